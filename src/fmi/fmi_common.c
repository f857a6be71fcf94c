/* Generic FMI 2.0 plumbing: see fmi_common.h. */
#include "fmi_common.h"
#include "fmi_states.h"
#include "port.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *const cat_names[FMIC_LOG_NCAT] = {
    "logStatusError", "logStatusWarning", "logEvents", "logSolver", "logAll"};
static const char *const cat_descr[FMIC_LOG_NCAT] = {
    "Errors: every call that returns Error or Fatal",
    "Warnings: every call that returns Warning or Discard",
    "Mode changes, input clamping, solver restarts",
    "Integrator messages and statistics",
    "Everything, including each FMI call"};

const char *fmic_log_category_name(int cat)
{
    return (cat >= 0 && cat < FMIC_LOG_NCAT) ? cat_names[cat] : "logAll";
}

const char *fmic_log_category_description(int cat)
{
    return (cat >= 0 && cat < FMIC_LOG_NCAT) ? cat_descr[cat] : "";
}

const char *fmic_state_name(int state)
{
    switch (state) {
    case FMIC_INSTANTIATED: return "instantiated";
    case FMIC_INIT_MODE: return "initializationMode";
    case FMIC_STEP_COMPLETE: return "stepComplete";
    case FMIC_STEP_FAILED: return "stepFailed";
    case FMIC_TERMINATED: return "terminated";
    case FMIC_ERROR: return "error";
    case FMIC_FATAL: return "fatal";
    case FMIC_EVENT_MODE: return "eventMode";
    case FMIC_CT_MODE: return "continuousTimeMode";
    default: return "unknown";
    }
}

int fmic_base_init(fmic_base *b, const char *instance_name, const char *fallback_name,
                   const fmi2CallbackFunctions *cb, int logging_on)
{
    const char *name = (instance_name && instance_name[0]) ? instance_name
                       : (fallback_name && fallback_name[0]) ? fallback_name : "instance";
    b->instance_name = strdup(name);
    if (!b->instance_name)
        return -1;
    b->logger = cb ? cb->logger : NULL;
    b->env = cb ? cb->componentEnvironment : NULL;
    b->logging_on = logging_on ? 1 : 0;
    b->cat_mask = logging_on ? (1u << FMIC_LOG_NCAT) - 1u : 0u;
    b->state = FMIC_INSTANTIATED;
    b->magic = FMIC_MAGIC;
    return 0;
}

void fmic_base_free(fmic_base *b)
{
    fmic_states_free_all(b);
    free(b->instance_name);
    b->instance_name = NULL;
    b->magic = 0;
}

fmic_base *fmic_base_of(fmi2Component c)
{
    fmic_base *b = c;
    return (b && b->magic == FMIC_MAGIC) ? b : NULL;
}

void *fmic_instance_new(size_t size, fmi2String instance_name, const char *fallback_name,
                        const fmi2CallbackFunctions *cb, fmi2Boolean logging_on)
{
    if (size < sizeof(fmic_base))
        return NULL;
    fmic_base *b = calloc(1, size);
    if (!b)
        return NULL;
    if (fmic_base_init(b, instance_name, fallback_name, cb, logging_on) != 0) {
        free(b);
        return NULL;
    }
    if (!cb) {
        fmic_instance_delete(b);
        return NULL;
    }
    return b;
}

void fmic_instance_delete(fmic_base *b)
{
    if (!b)
        return;
    fmic_base_free(b);
    free(b);
}

int fmic_check_guid(fmic_base *b, const char *fn, fmi2String given, const char *expected)
{
    if (given && strcmp(given, expected) == 0)
        return 0;
    fmic_log(b, fmi2Error, FMIC_LOG_ERROR,
             "%s: GUID mismatch: the host passed %s, this binary is %s "
             "(modelDescription.xml and binary come from different builds)", fn,
             given ? given : "(null)", expected);
    return -1;
}

/* Copies src into dst doubling every '%'. */
static void escape_percent(const char *src, char *dst, size_t dstlen)
{
    size_t j = 0;
    for (size_t i = 0; src[i] && j + 2 < dstlen; i++) {
        if (src[i] == '%')
            dst[j++] = '%';
        dst[j++] = src[i];
    }
    dst[j] = '\0';
}

