/* Instance lifecycle, logger and call wrappers over the version backends (see fr_instance.h,
 * fr_backend.h). */
#include "fr_instance.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "fr_backend.h"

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

const char *fr_instance_status_name(const fr_instance *i, fmi2Status s)
{
    return s >= fmi2OK && s <= fmi2Pending ? i->be->status_names[s] : "(invalid status)";
}

const char *fr_instance_fn_name(const fr_instance *i, fr_fn fn) { return i->be->fn_name(fn); }

/* "OK", "Warning", ... for the message logger (the same words in both versions). */
static const char *short_status(fmi2Status s)
{
    const char *n = fr_status_name(s);
    return strncmp(n, "fmi2", 4) == 0 ? n + 4 : n;
}

void fr_instance_log_message(const fr_instance *i, const char *instance, fmi2Status status, const char *category,
                             const char *message)
{
    FILE *out = i ? i->log : stderr;
    size_t len = strlen(message);
    while (len > 0 && (message[len - 1] == '\n' || message[len - 1] == '\r')) len--;
    fprintf(out, "[%s] %s %s: %.*s\n", instance ? instance : "?", short_status(status), category ? category : "",
            (int)len, message);
    fflush(out);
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

static const char *tf(const fr_instance *i, fmi2Boolean x) { return x ? i->be->true_name : i->be->false_name; }

static void sb_bools(const fr_instance *i, sbuf *b, const fmi2Boolean v[], size_t n)
{
    sb_printf(b, ", value=[");
    for (size_t k = 0; v && k < n; k++) sb_printf(b, "%s%s", k ? ", " : "", tf(i, v[k]));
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

/* What --log-fmi-calls prints for a call that reached the FMU. */
static bool logging(const fr_instance *i, fr_fn fn) { return i->log_calls && !i->be->quiet(fn); }

static void log_call(fr_instance *i, fr_fn fn, sbuf *args, fmi2Status s)
{
    fprintf(i->log, "%s(%s) -> %s\n", i->be->fn_name(fn), args && args->p ? args->p : "",
            fr_instance_status_name(i, s));
    fflush(i->log);
    if (args) free(args->p);
}

static fmi2Status track(fr_instance *i, fmi2Status s)
{
    if (s == fmi2Fatal) i->fatal = true;
    return s;
}

/* False (and a log line) if the call must not reach the FMU; has_op: the version has the call. */
static bool ready(fr_instance *i, fr_fn fn, bool has_op)
{
    const char *name = i->be->fn_name(fn);
    if (i->fatal) {
        fprintf(i->log, "fmurun: not calling %s: the instance returned %s before\n", name,
                fr_instance_status_name(i, fmi2Fatal));
        return false;
    }
    if (!has_op) {
        fprintf(i->log, "fmurun: %s has no counterpart in FMI %d.0\n", name, i->be->fmi_major);
        return false;
    }
    if (!i->be->present(i->fmu, fn)) {
        fprintf(i->log, "fmurun: the FMU does not export %s\n", name);
        return false;
    }
    return true;
}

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
    i->be = fmu->fmi_major == 3 ? &fr_backend_fmi3 : &fr_backend_fmi2;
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
    const bool visible = opt && opt->visible, logging_on = opt && opt->logging_on;
    const bool me = opt && opt->model_exchange;
    i->c = i->be->instantiate(i, me, visible, logging_on);
    if (!i->c) {
        fr_error_set(err, "%s(\"%s\") failed (returned NULL)",
                     me && fmu->fmi_major == 3 ? "fmi3InstantiateModelExchange" : i->be->fn_name(FR_FN_INSTANTIATE),
                     i->name);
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
        i->be->free_instance(i);
        if (i->log_calls) {
            fprintf(i->log, "%s()\n", i->be->fn_name(FR_FN_FREE_INSTANCE));
            fflush(i->log);
        }
    }
    free(i->name);
    free(i);
}

const char *fr_instance_name(const fr_instance *i) { return i->name; }
fmi2Component fr_instance_component(const fr_instance *i) { return i->c; }
const fr_fmi2_api *fr_instance_api(const fr_instance *i) { return i->fmu->fmi_major == 2 ? &i->fmu->api : NULL; }
bool fr_instance_fatal(const fr_instance *i) { return i->fatal; }
int fr_instance_fmi_major(const fr_instance *i) { return i->be->fmi_major; }

fmi2Status fr_set_debug_logging(fr_instance *i, fmi2Boolean on, size_t n, const fmi2String cats[])
{
    if (!ready(i, FR_FN_SET_DEBUG_LOGGING, i->be->set_debug_logging != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_debug_logging(i, on, n, cats);
    if (logging(i, FR_FN_SET_DEBUG_LOGGING)) {
        sbuf b = {0};
        sb_printf(&b, "loggingOn=%s, nCategories=%zu", tf(i, on), n);
        sb_strings(&b, cats, n);
        log_call(i, FR_FN_SET_DEBUG_LOGGING, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_setup_experiment(fr_instance *i, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop)
{
    if (!ready(i, FR_FN_SETUP_EXPERIMENT, i->be->setup_experiment != NULL)) return fmi2Error;
    fmi2Status s = i->be->setup_experiment(i, tol_defined, tol, start, stop_defined, stop);
    if (logging(i, FR_FN_SETUP_EXPERIMENT)) {
        sbuf b = {0};
        sb_printf(&b, "toleranceDefined=%s, tolerance=%.17g, startTime=%.17g, stopTimeDefined=%s, stopTime=%.17g",
                  tf(i, tol_defined), tol, start, tf(i, stop_defined), stop);
        log_call(i, FR_FN_SETUP_EXPERIMENT, &b, s);
    }
    return track(i, s);
}

/* FMI 3.0 passes the experiment here (its backend kept fmi2SetupExperiment's values): the log
 * shows what the FMU got */
fmi2Status fr_enter_initialization_mode(fr_instance *i)
{
    const fr_fn fn = FR_FN_ENTER_INITIALIZATION_MODE;
    if (!ready(i, fn, i->be->enter_initialization_mode != NULL)) return fmi2Error;
    fmi2Status s = i->be->enter_initialization_mode(i);
    if (logging(i, fn)) {
        sbuf b = {0};
        if (i->be->fmi_major == 3)
            sb_printf(&b, "toleranceDefined=%s, tolerance=%.17g, startTime=%.17g, stopTimeDefined=%s, stopTime=%.17g",
                      tf(i, i->v3.tolerance_defined), i->v3.tolerance, i->v3.start, tf(i, i->v3.stop_defined),
                      i->v3.stop);
        log_call(i, fn, &b, s);
    }
    return track(i, s);
}

#define SIMPLE_CALL(wrapper, op, fn)                                       \
    fmi2Status wrapper(fr_instance *i)                                     \
    {                                                                      \
        if (!ready(i, fn, i->be->op != NULL)) return fmi2Error;            \
        fmi2Status s = i->be->op(i);                                       \
        if (logging(i, fn)) log_call(i, fn, NULL, s);                      \
        return track(i, s);                                                \
    }
SIMPLE_CALL(fr_exit_initialization_mode, exit_initialization_mode, FR_FN_EXIT_INITIALIZATION_MODE)
SIMPLE_CALL(fr_terminate, terminate, FR_FN_TERMINATE)
SIMPLE_CALL(fr_reset, reset, FR_FN_RESET)
SIMPLE_CALL(fr_cancel_step, cancel_step, FR_FN_CANCEL_STEP)
#undef SIMPLE_CALL

fmi2Status fr_get_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    if (!ready(i, FR_FN_GET_REAL, i->be->get_real != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_real(i, vr, n, v);
    if (logging(i, FR_FN_GET_REAL)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_reals(&b, "value", s <= fmi2Warning ? v : NULL, n);
        log_call(i, FR_FN_GET_REAL, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    if (!ready(i, FR_FN_GET_INTEGER, i->be->get_integer != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_integer(i, vr, n, v);
    if (logging(i, FR_FN_GET_INTEGER)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "value", s <= fmi2Warning ? v : NULL, n);
        log_call(i, FR_FN_GET_INTEGER, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    if (!ready(i, FR_FN_GET_BOOLEAN, i->be->get_boolean != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_boolean(i, vr, n, v);
    if (logging(i, FR_FN_GET_BOOLEAN)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_bools(i, &b, s <= fmi2Warning ? v : NULL, n);
        log_call(i, FR_FN_GET_BOOLEAN, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    if (!ready(i, FR_FN_GET_STRING, i->be->get_string != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_string(i, vr, n, v);
    if (logging(i, FR_FN_GET_STRING)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_strings(&b, s <= fmi2Warning ? v : NULL, n);
        log_call(i, FR_FN_GET_STRING, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    if (!ready(i, FR_FN_SET_REAL, i->be->set_real != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_real(i, vr, n, v);
    if (logging(i, FR_FN_SET_REAL)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_reals(&b, "value", v, n);
        log_call(i, FR_FN_SET_REAL, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    if (!ready(i, FR_FN_SET_INTEGER, i->be->set_integer != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_integer(i, vr, n, v);
    if (logging(i, FR_FN_SET_INTEGER)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "value", v, n);
        log_call(i, FR_FN_SET_INTEGER, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    if (!ready(i, FR_FN_SET_BOOLEAN, i->be->set_boolean != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_boolean(i, vr, n, v);
    if (logging(i, FR_FN_SET_BOOLEAN)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_bools(i, &b, v, n);
        log_call(i, FR_FN_SET_BOOLEAN, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    if (!ready(i, FR_FN_SET_STRING, i->be->set_string != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_string(i, vr, n, v);
    if (logging(i, FR_FN_SET_STRING)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_strings(&b, v, n);
        log_call(i, FR_FN_SET_STRING, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_real_input_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                         const fmi2Integer order[], const fmi2Real v[])
{
    if (!ready(i, FR_FN_SET_REAL_INPUT_DERIVATIVES, i->be->set_real_input_derivatives != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_real_input_derivatives(i, vr, n, order, v);
    if (logging(i, FR_FN_SET_REAL_INPUT_DERIVATIVES)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "order", order, n);
        sb_reals(&b, "value", v, n);
        log_call(i, FR_FN_SET_REAL_INPUT_DERIVATIVES, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_real_output_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                          const fmi2Integer order[], fmi2Real v[])
{
    if (!ready(i, FR_FN_GET_REAL_OUTPUT_DERIVATIVES, i->be->get_real_output_derivatives != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_real_output_derivatives(i, vr, n, order, v);
    if (logging(i, FR_FN_GET_REAL_OUTPUT_DERIVATIVES)) {
        sbuf b = {0};
        sb_vrs(&b, vr, n);
        sb_ints(&b, "order", order, n);
        sb_reals(&b, "value", s <= fmi2Warning ? v : NULL, n);
        log_call(i, FR_FN_GET_REAL_OUTPUT_DERIVATIVES, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_do_step(fr_instance *i, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior)
{
    if (!ready(i, FR_FN_DO_STEP, i->be->do_step != NULL)) return fmi2Error;
    fmi2Status s = i->be->do_step(i, t, h, no_set_prior);
    if (logging(i, FR_FN_DO_STEP)) {
        sbuf b = {0};
        sb_printf(&b, "currentCommunicationPoint=%.17g, communicationStepSize=%.17g, noSetFMUStatePriorToCurrentPoint=%s",
                  t, h, tf(i, no_set_prior));
        log_call(i, FR_FN_DO_STEP, &b, s);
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
    if (!ready(i, FR_FN_GET_STATUS, i->be->get_status != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_status(i, k, v);
    if (logging(i, FR_FN_GET_STATUS)) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%s", kind_name(k), s <= fmi2Warning ? fr_instance_status_name(i, *v) : "?");
        log_call(i, FR_FN_GET_STATUS, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_real_status(fr_instance *i, fmi2StatusKind k, fmi2Real *v)
{
    if (!ready(i, FR_FN_GET_REAL_STATUS, i->be->get_real_status != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_real_status(i, k, v);
    if (logging(i, FR_FN_GET_REAL_STATUS)) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%.17g", kind_name(k), s <= fmi2Warning ? *v : 0.0);
        log_call(i, FR_FN_GET_REAL_STATUS, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_integer_status(fr_instance *i, fmi2StatusKind k, fmi2Integer *v)
{
    if (!ready(i, FR_FN_GET_INTEGER_STATUS, i->be->get_integer_status != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_integer_status(i, k, v);
    if (logging(i, FR_FN_GET_INTEGER_STATUS)) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%d", kind_name(k), s <= fmi2Warning ? *v : 0);
        log_call(i, FR_FN_GET_INTEGER_STATUS, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_boolean_status(fr_instance *i, fmi2StatusKind k, fmi2Boolean *v)
{
    if (!ready(i, FR_FN_GET_BOOLEAN_STATUS, i->be->get_boolean_status != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_boolean_status(i, k, v);
    if (logging(i, FR_FN_GET_BOOLEAN_STATUS)) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=%s", kind_name(k), s <= fmi2Warning ? tf(i, *v) : "?");
        log_call(i, FR_FN_GET_BOOLEAN_STATUS, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_string_status(fr_instance *i, fmi2StatusKind k, fmi2String *v)
{
    if (!ready(i, FR_FN_GET_STRING_STATUS, i->be->get_string_status != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_string_status(i, k, v);
    if (logging(i, FR_FN_GET_STRING_STATUS)) {
        sbuf b = {0};
        sb_printf(&b, "s=%s, value=\"%s\"", kind_name(k), s <= fmi2Warning && *v ? *v : "");
        log_call(i, FR_FN_GET_STRING_STATUS, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_fmu_state(fr_instance *i, fmi2FMUstate *st)
{
    if (!ready(i, FR_FN_GET_FMU_STATE, i->be->get_fmu_state != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_fmu_state(i, st);
    if (logging(i, FR_FN_GET_FMU_STATE)) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p", s <= fmi2Warning ? *st : NULL);
        log_call(i, FR_FN_GET_FMU_STATE, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_fmu_state(fr_instance *i, fmi2FMUstate st)
{
    if (!ready(i, FR_FN_SET_FMU_STATE, i->be->set_fmu_state != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_fmu_state(i, st);
    if (logging(i, FR_FN_SET_FMU_STATE)) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p", st);
        log_call(i, FR_FN_SET_FMU_STATE, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_free_fmu_state(fr_instance *i, fmi2FMUstate *st)
{
    if (!ready(i, FR_FN_FREE_FMU_STATE, i->be->free_fmu_state != NULL)) return fmi2Error;
    void *before = *st;
    fmi2Status s = i->be->free_fmu_state(i, st);
    if (logging(i, FR_FN_FREE_FMU_STATE)) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p", before);
        log_call(i, FR_FN_FREE_FMU_STATE, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_serialized_fmu_state_size(fr_instance *i, fmi2FMUstate st, size_t *size)
{
    if (!ready(i, FR_FN_SERIALIZED_FMU_STATE_SIZE, i->be->serialized_fmu_state_size != NULL)) return fmi2Error;
    fmi2Status s = i->be->serialized_fmu_state_size(i, st, size);
    if (logging(i, FR_FN_SERIALIZED_FMU_STATE_SIZE)) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p, size=%zu", st, s <= fmi2Warning ? *size : (size_t)0);
        log_call(i, FR_FN_SERIALIZED_FMU_STATE_SIZE, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_serialize_fmu_state(fr_instance *i, fmi2FMUstate st, fmi2Byte buf[], size_t size)
{
    if (!ready(i, FR_FN_SERIALIZE_FMU_STATE, i->be->serialize_fmu_state != NULL)) return fmi2Error;
    fmi2Status s = i->be->serialize_fmu_state(i, st, buf, size);
    if (logging(i, FR_FN_SERIALIZE_FMU_STATE)) {
        sbuf b = {0};
        sb_printf(&b, "FMUstate=%p, serializedState=%p, size=%zu", st, (void *)buf, size);
        log_call(i, FR_FN_SERIALIZE_FMU_STATE, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_deserialize_fmu_state(fr_instance *i, const fmi2Byte buf[], size_t size, fmi2FMUstate *st)
{
    if (!ready(i, FR_FN_DESERIALIZE_FMU_STATE, i->be->deserialize_fmu_state != NULL)) return fmi2Error;
    fmi2Status s = i->be->deserialize_fmu_state(i, buf, size, st);
    if (logging(i, FR_FN_DESERIALIZE_FMU_STATE)) {
        sbuf b = {0};
        sb_printf(&b, "serializedState=%p, size=%zu, FMUstate=%p", (const void *)buf, size,
                  s <= fmi2Warning ? *st : NULL);
        log_call(i, FR_FN_DESERIALIZE_FMU_STATE, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_get_directional_derivative(fr_instance *i, const fmi2ValueReference unknown[], size_t nu,
                                         const fmi2ValueReference known[], size_t nk, const fmi2Real dv_known[],
                                         fmi2Real dv_unknown[])
{
    if (!ready(i, FR_FN_GET_DIRECTIONAL_DERIVATIVE, i->be->get_directional_derivative != NULL)) return fmi2Error;
    fmi2Status s = i->be->get_directional_derivative(i, unknown, nu, known, nk, dv_known, dv_unknown);
    if (logging(i, FR_FN_GET_DIRECTIONAL_DERIVATIVE)) {
        sbuf b = {0};
        sb_printf(&b, "vUnknown_ref=");
        sb_vrs(&b, unknown, nu);
        sb_printf(&b, ", vKnown_ref=");
        sb_vrs(&b, known, nk);
        sb_reals(&b, "dvKnown", dv_known, nk);
        sb_reals(&b, "dvUnknown", s <= fmi2Warning ? dv_unknown : NULL, nu);
        log_call(i, FR_FN_GET_DIRECTIONAL_DERIVATIVE, &b, s);
    }
    return track(i, s);
}

/* ---- Model Exchange ---- */

fmi2Status fr_enter_event_mode(fr_instance *i)
{
    if (!ready(i, FR_FN_ENTER_EVENT_MODE, i->be->enter_event_mode != NULL)) return fmi2Error;
    fmi2Status s = i->be->enter_event_mode(i);
    if (logging(i, FR_FN_ENTER_EVENT_MODE)) log_call(i, FR_FN_ENTER_EVENT_MODE, NULL, s);
    return track(i, s);
}

fmi2Status fr_enter_continuous_time_mode(fr_instance *i)
{
    if (!ready(i, FR_FN_ENTER_CONTINUOUS_TIME_MODE, i->be->enter_continuous_time_mode != NULL)) return fmi2Error;
    fmi2Status s = i->be->enter_continuous_time_mode(i);
    if (logging(i, FR_FN_ENTER_CONTINUOUS_TIME_MODE)) log_call(i, FR_FN_ENTER_CONTINUOUS_TIME_MODE, NULL, s);
    return track(i, s);
}

fmi2Status fr_new_discrete_states(fr_instance *i, fmi2EventInfo *e)
{
    if (!ready(i, FR_FN_NEW_DISCRETE_STATES, i->be->new_discrete_states != NULL)) return fmi2Error;
    fmi2Status s = i->be->new_discrete_states(i, e);
    if (logging(i, FR_FN_NEW_DISCRETE_STATES)) {
        sbuf b = {0};
        if (s <= fmi2Warning)
            sb_printf(&b, "newDiscreteStatesNeeded=%s, terminateSimulation=%s, nominalsOfContinuousStatesChanged=%s, "
                      "valuesOfContinuousStatesChanged=%s, nextEventTimeDefined=%s, nextEventTime=%.17g",
                      tf(i, e->newDiscreteStatesNeeded), tf(i, e->terminateSimulation),
                      tf(i, e->nominalsOfContinuousStatesChanged), tf(i, e->valuesOfContinuousStatesChanged),
                      tf(i, e->nextEventTimeDefined), e->nextEventTime);
        log_call(i, FR_FN_NEW_DISCRETE_STATES, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_completed_integrator_step(fr_instance *i, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                        fmi2Boolean *terminate)
{
    if (!ready(i, FR_FN_COMPLETED_INTEGRATOR_STEP, i->be->completed_integrator_step != NULL)) return fmi2Error;
    fmi2Status s = i->be->completed_integrator_step(i, no_set_prior, enter_event, terminate);
    if (logging(i, FR_FN_COMPLETED_INTEGRATOR_STEP)) {
        sbuf b = {0};
        sb_printf(&b, "noSetFMUStatePriorToCurrentPoint=%s, enterEventMode=%s, terminateSimulation=%s",
                  tf(i, no_set_prior), s <= fmi2Warning ? tf(i, *enter_event) : "?",
                  s <= fmi2Warning ? tf(i, *terminate) : "?");
        log_call(i, FR_FN_COMPLETED_INTEGRATOR_STEP, &b, s);
    }
    return track(i, s);
}

fmi2Status fr_set_time(fr_instance *i, fmi2Real t)
{
    if (!ready(i, FR_FN_SET_TIME, i->be->set_time != NULL)) return fmi2Error;
    fmi2Status s = i->be->set_time(i, t);
    if (logging(i, FR_FN_SET_TIME)) {
        sbuf b = {0};
        sb_printf(&b, "time=%.17g", t);
        log_call(i, FR_FN_SET_TIME, &b, s);
    }
    return track(i, s);
}

/* The calls with a Real array and its length, logged the same way. */
#define ARRAY_CALL(wrapper, op, fname, label, out)                                      \
    fmi2Status wrapper(fr_instance *i, ARRAY_CALL_T_##out x[], size_t n)                \
    {                                                                                   \
        if (!ready(i, fname, i->be->op != NULL)) return fmi2Error;                      \
        fmi2Status s = i->be->op(i, x, n);                                              \
        if (logging(i, fname)) {                                                        \
            sbuf b = {0};                                                               \
            sb_printf(&b, "n=%zu", n);                                                  \
            sb_reals(&b, label, (out) && s > fmi2Warning ? NULL : x, n);                \
            log_call(i, fname, &b, s);                                                  \
        }                                                                               \
        return track(i, s);                                                             \
    }
#define ARRAY_CALL_T_0 const fmi2Real
#define ARRAY_CALL_T_1 fmi2Real
ARRAY_CALL(fr_set_continuous_states, set_continuous_states, FR_FN_SET_CONTINUOUS_STATES, "x", 0)
ARRAY_CALL(fr_get_derivatives, get_derivatives, FR_FN_GET_DERIVATIVES, "derivatives", 1)
ARRAY_CALL(fr_get_event_indicators, get_event_indicators, FR_FN_GET_EVENT_INDICATORS, "eventIndicators", 1)
ARRAY_CALL(fr_get_continuous_states, get_continuous_states, FR_FN_GET_CONTINUOUS_STATES, "x", 1)
#undef ARRAY_CALL
#undef ARRAY_CALL_T_0
#undef ARRAY_CALL_T_1
