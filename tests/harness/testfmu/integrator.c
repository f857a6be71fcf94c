/* Test FMU for the system runner: x' = g*u with the input held over each communication
 * step, so fmi2DoStep is exact: x(t+h) = x(t) + h*g*u. It also samples an Integer and a
 * Boolean input at the start of each step (ticks_seen, flag_seen) and counts its steps
 * (steps, odd), so a system of two of these has a closed-form discrete solution for
 * each master algorithm: a loop a' = b, b' = -a is explicit Euler under Jacobi and
 * symplectic Euler under Gauss-Seidel. fail_at >= 0 makes a step that passes it return
 * fmi2Discard. */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi/fmi2_api.h"

enum { R_X, R_U, R_G, R_FAIL_AT, R_TIME_OUT, R_COUNT_ };
enum { I_STEPS, I_TICKS_IN, I_TICKS_SEEN, I_COUNT_ };
enum { B_ODD, B_FLAG_IN, B_FLAG_SEEN, B_COUNT_ };

typedef enum { M_INSTANTIATED, M_INIT, M_STEP, M_STEP_FAILED, M_TERMINATED, M_ERROR } mode;

typedef struct integ {
    const fmi2CallbackFunctions *cb;
    char *name;
    mode mode;
    double r[R_COUNT_];
    int i[I_COUNT_];
    fmi2Boolean b[B_COUNT_];
    double time;
    double last_successful;
} integ;

static void say(integ *o, fmi2Status st, const char *cat, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void say(integ *o, fmi2Status st, const char *cat, const char *fmt, ...)
{
    if (!o->cb || !o->cb->logger) return;
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    o->cb->logger(o->cb->componentEnvironment, o->name, st, cat, "%s", msg);
}

static fmi2Status fail(integ *o, const char *what)
{
    say(o, fmi2Error, "logStatusError", "%s", what);
    return fmi2Error;
}

static void *alloc(const fmi2CallbackFunctions *cb, size_t n)
{
    return cb && cb->allocateMemory ? cb->allocateMemory(1, n) : calloc(1, n);
}

static void release(const fmi2CallbackFunctions *cb, void *p)
{
    if (cb && cb->freeMemory) cb->freeMemory(p);
    else free(p);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[])
{
    (void)c, (void)on, (void)n, (void)cats;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging)
{
    (void)guid, (void)resources, (void)visible, (void)logging;
    if (type != fmi2CoSimulation || !name) return NULL;
    integ *o = alloc(cb, sizeof *o);
    if (!o) return NULL;
    size_t n = strlen(name) + 1;
    o->name = alloc(cb, n);
    if (!o->name) {
        release(cb, o);
        return NULL;
    }
    memcpy(o->name, name, n);
    o->cb = cb;
    o->mode = M_INSTANTIATED;
    o->r[R_G] = 1.0;
    o->r[R_FAIL_AT] = -1.0;
    return o;
}

void fmi2FreeInstance(fmi2Component c)
{
    integ *o = c;
    if (!o) return;
    const fmi2CallbackFunctions *cb = o->cb;
    release(cb, o->name);
    release(cb, o);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_def, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_def, fmi2Real stop)
{
    integ *o = c;
    (void)tol_def, (void)tol, (void)stop_def, (void)stop;
    if (o->mode != M_INSTANTIATED) return fail(o, "fmi2SetupExperiment called in the wrong state");
    o->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    integ *o = c;
    if (o->mode != M_INSTANTIATED) return fail(o, "fmi2EnterInitializationMode called in the wrong state");
    o->mode = M_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    integ *o = c;
    if (o->mode != M_INIT) return fail(o, "fmi2ExitInitializationMode called in the wrong state");
    o->mode = M_STEP;
    o->last_successful = o->time;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    integ *o = c;
    if (o->mode != M_STEP && o->mode != M_STEP_FAILED) return fail(o, "fmi2Terminate called in the wrong state");
    o->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) { return fail(c, "fmi2Reset is not supported"); }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    integ *o = c;
    o->r[R_TIME_OUT] = o->time;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= R_COUNT_) return fail(o, "fmi2GetReal: unknown value reference");
        v[k] = o->r[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    integ *o = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= I_COUNT_) return fail(o, "fmi2GetInteger: unknown value reference");
        v[k] = o->i[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    integ *o = c;
    o->b[B_ODD] = o->i[I_STEPS] % 2 == 1;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= B_COUNT_) return fail(o, "fmi2GetBoolean: unknown value reference");
        v[k] = o->b[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    integ *o = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != 0) return fail(o, "fmi2GetString: unknown value reference");
        v[k] = o->name;
    }
    return fmi2OK;
}

