/* The table of callbacks an FMU supplies to the framework (fmi2_functions.c), which defines
 * every fmi2 entry point once: handle and state-machine checks, argument checks, status
 * functions, FMU-state envelopes and logging are the framework's; a callback sees only a
 * valid instance in a state that allows the call, with its arguments checked. The callbacks
 * name no FMI 2.0 function, so an FMI 3.0 set of entry points can sit beside the 2.0 one
 * over the same table. NULL marks a capability the FMU does not have. */
#ifndef AUV_FMI_MODEL_H
#define AUV_FMI_MODEL_H

#include "fmi_common.h"
#include "fmi_states.h"

/* Interfaces an FMU implements (fmic_model.interfaces). */
enum { FMIC_IF_COSIM = 1, FMIC_IF_ME = 2 };

typedef struct {
    const char *name;           /* modelIdentifier: also the instance name when none given */
    const char *guid;
    unsigned interfaces;        /* FMIC_IF_* */
    size_t instance_size;       /* bytes of the FMU's instance, whose first member is fmic_base */
    int checks_tolerance;       /* 1: fmi2SetupExperiment rejects a tolerance that is not > 0 */

    /* ---- lifecycle ---- */
    /* Completes a fresh instance (type in b->is_me, GUID checked); 0, or -1 logged. */
    int (*instantiate)(fmic_base *b, const char *resource_uri);
    /* Releases what instantiate allocated (also after it failed half-way). */
    void (*free_instance)(fmic_base *b);
    /* Takes the experiment (times checked; an infinite stop time is "undefined"). */
    void (*setup_experiment)(fmic_base *b, int tolerance_defined, double tolerance,
                             double start, int stop_defined, double stop);
    /* Initialization mode has begun (may be NULL). */
    void (*enter_initialization)(fmic_base *b);
    /* The work of leaving initialization mode; 0, or -1 with err. */
    int (*exit_initialization)(fmic_base *b, char *err, size_t errlen);
    /* Logs what the run did; the framework then terminates the instance (may be NULL). */
    void (*terminate)(fmic_base *b);
    /* Back to the start values; 0, or -1 with err. NULL: fmi2Reset is refused. */
    int (*reset)(fmic_base *b, char *err, size_t errlen);
    /* Time of the instance (communication point, or the time set in Model Exchange). */
    double (*time)(const fmic_base *b);

    /* ---- values by value reference (arrays checked non-NULL when nvr > 0) ---- */
    fmi2Status (*get)(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[],
                      size_t nvr, void *value);
    fmi2Status (*set)(fmic_base *b, const char *fn, fmic_type t, const fmi2ValueReference vr[],
                      size_t nvr, const void *value);

    /* ---- co-simulation ---- */
    /* One step from tc by h >= 0 (finite; tol: how far tc may be from the FMU's time). */
    fmi2Status (*do_step)(fmic_base *b, double tc, double h, double tol);
    /* fmi2LastSuccessfulTime. */
    double (*last_successful_time)(const fmic_base *b);
    /* Input derivatives held over the next step (arrays non-NULL); NULL:
     * canInterpolateInputs false. */
    fmi2Status (*input_derivatives)(fmic_base *b, const fmi2ValueReference vr[], size_t nvr,
                                    const fmi2Integer order[], const fmi2Real value[]);
    /* First derivatives of outputs (arrays non-NULL); NULL: maxOutputDerivativeOrder 0. */
    fmi2Status (*output_derivatives)(fmic_base *b, const fmi2ValueReference vr[], size_t nvr,
                                     const fmi2Integer order[], fmi2Real value[]);

    /* ---- Model Exchange (only with FMIC_IF_ME) ---- */
    size_t n_states;            /* continuous states */
    /* Event iteration: fills info (zeroed by the framework). */
    void (*new_discrete_states)(fmic_base *b, fmi2EventInfo *info);
    /* After an accepted integrator step: 1 to ask for event mode. */
    int (*completed_integrator_step)(fmic_base *b);
    void (*set_time)(fmic_base *b, double t);
    /* States already checked finite and n_states long. */
    void (*set_states)(fmic_base *b, const double x[]);
    /* 0, or -1 (logged, error state). */
    int (*get_states)(fmic_base *b, double x[]);
    void (*get_derivatives)(fmic_base *b, double dx[]);

    /* ---- directional derivative (arrays non-NULL); NULL: not provided ---- */
    int (*directional_derivative)(fmic_base *b, const fmi2ValueReference unknown[], size_t nu,
                                  const fmi2ValueReference known[], size_t nk,
                                  const double dv_known[], double dv_unknown[], char *err,
                                  size_t errlen);

    /* ---- FMU state (codec NULL: canGetAndSetFMUstate false) ---- */
    const fmic_state_codec *codec;
    /* Applies an image the codec wrote; 0, or -1 with err. */
    int (*set_state)(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen);
    /* A state was captured at this point (may be NULL). */
    void (*state_captured)(fmic_base *b);
    /* States in the FMU's raw form (fmi_states.h; NULL: images written by the codec): taken
     * with raw_ops, and a raw state is applied by set_state_raw (0, or -1 with err); images
     * (deserialized states) still go to set_state. */
    const fmic_state_raw_ops *raw_ops;
    int (*set_state_raw)(fmic_base *b, const void *raw, size_t len, char *err, size_t errlen);
} fmic_model;

/* The one table of the FMU being linked: each FMU's adapter defines it. */
extern const fmic_model fmic_this_model;

#endif
