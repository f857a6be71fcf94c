/* Generic FMI 2.0 plumbing any FMU of this project can reuse (the vehicle plant, the
 * autopilot): instance base (callbacks, logging, state machine), resource-URI parsing,
 * variable descriptors shared by the runtime and the modelDescription generator, and a
 * checked byte format for serialized FMU states. Nothing in here knows a model. */
#ifndef AUV_FMI_COMMON_H
#define AUV_FMI_COMMON_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include "fmi2_api.h"
#include "fmi3_api.h"
#include "../port/port.h"

/* ---- log categories (declared in <LogCategories> in this order) --------------------- */
enum fmic_log_category {
    FMIC_LOG_ERROR,    /* logStatusError: every fmi2Error/fmi2Fatal, always delivered */
    FMIC_LOG_WARNING,  /* logStatusWarning: every fmi2Warning/fmi2Discard, always delivered */
    FMIC_LOG_EVENTS,   /* logEvents: mode changes, input clamping, restarts */
    FMIC_LOG_SOLVER,   /* logSolver: integrator statistics and messages */
    FMIC_LOG_ALL,      /* logAll: every call */
    FMIC_LOG_NCAT
};

/* Category name as declared in modelDescription.xml. */
const char *fmic_log_category_name(int cat);
/* Description of a category for <LogCategories>. */
const char *fmic_log_category_description(int cat);

/* ---- the FMI 2.0 states (bit flags) and allowed-call masks ----------------------------
 * Co-simulation: instantiated -> initializationMode -> stepComplete/stepFailed ->
 * terminated; Model Exchange: initializationMode -> eventMode <-> continuousTimeMode ->
 * terminated. One instance is one or the other; a state of the other kind is never reached. */
enum fmic_state {
    FMIC_INSTANTIATED = 1 << 0,
    FMIC_INIT_MODE = 1 << 1,
    FMIC_STEP_COMPLETE = 1 << 2,
    FMIC_STEP_FAILED = 1 << 3,
    FMIC_TERMINATED = 1 << 4,
    FMIC_ERROR = 1 << 5,
    FMIC_FATAL = 1 << 6,
    FMIC_EVENT_MODE = 1 << 7,     /* Model Exchange */
    FMIC_CT_MODE = 1 << 8         /* Model Exchange: continuous-time mode */
};
/* Masks from the standard's tables of allowed calls (FMI 2.0.x, sections 3.2.3 and 4.2.4). */
#define FMIC_ME_MODES (FMIC_EVENT_MODE | FMIC_CT_MODE)
#define FMIC_ANY_LIVE (FMIC_INSTANTIATED | FMIC_INIT_MODE | FMIC_STEP_COMPLETE | \
                       FMIC_STEP_FAILED | FMIC_TERMINATED | FMIC_ERROR | FMIC_ME_MODES)
#define FMIC_MASK_SetDebugLogging FMIC_ANY_LIVE
#define FMIC_MASK_SetupExperiment FMIC_INSTANTIATED
#define FMIC_MASK_EnterInitializationMode FMIC_INSTANTIATED
#define FMIC_MASK_ExitInitializationMode FMIC_INIT_MODE
#define FMIC_MASK_Terminate (FMIC_STEP_COMPLETE | FMIC_STEP_FAILED | FMIC_ME_MODES)
#define FMIC_MASK_Reset FMIC_ANY_LIVE
#define FMIC_MASK_Get (FMIC_INIT_MODE | FMIC_STEP_COMPLETE | FMIC_STEP_FAILED | \
                       FMIC_TERMINATED | FMIC_ERROR | FMIC_ME_MODES)
#define FMIC_MASK_Set (FMIC_INSTANTIATED | FMIC_INIT_MODE | FMIC_STEP_COMPLETE | FMIC_ME_MODES)
#define FMIC_MASK_FMUstate FMIC_ANY_LIVE
#define FMIC_MASK_SetRealInputDerivatives (FMIC_INSTANTIATED | FMIC_INIT_MODE | FMIC_STEP_COMPLETE)
#define FMIC_MASK_GetRealOutputDerivatives (FMIC_STEP_COMPLETE | FMIC_STEP_FAILED | \
                                            FMIC_TERMINATED | FMIC_ERROR)
#define FMIC_MASK_DoStep FMIC_STEP_COMPLETE
#define FMIC_MASK_GetStatus (FMIC_STEP_COMPLETE | FMIC_STEP_FAILED | FMIC_TERMINATED)
#define FMIC_MASK_GetDirectionalDerivative (FMIC_STEP_COMPLETE | FMIC_STEP_FAILED | \
                                            FMIC_TERMINATED | FMIC_ERROR | FMIC_ME_MODES)
