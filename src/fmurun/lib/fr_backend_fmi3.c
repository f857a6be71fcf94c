/* The FMI 3.0 backend of fr_instance (see fr_backend.h and fr_instance.h): the interface's
 * FMI 2.0-shaped calls in FMI 3.0's terms. Float64 and Int32 are the same C types as fmi2Real
 * and fmi2Integer; Booleans are converted (fmi2Boolean is an int, fmi3Boolean a bool). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fr_backend.h"

_Static_assert((int)fmi3OK == (int)fmi2OK && (int)fmi3Warning == (int)fmi2Warning &&
                   (int)fmi3Discard == (int)fmi2Discard && (int)fmi3Error == (int)fmi2Error &&
                   (int)fmi3Fatal == (int)fmi2Fatal,
               "the FMI 3.0 statuses are the FMI 2.0 ones without fmi2Pending");
_Static_assert(sizeof(fmi2Integer) == sizeof(fmi3Int32) && sizeof(fmi2Real) == sizeof(fmi3Float64),
               "Int32 and Float64 values are passed as they are");

#define NONE ((size_t)-1)

/* The fr_fmi3_api field a call needs (NONE: FMI 3.0 has no such function), the name of that
 * function, and whether the host answers the call itself from what the FMU said before. */
typedef struct fn3 {
    size_t offset;
    const char *name;
    bool quiet;
} fn3;

#define F(n) {offsetof(fr_fmi3_api, n), "fmi3" #n, false}
#define HOST(n) {offsetof(fr_fmi3_api, n), "fmi3" #n, true}
static const fn3 FN3[FR_FN_COUNT] = {
    [FR_FN_INSTANTIATE] = F(InstantiateCoSimulation),
    [FR_FN_FREE_INSTANCE] = F(FreeInstance),
    [FR_FN_SET_DEBUG_LOGGING] = F(SetDebugLogging),
    [FR_FN_SETUP_EXPERIMENT] = HOST(EnterInitializationMode),
    [FR_FN_ENTER_INITIALIZATION_MODE] = F(EnterInitializationMode),
    [FR_FN_EXIT_INITIALIZATION_MODE] = F(ExitInitializationMode),
    [FR_FN_TERMINATE] = F(Terminate),
    [FR_FN_RESET] = F(Reset),
    [FR_FN_GET_REAL] = F(GetFloat64),
    [FR_FN_GET_INTEGER] = F(GetInt32),
    [FR_FN_GET_BOOLEAN] = F(GetBoolean),
    [FR_FN_GET_STRING] = F(GetString),
    [FR_FN_SET_REAL] = F(SetFloat64),
    [FR_FN_SET_INTEGER] = F(SetInt32),
    [FR_FN_SET_BOOLEAN] = F(SetBoolean),
    [FR_FN_SET_STRING] = F(SetString),
    [FR_FN_SET_REAL_INPUT_DERIVATIVES] = {NONE, "fmi2SetRealInputDerivatives", false},
    [FR_FN_GET_REAL_OUTPUT_DERIVATIVES] = F(GetOutputDerivatives),
    [FR_FN_DO_STEP] = F(DoStep),
    [FR_FN_CANCEL_STEP] = {NONE, "fmi2CancelStep", false},
    [FR_FN_GET_STATUS] = {NONE, "fmi2GetStatus", false},
    [FR_FN_GET_REAL_STATUS] = HOST(DoStep),
    [FR_FN_GET_INTEGER_STATUS] = {NONE, "fmi2GetIntegerStatus", false},
    [FR_FN_GET_BOOLEAN_STATUS] = HOST(DoStep),
    [FR_FN_GET_STRING_STATUS] = {NONE, "fmi2GetStringStatus", false},
    [FR_FN_GET_FMU_STATE] = F(GetFMUState),
    [FR_FN_SET_FMU_STATE] = F(SetFMUState),
    [FR_FN_FREE_FMU_STATE] = F(FreeFMUState),
    [FR_FN_SERIALIZED_FMU_STATE_SIZE] = F(SerializedFMUStateSize),
    [FR_FN_SERIALIZE_FMU_STATE] = F(SerializeFMUState),
    [FR_FN_DESERIALIZE_FMU_STATE] = F(DeserializeFMUState),
    [FR_FN_GET_DIRECTIONAL_DERIVATIVE] = F(GetDirectionalDerivative),
    [FR_FN_ENTER_EVENT_MODE] = F(EnterEventMode),
    [FR_FN_NEW_DISCRETE_STATES] = F(UpdateDiscreteStates),
    [FR_FN_ENTER_CONTINUOUS_TIME_MODE] = F(EnterContinuousTimeMode),
    [FR_FN_COMPLETED_INTEGRATOR_STEP] = F(CompletedIntegratorStep),
    [FR_FN_SET_TIME] = F(SetTime),
    [FR_FN_SET_CONTINUOUS_STATES] = F(SetContinuousStates),
    [FR_FN_GET_DERIVATIVES] = F(GetContinuousStateDerivatives),
    [FR_FN_GET_EVENT_INDICATORS] = F(GetEventIndicators),
    [FR_FN_GET_CONTINUOUS_STATES] = F(GetContinuousStates),
};
#undef F
#undef HOST