void fmic_vlog(const fmic_base *b, fmi2Status status, int cat, const char *fmt, va_list ap)
{
    if (!b || (!b->logger && !b->log3))
        return;
    if (status == fmi2Error || status == fmi2Fatal)
        cat = FMIC_LOG_ERROR;
    else if (status == fmi2Warning || status == fmi2Discard)
        cat = FMIC_LOG_WARNING;
    else if (!b->logging_on || !(b->cat_mask & (1u << cat)))
        return;
    char raw[1024], esc[2048];
    vsnprintf(raw, sizeof raw, fmt, ap);
    if (b->log3) {
        /* an FMI 3.0 message is plain text, never a format: no escaping */
        b->log3(b->env, (fmi3Status)status, fmic_log_category_name(cat), raw);
        return;
    }
    escape_percent(raw, esc, sizeof esc);
    b->logger(b->env, b->instance_name ? b->instance_name : "instance", status,
              fmic_log_category_name(cat), esc);
}

void fmic_log(const fmic_base *b, fmi2Status status, int cat, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fmic_vlog(b, status, cat, fmt, ap);
    va_end(ap);
}

fmi2Status fmic_error(fmic_base *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fmic_vlog(b, fmi2Error, FMIC_LOG_ERROR, fmt, ap);
    va_end(ap);
    if (b->state != FMIC_FATAL)
        b->state = FMIC_ERROR;
    return fmi2Error;
}

fmi2Status fmic_set_debug_logging(fmi2Component c, const char *fn, fmi2Boolean on, size_t n,
                                  const fmi2String categories[])
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_SetDebugLogging, fn);
    if (!b)
        return fmi2Error;
    unsigned mask = b->cat_mask;
    if (n == 0) {
        mask = on ? (1u << FMIC_LOG_NCAT) - 1u : 0u;
    } else {
        if (!categories)
            return fmic_error(b, "%s: categories is NULL with nCategories = %zu", fn, n);
        for (size_t i = 0; i < n; i++) {
            int found = -1;
            for (int c = 0; c < FMIC_LOG_NCAT; c++)
                if (categories[i] && strcmp(categories[i], cat_names[c]) == 0)
                    found = c;
            if (found < 0)
                return fmic_error(b, "%s: unknown log category \"%s\"", fn,
                                  categories[i] ? categories[i] : "(null)");
            unsigned bits = found == FMIC_LOG_ALL ? (1u << FMIC_LOG_NCAT) - 1u : 1u << found;
            mask = on ? (mask | bits) : (mask & ~bits);
        }
    }
    b->cat_mask = mask;
    b->logging_on = mask != 0;
    return fmi2OK;
}

int fmic_allowed(fmic_base *b, unsigned mask, const char *fn)
{
    b->fn = fn;
    if ((unsigned)b->state & mask)
        return 1;
    int was = b->state;
    fmic_error(b, "%s: illegal call in state %s", fn, fmic_state_name(was));
    return 0;
}

fmic_base *fmic_enter(fmi2Component c, unsigned mask, const char *fn)
{
    fmic_base *b = fmic_base_of(c);
    return (b && fmic_allowed(b, mask, fn)) ? b : NULL;
}

fmic_base *fmic_enter_vr(fmi2Component c, unsigned mask, const char *fn, size_t nvr,
                         const void *vr, const void *value)
{
    fmic_base *b = fmic_enter(c, mask, fn);
    if (b && nvr > 0 && (!vr || !value)) {
        fmic_error(b, "%s: NULL array with nvr = %zu", fn, nvr);
        return NULL;
    }
    return b;
}

int fmic_check_experiment(fmic_base *b, const char *fn, double start, int stop_defined,
                          double stop)
{
    if (!isfinite(start)) {
        fmic_error(b, "%s: startTime is not finite", fn);
        return -1;
    }
    if (stop_defined && !(stop >= start && isfinite(stop))) {
        fmic_error(b, "%s: stopTime %g before startTime %g", fn, stop, start);
        return -1;
    }
    return 0;
}