/* Model Exchange only */
#define FMIC_MASK_EnterEventMode FMIC_ME_MODES
#define FMIC_MASK_NewDiscreteStates FMIC_EVENT_MODE
#define FMIC_MASK_EnterContinuousTimeMode FMIC_EVENT_MODE
#define FMIC_MASK_CompletedIntegratorStep FMIC_CT_MODE
#define FMIC_MASK_SetTime FMIC_ME_MODES
#define FMIC_MASK_SetContinuousStates FMIC_CT_MODE
#define FMIC_MASK_GetEventIndicators (FMIC_INIT_MODE | FMIC_ME_MODES | FMIC_TERMINATED | FMIC_ERROR)
#define FMIC_MASK_GetContinuousStates FMIC_MASK_GetEventIndicators
#define FMIC_MASK_GetDerivatives (FMIC_ME_MODES | FMIC_TERMINATED | FMIC_ERROR)
#define FMIC_MASK_GetNominalsOfContinuousStates (FMIC_INSTANTIATED | FMIC_ME_MODES | \
                                                 FMIC_TERMINATED | FMIC_ERROR)

/* Name of a state for messages. */
const char *fmic_state_name(int state);

/* ---- instance base: embed as the FIRST member of an FMU's instance struct ----------- */
typedef struct {
    fmi2CallbackLogger logger;            /* FMI 2.0 host's logger, may be NULL */
    fmi3LogMessageCallback log3;          /* FMI 3.0 host's logger, may be NULL */
    fmi2ComponentEnvironment env;         /* passed back to the logger, may be NULL */
    char *instance_name;                  /* never NULL once initialised */
    int logging_on;
    unsigned cat_mask;                    /* enabled categories, bit per fmic_log_category */
    int state;                            /* enum fmic_state */
    int is_me;                            /* instantiated for Model Exchange (else co-simulation) */
    unsigned long magic;                  /* guards against foreign pointers */
    const char *fn;                       /* the entry point being run (fmi2... or fmi3...),
                                             named by the model's messages; set by
                                             fmic_allowed and fmic_call_instantiate */
    void *states;                         /* live FMU states (fmi_states.c), freed with it */
} fmic_base;

#define FMIC_MAGIC 0x41555646UL /* "AUVF" */

/* Memory: the FMUs declare canNotUseMemoryManagementFunctions="true" and use calloc/free
 * (CVODE and libxml2 allocate with malloc anyway), so a host's allocateMemory may be NULL. */

/* Fills the base from fmi2Instantiate's arguments (name copied; NULL/"" -> fallback_name).
 * Returns 0, or -1 when out of memory. State becomes FMIC_INSTANTIATED. */
int fmic_base_init(fmic_base *b, const char *instance_name, const char *fallback_name,
                   const fmi2CallbackFunctions *cb, int logging_on);
/* Releases what fmic_base_init allocated and the FMU states the host did not free. */
void fmic_base_free(fmic_base *b);

/* The start of every fmi2Instantiate: a zeroed instance of `size` bytes (an FMU struct whose
 * first member is the fmic_base) with the base initialised. NULL when out of memory or when
 * the host gave no callbacks (nowhere to report to). */
void *fmic_instance_new(size_t size, fmi2String instance_name, const char *fallback_name,
                        const fmi2CallbackFunctions *cb, fmi2Boolean logging_on);
/* Frees an instance made by fmic_instance_new after its FMU-specific parts are released. */
void fmic_instance_delete(fmic_base *b);
/* The instantiation's GUID (instantiationToken) check, fn naming the entry point: 0, or -1
 * with an error logged. */
int fmic_check_guid(fmic_base *b, const char *fn, fmi2String given, const char *expected);

/* Logs a printf-style message if the category is enabled (errors and warnings always).
 * '%' in the formatted text is escaped, since hosts treat the message as a format. */
void fmic_log(const fmic_base *b, fmi2Status status, int cat, const char *fmt, ...)
    PORT_PRINTF(4, 5);

/* fmic_log with a va_list (the message is formatted only when it will be delivered). */
void fmic_vlog(const fmic_base *b, fmi2Status status, int cat, const char *fmt, va_list ap);

/* Logs an error, moves the instance to FMIC_ERROR and returns fmi2Error. */
fmi2Status fmic_error(fmic_base *b, const char *fmt, ...) PORT_PRINTF(2, 3);

/* fmi2SetDebugLogging and fmi3SetDebugLogging (fn) for the standard categories (handle and
 * state checked here). */
