/* Test FMU for the system runner: x' = g*u with the input held over each communication
 * step, so fmi2DoStep is exact: x(t+h) = x(t) + h*g*u. It also samples an Integer and a
 * Boolean input at the start of each step (ticks_seen, flag_seen) and counts its steps
 * (steps, odd), so a system of two of these has a closed-form discrete solution for
 * each master algorithm: a loop a' = b, b' = -a is explicit Euler under Jacobi and
 * symplectic Euler under Gauss-Seidel. fail_at >= 0 makes a step that passes it return
 * fmi2Discard. The entry points are the project's FMI framework (src/fmi) over this file's
 * callbacks. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "fmi/fmi_model.h"

enum { R_X, R_U, R_G, R_FAIL_AT, R_TIME_OUT, R_COUNT_ };
enum { I_STEPS, I_TICKS_IN, I_TICKS_SEEN, I_COUNT_ };
enum { B_ODD, B_FLAG_IN, B_FLAG_SEEN, B_COUNT_ };

typedef struct integ {
    fmic_base base; /* must stay first */
    double r[R_COUNT_];
    int i[I_COUNT_];
    fmi2Boolean b[B_COUNT_];
    double time;
    double last_successful;
} integ;

static int ig_instantiate(fmic_base *b, const char *resources)
{
    (void)resources;
    integ *o = (integ *)b;
    o->r[R_G] = 1.0;
    o->r[R_FAIL_AT] = -1.0;
    return 0;
}

static void ig_free(fmic_base *b) { (void)b; }

static void ig_setup(fmic_base *b, int tol_def, double tol, double start, int stop_def, double stop)
{
    (void)tol_def, (void)tol, (void)stop_def, (void)stop;
    ((integ *)b)->time = start;
}

static int ig_exit_init(fmic_base *b, char *err, size_t errlen)
{
    (void)err, (void)errlen;
    integ *o = (integ *)b;
    o->last_successful = o->time;
    return 0;
}

static double ig_time(const fmic_base *b) { return ((const integ *)b)->time; }
static double ig_last_successful(const fmic_base *b) { return ((const integ *)b)->last_successful; }

static fmi2Status ig_get(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[], size_t n,
                         void *value)
{
    integ *o = (integ *)b;
    o->r[R_TIME_OUT] = o->time;
    o->b[B_ODD] = o->i[I_STEPS] % 2 == 1;
    for (size_t k = 0; k < n; k++) {
        switch (t) {
        case FMIC_REAL:
            if (vr[k] >= R_COUNT_) return fmic_unknown_vr(b, fn, vr[k]);
            ((fmi2Real *)value)[k] = o->r[vr[k]];
            break;
        case FMIC_INTEGER:
            if (vr[k] >= I_COUNT_) return fmic_unknown_vr(b, fn, vr[k]);
            ((fmi2Integer *)value)[k] = o->i[vr[k]];
            break;
        case FMIC_BOOLEAN:
            if (vr[k] >= B_COUNT_) return fmic_unknown_vr(b, fn, vr[k]);
            ((fmi2Boolean *)value)[k] = o->b[vr[k]];
            break;
        case FMIC_STRING:
            if (vr[k] != 0) return fmic_unknown_vr(b, fn, vr[k]);
            ((fmi2String *)value)[k] = o->base.instance_name;
            break;
        }
    }
    return fmi2OK;
}

static bool before_step(const integ *o)
{
    return o->base.state == FMIC_INSTANTIATED || o->base.state == FMIC_INIT_MODE;
}
static bool input_settable(const integ *o)
{
    return o->base.state == FMIC_INIT_MODE || o->base.state == FMIC_STEP_COMPLETE;
}

static fmi2Status ig_set(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[], size_t n,
                         const void *value)
{
    integ *o = (integ *)b;
    for (size_t k = 0; k < n; k++) {
        const fmi2ValueReference r = vr[k];
        switch (t) {
        case FMIC_REAL:
            if (r == R_U) {
                if (!input_settable(o)) return fmic_error(b, "%s: u is not settable now", fn);
            } else if (r == R_X || r == R_G || r == R_FAIL_AT) {
                if (!before_step(o))
                    return fmic_error(b, "%s: parameters and start values are fixed after initialization", fn);
            } else {
                return fmic_error(b, "%s: not a settable value reference", fn);
            }
            o->r[r] = ((const fmi2Real *)value)[k];
            break;
        case FMIC_INTEGER:
            if (r != I_TICKS_IN || !input_settable(o)) return fmic_error(b, "%s: not settable", fn);
            o->i[I_TICKS_IN] = ((const fmi2Integer *)value)[k];
            break;
        case FMIC_BOOLEAN:
            if (r != B_FLAG_IN || !input_settable(o)) return fmic_error(b, "%s: not settable", fn);
            o->b[B_FLAG_IN] = ((const fmi2Boolean *)value)[k] ? fmi2True : fmi2False;
            break;
        case FMIC_STRING:
            return fmic_error(b, "%s: nothing is settable", fn);
        }
    }
    return fmi2OK;
}

static fmi2Status ig_do_step(fmic_base *b, double t, double h, double tol)
{
    (void)tol; /* this FMU insists on exact communication points */
    integ *o = (integ *)b;
    if (t != o->time)
        return fmic_error(b, "fmi2DoStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t,
                          o->time);
    if (!(h > 0.0)) return fmic_error(b, "fmi2DoStep: the step must be > 0");
    if (o->r[R_FAIL_AT] >= 0.0 && t + h > o->r[R_FAIL_AT]) {
        o->base.state = FMIC_STEP_FAILED;
        fmic_log(b, fmi2Discard, FMIC_LOG_WARNING, "the step to t=%.17g passes fail_at=%.17g", t + h,
                 o->r[R_FAIL_AT]);
        return fmi2Discard;
    }
    o->r[R_X] += h * (o->r[R_G] * o->r[R_U]);
    o->i[I_TICKS_SEEN] = o->i[I_TICKS_IN];
    o->b[B_FLAG_SEEN] = o->b[B_FLAG_IN];
    o->i[I_STEPS]++;
    o->time = t + h;
    o->last_successful = o->time;
    return fmi2OK;
}

const fmic_model fmic_this_model = {
    .name = TESTFMU_ID,
    .guid = "{6d2b1c7e-3a41-4f0e-8c55-harness-integrator-" TESTFMU_ID "}",
    .interfaces = FMIC_IF_COSIM,
    .instance_size = sizeof(integ),
    .instantiate = ig_instantiate,
    .free_instance = ig_free,
    .setup_experiment = ig_setup,
    .exit_initialization = ig_exit_init,
    .time = ig_time,
    .get = ig_get,
    .set = ig_set,
    .do_step = ig_do_step,
    .last_successful_time = ig_last_successful,
};
