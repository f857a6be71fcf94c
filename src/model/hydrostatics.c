/* Restoring force of weight and buoyancy, seed eq. (8), written as vectors so that no sign
 * is left to guess: with k_b = R^T e3 (the NED down axis in body axes),
 *   weight   W k_b at rG,   buoyancy -B k_b at rB,
 *   F = (W - B) k_b,   M = (W rG - B rB) x k_b.
 * Since k_b = [-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi)] this is eq. (8)
 * component by component, e.g. K = (yG W - yB B) cos(theta) cos(phi)
 * - (zG W - zB B) cos(theta) sin(phi). Using R (not Euler angles) keeps it valid at
 * theta = +-90 deg. */
#include "forces.h"

/* Linear interpolation in a depth table, held constant beyond its ends. */
static double profile_at(const veh_profile *t, double z)
{
    if (t->n <= 0) return 0.0;
    if (t->n == 1 || z <= t->z[0]) return t->value[0];
    if (z >= t->z[t->n - 1]) return t->value[t->n - 1];
    int lo = 0, hi = t->n - 1; /* invariant: z[lo] <= z < z[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (z < t->z[mid]) hi = mid;
        else lo = mid;
    }
    double s = (z - t->z[lo]) / (t->z[hi] - t->z[lo]);
    return t->value[lo] + s * (t->value[hi] - t->value[lo]);
}

/* Water density at depth z, from the rho profile. */
double vehicle_rho_at(const vehicle_params *p, double z) { return profile_at(&p->rho, z); }

/* Displaced volume at depth z (hull compressibility), from the volume profile. */
double vehicle_volume_at(const vehicle_params *p, double z) { return profile_at(&p->volume, z); }

/* Adds the restoring force; buoyancy uses rho and volume at the depth of the body origin. */
void hydrostatics_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const double W = p->m * p->g;
    const double B = c->rho * p->g * vehicle_volume_at(p, c->z);
    const double k[3] = {c->R[2][0], c->R[2][1], c->R[2][2]}; /* R^T e3 = third row of R */
    double a[3];
    for (int i = 0; i < 3; i++) a[i] = W * p->rG[i] - B * p->rB[i];
    for (int i = 0; i < 3; i++) tau[i] += (W - B) * k[i];
    tau[3] += a[1] * k[2] - a[2] * k[1];
    tau[4] += a[2] * k[0] - a[0] * k[2];
    tau[5] += a[0] * k[1] - a[1] * k[0];
}
