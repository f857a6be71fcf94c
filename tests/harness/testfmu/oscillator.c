/* Test FMU for the harness: a linear oscillator x'' + 2 zeta w0 x' + w0^2 x = F/m with an
 * exact step. Over one communication step the input is F(s) = F0 + F1*s (F1 from
 * fmi2SetRealInputDerivatives, else 0), whose response is the particular solution
 * x_p = a + c*s plus the homogeneous part advanced by the 2x2 matrix exponential, so
 * results are exact to rounding and a test can compare them with a closed form.
 *
 * Build variants (for the loader tests): -DTESTFMU_OMIT_DOSTEP leaves out fmi2DoStep,
 * -DTESTFMU_WRONG_VERSION makes fmi2GetVersion answer "1.0". */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi/fmi2_api.h"

enum { R_X, R_V, R_F, R_W0, R_M, R_ZETA, R_ANGLE, R_SPEED, R_DISCARD_AT, R_ANGLE_OUT, R_SPEED_OUT, R_F_OUT,
       R_TIME_OUT, R_RESOURCE, R_TEMP, R_TEMP_OUT, R_COUNT_ };
enum { I_COUNT, I_COUNT_OUT, I_STEPS, I_COUNT_ };
enum { B_DAMPED, B_DAMPED_OUT, B_COUNT_ };
enum { S_LABEL, S_LABEL_OUT, S_COUNT_ };

typedef enum { M_INSTANTIATED, M_INIT, M_STEP, M_STEP_FAILED, M_TERMINATED, M_ERROR } mode;

typedef struct osc {
    const fmi2CallbackFunctions *cb;
    char *name;
    mode mode;
    bool logging;
    double r[R_COUNT_];
    int steps;
    int count;
    fmi2Boolean damped;
    char *label;
    double time;
    double F_slope;
    double last_successful;
} osc;

