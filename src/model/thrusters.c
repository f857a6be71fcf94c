/* Through-body thrusters: thruster i at r_i along unit axis e_i gives T_i e_i and
 * r_i x (T_i e_i), with T = T_nn n|n| + T_nU |n| U_A and the axial inflow
 * U_A = e . (v_r + omega x r) of the water through the tunnel. */
#include <math.h>
#include "forces.h"

/* Adds the force and moment of every thruster; speeds from c->in->thr_n, limited by n_max. */
void thrusters_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    if (!c->in) return;
    const double *vr = c->nu_r, *om = c->nu_r + 3;
    for (int i = 0; i < p->nthrusters; i++) {
        const veh_thruster *t = &p->thr[i];
        double n = c->in->thr_n[i];
        if (t->n_max > 0.0) n = fmax(-t->n_max, fmin(t->n_max, n));
        const double *r = t->r, *e = t->e;
        const double vl[3] = { vr[0] + om[1] * r[2] - om[2] * r[1],
                               vr[1] + om[2] * r[0] - om[0] * r[2],
                               vr[2] + om[0] * r[1] - om[1] * r[0] };
        const double ua = e[0] * vl[0] + e[1] * vl[1] + e[2] * vl[2];
        const double an = fabs(n);
        const double T = t->T_nn * n * an + t->T_nU * an * ua;
        const double F[3] = { T * e[0], T * e[1], T * e[2] };
        forces_add_at(tau, r, F);
    }
}
