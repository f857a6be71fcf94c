/* Instance lifecycle, logger and call wrappers (see fr_instance.h). */
#include "fr_instance.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

struct fr_instance {
    fmi2CallbackFunctions callbacks; /* must stay valid while the FMU lives: it may keep the pointer */
    const fr_fmu *fmu;
    const fr_model_description *md;
    fmi2Component c;
    char *name;
    bool log_calls;
    bool fatal;
    FILE *log;
};

const char *fr_status_name(fmi2Status s)
{
    switch (s) {
    case fmi2OK: return "fmi2OK";
    case fmi2Warning: return "fmi2Warning";
    case fmi2Discard: return "fmi2Discard";
    case fmi2Error: return "fmi2Error";
    case fmi2Fatal: return "fmi2Fatal";
    case fmi2Pending: return "fmi2Pending";
    }
    return "(invalid status)";
}

static const char *short_status(fmi2Status s)
{
    const char *n = fr_status_name(s);
    return strncmp(n, "fmi2", 4) == 0 ? n + 4 : n;
}

/* The logger: the message is a printf format with the variadic arguments (FMI 2.0,
 * section 2.1.5); the environment is our instance, but a careless FMU may pass NULL. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    FILE *out = env ? ((fr_instance *)env)->log : stderr;
    char small[512];
    char *msg = small;
    if (message) {
        va_list ap, ap2;
        va_start(ap, message);
        va_copy(ap2, ap);
        int n = vsnprintf(small, sizeof small, message, ap);
        if (n >= (int)sizeof small && (msg = malloc((size_t)n + 1)) != NULL)
            vsnprintf(msg, (size_t)n + 1, message, ap2);
        else if (n >= (int)sizeof small)
            msg = small;
        else if (n < 0)
            snprintf(small, sizeof small, "%s", message);
        va_end(ap2);
        va_end(ap);
    } else {
        small[0] = '\0';
    }
    size_t len = strlen(msg);
    while (len > 0 && (msg[len - 1] == '\n' || msg[len - 1] == '\r')) len--;
    fprintf(out, "[%s] %s %s: %.*s\n", instance ? instance : "?", short_status(status), category ? category : "",
            (int)len, msg);
    fflush(out);
    if (msg != small) free(msg);
}

/* ---- a small growable string for the call log ---- */
typedef struct sbuf {
    char *p;
    size_t n, cap;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) PORT_PRINTF(2, 3);
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int k = b->p ? vsnprintf(b->p + b->n, b->cap - b->n, fmt, ap) : -2;
        va_end(ap);
        if (k >= 0 && (size_t)k < b->cap - b->n) {
            b->n += (size_t)k;
            return;
        }
        size_t need = b->cap ? b->cap * 2 : 256;
        while (k >= 0 && need < b->n + (size_t)k + 1) need *= 2;
        char *q = realloc(b->p, need);
        if (!q) return;
        b->p = q;
        b->cap = need;
    }
}

static void sb_vrs(sbuf *b, const fmi2ValueReference vr[], size_t n)
{
    sb_printf(b, "vr=[");
    for (size_t k = 0; k < n; k++) sb_printf(b, "%s%u", k ? ", " : "", (unsigned)vr[k]);
    sb_printf(b, "], nvr=%zu", n);
}

static void sb_reals(sbuf *b, const char *label, const fmi2Real v[], size_t n)
{
    sb_printf(b, ", %s=[", label);
    for (size_t k = 0; v && k < n; k++) sb_printf(b, "%s%.17g", k ? ", " : "", v[k]);
    sb_printf(b, "]");
}

static void sb_ints(sbuf *b, const char *label, const int v[], size_t n)
{
    sb_printf(b, ", %s=[", label);
    for (size_t k = 0; v && k < n; k++) sb_printf(b, "%s%d", k ? ", " : "", v[k]);
    sb_printf(b, "]");
}

