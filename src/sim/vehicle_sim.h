/* One vehicle in time, below FMI: the prepared parameters and the sea, the inputs with
 * their limits, the state with the fin actuator states, the integrator with its restart and
 * stop policy, and the outputs with the force breakdown. The vehicle FMU is an adapter over
 * it; benchmarks and tests can drive it directly. It knows nothing of FMI or of value
 * references. */
#ifndef AUV_VEHICLE_SIM_H
#define AUV_VEHICLE_SIM_H

#include <stdarg.h>
#include <stddef.h>
#include "integrator.h"
#include "model/vehicle.h"
#include "model/waves.h"

/* What the sim reports: events (input clamping) or solver messages (restarts, CVODE), as a
 * printf format and its arguments, so a receiver that drops the kind never formats it. */
enum { VSIM_LOG_EVENTS, VSIM_LOG_SOLVER };
typedef void (*vsim_log_fn)(void *user, int kind, const char *fmt, va_list ap);

/* Input channels that are limited (logged once per excursion beyond the limit). */
enum { VSIM_CL_RUDDER, VSIM_CL_STERN, VSIM_CL_BOW, VSIM_CL_PROP, VSIM_CL_THR0,
       VSIM_CL_COUNT = VSIM_CL_THR0 + VEH_MAX_THRUSTERS };

/* How the parameters of a coefficient set are completed for a run. */
typedef struct {
    int enable[VF_COUNT];            /* force families switched on */
    double fin_time_constant, fin_rate_limit, fin_max; /* one actuator for every fin */
    /* the sea (checked even when waves are off, so a bad value never waits for the switch) */
    int wave_spectrum;               /* SEA_REGULAR, SEA_JONSWAP, SEA_PM */
    double wave_Hs, wave_Tp, wave_gamma, wave_direction, wave_spreading, water_depth;
    int wave_components, wave_seed, wave_mode;
} vsim_settings;

typedef struct {
    vehicle_params params;           /* prepared parameters in use; params.sea = sea (NULL: calm) */
    veh_sea *sea;                    /* the waves (allocated when first on; NULL: calm) */
    vehicle_inputs in;               /* inputs as the model sees them (limited); in.t is
                                        unused: every evaluation passes a copy with its time */
    vehicle_inputs in_step;          /* the inputs of the last integration step */
    integrator *integ;
    int n_active;                    /* leading states the integrator carries; the rest
                                        (ideal fins) stay at x */
    double t;                        /* time of the last communication point */
    double x[VEH_NSTATE];            /* state at t */
    double last_successful_time;
    int restart_pending;             /* the integrator must be re-initialised at (t, x) */
    int steps_since_input;           /* steps since an input changed (saturates) */
    int stop_steps;                  /* > 0: steps left in which CVODE stops at every point */
    unsigned char clamped[VSIM_CL_COUNT]; /* currently clamped: logged once per excursion */
    double euler[3];                 /* phi, theta, psi at (t, x) */
    vehicle_output_values out;       /* outputs at (t, x) (vsim_update_outputs) */
    vehicle_forces forces;           /* force breakdown at (t, x) */
    int eval_fresh;                  /* out and forces are those of (t, x) */
    int eval_at_step;                /* a step ends with the whole evaluation (and refuses
                                        an end where it is not finite); 0: with the motion
                                        only, the evaluation made when it is asked for */
    vsim_log_fn log;
    void *log_user;
    char err[1024];                  /* the last solver message */
} vehicle_sim;

/* Creates the integrator; log may be NULL. 0, or -1 with err. */
int vsim_init(vehicle_sim *S, vsim_log_fn log, void *log_user, char *err, size_t errlen);
/* Frees what vsim_init allocated. */
void vsim_free(vehicle_sim *S);

/* The settings a set implies: its families on but the waves, one actuator for every fin
 * (that of the first channel the set has), a calm sea of valid wave settings. */
void vsim_settings_defaults(const vehicle_params *set, vsim_settings *st);

/* Prepares S->params from a coefficient set's parameters and the settings, and builds the
 * sea; 0, or -1 with err naming the setting. */
int vsim_build(vehicle_sim *S, const vehicle_params *set, const vsim_settings *st, char *err,
               size_t errlen);
/* Tolerances, largest step and the time the integrator must not pass; 0, or -1 with err. */
int vsim_configure(vehicle_sim *S, double rtol, double atol, double max_step, double horizon,
                   char *err, size_t errlen);

/* The model's inputs from commanded ones (thruster speeds in the parameters' order,
 * thr_name their names for messages, NULL: no log): fins, propeller and thrusters limited.
 * With log set, S->clamped follows the excursions and each new one is logged. */
void vsim_limit_inputs(vehicle_sim *S, const vehicle_inputs *cmd,
                       const char *const thr_name[], int log, vehicle_inputs *in);

/* State derivative at (t, x) with the inputs in S->in. */
void vsim_derivatives(const vehicle_sim *S, double t, const double x[VEH_NSTATE],
                      double dx[VEH_NSTATE]);
/* Recomputes S->euler, S->out and S->forces at (S->t, S->x); 0, or -1 when one of them is
 * not finite (a state far outside any physical range). */
int vsim_update_outputs(vehicle_sim *S);
/* Recomputes S->euler only (S->out and S->forces are then stale); 0, or -1 when the state
 * or an angle is not finite. */
int vsim_update_motion(vehicle_sim *S);
/* S->out and S->forces at (S->t, S->x) if they are stale; 0, or -1 when one is not finite. */
int vsim_refresh_evaluation(vehicle_sim *S);

/* Outcome of vsim_step. */
enum { VSIM_OK, VSIM_RESTART_FAILED, VSIM_FAILED, VSIM_NOT_FINITE };

/* Integrates from (t, x) to t + h with S->in held; inputs_changed: S->in changed since the
 * last step (a restart was not already pending). tol: the time resolution at t. On success
 * t, x and the outputs are at t + h; otherwise they stay at t and the next step restarts. */
int vsim_step(vehicle_sim *S, double h, double tol, int inputs_changed);

/* The integrator's right-hand side (S as user). */
int vsim_rhs(double t, const double *x, double *dx, void *user);

#endif
