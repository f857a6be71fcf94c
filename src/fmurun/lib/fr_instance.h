/* One FMU instance seen from the host, whatever the FMU's FMI version: instantiation with
 * our logger (it prints "[instance] status category: message"), and a wrapper per call that
 * can print the call, its arguments and its status (--log-fmi-calls). After a Fatal status no
 * further call reaches the FMU, not even FreeInstance, as both standards require.
 *
 * The interface has FMI 2.0's shape and types (fmi2Status, fmi2Real = fmi3Float64, fmi2Integer
 * = fmi3Int32, ...): the FMI 2.0 backend passes the calls through, the FMI 3.0 one
 * (fr_backend_fmi3.c) translates them: fmi2SetupExperiment's values go to
 * fmi3EnterInitializationMode, fmi2NewDiscreteStates is fmi3UpdateDiscreteStates,
 * fmi2Get*Status(LastSuccessfulTime/Terminated) answer what the last fmi3DoStep returned. A
 * call that has no FMI 3.0 counterpart (input derivatives, asynchronous steps) fails with
 * fmi2Error. The call log and fr_instance_fn_name name the version's own functions. */
#ifndef FR_INSTANCE_H
#define FR_INSTANCE_H

#include <stdbool.h>
#include <stdio.h>

#include "fmi/fmi2_api.h"
#include "fr_error.h"
#include "fr_loader.h"
#include "fr_md.h"

typedef struct fr_instance fr_instance;

/* The calls of the interface, to name them in messages (fr_instance_fn_name). */
typedef enum {
    FR_FN_INSTANTIATE,
    FR_FN_FREE_INSTANCE,
    FR_FN_SET_DEBUG_LOGGING,
    FR_FN_SETUP_EXPERIMENT,
    FR_FN_ENTER_INITIALIZATION_MODE,
    FR_FN_EXIT_INITIALIZATION_MODE,
    FR_FN_TERMINATE,
    FR_FN_RESET,
    FR_FN_GET_REAL,
    FR_FN_GET_INTEGER,
    FR_FN_GET_BOOLEAN,
    FR_FN_GET_STRING,
    FR_FN_SET_REAL,
    FR_FN_SET_INTEGER,
    FR_FN_SET_BOOLEAN,
    FR_FN_SET_STRING,
    FR_FN_SET_REAL_INPUT_DERIVATIVES,
    FR_FN_GET_REAL_OUTPUT_DERIVATIVES,
    FR_FN_DO_STEP,
    FR_FN_CANCEL_STEP,
    FR_FN_GET_STATUS,
    FR_FN_GET_REAL_STATUS,
    FR_FN_GET_INTEGER_STATUS,
    FR_FN_GET_BOOLEAN_STATUS,
    FR_FN_GET_STRING_STATUS,
    FR_FN_GET_FMU_STATE,
    FR_FN_SET_FMU_STATE,
    FR_FN_FREE_FMU_STATE,
    FR_FN_SERIALIZED_FMU_STATE_SIZE,
    FR_FN_SERIALIZE_FMU_STATE,
    FR_FN_DESERIALIZE_FMU_STATE,
    FR_FN_GET_DIRECTIONAL_DERIVATIVE,
    FR_FN_ENTER_EVENT_MODE,
    FR_FN_NEW_DISCRETE_STATES,
    FR_FN_ENTER_CONTINUOUS_TIME_MODE,
    FR_FN_COMPLETED_INTEGRATOR_STEP,
    FR_FN_SET_TIME,
    FR_FN_SET_CONTINUOUS_STATES,
    FR_FN_GET_DERIVATIVES,
    FR_FN_GET_EVENT_INDICATORS,
    FR_FN_GET_CONTINUOUS_STATES,
    FR_FN_COUNT
} fr_fn;

typedef struct fr_instance_options {
    const char *name; /* instanceName; NULL means the modelIdentifier */
    bool visible;
    bool logging_on;  /* loggingOn argument of fmi2Instantiate */
    bool log_calls;   /* print every fmi2 call */
    FILE *log;        /* where the logger and call log write; NULL means stderr */
    bool model_exchange; /* fmi2ModelExchange instead of fmi2CoSimulation */
} fr_instance_options;

/* Instantiates a co-simulation slave (or a Model Exchange model, opt->model_exchange).
 * fmu and md must outlive the instance. */
fr_instance *fr_instance_new(const fr_fmu *fmu, const fr_model_description *md, const fr_instance_options *opt,
                             fr_error *err);

/* fmi2FreeInstance (skipped after fmi2Fatal) and release. NULL is allowed. */
void fr_instance_free(fr_instance *inst);

