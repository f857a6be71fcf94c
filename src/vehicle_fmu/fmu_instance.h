/* The vehicle FMU instance (private to src/vehicle_fmu). */
#ifndef AUV_FMU_INSTANCE_H
#define AUV_FMU_INSTANCE_H

#include <limits.h>
#include "coeffs/coeffset.h"
#include "fmi_common.h"
#include "fmi_states.h"
#include "fmu_vars.h"
#include "sim/vehicle_sim.h"
#include "model/trim.h"
#include "model/vehicle.h"
#include "model/waves.h"

/* Input channels that are clamped (the sim's, saved in FMU states). */
enum { CL_COUNT = VSIM_CL_COUNT };

typedef struct {
    fmic_base base;                  /* must stay first */
    int renorm_pending;              /* ME: |quat| drifted; renormalise at the next event */
    char resource_dir[PATH_MAX];     /* ends with '/' */
    /* coefficient sets: pkg defines the coefficient value references; base is the loaded
       coefficient_file (a copy of pkg by default); work = base + the host's overrides */
    coeffset *cs_pkg;
    coeffset *cs_base;
    coeffset *cs_work;
    size_t ncoef, nthr;              /* counts of the packaged set */
    long *coef_map;                  /* pkg entry -> work entry, -1 if absent */
    long *thr_map;                   /* pkg thruster -> work thruster, -1 if absent */
    unsigned char *coef_set;         /* host override flag per pkg entry */
    double *coef_val;                /* host override value per pkg entry */
    unsigned long coef_gen;          /* counts changes of coef_set/coef_val: a reused raw
                                        state keeps its copy of them while it is the same */
    unsigned long host_gen;          /* counts changes of vals (but the outputs) and of the
                                        run fields a state holds, the same way (fmu_state.c) */
    vehicle_params pkg_params;       /* packaged set's parameters (for defaults) */
    fmu_varlist vars;
    /* variable values */
    fmu_values vals;
    unsigned char host_set[FMU_NTABLE];
    int enable[VF_COUNT];
    int enable_default[VF_COUNT];
    double thr_n[VEH_MAX_THRUSTERS];  /* per pkg thruster */
    double thr_actual[VEH_MAX_THRUSTERS]; /* output n_<thruster>_actual, per pkg thruster */
    /* experiment */
    double t_start, t_stop;
    int stop_defined;
    double tolerance;
    int tolerance_defined;
    /* run */
    vehicle_sim sim;                 /* the vehicle in time: parameters, sea, inputs, state,
                                        integrator, outputs */
    double clock_offset;             /* host time - FMU time last seen in fmi2DoStep */
    int inputs_dirty;                /* an input changed since the last step */
    int init_dirty;                  /* values changed since the last prepare */
    int outputs_stale;               /* step mode: inputs changed since outputs were computed */
} fmu_instance;

/* fmu_run.c ------------------------------------------------------------------------- */
/* Loads a coefficient file given as the coefficient_file parameter ("" = packaged). */
coeffset *fmu_load_coeffset(fmu_instance *I, const char *file, char *err, size_t errlen);
/* Makes cs the base set and base + the host's overrides (coef_set/coef_val, by name) the
 * working set; rebuilds the maps. Takes ownership of cs: on failure it is freed and
 * nothing changes. */
int fmu_adopt_coeffset(fmu_instance *I, coeffset *cs, char *err, size_t errlen);
/* Restores the start values of everything (fmi2Instantiate, fmi2Reset). */
int fmu_reset_values(fmu_instance *I, char *err, size_t errlen);
/* Builds the sea from the wave parameters and the prepared parameters from the working set
 * and the parameter values. */
int fmu_build_params(fmu_instance *I, char *err, size_t errlen);
/* Params + inputs + trim + initial state + outputs: the work of leaving init mode. */
int fmu_prepare_initial(fmu_instance *I, char *err, size_t errlen);
/* Converts the input values into the model's inputs, clamping with one log line. */
void fmu_update_inputs(fmu_instance *I);
/* Recomputes every output from (t, x) and the inputs; 0, or -1 when one of them is not
 * finite (a state far outside any physical range: a step that ends there has failed). */
