/* The FMI 2.0 backend of fr_instance: every call goes through unchanged (see fr_backend.h). */
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "fr_backend.h"

/* Where each call's function sits in fr_fmi2_api, and its name. */
typedef struct fn2 {
    size_t offset;
    const char *name;
} fn2;

#define F(n) {offsetof(fr_fmi2_api, n), "fmi2" #n}
static const fn2 FN2[FR_FN_COUNT] = {
    [FR_FN_INSTANTIATE] = F(Instantiate),
    [FR_FN_FREE_INSTANCE] = F(FreeInstance),
    [FR_FN_SET_DEBUG_LOGGING] = F(SetDebugLogging),
    [FR_FN_SETUP_EXPERIMENT] = F(SetupExperiment),
    [FR_FN_ENTER_INITIALIZATION_MODE] = F(EnterInitializationMode),
    [FR_FN_EXIT_INITIALIZATION_MODE] = F(ExitInitializationMode),
    [FR_FN_TERMINATE] = F(Terminate),
    [FR_FN_RESET] = F(Reset),
    [FR_FN_GET_REAL] = F(GetReal),
    [FR_FN_GET_INTEGER] = F(GetInteger),
    [FR_FN_GET_BOOLEAN] = F(GetBoolean),
    [FR_FN_GET_STRING] = F(GetString),
    [FR_FN_SET_REAL] = F(SetReal),
    [FR_FN_SET_INTEGER] = F(SetInteger),
    [FR_FN_SET_BOOLEAN] = F(SetBoolean),
    [FR_FN_SET_STRING] = F(SetString),
    [FR_FN_SET_REAL_INPUT_DERIVATIVES] = F(SetRealInputDerivatives),
    [FR_FN_GET_REAL_OUTPUT_DERIVATIVES] = F(GetRealOutputDerivatives),
    [FR_FN_DO_STEP] = F(DoStep),
    [FR_FN_CANCEL_STEP] = F(CancelStep),
    [FR_FN_GET_STATUS] = F(GetStatus),
    [FR_FN_GET_REAL_STATUS] = F(GetRealStatus),
    [FR_FN_GET_INTEGER_STATUS] = F(GetIntegerStatus),
    [FR_FN_GET_BOOLEAN_STATUS] = F(GetBooleanStatus),
    [FR_FN_GET_STRING_STATUS] = F(GetStringStatus),
    [FR_FN_GET_FMU_STATE] = F(GetFMUstate),
    [FR_FN_SET_FMU_STATE] = F(SetFMUstate),
    [FR_FN_FREE_FMU_STATE] = F(FreeFMUstate),
    [FR_FN_SERIALIZED_FMU_STATE_SIZE] = F(SerializedFMUstateSize),
    [FR_FN_SERIALIZE_FMU_STATE] = F(SerializeFMUstate),
    [FR_FN_DESERIALIZE_FMU_STATE] = F(DeSerializeFMUstate),
    [FR_FN_GET_DIRECTIONAL_DERIVATIVE] = F(GetDirectionalDerivative),
    [FR_FN_ENTER_EVENT_MODE] = F(EnterEventMode),
    [FR_FN_NEW_DISCRETE_STATES] = F(NewDiscreteStates),
    [FR_FN_ENTER_CONTINUOUS_TIME_MODE] = F(EnterContinuousTimeMode),
    [FR_FN_COMPLETED_INTEGRATOR_STEP] = F(CompletedIntegratorStep),
    [FR_FN_SET_TIME] = F(SetTime),
    [FR_FN_SET_CONTINUOUS_STATES] = F(SetContinuousStates),
    [FR_FN_GET_DERIVATIVES] = F(GetDerivatives),
    [FR_FN_GET_EVENT_INDICATORS] = F(GetEventIndicators),
    [FR_FN_GET_CONTINUOUS_STATES] = F(GetContinuousStates),
};
#undef F

static const char *fn_name(fr_fn fn) { return FN2[fn].name; }
/* every FMI 2.0 call reaches the FMU */
static bool quiet(fr_fn fn)
{
    (void)fn;
    return false;
}