const char *fr_instance_name(const fr_instance *inst);
/* The raw component (fmi2Component or fmi3Instance), for calls the wrappers do not cover. */
fmi2Component fr_instance_component(const fr_instance *inst);
/* The FMI 2.0 functions; NULL for an FMI 3.0 FMU (its are fr_fmu's api3). */
const fr_fmi2_api *fr_instance_api(const fr_instance *inst);
/* True once any call returned fmi2Fatal. */
bool fr_instance_fatal(const fr_instance *inst);
/* 2 or 3: the FMI version of the instance's FMU. */
int fr_instance_fmi_major(const fr_instance *inst);

/* "fmi2OK", "fmi2Warning", ... */
const char *fr_status_name(fmi2Status s);
/* The same in the instance's version: "fmi3OK" for an FMI 3.0 FMU. */
const char *fr_instance_status_name(const fr_instance *inst, fmi2Status s);
/* The function of the FMU that the call reaches, e.g. "fmi2DoStep" or "fmi3DoStep";
 * FR_FN_SETUP_EXPERIMENT of an FMI 3.0 FMU is "fmi3EnterInitializationMode". */
const char *fr_instance_fn_name(const fr_instance *inst, fr_fn fn);

/* Wrappers: same arguments and result as the fmi2 function of the same name. */
fmi2Status fr_set_debug_logging(fr_instance *i, fmi2Boolean on, size_t n, const fmi2String cats[]);
fmi2Status fr_setup_experiment(fr_instance *i, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_defined, fmi2Real stop);
fmi2Status fr_enter_initialization_mode(fr_instance *i);
fmi2Status fr_exit_initialization_mode(fr_instance *i);
fmi2Status fr_terminate(fr_instance *i);
fmi2Status fr_reset(fr_instance *i);
fmi2Status fr_get_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Real v[]);
fmi2Status fr_get_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]);
fmi2Status fr_get_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]);
fmi2Status fr_get_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2String v[]);
fmi2Status fr_set_real(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]);
fmi2Status fr_set_integer(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]);
fmi2Status fr_set_boolean(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]);
fmi2Status fr_set_string(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2String v[]);
fmi2Status fr_set_real_input_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                         const fmi2Integer order[], const fmi2Real v[]);
fmi2Status fr_get_real_output_derivatives(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                          const fmi2Integer order[], fmi2Real v[]);
fmi2Status fr_do_step(fr_instance *i, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior);
fmi2Status fr_cancel_step(fr_instance *i);
fmi2Status fr_get_status(fr_instance *i, fmi2StatusKind k, fmi2Status *v);
fmi2Status fr_get_real_status(fr_instance *i, fmi2StatusKind k, fmi2Real *v);
fmi2Status fr_get_integer_status(fr_instance *i, fmi2StatusKind k, fmi2Integer *v);
fmi2Status fr_get_boolean_status(fr_instance *i, fmi2StatusKind k, fmi2Boolean *v);
fmi2Status fr_get_string_status(fr_instance *i, fmi2StatusKind k, fmi2String *v);
fmi2Status fr_get_fmu_state(fr_instance *i, fmi2FMUstate *s);
fmi2Status fr_set_fmu_state(fr_instance *i, fmi2FMUstate s);
fmi2Status fr_free_fmu_state(fr_instance *i, fmi2FMUstate *s);
fmi2Status fr_serialized_fmu_state_size(fr_instance *i, fmi2FMUstate s, size_t *size);
fmi2Status fr_serialize_fmu_state(fr_instance *i, fmi2FMUstate s, fmi2Byte buf[], size_t size);
fmi2Status fr_deserialize_fmu_state(fr_instance *i, const fmi2Byte buf[], size_t size, fmi2FMUstate *s);
/* Model Exchange */
fmi2Status fr_enter_event_mode(fr_instance *i);
fmi2Status fr_new_discrete_states(fr_instance *i, fmi2EventInfo *info);
fmi2Status fr_enter_continuous_time_mode(fr_instance *i);
fmi2Status fr_completed_integrator_step(fr_instance *i, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                        fmi2Boolean *terminate);
fmi2Status fr_set_time(fr_instance *i, fmi2Real t);
fmi2Status fr_set_continuous_states(fr_instance *i, const fmi2Real x[], size_t n);
fmi2Status fr_get_derivatives(fr_instance *i, fmi2Real dx[], size_t n);
fmi2Status fr_get_event_indicators(fr_instance *i, fmi2Real z[], size_t n);
fmi2Status fr_get_continuous_states(fr_instance *i, fmi2Real x[], size_t n);
fmi2Status fr_get_directional_derivative(fr_instance *i, const fmi2ValueReference unknown[], size_t nu,
                                         const fmi2ValueReference known[], size_t nk, const fmi2Real dv_known[],
                                         fmi2Real dv_unknown[]);

#endif
