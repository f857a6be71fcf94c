/* Trim: the steady state at a requested forward speed, so a run can start in equilibrium. */
#ifndef AUV_TRIM_H
#define AUV_TRIM_H

#include "vehicle.h"

typedef struct {
    double speed;                 /* requested steady forward speed, m/s */
    double n;                     /* propeller speed found, rev/s */
    double phi, theta;            /* attitude in the steady state (roll from propeller torque,
                                     pitch for a non-neutral vehicle), rad */
    double delta[FIN_NCHAN];      /* fin angles that hold level straight flight, rad */
    double x[VEH_NSTATE];         /* the full steady state (position 0, heading 0) */
    double residual;              /* max |acceleration| left, SI */
    int iterations;
} veh_trim;

/* Finds the steady level straight run at `speed` in still water (current from `in` is
 * ignored); in->thr_n is kept. Returns 0 on success, -1 with a message otherwise. */
int vehicle_trim(const vehicle_params *p, double speed, const vehicle_inputs *in,
                 veh_trim *out, char *err, size_t errlen);

#endif