int fmic_do_step_begin(fmic_base *b, const char *fn, double tc, double h, double t,
                       double *tol)
{
    fmic_log(b, fmi2OK, FMIC_LOG_ALL, "%s(%.17g, %.17g)", fn, tc, h);
    if (!isfinite(tc) || !isfinite(h)) {
        fmic_error(b, "%s: non-finite time %g or step %g", fn, tc, h);
        return -1;
    }
    if (h < 0.0) {
        fmic_error(b, "%s: negative communication step %g", fn, h);
        return -1;
    }
    *tol = 1e3 * DBL_EPSILON * fmax(1.0, fabs(t));
    return 0;
}

/* ---- status functions --------------------------------------------------------------- */

/* The checks every status function starts with; 1 to go on. */
static int status_call(fmic_base *b, const char *fn, const void *value, int need_value)
{
    if (!b || !fmic_allowed(b, FMIC_MASK_GetStatus, fn))
        return 0;
    if (need_value && !value) {
        fmic_error(b, "%s: value is NULL", fn);
        return 0;
    }
    return 1;
}

static fmi2Status status_unavailable(fmic_base *b, const char *fn, fmi2StatusKind s)
{
    fmic_log(b, fmi2Discard, FMIC_LOG_WARNING, "%s: status kind %d not available", fn, (int)s);
    return fmi2Discard;
}

fmi2Status fmic_get_status(fmic_base *b, fmi2StatusKind s, fmi2Status *value, fmi2Status dostep)
{
    if (!status_call(b, "fmi2GetStatus", value, 1))
        return fmi2Error;
    if (s == fmi2DoStepStatus) {
        *value = dostep;
        return fmi2OK;
    }
    return status_unavailable(b, "fmi2GetStatus", s);
}

fmi2Status fmic_get_real_status(fmic_base *b, fmi2StatusKind s, fmi2Real *value,
                                double last_successful_time)
{
    if (!status_call(b, "fmi2GetRealStatus", value, 1))
        return fmi2Error;
    if (s == fmi2LastSuccessfulTime) {
        *value = last_successful_time;
        return fmi2OK;
    }
    return status_unavailable(b, "fmi2GetRealStatus", s);
}

fmi2Status fmic_get_integer_status(fmic_base *b, fmi2StatusKind s, fmi2Integer *value)
{
    if (!status_call(b, "fmi2GetIntegerStatus", value, 0))
        return fmi2Error;
    return status_unavailable(b, "fmi2GetIntegerStatus", s);
}

fmi2Status fmic_get_boolean_status(fmic_base *b, fmi2StatusKind s, fmi2Boolean *value)
{
    if (!status_call(b, "fmi2GetBooleanStatus", value, 1))
        return fmi2Error;
    if (s == fmi2Terminated) {
        *value = fmi2False;
        return fmi2OK;
    }
    return status_unavailable(b, "fmi2GetBooleanStatus", s);
}

fmi2Status fmic_get_string_status(fmic_base *b, fmi2StatusKind s, fmi2String *value)
{
    if (!status_call(b, "fmi2GetStringStatus", value, 0))
        return fmi2Error;
    return status_unavailable(b, "fmi2GetStringStatus", s);
}

fmi2Status fmic_cancel_step(fmi2Component c)
{
    fmic_base *b = fmic_base_of(c);
    if (!b)
        return fmi2Error;
    return fmic_error(b, "fmi2CancelStep: illegal call in state %s (no asynchronous steps)",
                      fmic_state_name(b->state));
}

/* ---- resource location ------------------------------------------------------------- */

