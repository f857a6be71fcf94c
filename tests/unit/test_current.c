/* Uniform current, rigid body + added mass only: seen from the water the motion must be
 * the same as in still water (Galilean invariance; the rigid-body inertial force is
 * invariant and every fluid force depends on nu_r and dnu_r/dt only). So with
 *   run A: current c,  nu(0) = nu_r0 + [R(0)^T c; 0],
 *   run B: no current, nu(0) = nu_r0,
 * the attitudes agree and x_A(t) - x_B(t) = c t. A vehicle turning in a current exercises
 * the term -M_A [w x vc_b; 0]: without it the fluid would react to the absolute
 * acceleration and A would drift away from B. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static void setup(vehicle_params *p)
{
    vehicle_params_init(p);
    for (int f = 0; f < VF_COUNT; f++) p->enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS);
    /* REMUS 100 (Prestero 2001), with its Y_rdot/N_vdot and Z_qdot/M_wdot couplings */
    p->m = 30.48;
    p->rG[2] = 0.0196;
    p->Ixx = 0.177; p->Iyy = 3.45; p->Izz = 3.45;
    p->MA[0][0] = 0.93; p->MA[1][1] = 35.5; p->MA[2][2] = 35.5;
    p->MA[3][3] = 0.0704; p->MA[4][4] = 4.88; p->MA[5][5] = 4.88;
    p->MA[1][5] = p->MA[5][1] = -1.93;
    p->MA[2][4] = p->MA[4][2] = 1.93;
}

static void rotation_T(double phi, double th, double psi, double R[3][3])
{
    /* Rz(psi) Ry(theta) Rx(phi), written out */
    const double cf = cos(phi), sf = sin(phi), ct = cos(th), st = sin(th), cp = cos(psi),
                 sp = sin(psi);
    R[0][0] = cp * ct; R[0][1] = cp * st * sf - sp * cf; R[0][2] = cp * st * cf + sp * sf;
    R[1][0] = sp * ct; R[1][1] = sp * st * sf + cp * cf; R[1][2] = sp * st * cf - cp * sf;
    R[2][0] = -st;     R[2][1] = ct * sf;                R[2][2] = ct * cf;
}

