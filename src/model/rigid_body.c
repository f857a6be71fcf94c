/* Rigid-body inertia, seed eqs. (1)-(6).
 *
 * M_RB = [ m I        -m S(rG) ]      I_o = [  Ixx  -Ixy  -Ixz ]
 *        [ m S(rG)     I_o     ]            [ -Ixy   Iyy  -Iyz ]
 *                                           [ -Ixz  -Iyz   Izz ]
 * with S(a) b = a x b. Checked row by row against seed eqs. (1)-(6) (docs/model.md):
 *  X: m du + m zG dq - m yG dr            Y: m dv - m zG dp + m xG dr
 *  Z: m dw - m xG dq + m yG dp
 *  K: Ixx dp - Ixy dq - Ixz dr + m (yG dw - zG dv)
 *  M: -Ixy dp + Iyy dq - Iyz dr + m (zG du - xG dw)
 *  N: -Ixz dp - Iyz dq + Izz dr + m (xG dv - yG du)
 * i.e. the products of inertia enter with a minus sign in the tensor, as in (4)-(6)
 * ("-(dr + p q) Ixz", "(p r - dq) Ixy", ...). The velocity terms of (1)-(6) are exactly
 *   -C_RB(nu) nu = -[ m (w x v + w x (w x rG)) ;  m rG x (w x v) + w x (I_o w) ]
 * e.g. X: m(-v r + w q - xG(q^2+r^2) + yG p q + zG p r), K: (Izz-Iyy) q r - p q Ixz
 * + (r^2-q^2) Iyz + p r Ixy + m[yG(-u q + v p) - zG(-w p + u r)], and so on for all six rows
 * (tests/unit/test_rigid_body.c compares both against (1)-(6) written out term by term). */
#include "forces.h"

static void inertia_tensor(const vehicle_params *p, double I[3][3])
{
    I[0][0] = p->Ixx;  I[0][1] = -p->Ixy; I[0][2] = -p->Ixz;
    I[1][0] = -p->Ixy; I[1][1] = p->Iyy;  I[1][2] = -p->Iyz;
    I[2][0] = -p->Ixz; I[2][1] = -p->Iyz; I[2][2] = p->Izz;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The constant 6x6 rigid-body mass matrix about the body origin. */
void rigid_body_mass_matrix(const vehicle_params *p, double M[6][6])
{
    const double m = p->m, *rg = p->rG;
    /* S(rG) */
    const double S[3][3] = {{0.0, -rg[2], rg[1]}, {rg[2], 0.0, -rg[0]}, {-rg[1], rg[0], 0.0}};
    double I[3][3];
    inertia_tensor(p, I);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            M[i][j] = (i == j) ? m : 0.0;
            M[i][j + 3] = -m * S[i][j];
            M[i + 3][j] = m * S[i][j];
            M[i + 3][j + 3] = I[i][j];
        }
    }
}

/* Adds -C_RB(nu) nu; uses the ABSOLUTE velocity, since rigid-body inertia does not care
 * about the water. */
void rigid_body_coriolis(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const double *v = c->nu, *w = c->nu + 3, *rg = p->rG, m = p->m;
    double I[3][3], wxv[3], wxrg[3], wxwxrg[3], rgxwxv[3], Iw[3], wxIw[3];
    inertia_tensor(p, I);
    cross(w, v, wxv);
    cross(w, rg, wxrg);
    cross(w, wxrg, wxwxrg);
    cross(rg, wxv, rgxwxv);
    for (int i = 0; i < 3; i++) Iw[i] = I[i][0] * w[0] + I[i][1] * w[1] + I[i][2] * w[2];
    cross(w, Iw, wxIw);
    for (int i = 0; i < 3; i++) {
        tau[i] -= m * (wxv[i] + wxwxrg[i]);
        tau[i + 3] -= m * rgxwxv[i] + wxIw[i];
    }
}
