/* Inside fr_instance: one table of functions per FMI version. fr_instance.c keeps what both
 * versions share (the fatal rule, the call log, the message logger); a backend only turns
 * the interface's call into its version's and says which FMU function that reaches. Not
 * for use outside fr_instance.c and the two backends. */
#ifndef FR_BACKEND_H
#define FR_BACKEND_H

#include <stdbool.h>
#include <stdio.h>

#include "fr_instance.h"

typedef struct fr_backend fr_backend;

struct fr_instance {
    fmi2CallbackFunctions callbacks; /* FMI 2.0: must stay valid while the FMU lives, it may keep the pointer */
    const fr_backend *be;
    const fr_fmu *fmu;
    const fr_model_description *md;
    void *c; /* fmi2Component or fmi3Instance */
    char *name;
    bool log_calls;
    bool fatal;
    FILE *log;
    /* FMI 3.0: fmi2SetupExperiment's values wait for fmi3EnterInitializationMode; what the
       last fmi3DoStep returned answers the status queries */
    struct {
        bool tolerance_defined, stop_defined;
        double tolerance, start, stop;
        double last_successful_time;
        bool terminate;
    } v3;
};

/* One operation per call; NULL where the version has no such function. */
struct fr_backend {
    int fmi_major;
    const char *(*fn_name)(fr_fn fn); /* the FMU function a call reaches */
    bool (*quiet)(fr_fn fn);          /* true: answered by the host, so not logged as a call */
    const char *const *status_names; /* [fmi2Pending + 1] */
    const char *true_name, *false_name;
    /* true if the FMU exports what the call needs */
    bool (*present)(const fr_fmu *fmu, fr_fn fn);
    /* NULL on failure; logs the call itself when i->log_calls */
    void *(*instantiate)(fr_instance *i, bool model_exchange, bool visible, bool logging_on);
    void (*free_instance)(fr_instance *i);
    fmi2Status (*set_debug_logging)(fr_instance *i, fmi2Boolean on, size_t n, const fmi2String cats[]);
    fmi2Status (*setup_experiment)(fr_instance *i, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                   fmi2Boolean stop_defined, fmi2Real stop);
    fmi2Status (*enter_initialization_mode)(fr_instance *i);
    fmi2Status (*exit_initialization_mode)(fr_instance *i);
    fmi2Status (*terminate)(fr_instance *i);
    fmi2Status (*reset)(fr_instance *i);
    fmi2Status (*get_real)(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Real v[]);
    fmi2Status (*get_integer)(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]);
    fmi2Status (*get_boolean)(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]);
    fmi2Status (*get_string)(fr_instance *i, const fmi2ValueReference vr[], size_t n, fmi2String v[]);
    fmi2Status (*set_real)(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]);
    fmi2Status (*set_integer)(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]);
    fmi2Status (*set_boolean)(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]);
    fmi2Status (*set_string)(fr_instance *i, const fmi2ValueReference vr[], size_t n, const fmi2String v[]);
    fmi2Status (*set_real_input_derivatives)(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                             const fmi2Integer order[], const fmi2Real v[]);
    fmi2Status (*get_real_output_derivatives)(fr_instance *i, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer order[], fmi2Real v[]);
    fmi2Status (*do_step)(fr_instance *i, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior);
    fmi2Status (*cancel_step)(fr_instance *i);
    fmi2Status (*get_status)(fr_instance *i, fmi2StatusKind k, fmi2Status *v);
    fmi2Status (*get_real_status)(fr_instance *i, fmi2StatusKind k, fmi2Real *v);
    fmi2Status (*get_integer_status)(fr_instance *i, fmi2StatusKind k, fmi2Integer *v);
    fmi2Status (*get_boolean_status)(fr_instance *i, fmi2StatusKind k, fmi2Boolean *v);
    fmi2Status (*get_string_status)(fr_instance *i, fmi2StatusKind k, fmi2String *v);
    fmi2Status (*get_fmu_state)(fr_instance *i, fmi2FMUstate *s);
    fmi2Status (*set_fmu_state)(fr_instance *i, fmi2FMUstate s);
    fmi2Status (*free_fmu_state)(fr_instance *i, fmi2FMUstate *s);
    fmi2Status (*serialized_fmu_state_size)(fr_instance *i, fmi2FMUstate s, size_t *size);
    fmi2Status (*serialize_fmu_state)(fr_instance *i, fmi2FMUstate s, fmi2Byte buf[], size_t size);
    fmi2Status (*deserialize_fmu_state)(fr_instance *i, const fmi2Byte buf[], size_t size, fmi2FMUstate *s);
    fmi2Status (*get_directional_derivative)(fr_instance *i, const fmi2ValueReference unknown[], size_t nu,
                                             const fmi2ValueReference known[], size_t nk, const fmi2Real dv_known[],
                                             fmi2Real dv_unknown[]);
    fmi2Status (*enter_event_mode)(fr_instance *i);
    fmi2Status (*new_discrete_states)(fr_instance *i, fmi2EventInfo *info);
    fmi2Status (*enter_continuous_time_mode)(fr_instance *i);
    fmi2Status (*completed_integrator_step)(fr_instance *i, fmi2Boolean no_set_prior, fmi2Boolean *enter_event,
                                            fmi2Boolean *terminate);
    fmi2Status (*set_time)(fr_instance *i, fmi2Real t);
    fmi2Status (*set_continuous_states)(fr_instance *i, const fmi2Real x[], size_t n);
    fmi2Status (*get_derivatives)(fr_instance *i, fmi2Real dx[], size_t n);
    fmi2Status (*get_event_indicators)(fr_instance *i, fmi2Real z[], size_t n);
    fmi2Status (*get_continuous_states)(fr_instance *i, fmi2Real x[], size_t n);
};

extern const fr_backend fr_backend_fmi2;
extern const fr_backend fr_backend_fmi3;

/* Writes one message of the FMU as "[instance] status category: message" to i's log (or
 * stderr when i is NULL, for an FMU that loses its environment). */
void fr_instance_log_message(const fr_instance *i, const char *instance, fmi2Status status, const char *category,
                             const char *message);

#endif
