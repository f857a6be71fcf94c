/* One FMU instance seen from the host: fmi2Instantiate with our callbacks (a logger that
 * prints "[instance] status category: message"), and a wrapper per fmi2 function that
 * can print the call, its arguments and its status (--log-fmi-calls). After fmi2Fatal no
 * further call reaches the FMU, not even fmi2FreeInstance, as the standard requires. */
#ifndef FR_INSTANCE_H
#define FR_INSTANCE_H

#include <stdbool.h>
#include <stdio.h>

#include "fmi/fmi2_api.h"
#include "fr_error.h"
#include "fr_loader.h"
#include "fr_md.h"

typedef struct fr_instance fr_instance;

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
/* The raw component and functions, for calls the wrappers do not cover. */
fmi2Component fr_instance_component(const fr_instance *inst);
const fr_fmi2_api *fr_instance_api(const fr_instance *inst);
/* True once any call returned fmi2Fatal. */
bool fr_instance_fatal(const fr_instance *inst);

/* "fmi2OK", "fmi2Warning", ... */
const char *fr_status_name(fmi2Status s);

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
