/* Added-mass velocity forces F_I2 in Kirchhoff form, seed eqs. (14)/(33)-(34), for any
 * symmetric M_A, plus the current term (docs/model.md, 'Current').
 * (-M_A dnu/dt, seed eq. (13), is on the left side through the total mass matrix.) */
#include "forces.h"

static void cross_add(const double a[3], const double b[3], double c[3])
{
    c[0] += a[1] * b[2] - a[2] * b[1];
    c[1] += a[2] * b[0] - a[0] * b[2];
    c[2] += a[0] * b[1] - a[1] * b[0];
}

/* Adds [a x w ; a x v_r + b x w] with [a;b] = M_A nu_r, and -M_A [w x vc_b; 0].
 * The second term exists because the fluid reacts to the RELATIVE acceleration and a
 * current fixed in NED rotates in body axes: d(vc_b)/dt = -w x vc_b. */
void added_mass_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const double *nr = c->nu_r, *w = c->nu_r + 3; /* rates are the same relative or absolute */
    double ab[6];
    for (int i = 0; i < 6; i++) {
        double s = 0.0;
        for (int j = 0; j < 6; j++) s += p->MA[i][j] * nr[j];
        ab[i] = s;
    }
    double f[3] = {0.0, 0.0, 0.0}, m[3] = {0.0, 0.0, 0.0};
    cross_add(ab, w, f);        /* a x w   */
    cross_add(ab, nr, m);       /* a x v_r */
    cross_add(ab + 3, w, m);    /* b x w   */

    double wxvc[3] = {0.0, 0.0, 0.0};
    cross_add(w, c->vc_b, wxvc);
    /* A set whose term table already holds these velocity products (Healey's whole
       coefficients) keeps only the current term. */
    const double kirchhoff = p->added_mass_coriolis_in_terms ? 0.0 : 1.0;
    for (int i = 0; i < 6; i++) {
        double cur = p->MA[i][0] * wxvc[0] + p->MA[i][1] * wxvc[1] + p->MA[i][2] * wxvc[2];
        tau[i] += kirchhoff * (i < 3 ? f[i] : m[i - 3]) - cur;
    }
}
