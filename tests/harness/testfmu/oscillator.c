/* Test FMU for the harness: a linear oscillator x'' + 2 zeta w0 x' + w0^2 x = F/m with an
 * exact step. Over one communication step the input is F(s) = F0 + F1*s (F1 from
 * fmi2SetRealInputDerivatives, else 0), whose response is the particular solution
 * x_p = a + c*s plus the homogeneous part advanced by the 2x2 matrix exponential, so
 * results are exact to rounding and a test can compare them with a closed form.
 *
 * The entry points are the project's FMI framework (src/fmi) over this file's callbacks.
 * Build variants for the loader tests (tests/harness/CMakeLists.txt): NoDoStep hides
 * fmi2DoStep with a version script, WrongVersion makes fmi2GetVersion answer "1.0";
 * Oscillator3 is the same model as an FMI 3.0 FMU, NoDoStep3 that without fmi3DoStep. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi/fmi_model.h"

enum { R_X, R_V, R_F, R_W0, R_M, R_ZETA, R_ANGLE, R_SPEED, R_DISCARD_AT, R_ANGLE_OUT, R_SPEED_OUT, R_F_OUT,
       R_TIME_OUT, R_RESOURCE, R_TEMP, R_TEMP_OUT, R_COUNT_ };
enum { I_COUNT, I_COUNT_OUT, I_STEPS, I_COUNT_ };
enum { B_DAMPED, B_DAMPED_OUT, B_COUNT_ };
enum { S_LABEL, S_LABEL_OUT, S_COUNT_ };

typedef struct osc {
    fmic_base base; /* must stay first */
    double r[R_COUNT_];
    int steps;
    int count;
    fmi2Boolean damped;
    char *label;
    double time;
    double F_slope;
    double last_successful;
} osc;

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* file:///a%20b/, file:/a, file://localhost/a -> /a b/ (a decoder of its own, so a test
 * of the host's encoder is not checked by the same code). */
static int uri_to_path(const char *uri, char *out, size_t size)
{
    const char *p;
    if (strncmp(uri, "file://localhost/", 17) == 0) p = uri + 16;
    else if (strncmp(uri, "file:///", 8) == 0) p = uri + 7;
    else if (strncmp(uri, "file:/", 6) == 0) p = uri + 5;
    else return -1;
    size_t n = 0;
    for (; *p; p++) {
        int c = (unsigned char)*p;
        if (c == '%') {
            unsigned v;
            if (!p[1] || !p[2] || sscanf(p + 1, "%2x", &v) != 1) return -1;
            c = (int)v;
            p += 2;
        }
        if (n + 1 >= size) return -1;
        out[n++] = (char)c;
    }
    out[n] = '\0';
    return 0;
}

static double read_resource(osc *o, const char *uri)
{
    char dir[4096], path[4200];
    /* FMI 2.0 hands a file: URI, FMI 3.0 (Oscillator3) an absolute directory path */
    bool bad = !uri || (uri[0] == '/' ? snprintf(dir, sizeof dir, "%s", uri) >= (int)sizeof dir
                                      : uri_to_path(uri, dir, sizeof dir) != 0);
    if (bad) {
        fmic_log(&o->base, fmi2Error, FMIC_LOG_ERROR, "bad resource location '%s'", uri ? uri : "(null)");
        return NAN;
    }
    size_t n = strlen(dir);
    snprintf(path, sizeof path, "%s%svalue.txt", dir, n && dir[n - 1] == '/' ? "" : "/");
    FILE *f = fopen(path, "r");
    double v = NAN;
    if (!f || fscanf(f, "%lf", &v) != 1) fmic_log(&o->base, fmi2Error, FMIC_LOG_ERROR, "cannot read '%s'", path);
    if (f) fclose(f);
    return v;
}