static const char *fn_name(fr_fn fn) { return FN3[fn].name; }
static bool quiet(fr_fn fn) { return FN3[fn].quiet; }

static bool present(const fr_fmu *fmu, fr_fn fn)
{
    if (FN3[fn].offset == NONE) return false;
    void *p;
    memcpy(&p, (const char *)&fmu->api3 + FN3[fn].offset, sizeof p);
    return p != NULL;
}

static fmi2Status st(fmi3Status s) { return (fmi2Status)s; }

/* FMI 3.0 hands the logger the finished message and no instance name. */
static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    const fr_instance *i = env;
    fr_instance_log_message(i, i ? i->name : NULL, st(status), category, message ? message : "");
}

static const char *tf(bool x) { return x ? "true" : "false"; }

static void *instantiate(fr_instance *i, bool me, bool visible, bool logging)
{
    const fr_fmu *fmu = i->fmu;
    const char *token = i->md->guid, *res = fmu->resource_path;
    void *c = me ? fmu->api3.InstantiateModelExchange(i->name, token, res, visible, logging, i, logger)
                 : fmu->api3.InstantiateCoSimulation(i->name, token, res, visible, logging, false, false, NULL, 0, i,
                                                     logger, NULL);
    if (i->log_calls) {
        if (me)
            fprintf(i->log,
                    "fmi3InstantiateModelExchange(instanceName=\"%s\", instantiationToken=\"%s\", resourcePath=\"%s\", "
                    "visible=%s, loggingOn=%s, instanceEnvironment=%p) -> %p\n",
                    i->name, token, res, tf(visible), tf(logging), (void *)i, c);
        else
            fprintf(i->log,
                    "fmi3InstantiateCoSimulation(instanceName=\"%s\", instantiationToken=\"%s\", resourcePath=\"%s\", "
                    "visible=%s, loggingOn=%s, eventModeUsed=false, earlyReturnAllowed=false, "
                    "nRequiredIntermediateVariables=0, instanceEnvironment=%p) -> %p\n",
                    i->name, token, res, tf(visible), tf(logging), (void *)i, c);
        fflush(i->log);
    }
    return c;
}

#define API (i->fmu->api3)

static void free_instance(fr_instance *i) { API.FreeInstance(i->c); }
static fmi2Status set_debug_logging(fr_instance *i, fmi2Boolean on, size_t n, const fmi2String cats[])
{
    return st(API.SetDebugLogging(i->c, on != fmi2False, n, cats));
}

/* FMI 3.0 takes the experiment with fmi3EnterInitializationMode: kept until then. */
static fmi2Status setup_experiment(fr_instance *i, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                   fmi2Boolean stop_defined, fmi2Real stop)
{
    i->v3.tolerance_defined = tol_defined != fmi2False;
    i->v3.tolerance = tol;
    i->v3.start = start;
    i->v3.stop_defined = stop_defined != fmi2False;
    i->v3.stop = stop;
    i->v3.last_successful_time = start;
    return fmi2OK;
}
static fmi2Status enter_initialization_mode(fr_instance *i)
{
    return st(API.EnterInitializationMode(i->c, i->v3.tolerance_defined, i->v3.tolerance, i->v3.start,
                                          i->v3.stop_defined, i->v3.stop));
}
static fmi2Status exit_initialization_mode(fr_instance *i) { return st(API.ExitInitializationMode(i->c)); }
static fmi2Status terminate(fr_instance *i) { return st(API.Terminate(i->c)); }
static fmi2Status reset(fr_instance *i) { return st(API.Reset(i->c)); }
static fmi2Status enter_event_mode(fr_instance *i) { return st(API.EnterEventMode(i->c)); }
static fmi2Status enter_continuous_time_mode(fr_instance *i) { return st(API.EnterContinuousTimeMode(i->c)); }

