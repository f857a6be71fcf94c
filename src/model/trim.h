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
    double x[VEH_NSTATE];         /* the full steady state (x = y = 0, z = vehicle_trim_depth,
                                     heading 0) */
    double residual;              /* max |acceleration| left, SI */
    int iterations;
} veh_trim;

/* Finds the steady level straight run at `speed` in still water (current from `in` is
 * ignored), fully submerged; in->thr_n is kept. Returns 0 on success, -1 with a message
 * otherwise. */
int vehicle_trim(const vehicle_params *p, double speed, const vehicle_inputs *in,
                 veh_trim *out, char *err, size_t errlen);

/* Depth of the origin at which the trim is solved: the shallowest at which nothing of the
 * vehicle can reach the surface (0 without a hull profile). */
double vehicle_trim_depth(const vehicle_params *p);

#endif