static bool present(const fr_fmu *fmu, fr_fn fn)
{
    void *p;
    memcpy(&p, (const char *)&fmu->api + FN2[fn].offset, sizeof p);
    return p != NULL;
}

/* The FMI 2.0 logger: message is a printf format with the variadic arguments (section
 * 2.1.5); the environment is our instance, but a careless FMU may pass NULL. */
static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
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
    fr_instance_log_message(env, instance, status, category, msg);
    if (msg != small) free(msg);
}

static const char *tf(fmi2Boolean x) { return x ? "fmi2True" : "fmi2False"; }

static void *instantiate(fr_instance *i, bool me, bool visible, bool logging)
{
    const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, i};
    memcpy(&i->callbacks, &cb, sizeof cb);
    const fr_fmu *fmu = i->fmu;
    void *c = fmu->api.Instantiate(i->name, me ? fmi2ModelExchange : fmi2CoSimulation, i->md->guid, fmu->resource_uri,
                                   &i->callbacks, visible, logging);
    if (i->log_calls) {
        fprintf(i->log,
                "fmi2Instantiate(instanceName=\"%s\", fmuType=%s, fmuGUID=\"%s\", "
                "fmuResourceLocation=\"%s\", functions=%p, visible=%s, loggingOn=%s) -> %p\n",
                i->name, me ? "fmi2ModelExchange" : "fmi2CoSimulation", i->md->guid, fmu->resource_uri,
                (const void *)&i->callbacks, tf(visible), tf(logging), c);
        fflush(i->log);
    }
    return c;
}

#define API (i->fmu->api)

static void free_instance(fr_instance *i) { API.FreeInstance(i->c); }
static fmi2Status set_debug_logging(fr_instance *i, fmi2Boolean on, size_t n, const fmi2String cats[])
{
    return API.SetDebugLogging(i->c, on, n, cats);
}
static fmi2Status setup_experiment(fr_instance *i, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                   fmi2Boolean stop_defined, fmi2Real stop)
{
    return API.SetupExperiment(i->c, tol_defined, tol, start, stop_defined, stop);
}
static fmi2Status enter_initialization_mode(fr_instance *i) { return API.EnterInitializationMode(i->c); }
static fmi2Status exit_initialization_mode(fr_instance *i) { return API.ExitInitializationMode(i->c); }
static fmi2Status terminate(fr_instance *i) { return API.Terminate(i->c); }
static fmi2Status reset(fr_instance *i) { return API.Reset(i->c); }
static fmi2Status cancel_step(fr_instance *i) { return API.CancelStep(i->c); }
static fmi2Status enter_event_mode(fr_instance *i) { return API.EnterEventMode(i->c); }
static fmi2Status enter_continuous_time_mode(fr_instance *i) { return API.EnterContinuousTimeMode(i->c); }

/* Get/Set of one type: the same arguments as the interface's. */
#define GETSET(op, field, T, CONST)                                                          \
    static fmi2Status op(fr_instance *i, const fmi2ValueReference vr[], size_t n, CONST T v[]) \
    {                                                                                       \
        return API.field(i->c, vr, n, v);                                                   \
    }
GETSET(get_real, GetReal, fmi2Real, )
GETSET(get_integer, GetInteger, fmi2Integer, )
GETSET(get_boolean, GetBoolean, fmi2Boolean, )
GETSET(get_string, GetString, fmi2String, )
GETSET(set_real, SetReal, fmi2Real, const)
GETSET(set_integer, SetInteger, fmi2Integer, const)
GETSET(set_boolean, SetBoolean, fmi2Boolean, const)
GETSET(set_string, SetString, fmi2String, const)
#undef GETSET