static int osc_instantiate(fmic_base *b, const char *resources)
{
    osc *o = (osc *)b;
    o->label = dup_str("osc");
    if (!o->label) return -1;
    o->r[R_X] = 1.0;
    o->r[R_W0] = 2.0;
    o->r[R_M] = 1.0;
    o->r[R_ZETA] = 0.1;
    o->r[R_DISCARD_AT] = -1.0;
    o->r[R_TEMP] = 300.0;
    o->r[R_RESOURCE] = read_resource(o, resources);
    if (isnan(o->r[R_RESOURCE])) return -1;
    fmic_log(b, fmi2OK, FMIC_LOG_EVENTS, "instantiated with resources at %s", resources);
    return 0;
}

static void osc_free(fmic_base *b) { free(((osc *)b)->label); }

static void osc_setup(fmic_base *b, int tol_def, double tol, double start, int stop_def, double stop)
{
    (void)tol_def, (void)tol, (void)stop_def, (void)stop;
    ((osc *)b)->time = start;
}

static int osc_exit_init(fmic_base *b, char *err, size_t errlen)
{
    osc *o = (osc *)b;
    if (!(o->r[R_W0] > 0.0) || !(o->r[R_M] > 0.0) || o->r[R_ZETA] < 0.0) {
        snprintf(err, errlen, "w0 and m must be > 0, zeta >= 0");
        return -1;
    }
    o->last_successful = o->time;
    return 0;
}

static double osc_time(const fmic_base *b) { return ((const osc *)b)->time; }
static double osc_last_successful(const fmic_base *b) { return ((const osc *)b)->last_successful; }

static void update_outputs(osc *o)
{
    o->r[R_ANGLE_OUT] = o->r[R_ANGLE];
    o->r[R_SPEED_OUT] = o->r[R_SPEED];
    o->r[R_F_OUT] = o->r[R_F];
    o->r[R_TIME_OUT] = o->time;
    o->r[R_TEMP_OUT] = o->r[R_TEMP];
}

static fmi2Status osc_get(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[], size_t n,
                          void *value)
{
    osc *o = (osc *)b;
    update_outputs(o);
    for (size_t i = 0; i < n; i++) {
        switch (t) {
        case FMIC_REAL:
            if (vr[i] >= R_COUNT_) return fmic_unknown_vr(b, fn, vr[i]);
            ((fmi2Real *)value)[i] = o->r[vr[i]];
            break;
        case FMIC_INTEGER:
            if (vr[i] >= I_COUNT_) return fmic_unknown_vr(b, fn, vr[i]);
            ((fmi2Integer *)value)[i] = vr[i] == I_STEPS ? o->steps : o->count;
            break;
        case FMIC_BOOLEAN:
            if (vr[i] >= B_COUNT_) return fmic_unknown_vr(b, fn, vr[i]);
            ((fmi2Boolean *)value)[i] = o->damped;
            break;
        case FMIC_STRING:
            if (vr[i] >= S_COUNT_) return fmic_unknown_vr(b, fn, vr[i]);
            ((fmi2String *)value)[i] = o->label;
            break;
        }
    }
    return fmi2OK;
}

static bool before_step(const osc *o)
{
    return o->base.state == FMIC_INSTANTIATED || o->base.state == FMIC_INIT_MODE;
}

static fmi2Status osc_set(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[], size_t n,
                          const void *value)
{
    osc *o = (osc *)b;
    for (size_t i = 0; i < n; i++) {
        const fmi2ValueReference r = vr[i];
        switch (t) {
        case FMIC_REAL:
            if (r == R_F) {
                if (o->base.state == FMIC_INSTANTIATED) return fmic_error(b, "%s: F not settable now", fn);
                o->r[R_F] = ((const fmi2Real *)value)[i];
                o->F_slope = 0.0;
            } else if (r <= R_DISCARD_AT || r == R_TEMP) {
                if (!before_step(o))
                    return fmic_error(b, "%s: parameters and start values are fixed after initialization", fn);
                o->r[r] = ((const fmi2Real *)value)[i];
            } else {
                return fmic_error(b, "%s: not a settable value reference", fn);
            }
            break;
        case FMIC_INTEGER:
            if (r != I_COUNT) return fmic_error(b, "%s: not a settable value reference", fn);
            if (o->base.state == FMIC_INSTANTIATED) return fmic_error(b, "%s: count not settable now", fn);
            o->count = ((const fmi2Integer *)value)[i];
            break;
        case FMIC_BOOLEAN:
            if (r != B_DAMPED || !before_step(o)) return fmic_error(b, "%s: not settable", fn);
            o->damped = ((const fmi2Boolean *)value)[i] ? fmi2True : fmi2False;
            break;
        case FMIC_STRING: {
            const char *v = ((const fmi2String *)value)[i];
            if (r != S_LABEL || !before_step(o) || !v) return fmic_error(b, "%s: not settable", fn);
            char *s = dup_str(v);
            if (!s) return fmic_error(b, "%s: out of memory", fn);
            free(o->label);
            o->label = s;
            break;
        }
        }
    }
    return fmi2OK;
}