int fmu_compute_outputs(fmu_instance *I);
/* The output values from the sim's outputs as they are. */
void fmu_copy_outputs(fmu_instance *I);
/* Applies tolerances etc. to the integrator; 0 or -1. */
int fmu_configure_solver(fmu_instance *I, char *err, size_t errlen);
/* First time derivative of the Real output vr at the current point; 0 or -1. */
int fmu_output_derivative(fmu_instance *I, fmi2ValueReference vr, double *value);
/* State derivative at the instance's (t, x) with its current model inputs. */
void fmu_derivatives(const fmu_instance *I, double dx[VEH_NSTATE]);
/* fmi2GetDirectionalDerivative's work: dvUnknown = J dvKnown at the current point, J the
 * partial derivatives of outputs / state derivatives w.r.t. inputs / continuous states.
 * 0, or -1 with a message in err. */
int fmu_directional_derivative(fmu_instance *I, const fmi2ValueReference unknown[], size_t nu,
                               const fmi2ValueReference known[], size_t nk, const double dv_known[],
                               double dv_unknown[], char *err, size_t errlen);

/* The vehicle's callbacks for the framework (fmi_model.h says what each must do). */
/* cosim.c: a co-simulation step through the sim, mapped to status and log lines. */
fmi2Status fmu_do_step(fmic_base *b, double tc, double h, double tol);
/* cosim.c: fmi2LastSuccessfulTime. */
double fmu_last_successful_time(const fmic_base *b);
/* cosim.c: first time derivatives of Real outputs (maxOutputDerivativeOrder 1). */
fmi2Status fmu_output_derivatives(fmic_base *b, const fmi2ValueReference vr[], size_t nvr,
                                  const fmi2Integer order[], fmi2Real value[]);
/* modex.c: the event iteration (quaternion renormalisation). */
void fmu_new_discrete_states(fmic_base *b, fmi2EventInfo *info);
/* modex.c: 1 when |q| drifted enough to ask for event mode. */
int fmu_completed_integrator_step(fmic_base *b);
/* modex.c: the host's time. */
void fmu_set_time(fmic_base *b, double t);
/* modex.c: the host's states. */
void fmu_set_states(fmic_base *b, const double x[]);
/* modex.c: the states (after the initial values are refreshed); 0 or -1. */
int fmu_get_states(fmic_base *b, double x[]);
/* modex.c: the state derivatives with the inputs set so far. */
void fmu_get_derivatives(fmic_base *b, double dx[]);
/* modex.c: fmi2GetDirectionalDerivative's work (fmu_directional_derivative). */
int fmu_dirder(fmic_base *b, const fmi2ValueReference unknown[], size_t nu,
               const fmi2ValueReference known[], size_t nk, const double dv_known[],
               double dv_unknown[], char *err, size_t errlen);
/* fmu_state.c: the vehicle's FMU-state image format. */
extern const fmic_state_codec fmu_state_codec;
/* fmu_state.c: checks and applies an image; 0, or -1 with err. */
int fmu_set_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen);
/* fmu_state.c: states in raw form (an integrator snapshot, a few memcpy to take). */
extern const fmic_state_raw_ops fmu_state_raw_ops;
/* fmu_state.c: applies a raw state; 0, or -1 with err. */
int fmu_set_state_raw(fmic_base *b, const void *raw, size_t len, char *err, size_t errlen);
/* fmu_state.c: a state was captured here: without an integrator snapshot in it, restart the
 * integrator at this point. */
void fmu_state_captured(fmic_base *b);

/* instance.c ------------------------------------------------------------------------ */
/* In initialization mode, recomputes the calculated values from the values set so far;
 * 0, or -1 (logged, error state). */
int fmu_refresh_initial(fmu_instance *I, const char *fn);

#endif