/* Scalars: as many values as value references. */
static fmi2Status get_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    return st(API.GetFloat64(i->c, vr, n, v, n));
}
static fmi2Status get_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    return st(API.GetInt32(i->c, vr, n, (fmi3Int32 *)v, n));
}
static fmi2Status get_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    return st(API.GetString(i->c, vr, n, v, n));
}
static fmi2Status set_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    return st(API.SetFloat64(i->c, vr, n, v, n));
}
static fmi2Status set_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    return st(API.SetInt32(i->c, vr, n, (const fmi3Int32 *)v, n));
}
static fmi2Status set_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    return st(API.SetString(i->c, vr, n, v, n));
}

/* Booleans through a bool buffer: on the stack for the usual few, else on the heap. */
enum { BOOL_STACK = 64 };

static fmi2Status get_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    bool stack[BOOL_STACK], *b = n <= BOOL_STACK ? stack : malloc(n * sizeof *b);
    if (!b) return fmi2Error;
    fmi2Status s = st(API.GetBoolean(i->c, vr, n, b, n));
    for (size_t k = 0; s <= fmi2Warning && k < n; k++) v[k] = b[k] ? fmi2True : fmi2False;
    if (b != stack) free(b);
    return s;
}

static fmi2Status set_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    bool stack[BOOL_STACK] = {false}, *b = n <= BOOL_STACK ? stack : malloc(n * sizeof *b);
    if (!b) return fmi2Error;
    for (size_t k = 0; k < n; k++) b[k] = v[k] != fmi2False;
    fmi2Status s = st(API.SetBoolean(i->c, vr, n, b, n));
    if (b != stack) free(b);
    return s;
}

static fmi2Status get_real_output_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer order[], fmi2Real v[])
{
    return st(API.GetOutputDerivatives(i->c, vr, n, (const fmi3Int32 *)order, v, n));
}

/* The host asks for neither event handling nor early return, so a step that returns early
 * did not reach its end: it is reported as FMI 2.0's discarded step. */
static fmi2Status do_step(fr_instance *i, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior)
{
    bool event = false, terminate_simulation = false, early = false;
    double last = t;
    fmi3Status s = API.DoStep(i->c, t, h, no_set_prior != fmi2False, &event, &terminate_simulation, &early, &last);
    if (s <= fmi3Warning || s == fmi3Discard) {
        i->v3.last_successful_time = last;
        i->v3.terminate = terminate_simulation;
    }
    if (s <= fmi3Warning && (early || terminate_simulation)) return fmi2Discard;
    return st(s);
}