static void logf_(osc *o, fmi2Status st, const char *cat, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void logf_(osc *o, fmi2Status st, const char *cat, const char *fmt, ...)
{
    if (!o->cb || !o->cb->logger) return;
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* The host treats the message as a format: pass ours through "%s". */
    o->cb->logger(o->cb->componentEnvironment, o->name, st, cat, "%s", msg);
}

static fmi2Status fail(osc *o, const char *fmt, const char *what)
{
    logf_(o, fmi2Error, "logStatusError", fmt, what);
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

static char *dup_str(const fmi2CallbackFunctions *cb, const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = alloc(cb, n);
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
    if (!uri || uri_to_path(uri, dir, sizeof dir) != 0) {
        logf_(o, fmi2Error, "logStatusError", "bad resource location '%s'", uri ? uri : "(null)");
        return NAN;
    }
    size_t n = strlen(dir);
    snprintf(path, sizeof path, "%s%svalue.txt", dir, n && dir[n - 1] == '/' ? "" : "/");
    FILE *f = fopen(path, "r");
    double v = NAN;
    if (!f || fscanf(f, "%lf", &v) != 1) logf_(o, fmi2Error, "logStatusError", "cannot read '%s'", path);
    if (f) fclose(f);
    return v;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
#ifdef TESTFMU_WRONG_VERSION
const char *fmi2GetVersion(void) { return "1.0"; }
#else
const char *fmi2GetVersion(void) { return fmi2Version; }
#endif

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[])
{
    (void)n;
    (void)cats;
    ((osc *)c)->logging = on;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging)
{
    (void)visible;
    (void)guid;
    if (type != fmi2CoSimulation || !name) return NULL;
    osc *o = alloc(cb, sizeof *o);
    if (!o) return NULL;
    o->cb = cb;
    o->name = dup_str(cb, name);
    o->label = dup_str(cb, "osc");
    if (!o->name || !o->label) {
        release(cb, o->name);
        release(cb, o->label);
        release(cb, o);
        return NULL;
    }
    o->logging = logging;
    o->mode = M_INSTANTIATED;
    o->r[R_X] = 1.0;
    o->r[R_W0] = 2.0;
    o->r[R_M] = 1.0;
    o->r[R_ZETA] = 0.1;
    o->r[R_DISCARD_AT] = -1.0;
    o->r[R_TEMP] = 300.0;
    o->r[R_RESOURCE] = read_resource(o, resources);
    if (isnan(o->r[R_RESOURCE])) {
        release(cb, o->name);
        release(cb, o->label);
        release(cb, o);
        return NULL;
    }
    if (logging) logf_(o, fmi2OK, "logEvents", "instantiated with resources at %s", resources);
    return o;
}

void fmi2FreeInstance(fmi2Component c)
{
    osc *o = c;
    if (!o) return;
    const fmi2CallbackFunctions *cb = o->cb;
    release(cb, o->name);
    release(cb, o->label);
    release(cb, o);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_def, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_def, fmi2Real stop)
{
    osc *o = c;
    (void)tol_def;
    (void)tol;
    (void)stop_def;
    (void)stop;
    if (o->mode != M_INSTANTIATED) return fail(o, "%s called in the wrong state", "fmi2SetupExperiment");
    o->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    osc *o = c;
    if (o->mode != M_INSTANTIATED) return fail(o, "%s called in the wrong state", "fmi2EnterInitializationMode");
    o->mode = M_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    osc *o = c;
    if (o->mode != M_INIT) return fail(o, "%s called in the wrong state", "fmi2ExitInitializationMode");
    if (!(o->r[R_W0] > 0.0) || !(o->r[R_M] > 0.0) || o->r[R_ZETA] < 0.0)
        return fail(o, "%s: w0 and m must be > 0, zeta >= 0", "fmi2ExitInitializationMode");
    o->mode = M_STEP;
    o->last_successful = o->time;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    osc *o = c;
    if (o->mode != M_STEP && o->mode != M_STEP_FAILED) return fail(o, "%s called in the wrong state", "fmi2Terminate");
    o->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    (void)c;
    return fmi2Error;
}

static void update_outputs(osc *o)
{
    o->r[R_ANGLE_OUT] = o->r[R_ANGLE];
    o->r[R_SPEED_OUT] = o->r[R_SPEED];
    o->r[R_F_OUT] = o->r[R_F];
    o->r[R_TIME_OUT] = o->time;
    o->r[R_TEMP_OUT] = o->r[R_TEMP];
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    osc *o = c;
    update_outputs(o);
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= R_COUNT_) return fail(o, "fmi2GetReal: %s", "unknown value reference");
        v[i] = o->r[vr[i]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case I_COUNT:
        case I_COUNT_OUT: v[i] = o->count; break;
        case I_STEPS: v[i] = o->steps; break;
        default: return fail(o, "fmi2GetInteger: %s", "unknown value reference");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= B_COUNT_) return fail(o, "fmi2GetBoolean: %s", "unknown value reference");
        v[i] = o->damped;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= S_COUNT_) return fail(o, "fmi2GetString: %s", "unknown value reference");
        v[i] = o->label;
    }
    return fmi2OK;
}

