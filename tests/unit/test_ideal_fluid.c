/* A body tumbling freely in an ideal fluid (rigid body + added mass only): Kirchhoff's
 * equations conserve
 *   the kinetic energy   E = 1/2 nu^T (M_RB + M_A) nu,
 *   the linear impulse   P = R [a],              [a; b] = (M_RB + M_A) nu,
 *   the angular impulse  L = R [b] + x_o x P     about the NED origin (x_o: body origin).
 * (dP/dt = R(da/dt + w x a) = 0 and dL/dt = R(db/dt + w x b) + (R v) x P = R(a x v + v x a)
 * = 0 from da/dt = a x w, db/dt = b x w + a x v.) Every quantity here is built from the
 * parameters in this file, not from the model's own matrices. A full symmetric M_A, products
 * of inertia and a CG offset make every coupling term of M_RB, C_RB and F_I2 take part. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/vehicle.h"

typedef struct {
    double M[6][6];
    double E0, P0[3], L0[3], Pn, Ln;
    double errE, errP, errL;
    int nan_seen;
} monitor;

static void rot(const double *q, double R[3][3])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double a = q[0] / n, b = q[1] / n, c = q[2] / n, d = q[3] / n;
    R[0][0] = a * a + b * b - c * c - d * d;
    R[0][1] = 2 * (b * c - a * d);
    R[0][2] = 2 * (b * d + a * c);
    R[1][0] = 2 * (b * c + a * d);
    R[1][1] = a * a - b * b + c * c - d * d;
    R[1][2] = 2 * (c * d - a * b);
    R[2][0] = 2 * (b * d - a * c);
    R[2][1] = 2 * (c * d + a * b);
    R[2][2] = a * a - b * b - c * c + d * d;
}

static void invariants(const monitor *m, const double *x, double *E, double P[3], double L[3])
{
    const double *nu = x + S_U;
    double h[6], R[3][3];
    for (int i = 0; i < 6; i++) {
        h[i] = 0.0;
        for (int j = 0; j < 6; j++) h[i] += m->M[i][j] * nu[j];
    }
    *E = 0.0;
    for (int i = 0; i < 6; i++) *E += 0.5 * nu[i] * h[i];
    rot(x + S_Q0, R);
    double Rb[3];
    for (int i = 0; i < 3; i++) {
        P[i] = R[i][0] * h[0] + R[i][1] * h[1] + R[i][2] * h[2];
        Rb[i] = R[i][0] * h[3] + R[i][1] * h[4] + R[i][2] * h[5];
    }
    const double *o = x + S_X;
    L[0] = Rb[0] + o[1] * P[2] - o[2] * P[1];
    L[1] = Rb[1] + o[2] * P[0] - o[0] * P[2];
    L[2] = Rb[2] + o[0] * P[1] - o[1] * P[0];
}

static void watch(double t, const double *x, void *user)
{
    (void)t;
    monitor *m = user;
    double E, P[3], L[3];
    invariants(m, x, &E, P, L);
    if (!isfinite(E)) m->nan_seen = 1;
    m->errE = fmax(m->errE, fabs(E - m->E0) / m->E0);
    for (int i = 0; i < 3; i++) {
        m->errP = fmax(m->errP, fabs(P[i] - m->P0[i]) / m->Pn);
        m->errL = fmax(m->errL, fabs(L[i] - m->L0[i]) / m->Ln);
    }
}

int main(void)
{
    vehicle_params p;
    vehicle_params_init(&p);
    for (int f = 0; f < VF_COUNT; f++) p.enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS);
    /* REMUS 100-like numbers (Prestero), with products of inertia and a CG offset added */
    p.m = 30.48;
    p.rG[0] = 0.012; p.rG[1] = -0.006; p.rG[2] = 0.0196;
    p.rB[0] = p.rG[0]; p.rB[1] = p.rG[1]; p.rB[2] = p.rG[2]; /* CG = CB */
    p.rho.value[0] = 1030.0;
    p.volume.value[0] = p.m / 1030.0;                     /* neutral */
    p.Ixx = 0.177; p.Iyy = 3.45; p.Izz = 3.45;
    p.Ixy = 0.012; p.Ixz = -0.04; p.Iyz = 0.02;
    /* full symmetric added mass: Prestero's diagonal and Yrdot/Zqdot, plus made-up
       couplings in every other slot (still positive definite) */
    const double A[6][6] = {
        {0.93, 0.21, -0.33, 0.02, 0.41, -0.15},
        {0.21, 35.5, 0.52, -0.08, 0.27, -1.93},
        {-0.33, 0.52, 35.5, 0.06, 1.93, 0.31},
        {0.02, -0.08, 0.06, 0.0704, 0.011, -0.017},
        {0.41, 0.27, 1.93, 0.011, 4.88, 0.09},
        {-0.15, -1.93, 0.31, -0.017, 0.09, 4.88},
    };
    memcpy(p.MA, A, sizeof A);
    char err[256];
    if (vehicle_prepare(&p, err, sizeof err) != 0) {
        CHECK(0, "prepare: %s", err);
        return tu_finish("test_ideal_fluid");
    }

    monitor m;
    memset(&m, 0, sizeof m);
    /* M_RB from eqs. (1)-(6) (m I, -m S(rG); m S(rG), I_o) plus M_A */
    const double xg = p.rG[0], yg = p.rG[1], zg = p.rG[2], mm = p.m;
    const double MRB[6][6] = {
        {mm, 0, 0, 0, mm * zg, -mm * yg},
        {0, mm, 0, -mm * zg, 0, mm * xg},
        {0, 0, mm, mm * yg, -mm * xg, 0},
        {0, -mm * zg, mm * yg, p.Ixx, -p.Ixy, -p.Ixz},
        {mm * zg, 0, -mm * xg, -p.Ixy, p.Iyy, -p.Iyz},
        {-mm * yg, mm * xg, 0, -p.Ixz, -p.Iyz, p.Izz},
    };
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) m.M[i][j] = MRB[i][j] + A[i][j];

    double x[VEH_NSTATE];
    const double pos[3] = {3.0, -2.0, 40.0};
    const double nu0[6] = {1.2, 0.35, -0.25, 0.9, -0.6, 0.7}; /* tumbling */
    vehicle_state_from_euler(x, pos, 0.3, -0.5, 1.0, nu0);
    invariants(&m, x, &m.E0, m.P0, m.L0);
    m.Pn = sqrt(m.P0[0] * m.P0[0] + m.P0[1] * m.P0[1] + m.P0[2] * m.P0[2]);
    m.Ln = sqrt(m.L0[0] * m.L0[0] + m.L0[1] * m.L0[1] + m.L0[2] * m.L0[2]);

    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    tu_rk4(&p, x, &in, 100.0, 1e-3, watch, &m);

    double phi, th, psi;
    vehicle_state_euler(x, &phi, &th, &psi);
    printf("after 100 s: rates %.3f %.3f %.3f rad/s, attitude %.2f %.2f %.2f rad\n", x[S_P],
           x[S_Q], x[S_R], phi, th, psi);
    printf("max relative drift: energy %.2e, linear impulse (NED vector) %.2e, angular "
           "impulse about the NED origin %.2e\n", m.errE, m.errP, m.errL);
    CHECK(!m.nan_seen, "NaN");
    CHECK(m.errE < 1e-9, "kinetic energy drift %g", m.errE);
    CHECK(m.errP < 1e-9, "linear impulse drift %g", m.errP);
    CHECK(m.errL < 1e-9, "angular impulse drift %g", m.errL);
    /* make sure it really tumbled: the body-frame momentum must have turned a lot */
    CHECK(fabs(x[S_P] - nu0[3]) + fabs(x[S_Q] - nu0[4]) + fabs(x[S_R] - nu0[5]) > 0.1,
          "the body did not tumble");
    return tu_finish("test_ideal_fluid");
}