static bool before_step(const integ *o) { return o->mode == M_INSTANTIATED || o->mode == M_INIT; }
static bool input_settable(const integ *o) { return o->mode == M_INIT || o->mode == M_STEP; }

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    integ *o = c;
    for (size_t k = 0; k < n; k++) {
        fmi2ValueReference r = vr[k];
        if (r == R_U) {
            if (!input_settable(o)) return fail(o, "fmi2SetReal: u is not settable now");
        } else if (r == R_X || r == R_G || r == R_FAIL_AT) {
            if (!before_step(o)) return fail(o, "fmi2SetReal: parameters and start values are fixed after initialization");
        } else {
            return fail(o, "fmi2SetReal: not a settable value reference");
        }
        o->r[r] = v[k];
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    integ *o = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != I_TICKS_IN || !input_settable(o)) return fail(o, "fmi2SetInteger: not settable");
        o->i[I_TICKS_IN] = v[k];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    integ *o = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] != B_FLAG_IN || !input_settable(o)) return fail(o, "fmi2SetBoolean: not settable");
        o->b[B_FLAG_IN] = v[k] ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    (void)vr, (void)n, (void)v;
    return fail(c, "fmi2SetString: nothing is settable");
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    (void)s;
    return fail(c, "fmi2GetFMUstate is not supported");
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s)
{
    (void)s;
    return fail(c, "fmi2SetFMUstate is not supported");
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    (void)s;
    return fail(c, "fmi2FreeFMUstate is not supported");
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n)
{
    (void)s, (void)n;
    return fail(c, "fmi2SerializedFMUstateSize is not supported");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n)
{
    (void)s, (void)b, (void)n;
    return fail(c, "fmi2SerializeFMUstate is not supported");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s)
{
    (void)s, (void)b, (void)n;
    return fail(c, "fmi2DeSerializeFMUstate is not supported");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference k[], size_t nk, const fmi2Real dk[], fmi2Real du[])
{
    (void)u, (void)nu, (void)k, (void)nk, (void)dk, (void)du;
    return fail(c, "fmi2GetDirectionalDerivative is not supported");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[])
{
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "fmi2SetRealInputDerivatives is not supported (canInterpolateInputs=false)");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[])
{
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "fmi2GetRealOutputDerivatives is not supported");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior)
{
    integ *o = c;
    (void)no_prior;
    if (o->mode != M_STEP) return fail(o, "fmi2DoStep called in the wrong state");
    if (t != o->time) {
        say(o, fmi2Error, "logStatusError", "fmi2DoStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t,
            o->time);
        o->mode = M_ERROR;
        return fmi2Error;
    }
    if (!(h > 0.0)) return fail(o, "fmi2DoStep: the step must be > 0");
    if (o->r[R_FAIL_AT] >= 0.0 && t + h > o->r[R_FAIL_AT]) {
        o->mode = M_STEP_FAILED;
        say(o, fmi2Discard, "logStatusDiscard", "the step to t=%.17g passes fail_at=%.17g", t + h, o->r[R_FAIL_AT]);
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

fmi2Status fmi2CancelStep(fmi2Component c) { return fail(c, "fmi2CancelStep is not supported"); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v)
{
    integ *o = c;
    if (k != fmi2DoStepStatus) return fail(o, "fmi2GetStatus: only fmi2DoStepStatus");
    *v = o->mode == M_STEP_FAILED ? fmi2Discard : fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v)
{
    integ *o = c;
    if (k != fmi2LastSuccessfulTime) return fail(o, "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
    *v = o->last_successful;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v)
{
    (void)k, (void)v;
    return fail(c, "fmi2GetIntegerStatus is not supported");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v)
{
    integ *o = c;
    if (k != fmi2Terminated) return fail(o, "fmi2GetBooleanStatus: only fmi2Terminated");
    *v = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v)
{
    (void)k, (void)v;
    return fail(c, "fmi2GetStringStatus is not supported");
}