static bool before_step(const osc *o) { return o->mode == M_INSTANTIATED || o->mode == M_INIT; }

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        fmi2ValueReference r = vr[i];
        if (r == R_F) {
            if (o->mode == M_INSTANTIATED || o->mode > M_STEP) return fail(o, "fmi2SetReal: %s", "F not settable now");
            o->r[R_F] = v[i];
            o->F_slope = 0.0;
        } else if (r <= R_DISCARD_AT || r == R_TEMP) {
            if (!before_step(o)) return fail(o, "fmi2SetReal: %s", "parameters and start values are fixed after initialization");
            o->r[r] = v[i];
        } else {
            return fail(o, "fmi2SetReal: %s", "not a settable value reference");
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != I_COUNT) return fail(o, "fmi2SetInteger: %s", "not a settable value reference");
        if (o->mode == M_INSTANTIATED || o->mode > M_STEP) return fail(o, "fmi2SetInteger: %s", "count not settable now");
        o->count = v[i];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != B_DAMPED || !before_step(o)) return fail(o, "fmi2SetBoolean: %s", "not settable");
        o->damped = v[i] ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != S_LABEL || !before_step(o) || !v[i]) return fail(o, "fmi2SetString: %s", "not settable");
        char *s = dup_str(o->cb, v[i]);
        if (!s) return fail(o, "fmi2SetString: %s", "out of memory");
        release(o->cb, o->label);
        o->label = s;
    }
    return fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    (void)s;
    return fail(c, "%s is not supported", "fmi2GetFMUstate");
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s)
{
    (void)s;
    return fail(c, "%s is not supported", "fmi2SetFMUstate");
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{
    (void)s;
    return fail(c, "%s is not supported", "fmi2FreeFMUstate");
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n)
{
    (void)s;
    (void)n;
    return fail(c, "%s is not supported", "fmi2SerializedFMUstateSize");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n)
{
    (void)s;
    (void)b;
    (void)n;
    return fail(c, "%s is not supported", "fmi2SerializeFMUstate");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s)
{
    (void)s;
    (void)b;
    (void)n;
    return fail(c, "%s is not supported", "fmi2DeSerializeFMUstate");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference k[], size_t nk, const fmi2Real dk[], fmi2Real du[])
{
    (void)u, (void)nu, (void)k, (void)nk, (void)dk, (void)du;
    return fail(c, "%s is not supported", "fmi2GetDirectionalDerivative");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[])
{
    osc *o = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != R_F || order[i] != 1) return fail(o, "fmi2SetRealInputDerivatives: %s", "only dF/dt (order 1)");
        o->F_slope = v[i];
    }
    return fmi2OK;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[])
{
    (void)vr, (void)n, (void)order, (void)v;
    return fail(c, "%s is not supported", "fmi2GetRealOutputDerivatives");
}

#ifndef TESTFMU_OMIT_DOSTEP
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

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior)
{
    osc *o = c;
    (void)no_prior;
    if (o->mode != M_STEP) return fail(o, "%s called in the wrong state", "fmi2DoStep");
    if (t != o->time) {
        logf_(o, fmi2Error, "logStatusError",
              "fmi2DoStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t, o->time);
        o->mode = M_ERROR;
        return fmi2Error;
    }
    if (h < 0.0) return fail(o, "%s: negative step", "fmi2DoStep");
    if (h == 0.0) return fmi2OK;
    const double limit = o->r[R_DISCARD_AT];
    if (limit >= 0.0 && t + h > limit) {
        if (limit > t) {
            exact_step(o, limit - t);
            o->time = limit;
        }
        o->last_successful = o->time;
        o->mode = M_STEP_FAILED;
        logf_(o, fmi2Discard, "logStatusDiscard", "the step to t=%.17g passes discard_at=%.17g; stopped at %.17g",
              t + h, limit, o->time);
        return fmi2Discard;
    }
    exact_step(o, h);
    o->time = t + h;
    o->last_successful = o->time;
    o->steps++;
    return fmi2OK;
}
#endif

fmi2Status fmi2CancelStep(fmi2Component c) { return fail(c, "%s is not supported", "fmi2CancelStep"); }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v)
{
    osc *o = c;
    if (k != fmi2DoStepStatus) return fail(o, "fmi2GetStatus: %s", "only fmi2DoStepStatus");
    *v = o->mode == M_STEP_FAILED ? fmi2Discard : fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v)
{
    osc *o = c;
    if (k != fmi2LastSuccessfulTime) return fail(o, "fmi2GetRealStatus: %s", "only fmi2LastSuccessfulTime");
    *v = o->last_successful;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v)
{
    (void)k;
    (void)v;
    return fail(c, "%s is not supported", "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v)
{
    osc *o = c;
    if (k != fmi2Terminated) return fail(o, "fmi2GetBooleanStatus: %s", "only fmi2Terminated");
    *v = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v)
{
    (void)k;
    (void)v;
    return fail(c, "%s is not supported", "fmi2GetStringStatus");
}