/* FMI 2.0's status queries, answered by what the last fmi3DoStep returned. */
static fmi2Status get_real_status(fr_instance *i, fmi2StatusKind k, fmi2Real *v)
{
    if (k != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = i->v3.last_successful_time;
    return fmi2OK;
}
static fmi2Status get_boolean_status(fr_instance *i, fmi2StatusKind k, fmi2Boolean *v)
{
    if (k != fmi2Terminated) return fmi2Discard;
    *v = i->v3.terminate ? fmi2True : fmi2False;
    return fmi2OK;
}

static fmi2Status get_fmu_state(fr_instance *i, fmi2FMUstate *s) { return st(API.GetFMUState(i->c, s)); }
static fmi2Status set_fmu_state(fr_instance *i, fmi2FMUstate s) { return st(API.SetFMUState(i->c, s)); }
static fmi2Status free_fmu_state(fr_instance *i, fmi2FMUstate *s) { return st(API.FreeFMUState(i->c, s)); }
static fmi2Status serialized_fmu_state_size(fr_instance *i, fmi2FMUstate s, size_t *size)
{
    return st(API.SerializedFMUStateSize(i->c, s, size));
}
static fmi2Status serialize_fmu_state(fr_instance *i, fmi2FMUstate s, fmi2Byte buf[], size_t size)
{
    return st(API.SerializeFMUState(i->c, s, (fmi3Byte *)buf, size));
}
static fmi2Status deserialize_fmu_state(fr_instance *i, const fmi2Byte buf[], size_t size, fmi2FMUstate *s)
{
    return st(API.DeserializeFMUState(i->c, (const fmi3Byte *)buf, size, s));
}
static fmi2Status get_directional_derivative(fr_instance *i, const fmi2ValueReference unknown[], size_t nu,
                                             const fmi2ValueReference known[], size_t nk, const fmi2Real dv_known[],
                                             fmi2Real dv_unknown[])
{
    return st(API.GetDirectionalDerivative(i->c, unknown, nu, known, nk, dv_known, nk, dv_unknown, nu));
}

static fmi2Status new_discrete_states(fr_instance *i, fmi2EventInfo *info)
{
    bool need = false, term = false, nominals = false, values = false, defined = false;
    double next = 0.0;
    fmi2Status s = st(API.UpdateDiscreteStates(i->c, &need, &term, &nominals, &values, &defined, &next));
    info->newDiscreteStatesNeeded = need ? fmi2True : fmi2False;
    info->terminateSimulation = term ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = nominals ? fmi2True : fmi2False;
    info->valuesOfContinuousStatesChanged = values ? fmi2True : fmi2False;
    info->nextEventTimeDefined = defined ? fmi2True : fmi2False;
    info->nextEventTime = next;
    return s;
}

static fmi2Status completed_integrator_step(fr_instance *i, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                            fmi2Boolean *terminate_simulation)
{
    bool enter = false, term = false;
    fmi2Status s = st(API.CompletedIntegratorStep(i->c, no_set_prior != fmi2False, &enter, &term));
    *enter_event = enter ? fmi2True : fmi2False;
    *terminate_simulation = term ? fmi2True : fmi2False;
    return s;
}
static fmi2Status set_time(fr_instance *i, fmi2Real t) { return st(API.SetTime(i->c, t)); }
static fmi2Status set_continuous_states(fr_instance *i, const fmi2Real x[], size_t n)
{
    return st(API.SetContinuousStates(i->c, x, n));
}
static fmi2Status get_derivatives(fr_instance *i, fmi2Real dx[], size_t n)
{
    return st(API.GetContinuousStateDerivatives(i->c, dx, n));
}
static fmi2Status get_event_indicators(fr_instance *i, fmi2Real z[], size_t n)
{
    return st(API.GetEventIndicators(i->c, z, n));
}
static fmi2Status get_continuous_states(fr_instance *i, fmi2Real x[], size_t n)
{
    return st(API.GetContinuousStates(i->c, x, n));
}
#undef API

/* fmi2Pending does not exist in FMI 3.0; its slot is never used. */
static const char *const STATUS_NAMES[] = {"fmi3OK", "fmi3Warning", "fmi3Discard", "fmi3Error", "fmi3Fatal",
                                            "(fmi2Pending)"};

const fr_backend fr_backend_fmi3 = {
    .fmi_major = 3,
    .fn_name = fn_name,
    .quiet = quiet,
    .status_names = STATUS_NAMES,
    .true_name = "true",
    .false_name = "false",
    .present = present,
    .instantiate = instantiate,
    .free_instance = free_instance,
    .set_debug_logging = set_debug_logging,
    .setup_experiment = setup_experiment,
    .enter_initialization_mode = enter_initialization_mode,
    .exit_initialization_mode = exit_initialization_mode,
    .terminate = terminate,
    .reset = reset,
    .get_real = get_real,
    .get_integer = get_integer,
    .get_boolean = get_boolean,
    .get_string = get_string,
    .set_real = set_real,
    .set_integer = set_integer,
    .set_boolean = set_boolean,
    .set_string = set_string,
    .set_real_input_derivatives = NULL,
    .get_real_output_derivatives = get_real_output_derivatives,
    .do_step = do_step,
    .cancel_step = NULL,
    .get_status = NULL,
    .get_real_status = get_real_status,
    .get_integer_status = NULL,
    .get_boolean_status = get_boolean_status,
    .get_string_status = NULL,
    .get_fmu_state = get_fmu_state,
    .set_fmu_state = set_fmu_state,
    .free_fmu_state = free_fmu_state,
    .serialized_fmu_state_size = serialized_fmu_state_size,
    .serialize_fmu_state = serialize_fmu_state,
    .deserialize_fmu_state = deserialize_fmu_state,
    .get_directional_derivative = get_directional_derivative,
    .enter_event_mode = enter_event_mode,
    .new_discrete_states = new_discrete_states,
    .enter_continuous_time_mode = enter_continuous_time_mode,
    .completed_integrator_step = completed_integrator_step,
    .set_time = set_time,
    .set_continuous_states = set_continuous_states,
    .get_derivatives = get_derivatives,
    .get_event_indicators = get_event_indicators,
    .get_continuous_states = get_continuous_states,
};
