/* The waves family (docs/model.md 'Surface waves'; waves.h, how the sea acts): the loads of the
 * undisturbed wave pressure and of the fluid's acceleration on the added mass. The wave
 * velocity itself acts through nu_r in the other families; the kinematics were evaluated
 * once per RHS call by kin_context() (aw_b, aw_st: material accelerations, body axes).
 *
 * With a_f the fluid acceleration at the CB and nu_r = nu - [v_c,b + v_w,b; 0], the fluid
 * reacts to the relative acceleration: F_I1 = -M_A dnu/dt + M_A [a_f - w x (v_c,b + v_w,b); 0].
 * The first term is on the left side, the rotation term is in added_mass.c; what is left is
 *   added-mass reaction  M_A [a_f; 0]                  (only when M_A is in the mass matrix)
 *   Froude-Krylov        [rho Vol a_f; r_B x rho Vol a_f]
 * so that a neutrally buoyant body (rho Vol = m, CG = CB) accelerates with the water for any
 * M_A: (m + M_A) a = (rho Vol + M_A) a_f. At the surface the pressure acts on the wet volume
 * only: Vol becomes Vol times the submerged fraction, at the wet centroid, while the
 * hydrostatics take the buoyancy below the local elevation (together the pressure of the
 * undisturbed wave on the wet hull); M_A stays, as in the mass matrix. */
#include "forces.h"
#include "waves.h"

/* Adds Froude-Krylov (at the CB, or integrated over the cross-flow nodes) and M_A [a_f; 0]. */
void wave_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    /* as the hydrostatics use it: at the surface the wave pressure acts on the wet volume */
    const double vol = vehicle_volume_at(p, c->z) * (c->surfaced ? c->wet : 1.0);
    const double *a = c->aw_b;
    if (c->wave_nst > 0) {
        /* nodes on the hull axis; the area weights are rescaled to rho Vol in total */
        static const double axis[3] = {0.0, 0.0, 0.0};
        waves_strip_fk(c->wave_nst, p->crossflow.gx, axis, p->crossflow.gws,
                       (const double (*)[3])c->aw_st, c->rho, vol, tau);
    } else {
        const double rv = c->rho * vol, *rB = c->surfaced ? c->wet_c : p->rB;
        const double F[3] = {rv * a[0], rv * a[1], rv * a[2]};
        for (int i = 0; i < 3; i++) tau[i] += F[i];
        tau[3] += rB[1] * F[2] - rB[2] * F[1];
        tau[4] += rB[2] * F[0] - rB[0] * F[2];
        tau[5] += rB[0] * F[1] - rB[1] * F[0];
    }
    if (p->enable[VF_ADDED_MASS])
        for (int i = 0; i < 6; i++)
            tau[i] += p->MA[i][0] * a[0] + p->MA[i][1] * a[1] + p->MA[i][2] * a[2];
}