static fmi2Status set_real_input_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                             const fmi2Integer order[], const fmi2Real v[])
{
    return API.SetRealInputDerivatives(i->c, vr, n, order, v);
}
static fmi2Status get_real_output_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer order[], fmi2Real v[])
{
    return API.GetRealOutputDerivatives(i->c, vr, n, order, v);
}
static fmi2Status do_step(fr_instance *i, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior)
{
    return API.DoStep(i->c, t, h, no_set_prior);
}
static fmi2Status get_status(fr_instance *i, fmi2StatusKind k, fmi2Status *v) { return API.GetStatus(i->c, k, v); }
static fmi2Status get_real_status(fr_instance *i, fmi2StatusKind k, fmi2Real *v)
{
    return API.GetRealStatus(i->c, k, v);
}
static fmi2Status get_integer_status(fr_instance *i, fmi2StatusKind k, fmi2Integer *v)
{
    return API.GetIntegerStatus(i->c, k, v);
}
static fmi2Status get_boolean_status(fr_instance *i, fmi2StatusKind k, fmi2Boolean *v)
{
    return API.GetBooleanStatus(i->c, k, v);
}
static fmi2Status get_string_status(fr_instance *i, fmi2StatusKind k, fmi2String *v)
{
    return API.GetStringStatus(i->c, k, v);
}
static fmi2Status get_fmu_state(fr_instance *i, fmi2FMUstate *s) { return API.GetFMUstate(i->c, s); }
static fmi2Status set_fmu_state(fr_instance *i, fmi2FMUstate s) { return API.SetFMUstate(i->c, s); }
static fmi2Status free_fmu_state(fr_instance *i, fmi2FMUstate *s) { return API.FreeFMUstate(i->c, s); }
static fmi2Status serialized_fmu_state_size(fr_instance *i, fmi2FMUstate s, size_t *size)
{
    return API.SerializedFMUstateSize(i->c, s, size);
}
static fmi2Status serialize_fmu_state(fr_instance *i, fmi2FMUstate s, fmi2Byte buf[], size_t size)
{
    return API.SerializeFMUstate(i->c, s, buf, size);
}
static fmi2Status deserialize_fmu_state(fr_instance *i, const fmi2Byte buf[], size_t size, fmi2FMUstate *s)
{
    return API.DeSerializeFMUstate(i->c, buf, size, s);
}
static fmi2Status get_directional_derivative(fr_instance *i, const fmi2ValueReference unknown[], size_t nu,
                                             const fmi2ValueReference known[], size_t nk, const fmi2Real dv_known[],
                                             fmi2Real dv_unknown[])
{
    return API.GetDirectionalDerivative(i->c, unknown, nu, known, nk, dv_known, dv_unknown);
}
static fmi2Status new_discrete_states(fr_instance *i, fmi2EventInfo *info) { return API.NewDiscreteStates(i->c, info); }
static fmi2Status completed_integrator_step(fr_instance *i, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                            fmi2Boolean *terminate_simulation)
{
    return API.CompletedIntegratorStep(i->c, no_set_prior, enter_event, terminate_simulation);
}
static fmi2Status set_time(fr_instance *i, fmi2Real t) { return API.SetTime(i->c, t); }
static fmi2Status set_continuous_states(fr_instance *i, const fmi2Real x[], size_t n)
{
    return API.SetContinuousStates(i->c, x, n);
}
static fmi2Status get_derivatives(fr_instance *i, fmi2Real dx[], size_t n) { return API.GetDerivatives(i->c, dx, n); }
static fmi2Status get_event_indicators(fr_instance *i, fmi2Real z[], size_t n)
{
    return API.GetEventIndicators(i->c, z, n);
}
static fmi2Status get_continuous_states(fr_instance *i, fmi2Real x[], size_t n)
{
    return API.GetContinuousStates(i->c, x, n);
}
#undef API

static const char *const STATUS_NAMES[] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal",
                                            "fmi2Pending"};

const fr_backend fr_backend_fmi2 = {
    .fmi_major = 2,
    .fn_name = fn_name,
    .quiet = quiet,
    .status_names = STATUS_NAMES,
    .true_name = "fmi2True",
    .false_name = "fmi2False",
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
    .set_real_input_derivatives = set_real_input_derivatives,
    .get_real_output_derivatives = get_real_output_derivatives,
    .do_step = do_step,
    .cancel_step = cancel_step,
    .get_status = get_status,
    .get_real_status = get_real_status,
    .get_integer_status = get_integer_status,
    .get_boolean_status = get_boolean_status,
    .get_string_status = get_string_status,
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