static int hexval(int c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* "C:/", "C:\\" or "C:" at s: a Windows drive. */
static int is_drive(const char *s)
{
    return ((s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z')) && s[1] == ':' &&
           (s[2] == '/' || s[2] == '\\' || s[2] == '\0');
}

/* The spellings hosts pass: file:///abs, file:/abs, file://localhost/abs, OMSimulator's
 * file:////abs, and from Windows hosts file:///C:/x, file:/C:/x, file://C:/x, backslashes,
 * and (on Windows) shares file://server/share/x. Windows paths come out as C:/x/ and
 * //server/share/x/, which the wide-character file APIs take as they are. */
int fmic_uri_to_dir(const char *uri, char *out, size_t outlen, char *err, size_t errlen)
{
    if (!uri || !uri[0]) {
        snprintf(err, errlen, "empty resource location");
        return -1;
    }
    const char *p = uri;
    int unc = 0;
    if (strncasecmp(p, "file:", 5) == 0) {
        p += 5;
        if (strncmp(p, "//", 2) == 0 || strncmp(p, "\\\\", 2) == 0) {
            /* authority: empty (file:///abs, file:////abs), localhost, a drive written as
             * one (file://C:/x) or, on Windows, the server of a share */
            const char *auth = p + 2;
            if (strncasecmp(auth, "localhost/", 10) == 0 || strncasecmp(auth, "localhost\\", 10) == 0)
                p = auth + 9;
            else if (auth[0] == '/' || auth[0] == '\\' || is_drive(auth))
                p = auth;
            else if (PORT_WINDOWS && auth[0]) {
                unc = 1;
                p = auth;
            } else {
                snprintf(err, errlen, "resource location \"%s\": remote host not supported", uri);
                return -1;
            }
        }
    } else if (strstr(p, "://")) {
        snprintf(err, errlen, "resource location \"%s\": only file: URIs are supported", uri);
        return -1;
    }
    size_t j = 0;
    if (unc) {
        out[j++] = '/';
        out[j++] = '/';
    }
    for (size_t i = 0; p[i]; i++) {
        int c = (unsigned char)p[i];
        if (c == '%' && hexval(p[i + 1]) >= 0 && hexval(p[i + 2]) >= 0) {
            c = hexval(p[i + 1]) * 16 + hexval(p[i + 2]);
            i += 2;
            if (c == 0) {
                snprintf(err, errlen, "resource location \"%s\" contains %%00", uri);
                return -1;
            }
        } else if (c == '\\') {
            c = '/'; /* Windows hosts write separators as backslashes */
        }
        if (j + 2 >= outlen) {
            snprintf(err, errlen, "resource location too long");
            return -1;
        }
        out[j++] = (char)c;
    }
    out[j] = '\0';
    size_t skip = 0;
    if (!unc) {
        while (out[skip] == '/' && out[skip + 1] == '/') /* OMSimulator's file://// */
            skip++;
        if (out[skip] == '/' && is_drive(out + skip + 1)) /* /C:/x -> C:/x */
            skip++;
    }
    memmove(out, out + skip, j - skip + 1);
    j -= skip;
    if (out[0] != '/' && !(is_drive(out) && out[2] == '/')) {
        snprintf(err, errlen, "resource location \"%s\" is not an absolute path", uri);
        return -1;
    }
    while (j > 1 && out[j - 1] == '/')
        j--;
    out[j++] = '/';
    out[j] = '\0';
    return 0;
}

int fmic_default_resource_dir(const void *addr, char *out, size_t outlen, char *err,
                              size_t errlen)
{
    char so[PATH_MAX];
    if (port_module_path(addr, so, sizeof so) != 0) {
        snprintf(err, errlen, "cannot find the shared object's own path");
        return -1;
    }
    char *slash = strrchr(so, '/');
    if (slash)
        *slash = '\0';
    char guess[PATH_MAX + 32];
    snprintf(guess, sizeof guess, "%s/../../resources", so);
    char res[PATH_MAX];
    if (port_realpath(guess, res, sizeof res) != 0) {
        snprintf(err, errlen, "no resources directory at %s", guess);
        return -1;
    }
    if ((size_t)snprintf(out, outlen, "%s/", res) >= outlen) {
        snprintf(err, errlen, "resource path too long");
        return -1;
    }
    return 0;
}

/* ---- variable descriptors ----------------------------------------------------------- */

const char *fmic_type_name(fmic_type t)
{
    switch (t) {
    case FMIC_REAL: return "Real";
    case FMIC_INTEGER: return "Integer";
    case FMIC_BOOLEAN: return "Boolean";
    case FMIC_STRING: return "String";
    }
    return "?";
}

const char *fmic_causality_name(fmic_causality c)
{
    switch (c) {
    case FMIC_PARAMETER: return "parameter";
    case FMIC_CALCULATED_PARAMETER: return "calculatedParameter";
    case FMIC_INPUT: return "input";
    case FMIC_OUTPUT: return "output";
    case FMIC_LOCAL: return "local";
    }
    return "?";
}

const char *fmic_variability_name(fmic_variability v)
{
    switch (v) {
    case FMIC_CONSTANT: return "constant";
    case FMIC_FIXED: return "fixed";
    case FMIC_TUNABLE: return "tunable";
    case FMIC_DISCRETE: return "discrete";
    case FMIC_CONTINUOUS: return "continuous";
    }
    return "?";
}

const char *fmic_initial_name(fmic_initial i)
{
    switch (i) {
    case FMIC_INITIAL_NONE: return NULL;
    case FMIC_EXACT: return "exact";
    case FMIC_APPROX: return "approx";
    case FMIC_CALCULATED: return "calculated";
    }
    return NULL;
}

int fmic_var_settable(const fmic_var *v, int state)
{
    if (v->variability == FMIC_CONSTANT)
        return 0;
    switch (state) {
    case FMIC_INSTANTIATED:
    case FMIC_INIT_MODE:
        return v->causality == FMIC_INPUT ||
               (v->causality == FMIC_PARAMETER &&
                (v->initial == FMIC_EXACT || v->initial == FMIC_APPROX));
    case FMIC_STEP_COMPLETE:
    case FMIC_EVENT_MODE:
        return v->causality == FMIC_INPUT ||
               (v->causality == FMIC_PARAMETER && v->variability == FMIC_TUNABLE);
    case FMIC_CT_MODE: /* continuous-time mode: only continuous inputs */
        return v->causality == FMIC_INPUT && v->variability == FMIC_CONTINUOUS;
    default:
        return 0;
    }
}

const fmic_var *fmic_settable(fmic_base *b, const fmic_var *d, const char *fn,
                              fmi2ValueReference vr)
{
    if (!d) {
        fmic_unknown_vr(b, fn, vr);
        return NULL;
    }
    if (!fmic_var_settable(d, b->state)) {
        fmic_error(b, "%s: %s (%s, %s) cannot be set in state %s", fn, d->name,
                   fmic_causality_name(d->causality), fmic_variability_name(d->variability),
                   fmic_state_name(b->state));
        return NULL;
    }
    return d;
}

fmi2Status fmic_unknown_vr(fmic_base *b, const char *fn, fmi2ValueReference vr)
{
    return fmic_error(b, "%s: unknown value reference %u", fn, vr);
}

/* ---- checked byte buffers ----------------------------------------------------------- */

uint64_t fmic_fnv1a64(const void *data, size_t len)
{
    const unsigned char *p = data;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < len; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

unsigned char *fmic_w_space(fmic_writer *w, size_t n)
{
    unsigned char *p = NULL;
    if (w->buf) {
        if (w->len + n > w->cap || w->len + n < w->len) {
            w->overflow = 1;
            return NULL;
        }
        p = w->buf + w->len;
    }
    w->len += n;
    return p;
}

void fmic_w_bytes(fmic_writer *w, const void *p, size_t n)
{
    unsigned char *d = fmic_w_space(w, n);
    if (d && n)
        memcpy(d, p, n);
}

void fmic_w_u32(fmic_writer *w, uint32_t v) { fmic_w_bytes(w, &v, sizeof v); }
void fmic_w_u64(fmic_writer *w, uint64_t v) { fmic_w_bytes(w, &v, sizeof v); }
void fmic_w_f64(fmic_writer *w, double v) { fmic_w_bytes(w, &v, sizeof v); }

void fmic_w_str(fmic_writer *w, const char *s)
{
    size_t n = s ? strlen(s) : 0;
    fmic_w_u32(w, (uint32_t)n);
    fmic_w_bytes(w, s ? s : "", n);
}

const unsigned char *fmic_r_span(fmic_reader *r, size_t n)
{
    if (r->bad || n > r->len - r->pos) {
        r->bad = 1;
        return NULL;
    }
    const unsigned char *p = r->buf + r->pos;
    r->pos += n;
    return p;
}

void fmic_r_bytes(fmic_reader *r, void *p, size_t n)
{
    const unsigned char *s = fmic_r_span(r, n);
    if (s)
        memcpy(p, s, n);
    else
        memset(p, 0, n);
}

uint32_t fmic_r_u32(fmic_reader *r) { uint32_t v; fmic_r_bytes(r, &v, sizeof v); return v; }
uint64_t fmic_r_u64(fmic_reader *r) { uint64_t v; fmic_r_bytes(r, &v, sizeof v); return v; }
double fmic_r_f64(fmic_reader *r) { double v; fmic_r_bytes(r, &v, sizeof v); return v; }

void fmic_r_str(fmic_reader *r, char *dst, size_t maxlen)
{
    uint32_t n = fmic_r_u32(r);
    dst[0] = '\0';
    if (r->bad)
        return;
    if (n > maxlen || n > r->len - r->pos) {
        r->bad = 1;
        return;
    }
    memcpy(dst, r->buf + r->pos, n);
    dst[n] = '\0';
    if (memchr(dst, '\0', n))
        r->bad = 1;
    r->pos += n;
}

void fmic_seal_begin(fmic_writer *w, const char magic[8], uint32_t version)
{
    fmic_w_bytes(w, magic, 8);
    fmic_w_u32(w, version);
    fmic_w_u32(w, 0);
    fmic_w_u64(w, 0); /* total size, patched by fmic_seal_finish */
}

void fmic_seal_finish(fmic_writer *w)
{
    uint64_t total = (uint64_t)w->len + FMIC_ENVELOPE_TAIL;
    if (w->buf && !w->overflow && w->len >= FMIC_ENVELOPE_HEAD) {
        memcpy(w->buf + 16, &total, sizeof total);
        uint64_t h = fmic_fnv1a64(w->buf, w->len);
        fmic_w_u64(w, h);
    } else {
        fmic_w_u64(w, 0);
    }
}

int fmic_open(const void *buf, size_t len, const char magic[8], uint32_t version,
              fmic_reader *r, char *err, size_t errlen)
{
    const unsigned char *b = buf;
    if (!buf || len < FMIC_ENVELOPE_HEAD + FMIC_ENVELOPE_TAIL) {
        snprintf(err, errlen, "serialized state too short (%zu bytes)", len);
        return -1;
    }
    if (memcmp(b, magic, 8) != 0) {
        snprintf(err, errlen, "serialized state has a wrong magic number");
        return -1;
    }
    uint32_t ver;
    uint64_t total, sum;
    memcpy(&ver, b + 8, sizeof ver);
    memcpy(&total, b + 16, sizeof total);
    if (ver != version) {
        snprintf(err, errlen, "serialized state version %u, this FMU reads version %u",
                 (unsigned)ver, (unsigned)version);
        return -1;
    }
    if (total > (uint64_t)len || total < FMIC_ENVELOPE_HEAD + FMIC_ENVELOPE_TAIL) {
        snprintf(err, errlen, "serialized state says %llu bytes, buffer has %zu",
                 (unsigned long long)total, len);
        return -1;
    }
    len = (size_t)total; /* a host may hand over a larger buffer than the state */
    memcpy(&sum, b + len - FMIC_ENVELOPE_TAIL, sizeof sum);
    if (sum != fmic_fnv1a64(b, len - FMIC_ENVELOPE_TAIL)) {
        snprintf(err, errlen, "serialized state checksum mismatch (corrupted buffer)");
        return -1;
    }
    r->buf = b + FMIC_ENVELOPE_HEAD;
    r->len = len - FMIC_ENVELOPE_HEAD - FMIC_ENVELOPE_TAIL;
    r->pos = 0;
    r->bad = 0;
    return 0;
}