static void rk4_step(const vehicle_params *p, double *x, const vehicle_inputs *in, double h)
{
    double k1[VEH_NSTATE], k2[VEH_NSTATE], k3[VEH_NSTATE], k4[VEH_NSTATE], t[VEH_NSTATE];
    vehicle_derivatives(p, x, in, k1);
    for (int i = 0; i < VEH_NSTATE; i++) t[i] = x[i] + 0.5 * h * k1[i];
    vehicle_derivatives(p, t, in, k2);
    for (int i = 0; i < VEH_NSTATE; i++) t[i] = x[i] + 0.5 * h * k2[i];
    vehicle_derivatives(p, t, in, k3);
    for (int i = 0; i < VEH_NSTATE; i++) t[i] = x[i] + h * k3[i];
    vehicle_derivatives(p, t, in, k4);
    for (int i = 0; i < VEH_NSTATE; i++)
        x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* Runs A and B side by side; returns the worst mismatch, prints what happened. */
static double run_case(const vehicle_params *p, const char *label, const double nu_r0[6],
                       double T, double *r_dev)
{
    const double cur[3] = {0.45, -0.3, 0.08};
    const double phi0 = 0.05, th0 = -0.08, psi0 = 0.6;

    /* the context's body-axis current against R^T c built from the Euler angles */
    double R[3][3];
    rotation_T(phi0, th0, psi0, R);
    double vcb[3];
    for (int i = 0; i < 3; i++) vcb[i] = R[0][i] * cur[0] + R[1][i] * cur[1] + R[2][i] * cur[2];

    vehicle_inputs ina, inb;
    memset(&ina, 0, sizeof ina);
    memset(&inb, 0, sizeof inb);
    for (int i = 0; i < 3; i++) ina.current_ned[i] = cur[i];

    double nua[6];
    for (int i = 0; i < 6; i++) nua[i] = nu_r0[i] + (i < 3 ? vcb[i] : 0.0);
    double xa[VEH_NSTATE], xb[VEH_NSTATE];
    const double pos0[3] = {10.0, 5.0, 30.0};
    vehicle_state_from_euler(xa, pos0, phi0, th0, psi0, nua);
    vehicle_state_from_euler(xb, pos0, phi0, th0, psi0, nu_r0);
    veh_ctx c;
    kin_context(p, xa, &ina, &c);
    for (int i = 0; i < 3; i++) {
        CHECK_NEAR(c.vc_b[i], vcb[i], 1e-15, "vc_b = R^T c");
        CHECK_NEAR(c.nu_r[i], nu_r0[i], 1e-15, "nu_r = nu - vc_b");
    }

    const double dt = 5e-4;
    long n = (long)(T / dt + 0.5);
    double worst_pos = 0.0, worst_q = 0.0, worst_nu = 0.0, psi_prev = psi0, turned = 0.0;
    double rmin = 1e9, rmax = -1e9;
    for (long s = 1; s <= n; s++) {
        rk4_step(p, xa, &ina, dt);
        rk4_step(p, xb, &inb, dt);
        double t = s * dt;
        for (int i = 0; i < 3; i++)
            worst_pos = fmax(worst_pos, fabs(xa[S_X + i] - xb[S_X + i] - cur[i] * t));
        for (int i = 0; i < 4; i++) worst_q = fmax(worst_q, fabs(xa[S_Q0 + i] - xb[S_Q0 + i]));
        /* and the relative velocity of A is the velocity of B */
        double f, th, ps, Ra[3][3];
        vehicle_state_euler(xa, &f, &th, &ps);
        rotation_T(f, th, ps, Ra);
        for (int i = 0; i < 3; i++) {
            double vc = Ra[0][i] * cur[0] + Ra[1][i] * cur[1] + Ra[2][i] * cur[2];
            worst_nu = fmax(worst_nu, fabs(xa[S_U + i] - vc - xb[S_U + i]));
        }
        for (int i = 3; i < 6; i++) worst_nu = fmax(worst_nu, fabs(xa[S_U + i] - xb[S_U + i]));
        turned += remainder(ps - psi_prev, 2 * 3.14159265358979323846); /* unwrapped */
        psi_prev = ps;
        rmin = fmin(rmin, xb[S_R]);
        rmax = fmax(rmax, xb[S_R]);
    }
    const double cn = sqrt(cur[0] * cur[0] + cur[1] * cur[1] + cur[2] * cur[2]);
    printf("%s, %.0f s in a %.2f m/s current (drift %.1f m): max |x_A - x_B - c t| %.2e m, "
           "max |q_A - q_B| %.2e, max |nu_rA - nu_B| %.2e; heading turned %.1f rad, "
           "r in [%.3f, %.3f] rad/s\n", label, T, cn, T * cn, worst_pos, worst_q, worst_nu,
           turned, rmin, rmax);
    CHECK(fabs(turned) > 3.0, "%s: the vehicle hardly turned (%g rad)", label, turned);
    *r_dev = fmax(rmax - nu_r0[5], nu_r0[5] - rmin);
    return fmax(worst_pos, fmax(worst_q, worst_nu));
}

int main(void)
{
    vehicle_params p;
    setup(&p);
    char err[256];
    if (vehicle_prepare(&p, err, sizeof err) != 0) {
        CHECK(0, "prepare: %s", err);
        return tu_finish("test_current");
    }
    /* 1) steady turn in the water: with no damping, constant r needs zero linear impulse,
     *    a = M nu_r = 0 in sway: (m + A22) v + (m xG + A26) r = 0. The only moment left,
     *    m zG v r in pitch, is tiny, so r stays constant (checked). */
    const double r0 = 0.5;
    const double v0 = -(p.m * p.rG[0] + p.MA[1][5]) * r0 / (p.m + p.MA[1][1]);
    const double spin[6] = {0.0, v0, 0.0, 0.0, 0.0, r0};
    double r_dev, e1 = run_case(&p, "steady turn", spin, 30.0, &r_dev);
    CHECK(r_dev < 0.01 * r0, "steady turn: r varied by %g rad/s", r_dev);
    CHECK(e1 < 1e-8, "steady turn: current run differs from the water-frame run by %g", e1);
    /* 2) a turn with forward speed; Munk's moment makes this one wander, which is fine:
     *    the equivalence holds for any motion */
    const double fwd[6] = {1.5, 0.05, -0.03, 0.02, 0.03, 0.25};
    double e2 = run_case(&p, "turn at 1.5 m/s", fwd, 30.0, &r_dev);
    CHECK(e2 < 1e-8, "turn at speed: current run differs from the water-frame run by %g", e2);
    return tu_finish("test_current");
}