fmi2Status fmic_set_debug_logging(fmi2Component c, const char *fn, fmi2Boolean on, size_t n,
                                  const fmi2String categories[]);

/* 1 when the call is allowed in the current state; else logs "<fn>: illegal call in state
 * <s>", moves to FMIC_ERROR (unless fatal) and returns 0. Either way fn becomes b->fn. */
int fmic_allowed(fmic_base *b, unsigned mask, const char *fn);

/* Validates an fmi2Component handle: non-NULL and carrying FMIC_MAGIC. */
fmic_base *fmic_base_of(fmi2Component c);

/* The opening of an fmi2 function: the instance behind c if the handle is valid and the call
 * allowed in its state (fmic_allowed), else NULL (then return fmi2Error). */
fmic_base *fmic_enter(fmi2Component c, unsigned mask, const char *fn);
/* fmic_enter for the fmi2Get/Set functions: also rejects NULL arrays with nvr > 0. */
fmic_base *fmic_enter_vr(fmi2Component c, unsigned mask, const char *fn, size_t nvr,
                         const void *vr, const void *value);

/* The checks of the experiment's times (fmi2SetupExperiment, fmi3EnterInitializationMode:
 * fn): 0, or -1 (logged, error state). */
int fmic_check_experiment(fmic_base *b, const char *fn, double start, int stop_defined,
                          double stop);

/* The common part of a step fn(tc, h) (fmi2DoStep, fmi3DoStep) for an FMU at time t: logs the call under logAll,
 * rejects non-finite or negative arguments (-1, logged, error state) and gives in *tol how
 * far tc may be from t and still count as the same time. */
int fmic_do_step_begin(fmic_base *b, const char *fn, double tc, double h, double t,
                       double *tol);

/* ---- status functions of a co-simulation FMU with synchronous steps (b may be NULL:
 * fmi2Error). Kinds other than those named are Discard, with a warning. ------------------ */
/* fmi2GetStatus: fmi2DoStepStatus gives dostep. */
fmi2Status fmic_get_status(fmic_base *b, fmi2StatusKind s, fmi2Status *value, fmi2Status dostep);
/* fmi2GetRealStatus: fmi2LastSuccessfulTime gives last_successful_time. */
fmi2Status fmic_get_real_status(fmic_base *b, fmi2StatusKind s, fmi2Real *value,
                                double last_successful_time);
/* fmi2GetIntegerStatus: no kind is available. */
fmi2Status fmic_get_integer_status(fmic_base *b, fmi2StatusKind s, fmi2Integer *value);
/* fmi2GetBooleanStatus: fmi2Terminated is false (the host decides when to end). */
fmi2Status fmic_get_boolean_status(fmic_base *b, fmi2StatusKind s, fmi2Boolean *value);
/* fmi2GetStringStatus: no kind is available. */
fmi2Status fmic_get_string_status(fmic_base *b, fmi2StatusKind s, fmi2String *value);
/* fmi2CancelStep: steps are synchronous, so there is never one to cancel. */
fmi2Status fmic_cancel_step(fmi2Component c);

/* ---- resource location ------------------------------------------------------------- */

/* Converts a resource URI (file:///abs, file:/abs, file://localhost/abs, file:////abs, or a
 * plain absolute path; %xx decoded) into a directory path ending in '/'.
 * Returns 0, or -1 with a reason in err. */
int fmic_uri_to_dir(const char *uri, char *out, size_t outlen, char *err, size_t errlen);

/* Directory "<dir of the shared object containing addr>/../../resources/", normalised.
 * Returns 0 or -1 with a reason in err. */
int fmic_default_resource_dir(const void *addr, char *out, size_t outlen, char *err,
                              size_t errlen);

/* ---- variable descriptors (runtime checks and modelDescription generation) ---------- */
typedef enum { FMIC_REAL, FMIC_INTEGER, FMIC_BOOLEAN, FMIC_STRING } fmic_type;
typedef enum {
    FMIC_PARAMETER, FMIC_CALCULATED_PARAMETER, FMIC_INPUT, FMIC_OUTPUT, FMIC_LOCAL
} fmic_causality;
typedef enum { FMIC_CONSTANT, FMIC_FIXED, FMIC_TUNABLE, FMIC_DISCRETE, FMIC_CONTINUOUS }
    fmic_variability;
typedef enum { FMIC_INITIAL_NONE, FMIC_EXACT, FMIC_APPROX, FMIC_CALCULATED } fmic_initial;

