/* The benchmark manoeuvre and its model-side twin. The FMU flies it through fmi2DoStep;
 * the same physics (vehicle_derivatives, the parameters the FMU's sim builds, the same
 * trim and initial state) is integrated here with a plain fixed-step RK4, so end-point
 * errors of both can be compared against one tight reference. */
#ifndef AUV_BENCH_MANOEUVRE_H
#define AUV_BENCH_MANOEUVRE_H

#include <stddef.h>
#include "model/vehicle.h"
#include "sim/vehicle_sim.h"

#define MAN_DT 0.05         /* communication step, s */
#define MAN_T_END 600.0     /* full manoeuvre, s */
#define MAN_T_QUICK 60.0    /* --quick: the first minute only */
#define MAN_SPEED 1.54      /* trim speed, m/s */
#define MAN_Z0 50.0         /* initial depth, m: far from the surface for the whole run */
#define MAN_NOUT 12         /* outputs compared: x y z phi theta psi u v w p q r */

/* A step of the fin commands at time t: rudder and stern plane as offsets from the trim
 * values, rad. Times are multiples of 10 s, so any RK4 step dividing 10 s meets them. */
typedef struct {
    double t, dr, ds;
} man_event;

/* The schedule, in time order; returns the count. */
size_t man_schedule(const man_event **ev);

/* Output names in MAN_NOUT order (FMU variable names). */
extern const char *const man_output_names[MAN_NOUT];

typedef struct {
    vehicle_sim *sim;         /* the FMU's simulation object, with the set's defaults */
    const vehicle_params *p;  /* its prepared parameters */
    double x0[VEH_NSTATE];    /* trimmed initial state at depth MAN_Z0 */
    vehicle_inputs in0;       /* trim inputs (clamped as the FMU clamps them) */
    double trim_dr, trim_ds;  /* trim fin angles the schedule's offsets add to */
} man_model;

/* Loads the set at path and builds the model the FMU runs; 0 or -1 with err. */
int man_model_init(man_model *m, const char *set_path, char *err, size_t errlen);
void man_model_free(man_model *m);

/* Model inputs for the fin offsets (dr, ds) from trim, clamped to the fin limit. */
void man_inputs(const man_model *m, double dr, double ds, vehicle_inputs *in);

/* Integrates the manoeuvre to t_end with classical RK4 of step about h (each segment
 * between events gets a whole number of equal steps); x_end gets the final state,
 * *nrhs the RHS evaluations used. */
void man_rk4(const man_model *m, double t_end, double h, double x_end[VEH_NSTATE], long *nrhs);

/* The MAN_NOUT outputs of a state, as the FMU defines them. */
void man_outputs(const double x[VEH_NSTATE], double out[MAN_NOUT]);

/* Distance between two output vectors: position error |dx, dy, dz| in m; *att and *vel get
 * the largest attitude (rad, wrapped) and velocity differences when not NULL. */
double man_position_error(const double a[MAN_NOUT], const double b[MAN_NOUT], double *att,
                          double *vel);

#endif