static fmi2Status osc_input_derivatives(fmic_base *b, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], const fmi2Real v[])
{
    osc *o = (osc *)b;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != R_F || order[i] != 1)
            return fmic_error(b, "fmi2SetRealInputDerivatives: only dF/dt (order 1)");
        o->F_slope = v[i];
    }
    return fmi2OK;
}

/* Advances the state by h under F(s) = F0 + F1*s (see the file comment). */
static void exact_step(osc *o, double h)
{
    const double w0 = o->r[R_W0], m = o->r[R_M];
    const double zeta = o->damped ? o->r[R_ZETA] : 0.0;
    const double F0 = o->r[R_F], F1 = o->F_slope;
    const double c = F1 / (m * w0 * w0);
    const double a = (F0 / m - 2.0 * zeta * w0 * c) / (w0 * w0);
    const double ex = o->r[R_X] - a, ev = o->r[R_V] - c;
    double C, S;
    if (zeta < 1.0) {
        double wd = w0 * sqrt(1.0 - zeta * zeta);
        C = cos(wd * h);
        S = sin(wd * h) / wd;
    } else if (zeta == 1.0) {
        C = 1.0;
        S = h;
    } else {
        double wd = w0 * sqrt(zeta * zeta - 1.0);
        C = cosh(wd * h);
        S = sinh(wd * h) / wd;
    }
    const double g = exp(-zeta * w0 * h);
    const double nx = g * (C * ex + S * (zeta * w0 * ex + ev));
    const double nv = g * (C * ev + S * (-w0 * w0 * ex - zeta * w0 * ev));
    o->r[R_X] = a + c * h + nx;
    o->r[R_V] = c + nv;
    o->r[R_F] = F0 + F1 * h;
}

static fmi2Status osc_do_step(fmic_base *b, double t, double h, double tol)
{
    (void)tol; /* this FMU insists on exact communication points */
    osc *o = (osc *)b;
    if (t != o->time)
        return fmic_error(b, "fmi2DoStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t,
                          o->time);
    if (h == 0.0) return fmi2OK;
    const double limit = o->r[R_DISCARD_AT];
    if (limit >= 0.0 && t + h > limit) {
        if (limit > t) {
            exact_step(o, limit - t);
            o->time = limit;
        }
        o->last_successful = o->time;
        o->base.state = FMIC_STEP_FAILED;
        fmic_log(b, fmi2Discard, FMIC_LOG_WARNING, "the step to t=%.17g passes discard_at=%.17g; stopped at %.17g",
                 t + h, limit, o->time);
        return fmi2Discard;
    }
    exact_step(o, h);
    o->time = t + h;
    o->last_successful = o->time;
    o->steps++;
    return fmi2OK;
}

const fmic_model fmic_this_model = {
    .name = TESTFMU_ID,
    .guid = "{5c8a3f0e-8f0d-4d3e-9a57-harness-oscillator-1}",
    .interfaces = FMIC_IF_COSIM,
    .instance_size = sizeof(osc),
    .instantiate = osc_instantiate,
    .free_instance = osc_free,
    .setup_experiment = osc_setup,
    .exit_initialization = osc_exit_init,
    .time = osc_time,
    .get = osc_get,
    .set = osc_set,
    .do_step = osc_do_step,
    .last_successful_time = osc_last_successful,
    .input_derivatives = osc_input_derivatives,
};