typedef struct {
    const char *name;
    fmi2ValueReference vr;
    fmic_type type;
    fmic_causality causality;
    fmic_variability variability;
    fmic_initial initial;         /* FMIC_INITIAL_NONE: attribute omitted (inputs) */
    double start;                 /* Real/Integer/Boolean start (ignored when calculated) */
    const char *start_string;     /* String start */
    const char *unit;             /* NULL or "": none */
    const char *display_unit;     /* NULL or "": none */
    const char *description;      /* may be NULL */
    const char *depends;          /* outputs and state derivatives: space-separated names of the
                                     inputs and continuous states this variable depends on
                                     directly; NULL or "" = none */
    const char *derivative;       /* a state derivative: name of its continuous state (the
                                     <Real derivative=...> attribute); NULL otherwise */
    const char *init_depends;     /* initial unknowns: space-separated names of the knowns of
                                     Initialization Mode (inputs, initial="exact") it depends
                                     on; NULL = the attribute is omitted (every known), "" =
                                     none */
    const char *init_constant;    /* the names of init_depends that enter as a constant factor
                                     (dependenciesKind="constant"); NULL or "" = none */
} fmic_var;

const char *fmic_type_name(fmic_type t);
const char *fmic_causality_name(fmic_causality c);
const char *fmic_variability_name(fmic_variability v);
const char *fmic_initial_name(fmic_initial i);

/* 1 if fmi2Set* may change v in the given state (FMI 2.0 section 2.2.7 / 4.2.4). */
int fmic_var_settable(const fmic_var *v, int state);

/* The checks of one value reference in an fmi2Set call: d is its descriptor as the FMU found
 * it (NULL: unknown). Returns d, or NULL after logging why it cannot be set now. */
const fmic_var *fmic_settable(fmic_base *b, const fmic_var *d, const char *fn,
                              fmi2ValueReference vr);
/* Logs "<fn>: unknown value reference <vr>" and returns fmi2Error (error state). */
fmi2Status fmic_unknown_vr(fmic_base *b, const char *fn, fmi2ValueReference vr);

/* ---- checked byte buffers for serialized FMU states ---------------------------------- */

/* 64-bit FNV-1a: the checksum of serialized states (no zlib in the shared object). */
uint64_t fmic_fnv1a64(const void *data, size_t len);

/* Writer: with buf == NULL it only counts, so the same code measures and writes. */
typedef struct {
    unsigned char *buf;
    size_t cap, len;
    int overflow;
} fmic_writer;
void fmic_w_bytes(fmic_writer *w, const void *p, size_t n);
void fmic_w_u32(fmic_writer *w, uint32_t v);
void fmic_w_u64(fmic_writer *w, uint64_t v);
void fmic_w_f64(fmic_writer *w, double v);   /* bit pattern, so NaN payloads survive */
void fmic_w_str(fmic_writer *w, const char *s); /* u32 length + bytes (NULL = "") */
/* Reserves n bytes for the caller to fill in place: their address, or NULL when only
 * counting or out of room. */
unsigned char *fmic_w_space(fmic_writer *w, size_t n);

typedef struct {
    const unsigned char *buf;
    size_t len, pos;
    int bad;          /* set on any read past the end or malformed field */
} fmic_reader;
void fmic_r_bytes(fmic_reader *r, void *p, size_t n);
uint32_t fmic_r_u32(fmic_reader *r);
uint64_t fmic_r_u64(fmic_reader *r);
double fmic_r_f64(fmic_reader *r);
/* The next n bytes in place (valid while the buffer is), or NULL when fewer are left. */
const unsigned char *fmic_r_span(fmic_reader *r, size_t n);
/* Reads a string written by fmic_w_str into dst (room for maxlen bytes + NUL); a longer or
 * NUL-containing string marks the reader bad. */
void fmic_r_str(fmic_reader *r, char *dst, size_t maxlen);

/* Envelope: magic[8] | u32 version | u32 reserved | u64 total size | payload | u64 FNV-1a of
 * everything before it. fmic_seal_* write it around a payload; fmic_open checks it. */
#define FMIC_ENVELOPE_HEAD 24u
#define FMIC_ENVELOPE_TAIL 8u
/* Writes the header (size filled in by fmic_seal_finish). */
void fmic_seal_begin(fmic_writer *w, const char magic[8], uint32_t version);
/* Patches the size and appends the checksum. */
void fmic_seal_finish(fmic_writer *w);
/* Checks magic, version, size and checksum; on success r reads the payload. 0 or -1. */
int fmic_open(const void *buf, size_t len, const char magic[8], uint32_t version,
              fmic_reader *r, char *err, size_t errlen);

#endif
