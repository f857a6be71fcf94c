/* Trim: REMUS 100 (Prestero data, built by hand) at 1.54 m/s. Neutral: n is the analytic
 * root of the surge balance and the roll is the propeller-torque heel asin(Kprop/(zG W)).
 * Positively buoyant (B = 306 N > W = 299 N): the returned state makes every acceleration
 * vanish, stays put in an RK4 run, and flies level. Failure is reported, not hidden. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/trim.h"
#include "model/forces.h"

static const double RHO = 1030.0, G = 9.81, U0 = 1.54;

static void term(vehicle_params *p, int fam, int dof, double c, int f1, int f2, int f3)
{
    veh_term *t = &p->terms[p->nterms++];
    t->coeff = c;
    t->family = (unsigned char)fam;
    t->dof = (unsigned char)dof;
    t->nfactors = (unsigned char)(f3 >= 0 ? 3 : 2);
    t->factor[0] = (unsigned char)f1;
    t->factor[1] = (unsigned char)f2;
    if (f3 >= 0) t->factor[2] = (unsigned char)f3;
}

/* REMUS 100 from remus100_prestero.csv: rigid body, added mass (Kirchhoff gives the Munk
 * parts, so only the body-lift *l and fin *f parts of Yuv... go into the table), quadratic
 * drag, coefficient-form fins, propeller mapped to 3.86 N / -0.543 N m at 1500 rpm. */
static void remus(vehicle_params *p, double B, int with_torque, double T_nU)
{
    vehicle_params_init(p);
    p->m = 299.0 / G; p->g = G;
    p->rG[2] = 0.0196;
    p->Ixx = 0.177; p->Iyy = 3.45; p->Izz = 3.45;
    p->rho.n = 1; p->rho.value[0] = RHO;
    p->volume.n = 1; p->volume.value[0] = B / (RHO * G);
    double (*MA)[6] = p->MA;
    MA[0][0] = 0.93; MA[1][1] = 35.5; MA[2][2] = 35.5;
    MA[3][3] = 0.0704; MA[4][4] = 4.88; MA[5][5] = 4.88;
    MA[1][5] = MA[5][1] = -1.93;   /* -Yrdot = -Nvdot */
    MA[2][4] = MA[4][2] = 1.93;    /* -Zqdot = -Mwdot */
    /* quadratic drag (Table C.1-C.3, adjusted) */
    term(p, VF_DAMPING, 0, -1.62, TF_U, TF_ABS_U, -1);
    term(p, VF_DAMPING, 1, -1310.0, TF_V, TF_ABS_V, -1);
    term(p, VF_DAMPING, 1, 0.632, TF_R, TF_ABS_R, -1);
    term(p, VF_DAMPING, 2, -131.0, TF_W, TF_ABS_W, -1);
    term(p, VF_DAMPING, 2, -0.632, TF_Q, TF_ABS_Q, -1);
    term(p, VF_DAMPING, 3, -0.13, TF_P, TF_ABS_P, -1);
    term(p, VF_DAMPING, 4, 3.18, TF_W, TF_ABS_W, -1);
    term(p, VF_DAMPING, 4, -188.0, TF_Q, TF_ABS_Q, -1);
    term(p, VF_DAMPING, 5, -3.18, TF_V, TF_ABS_V, -1);
    term(p, VF_DAMPING, 5, -94.0, TF_R, TF_ABS_R, -1);
    /* body lift + fin lift parts (Table C.4, C.10) */
    term(p, VF_DAMPING, 1, -28.6 - 9.64, TF_U, TF_V, -1);
    term(p, VF_DAMPING, 1, 6.15, TF_U, TF_R, -1);
    term(p, VF_DAMPING, 2, -28.6 - 9.64, TF_U, TF_W, -1);
    term(p, VF_DAMPING, 2, -6.15, TF_U, TF_Q, -1);
    term(p, VF_DAMPING, 4, -4.47 - 6.15, TF_U, TF_W, -1);
    term(p, VF_DAMPING, 4, -3.93, TF_U, TF_Q, -1);
    term(p, VF_DAMPING, 5, 4.47 + 6.15, TF_U, TF_V, -1);
    term(p, VF_DAMPING, 5, -3.93, TF_U, TF_R, -1);
    /* fins, coefficient form u^2 delta */
    term(p, VF_FINS, 1, 9.64, TF_U, TF_U, TF_DR);
    term(p, VF_FINS, 5, -6.15, TF_U, TF_U, TF_DR);
    term(p, VF_FINS, 2, -9.64, TF_U, TF_U, TF_DS);
    term(p, VF_FINS, 4, -6.15, TF_U, TF_U, TF_DS);
    p->fin_channel_present[FIN_RUDDER] = p->fin_channel_present[FIN_STERN] = 1;
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p->act[ch].max = 13.6 * 3.14159265358979323846 / 180.0;
        p->act[ch].time_constant = 0.0;
        p->act[ch].rate_limit = 0.0;
    }
    p->has_propeller = 1;
    p->prop.T_nn = 3.86 / 625.0;
    p->prop.T_nU = T_nU;
    p->prop.Q_nn = with_torque ? 0.543 / 625.0 : 0.0;
    p->prop.hand = -1.0;
    p->prop.n_max = 1600.0 / 60.0;
    for (int f = 0; f < VF_COUNT; f++) p->enable[f] = 1;
}