static void sb_bools(sbuf *b, const fmi2Boolean v[], size_t n)
{
    sb_printf(b, ", value=[");
    for (size_t k = 0; v && k < n; k++) sb_printf(b, "%s%s", k ? ", " : "", v[k] ? "fmi2True" : "fmi2False");
    sb_printf(b, "]");
}

static void sb_strings(sbuf *b, const fmi2String v[], size_t n)
{
    sb_printf(b, ", value=[");
    for (size_t k = 0; v && k < n; k++) {
        if (v[k])
            sb_printf(b, "%s\"%s\"", k ? ", " : "", v[k]);
        else
            sb_printf(b, "%sNULL", k ? ", " : "");
    }
    sb_printf(b, "]");
}

static const char *tf(fmi2Boolean x) { return x ? "fmi2True" : "fmi2False"; }

static void log_call(fr_instance *i, const char *fn, sbuf *args, fmi2Status s)
{
    fprintf(i->log, "%s(%s) -> %s\n", fn, args && args->p ? args->p : "", fr_status_name(s));
    fflush(i->log);
    if (args) free(args->p);
}

static fmi2Status track(fr_instance *i, fmi2Status s)
{
    if (s == fmi2Fatal) i->fatal = true;
    return s;
}

/* False (and a log line) if the call must not reach the FMU. */
static bool ready(fr_instance *i, bool present, const char *fn)
{
    if (i->fatal) {
        fprintf(i->log, "fmurun: not calling %s: the instance returned fmi2Fatal before\n", fn);
        return false;
    }
    if (!present) {
        fprintf(i->log, "fmurun: the FMU does not export %s\n", fn);
        return false;
    }
    return true;
}

#define PRESENT(f) (i->fmu->api.f != NULL)

fr_instance *fr_instance_new(const fr_fmu *fmu, const fr_model_description *md, const fr_instance_options *opt,
                             fr_error *err)
{
    if (!(opt && opt->model_exchange) && !md->cs.present) {
        fr_error_set(err, "the FMU has no <CoSimulation> interface (it is Model Exchange only: run it "
                          "with --me)");
        return NULL;
    }
    fr_instance *i = calloc(1, sizeof *i);
    if (!i) {
        fr_error_set(err, "out of memory");
        return NULL;
    }
    const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, i};
    memcpy(&i->callbacks, &cb, sizeof cb);
    i->fmu = fmu;
    i->md = md;
    i->log = opt && opt->log ? opt->log : stderr;
    i->log_calls = opt && opt->log_calls;
    i->name = strdup(opt && opt->name ? opt->name : md->model_identifier);
    if (!i->name) {
        free(i);
        fr_error_set(err, "out of memory");
        return NULL;
    }
    fmi2Boolean visible = opt && opt->visible, logging = opt && opt->logging_on;
    const bool me = opt && opt->model_exchange;

    i->c = fmu->api.Instantiate(i->name, me ? fmi2ModelExchange : fmi2CoSimulation, md->guid, fmu->resource_uri,
                                &i->callbacks, visible, logging);
    if (i->log_calls) {
        fprintf(i->log,
                "fmi2Instantiate(instanceName=\"%s\", fmuType=%s, fmuGUID=\"%s\", "
                "fmuResourceLocation=\"%s\", functions=%p, visible=%s, loggingOn=%s) -> %p\n",
                i->name, me ? "fmi2ModelExchange" : "fmi2CoSimulation", md->guid, fmu->resource_uri,
                (const void *)&i->callbacks, tf(visible), tf(logging), i->c);
        fflush(i->log);
    }
    if (!i->c) {
        fr_error_set(err, "fmi2Instantiate(\"%s\") failed (returned NULL)", i->name);
        free(i->name);
        free(i);
        return NULL;
    }
    return i;
}

void fr_instance_free(fr_instance *i)
{
    if (!i) return;
    if (i->c && !i->fatal) {
        i->fmu->api.FreeInstance(i->c);
        if (i->log_calls) {
            fprintf(i->log, "fmi2FreeInstance()\n");
            fflush(i->log);
        }
    }
    free(i->name);
    free(i);
}

const char *fr_instance_name(const fr_instance *i) { return i->name; }
fmi2Component fr_instance_component(const fr_instance *i) { return i->c; }
const fr_fmi2_api *fr_instance_api(const fr_instance *i) { return &i->fmu->api; }
bool fr_instance_fatal(const fr_instance *i) { return i->fatal; }

fmi2Status fr_set_debug_logging(fr_instance *i, fmi2Boolean on, size_t n, const fmi2String cats[])
{
    if (!ready(i, PRESENT(SetDebugLogging), "fmi2SetDebugLogging")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetDebugLogging(i->c, on, n, cats);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "loggingOn=%s, nCategories=%zu", tf(on), n);
        sb_strings(&b, cats, n);
        log_call(i, "fmi2SetDebugLogging", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_setup_experiment(fr_instance *i, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop)
{
    if (!ready(i, PRESENT(SetupExperiment), "fmi2SetupExperiment")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetupExperiment(i->c, tol_defined, tol, start, stop_defined, stop);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "toleranceDefined=%s, tolerance=%.17g, startTime=%.17g, stopTimeDefined=%s, stopTime=%.17g",
                  tf(tol_defined), tol, start, tf(stop_defined), stop);
        log_call(i, "fmi2SetupExperiment", &b, s);
    }
    return track(i, s);
}

#define SIMPLE_CALL(wrapper, field, fname)                                 \
    fmi2Status wrapper(fr_instance *i)                                     \
    {                                                                      \
        if (!ready(i, PRESENT(field), fname)) return fmi2Error;            \
        fmi2Status s = i->fmu->api.field(i->c);                            \
        if (i->log_calls) log_call(i, fname, NULL, s);                     \
        return track(i, s);                                                \
    }
SIMPLE_CALL(fr_enter_initialization_mode, EnterInitializationMode, "fmi2EnterInitializationMode")
SIMPLE_CALL(fr_exit_initialization_mode, ExitInitializationMode, "fmi2ExitInitializationMode")
SIMPLE_CALL(fr_terminate, Terminate, "fmi2Terminate")
SIMPLE_CALL(fr_reset, Reset, "fmi2Reset")
SIMPLE_CALL(fr_cancel_step, CancelStep, "fmi2CancelStep")
#undef SIMPLE_CALL

fmi2Status fr_get_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    if (!ready(i, PRESENT(GetReal), "fmi2GetReal")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetReal(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_reals(&b, "value", s <= fmi2Warning ? v : NULL, n);
        log_call(i, "fmi2GetReal", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    if (!ready(i, PRESENT(GetInteger), "fmi2GetInteger")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetInteger(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "value", s <= fmi2Warning ? v : NULL, n);
        log_call(i, "fmi2GetInteger", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    if (!ready(i, PRESENT(GetBoolean), "fmi2GetBoolean")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetBoolean(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_bools(&b, s <= fmi2Warning ? v : NULL, n);
        log_call(i, "fmi2GetBoolean", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    if (!ready(i, PRESENT(GetString), "fmi2GetString")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetString(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_strings(&b, s <= fmi2Warning ? v : NULL, n);
        log_call(i, "fmi2GetString", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    if (!ready(i, PRESENT(SetReal), "fmi2SetReal")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetReal(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_reals(&b, "value", v, n);
        log_call(i, "fmi2SetReal", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    if (!ready(i, PRESENT(SetInteger), "fmi2SetInteger")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetInteger(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "value", v, n);
        log_call(i, "fmi2SetInteger", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    if (!ready(i, PRESENT(SetBoolean), "fmi2SetBoolean")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetBoolean(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_bools(&b, v, n);
        log_call(i, "fmi2SetBoolean", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    if (!ready(i, PRESENT(SetString), "fmi2SetString")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetString(i->c, vr, n, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_strings(&b, v, n);
        log_call(i, "fmi2SetString", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_real_input_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                         const fmi2Integer order[], const fmi2Real v[])
{
    if (!ready(i, PRESENT(SetRealInputDerivatives), "fmi2SetRealInputDerivatives")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetRealInputDerivatives(i->c, vr, n, order, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "order", order, n);
        sb_reals(&b, "value", v, n);
        log_call(i, "fmi2SetRealInputDerivatives", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_real_output_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                          const fmi2Integer order[], fmi2Real v[])
{
    if (!ready(i, PRESENT(GetRealOutputDerivatives), "fmi2GetRealOutputDerivatives")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetRealOutputDerivatives(i->c, vr, n, order, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "order", order, n);
        sb_reals(&b, "value", s <= fmi2Warning ? v : NULL, n);
        log_call(i, "fmi2GetRealOutputDerivatives", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_do_step(fr_instance *i, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior)
{
    if (!ready(i, PRESENT(DoStep), "fmi2DoStep")) return fmi2Error;
    fmi2Status s = i->fmu->api.DoStep(i->c, t, h, no_set_prior);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "currentCommunicationPoint=%.17g, communicationStepSize=%.17g, noSetFMUStatePriorToCurrentPoint=%s",
                  t, h, tf(no_set_prior));
        log_call(i, "fmi2DoStep", &b, s);
    }
    return track(i, s);
}

static const char *kind_name(fmi2StatusKind k)
{
    switch (k) {
    case fmi2DoStepStatus: return "fmi2DoStepStatus";
    case fmi2PendingStatus: return "fmi2PendingStatus";
    case fmi2LastSuccessfulTime: return "fmi2LastSuccessfulTime";
    case fmi2Terminated: return "fmi2Terminated";
    }
    return "?";
}

fmi2Status fr_get_status(fr_instance *i, fmi2StatusKind k, fmi2Status *v)
{
    if (!ready(i, PRESENT(GetStatus), "fmi2GetStatus")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetStatus(i->c, k, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%s", kind_name(k), s <= fmi2Warning ? fr_status_name(*v) : "?");
        log_call(i, "fmi2GetStatus", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_real_status(fr_instance *i, fmi2StatusKind k, fmi2Real *v)
{
    if (!ready(i, PRESENT(GetRealStatus), "fmi2GetRealStatus")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetRealStatus(i->c, k, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%.17g", kind_name(k), s <= fmi2Warning ? *v : 0.0);
        log_call(i, "fmi2GetRealStatus", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_integer_status(fr_instance *i, fmi2StatusKind k, fmi2Integer *v)
{
    if (!ready(i, PRESENT(GetIntegerStatus), "fmi2GetIntegerStatus")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetIntegerStatus(i->c, k, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%d", kind_name(k), s <= fmi2Warning ? *v : 0);
        log_call(i, "fmi2GetIntegerStatus", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_boolean_status(fr_instance *i, fmi2StatusKind k, fmi2Boolean *v)
{
    if (!ready(i, PRESENT(GetBooleanStatus), "fmi2GetBooleanStatus")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetBooleanStatus(i->c, k, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%s", kind_name(k), s <= fmi2Warning ? tf(*v) : "?");
        log_call(i, "fmi2GetBooleanStatus", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_string_status(fr_instance *i, fmi2StatusKind k, fmi2String *v)
{
    if (!ready(i, PRESENT(GetStringStatus), "fmi2GetStringStatus")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetStringStatus(i->c, k, v);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=\"%s\"", kind_name(k), s <= fmi2Warning && *v ? *v : "");
        log_call(i, "fmi2GetStringStatus", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_fmu_state(fr_instance *i, fmi2FMUstate *st)
{
    if (!ready(i, PRESENT(GetFMUstate), "fmi2GetFMUstate")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetFMUstate(i->c, st);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p", s <= fmi2Warning ? *st : NULL);
        log_call(i, "fmi2GetFMUstate", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_fmu_state(fr_instance *i, fmi2FMUstate st)
{
    if (!ready(i, PRESENT(SetFMUstate), "fmi2SetFMUstate")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetFMUstate(i->c, st);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p", st);
        log_call(i, "fmi2SetFMUstate", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_free_fmu_state(fr_instance *i, fmi2FMUstate *st)
{
    if (!ready(i, PRESENT(FreeFMUstate), "fmi2FreeFMUstate")) return fmi2Error;
    void *before = *st;
    fmi2Status s = i->fmu->api.FreeFMUstate(i->c, st);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p", before);
        log_call(i, "fmi2FreeFMUstate", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_serialized_fmu_state_size(fr_instance *i, fmi2FMUstate st, size_t *size)
{
    if (!ready(i, PRESENT(SerializedFMUstateSize), "fmi2SerializedFMUstateSize")) return fmi2Error;
    fmi2Status s = i->fmu->api.SerializedFMUstateSize(i->c, st, size);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p, size=%zu", st, s <= fmi2Warning ? *size : (size_t)0);
        log_call(i, "fmi2SerializedFMUstateSize", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_serialize_fmu_state(fr_instance *i, fmi2FMUstate st, fmi2Byte buf[], size_t size)
{
    if (!ready(i, PRESENT(SerializeFMUstate), "fmi2SerializeFMUstate")) return fmi2Error;
    fmi2Status s = i->fmu->api.SerializeFMUstate(i->c, st, buf, size);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p, serializedState=%p, size=%zu", st, (void *)buf, size);
        log_call(i, "fmi2SerializeFMUstate", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_deserialize_fmu_state(fr_instance *i, const fmi2Byte buf[], size_t size, fmi2FMUstate *st)
{
    if (!ready(i, PRESENT(DeSerializeFMUstate), "fmi2DeSerializeFMUstate")) return fmi2Error;
    fmi2Status s = i->fmu->api.DeSerializeFMUstate(i->c, buf, size, st);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "serializedState=%p, size=%zu, FMUstate=%p", (const void *)buf, size,
                  s <= fmi2Warning ? *st : NULL);
        log_call(i, "fmi2DeSerializeFMUstate", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_directional_derivative(fr_instance *i, const fmi2ValueReference unknown[], size_t nu,
                                         const fmi2ValueReference known[], size_t nk, const fmi2Real dv_known[],
                                         fmi2Real dv_unknown[])
{
    if (!ready(i, PRESENT(GetDirectionalDerivative), "fmi2GetDirectionalDerivative")) return fmi2Error;
    fmi2Status s = i->fmu->api.GetDirectionalDerivative(i->c, unknown, nu, known, nk, dv_known, dv_unknown);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "vUnknown_ref=");
        sb_vrs(&b, unknown, nu);
        sb_printf(&b, ", vKnown_ref=");
        sb_vrs(&b, known, nk);
        sb_reals(&b, "dvKnown", dv_known, nk);
        sb_reals(&b, "dvUnknown", s <= fmi2Warning ? dv_unknown : NULL, nu);
        log_call(i, "fmi2GetDirectionalDerivative", &b, s);
    }
    return track(i, s);
}

/* ---- Model Exchange ---- */

fmi2Status fr_enter_event_mode(fr_instance *i)
{
    if (!ready(i, PRESENT(EnterEventMode), "fmi2EnterEventMode")) return fmi2Error;
    fmi2Status s = i->fmu->api.EnterEventMode(i->c);
    if (i->log_calls) log_call(i, "fmi2EnterEventMode", NULL, s);
    return track(i, s);
}

fmi2Status fr_enter_continuous_time_mode(fr_instance *i)
{
    if (!ready(i, PRESENT(EnterContinuousTimeMode), "fmi2EnterContinuousTimeMode")) return fmi2Error;
    fmi2Status s = i->fmu->api.EnterContinuousTimeMode(i->c);
    if (i->log_calls) log_call(i, "fmi2EnterContinuousTimeMode", NULL, s);
    return track(i, s);
}

fmi2Status fr_new_discrete_states(fr_instance *i, fmi2EventInfo *e)
{
    if (!ready(i, PRESENT(NewDiscreteStates), "fmi2NewDiscreteStates")) return fmi2Error;
    fmi2Status s = i->fmu->api.NewDiscreteStates(i->c, e);
    if (i->log_calls) {
        sbuf b = {0};
        if (s <= fmi2Warning)
            sb_printf(&b, "newDiscreteStatesNeeded=%s, terminateSimulation=%s, nominalsOfContinuousStatesChanged=%s, "
                      "valuesOfContinuousStatesChanged=%s, nextEventTimeDefined=%s, nextEventTime=%.17g",
                      tf(e->newDiscreteStatesNeeded), tf(e->terminateSimulation),
                      tf(e->nominalsOfContinuousStatesChanged), tf(e->valuesOfContinuousStatesChanged),
                      tf(e->nextEventTimeDefined), e->nextEventTime);
        log_call(i, "fmi2NewDiscreteStates", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_completed_integrator_step(fr_instance *i, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                        fmi2Boolean *terminate)
{
    if (!ready(i, PRESENT(CompletedIntegratorStep), "fmi2CompletedIntegratorStep")) return fmi2Error;
    fmi2Status s = i->fmu->api.CompletedIntegratorStep(i->c, no_set_prior, enter_event, terminate);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "noSetFMUStatePriorToCurrentPoint=%s, enterEventMode=%s, terminateSimulation=%s",
                  tf(no_set_prior), s <= fmi2Warning ? tf(*enter_event) : "?",
                  s <= fmi2Warning ? tf(*terminate) : "?");
        log_call(i, "fmi2CompletedIntegratorStep", &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_time(fr_instance *i, fmi2Real t)
{
    if (!ready(i, PRESENT(SetTime), "fmi2SetTime")) return fmi2Error;
    fmi2Status s = i->fmu->api.SetTime(i->c, t);
    if (i->log_calls) {
        sbuf b = {0};
        sb_printf(&b, "time=%.17g", t);
        log_call(i, "fmi2SetTime", &b, s);
    }
    return track(i, s);
}

/* The calls with a Real array and its length, logged the same way. */
#define ARRAY_CALL(wrapper, field, fname, label, out)                                   \
    fmi2Status wrapper(fr_instance *i, ARRAY_CALL_T_##out x[], size_t n)                \
    {                                                                                   \
        if (!ready(i, PRESENT(field), fname)) return fmi2Error;                         \
        fmi2Status s = i->fmu->api.field(i->c, x, n);                                   \
        if (i->log_calls) {                                                             \
            sbuf b = {0};                                                               \
            sb_printf(&b, "n=%zu", n);                                                  \
            sb_reals(&b, label, (out) && s > fmi2Warning ? NULL : x, n);                \
            log_call(i, fname, &b, s);                                                  \
        }                                                                               \
        return track(i, s);                                                             \
    }
#define ARRAY_CALL_T_0 const fmi2Real
#define ARRAY_CALL_T_1 fmi2Real
ARRAY_CALL(fr_set_continuous_states, SetContinuousStates, "fmi2SetContinuousStates", "x", 0)
ARRAY_CALL(fr_get_derivatives, GetDerivatives, "fmi2GetDerivatives", "derivatives", 1)
ARRAY_CALL(fr_get_event_indicators, GetEventIndicators, "fmi2GetEventIndicators", "eventIndicators", 1)
ARRAY_CALL(fr_get_continuous_states, GetContinuousStates, "fmi2GetContinuousStates", "x", 1)
#undef ARRAY_CALL
#undef ARRAY_CALL_T_0
#undef ARRAY_CALL_T_1