static double worst_drift;
static const double *trim_nu;
static void drift(double t, const double *x, void *user)
{
    (void)t; (void)user;
    for (int i = 0; i < 6; i++) worst_drift = fmax(worst_drift, fabs(x[S_U + i] - trim_nu[i]));
}

int main(void)
{
    vehicle_params P, *p = &P;
    char err[512];
    veh_trim tr;
    vehicle_inputs in;
    memset(&in, 0, sizeof in);

    /* --- neutral, no torque: n from 3.86/625 n^2 = 1.62 U^2, everything else 0 */
    remus(p, 299.0, 0, 0.0);
    CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
    int rc = vehicle_trim(p, U0, &in, &tr, err, sizeof err);
    CHECK(rc == 0, "neutral trim failed: %s", err);
    const double n_exact = sqrt(1.62 * U0 * U0 / (3.86 / 625.0));
    printf("REMUS neutral trim: n = %.10f rev/s (%.4f rpm), analytic %.10f; residual %.2e, %d it\n",
           tr.n, tr.n * 60.0, n_exact, tr.residual, tr.iterations);
    CHECK_REL(tr.n, n_exact, 1e-9, "neutral: n analytic");
    CHECK_NEAR(tr.theta, 0.0, 1e-9, "neutral: theta");
    CHECK_NEAR(tr.phi, 0.0, 1e-9, "neutral: phi");
    CHECK_NEAR(tr.delta[FIN_STERN], 0.0, 1e-9, "neutral: delta_s");
    CHECK_NEAR(tr.delta[FIN_RUDDER], 0.0, 1e-9, "neutral: delta_r");
    CHECK_NEAR(tr.x[S_U], U0, 1e-9, "neutral: u");

    /* --- with T_nU, wake and thrust deduction: quadratic root in n */
    remus(p, 299.0, 0, -0.02);
    p->prop.wake = 0.15;
    p->prop.thrust_deduction = 0.1;
    p->prop.n_max = 40.0;  /* the balance needs ~28.5 rev/s here */
    CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
    rc = vehicle_trim(p, U0, &in, &tr, err, sizeof err);
    CHECK(rc == 0, "trim with T_nU failed: %s", err);
    {
        const double a = 3.86 / 625.0, b = -0.02 * 0.85 * U0, c = 1.62 * U0 * U0 / 0.9;
        const double n2 = (-b + sqrt(b * b + 4.0 * a * c)) / (2.0 * a);
        CHECK_REL(tr.n, n2, 1e-9, "(1-t) T(n, (1-w)U) = -Xuu U^2");
    }

    /* --- neutral with propeller torque: heel phi = asin(Kprop / (zG W)), Prestero -5.3 deg */
    remus(p, 299.0, 1, 0.0);
    CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
    rc = vehicle_trim(p, U0, &in, &tr, err, sizeof err);
    CHECK(rc == 0, "trim with torque failed: %s", err);
    {
        /* Kprop at the trimmed n, not exactly 1500 rpm */
        const double K = -0.543 / 625.0 * tr.n * tr.n;
        const double phi_exact = asin(K / (0.0196 * 299.0));
        printf("REMUS neutral with torque: phi = %.4f deg (analytic %.4f, Prestero -5.3), n = %.4f\n",
               tr.phi * 180.0 / 3.14159265358979323846, phi_exact * 180.0 / 3.14159265358979323846, tr.n);
        CHECK_NEAR(tr.phi, phi_exact, 1e-9, "heel from propeller torque");
        CHECK_REL(tr.n, n_exact, 1e-9, "n unchanged by the heel");
    }

    /* --- positively buoyant REMUS (B = 306 N), with torque: all accelerations vanish */
    remus(p, 306.0, 1, 0.0);
    CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
    rc = vehicle_trim(p, U0, &in, &tr, err, sizeof err);
    CHECK(rc == 0, "buoyant trim failed: %s", err);
    {
        vehicle_forces fo;
        vehicle_inputs tin = in;
        tin.n = tr.n;
        for (int ch = 0; ch < FIN_NCHAN; ch++) tin.delta_cmd[ch] = tr.delta[ch];
        vehicle_forces_eval(p, tr.x, &tin, &fo);
        double m = 0.0;
        for (int i = 0; i < 6; i++) m = fmax(m, fabs(fo.nu_dot[i]));
        const double d2r = 180.0 / 3.14159265358979323846;
        printf("REMUS B=306 N trim: n %.4f rev/s, theta %.4f deg, phi %.4f deg, delta_s %.4f deg, "
               "delta_r %.4f deg, v %.2e m/s; max |nu_dot| %.2e (reported %.2e), %d it\n",
               tr.n, tr.theta * d2r, tr.phi * d2r, tr.delta[FIN_STERN] * d2r,
               tr.delta[FIN_RUDDER] * d2r, tr.x[S_V], m, tr.residual, tr.iterations);
        CHECK(m < 1e-8, "accelerations at the trim point: %g", m);
        CHECK_NEAR(tr.residual, m, 1e-15, "reported residual");
        /* level path: the NED vertical velocity is zero; the speed is the requested one */
        double R[3][3], q[4];
        kin_quat_normalise(tr.x + S_Q0, q);
        kin_rotation(q, R);
        const double zdot = R[2][0] * tr.x[S_U] + R[2][1] * tr.x[S_V] + R[2][2] * tr.x[S_W];
        CHECK_NEAR(zdot, 0.0, 1e-12, "level flight path");
        CHECK_NEAR(sqrt(tr.x[S_U] * tr.x[S_U] + tr.x[S_V] * tr.x[S_V] + tr.x[S_W] * tr.x[S_W]),
                   U0, 1e-12, "speed");
        /* 7 N of buoyancy is held down by a hydrodynamic force: the fins/hull must push down
           (Z > 0 from non-hydrostatic families) */
        CHECK(fo.tau[VF_HYDROSTATICS][2] < 0.0, "buoyancy pulls up");
        CHECK(fabs(tr.theta) < 0.2 && fabs(tr.delta[FIN_STERN]) < 0.2374, "plausible trim angles");
        /* steady: 20 s of RK4 from the trim state changes the velocities by < 1e-7 */
        double x[VEH_NSTATE];
        memcpy(x, tr.x, sizeof x);
        trim_nu = tr.x + S_U;
        worst_drift = 0.0;
        tu_rk4(p, x, &tin, 20.0, 0.01, drift, NULL);
        printf("drift of the velocities over 20 s from trim: %.2e\n", worst_drift);
        CHECK(worst_drift < 1e-7, "trim is a steady state (drift %g)", worst_drift);
        CHECK_NEAR(x[S_Z], 0.0, 1e-7, "depth held");
    }

    /* --- a Healey-type law (NPS AUV II): balance at eta = 1, n = U / (0.012 * 2 pi) */
    {
        const double rho = 1025.0, L = 5.3, Cd0 = 0.00385, eg = 0.012, r2 = 0.5 * rho * L * L;
        const double pi = 3.14159265358979323846;
        vehicle_params_init(p);
        p->m = 5443.4; p->Ixx = 2038.0; p->Iyy = 13587.0; p->Izz = 13587.0;
        p->rG[2] = 0.061;
        p->rho.value[0] = rho;
        p->volume.value[0] = p->m / rho;
        p->has_propeller = 1;
        p->prop.T_nn = r2 * Cd0 * eg * eg * 4.0 * pi * pi;
        p->prop.X_uu = -r2 * Cd0;
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        rc = vehicle_trim(p, 1.5, &in, &tr, err, sizeof err);
        CHECK(rc == 0, "NPS-type trim failed: %s", err);
        CHECK_REL(tr.n, 1.5 / (eg * 2.0 * pi), 1e-9, "eta = 1 at trim");
    }

    /* --- impossible: the speed needs more than n_max; trim says so */
    remus(p, 299.0, 0, 0.0);
    p->prop.n_max = 10.0;
    CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
    err[0] = '\0';
    rc = vehicle_trim(p, U0, &in, &tr, err, sizeof err);
    CHECK(rc != 0, "trim beyond n_max must fail");
    CHECK(strlen(err) > 0, "failure message");
    printf("expected failure: %s\n", err);

    /* --- no stern plane and neutral: the missing unknown is dropped, trim still works */
    remus(p, 299.0, 1, 0.0);
    p->fin_channel_present[FIN_STERN] = 0;
    p->nterms -= 2;  /* remove the two stern-plane terms (added last) */
    CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
    rc = vehicle_trim(p, U0, &in, &tr, err, sizeof err);
    CHECK(rc == 0, "trim without stern plane failed: %s", err);
    CHECK(tr.delta[FIN_STERN] == 0.0, "absent channel stays 0");
    return tu_finish("test_trim");
}
