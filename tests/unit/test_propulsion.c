/* Main propeller, hull resistance and Healey's race correction: formulas by hand, the
 * REMUS and NPS AUV II mappings, reversal, and the steady speed of an RK4 run against the
 * analytic root of (1-t) T(n, u) = -X_u|u| u|u|. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static const double PI = 3.14159265358979323846;

static void prop_eval(const vehicle_params *p, double u, double n, double tau[6])
{
    veh_ctx c;
    memset(&c, 0, sizeof c);
    c.rho = 1030.0;
    c.nu_r[0] = u;
    c.n = n;
    for (int i = 0; i < 6; i++) tau[i] = 0.0;
    propulsion_forces(p, &c, tau);
}

static double final_u;
static void keep_u(double t, const double *x, void *user)
{
    (void)t; (void)user;
    final_u = x[S_U];
}

int main(void)
{
    vehicle_params P, *p = &P;
    double tau[6];

    /* --- general law by hand */
    vehicle_params_init(p);
    p->has_propeller = 1;
    p->prop.T_nn = 0.011; p->prop.T_nU = -0.031;
    p->prop.Q_nn = 0.0012; p->prop.Q_nU = -0.0004;
    p->prop.hand = -1.0; p->prop.wake = 0.2; p->prop.thrust_deduction = 0.1;
    p->prop.X_uu = -1.62;
    {
        const double u = 1.3, n = 22.0, ua = 0.8 * u;
        const double T = 0.011 * n * n - 0.031 * n * ua, Q = 0.0012 * n * n - 0.0004 * n * ua;
        prop_eval(p, u, n, tau);
        CHECK_NEAR(tau[0], 0.9 * T - 1.62 * u * u, 1e-12, "X = (1-t) T + Xuu u|u|");
        CHECK_NEAR(tau[3], -Q, 1e-12, "K = hand * Q");
        for (int i = 1; i < 6; i++) if (i != 3) CHECK(tau[i] == 0.0, "tau[%d] must be 0", i);
        /* reversal: n < 0 gives negative thrust (and reversed torque) */
        prop_eval(p, 0.0, -n, tau);
        CHECK_NEAR(tau[0], -0.9 * 0.011 * n * n, 1e-12, "reverse thrust at u = 0");
        CHECK(tau[0] < 0.0 && tau[3] > 0.0, "reversal signs: X %g K %g", tau[0], tau[3]);
        prop_eval(p, u, -n, tau);
        const double Tr = -0.011 * n * n - 0.031 * n * ua;
        CHECK_NEAR(tau[0], 0.9 * Tr - 1.62 * u * u, 1e-12, "reverse thrust while moving ahead");
        CHECK(tau[0] < 0.0, "n < 0 brakes");
        /* going astern: resistance pushes forward */
        prop_eval(p, -0.5, 0.0, tau);
        CHECK_NEAR(tau[0], 1.62 * 0.25, 1e-14, "resistance astern");
        /* no propeller: hull resistance only */
        p->has_propeller = 0;
        prop_eval(p, u, n, tau);
        CHECK_NEAR(tau[0], -1.62 * u * u, 1e-14, "no propeller: Xuu only");
        CHECK(tau[3] == 0.0, "no propeller: no torque");
        p->has_propeller = 1;
    }

    /* --- REMUS (Prestero): constant 3.86 N and -0.543 N m at 1500 rpm */
    vehicle_params_init(p);
    p->has_propeller = 1;
    p->prop.T_nn = 3.86 / (25.0 * 25.0);
    p->prop.Q_nn = 0.543 / (25.0 * 25.0);
    p->prop.hand = -1.0;
    prop_eval(p, 1.54, 1500.0 / 60.0, tau);
    CHECK_NEAR(tau[0], 3.86, 1e-14, "REMUS Xprop at 1500 rpm");
    CHECK_NEAR(tau[3], -0.543, 1e-15, "REMUS Kprop at 1500 rpm");
    p->prop.X_uu = -1.62;
    prop_eval(p, 1.544, 25.0, tau);
    CHECK_NEAR(tau[0], 3.86 - 1.62 * 1.544 * 1.544, 1e-14, "REMUS near balance at 1.544 m/s");
    CHECK(fabs(tau[0]) < 0.01, "3.86 N balances Xuu at ~1.544 m/s (%g N left)", tau[0]);

    /* --- NPS AUV II (Healey): X = r2 Cd0 (eta|eta| - 1) u^2, eta = 0.012 n_rad / u */
    {
        const double rho = 1025.0, L = 5.3, Cd0 = 0.00385, eg = 0.012, r2 = 0.5 * rho * L * L;
        vehicle_params_init(p);
        p->has_propeller = 1;
        p->prop.T_nn = r2 * Cd0 * eg * eg * 4.0 * PI * PI;
        p->prop.X_uu = -r2 * Cd0;
        const double ns[3] = { 25.0, 10.0, -8.0 }, us[3] = { 1.885, 0.7, 2.2 };
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                const double n = ns[i], u = us[j], eta = eg * 2.0 * PI * n / u;
                prop_eval(p, u, n, tau);
                CHECK_NEAR(tau[0], r2 * Cd0 * (eta * fabs(eta) - 1.0) * u * u,
                           1e-12 * r2 * Cd0 * (1.0 + u * u * (1.0 + eta * eta)), "NPS Healey law");
            }
        /* straight run at 1500 rpm balances at eta = 1: u = 0.012 * 2 pi * 25 = 1.885 m/s */
        prop_eval(p, eg * 2.0 * PI * 25.0, 25.0, tau);
        CHECK_NEAR(tau[0], 0.0, 1e-9, "NPS balance at eta = 1");

        /* race correction */
        p->prop.race_model = 1;
        p->prop.eta_gain = eg; p->prop.ct_gain = 0.008; p->prop.race_L = L;
        const double kL2 = 0.5 * 0.008 * L * L;
        CHECK_NEAR(propulsion_race_eps(p, eg * 2.0 * PI * 25.0, 25.0), 0.0, 1e-14, "eps = 0 at eta = 1");
        {
            const double u = 1.2, n = 20.0, eta = eg * 2.0 * PI * n / u;
            const double want = -1.0 + (sqrt(kL2 * eta * eta + 1.0) - 1.0) / (sqrt(kL2 + 1.0) - 1.0);
            CHECK_NEAR(propulsion_race_eps(p, u, n), want, 1e-14, "eps ahead");
            /* moving astern with n > 0: sgn(n)/sgn(u) = -1, eta < 0 */
            const double eta2 = eg * 2.0 * PI * n / -0.9;
            const double want2 = -1.0 - (sqrt(kL2 * eta2 * fabs(eta2) + 1.0) - 1.0) / (sqrt(kL2 + 1.0) - 1.0);
            CHECK_NEAR(propulsion_race_eps(p, -0.9, n), want2, 1e-14, "eps astern");
            CHECK_NEAR(propulsion_race_eps(p, u, 0.0), -1.0, 1e-15, "eps at n = 0");
        }
        /* guard u -> 0: eps bounded, u*eps continuous to 0 */
        {
            const double e3 = propulsion_race_eps(p, 1e-3, 25.0);
            const double e4 = propulsion_race_eps(p, 1e-4, 25.0);
            const double e0 = propulsion_race_eps(p, 0.0, 25.0);
            CHECK(isfinite(e0) && isfinite(e4), "eps finite at u = 0 (%g)", e0);
            CHECK_NEAR(e4, e3, 1e-12 * fabs(e3), "eps held at |u| = 1e-3 below it");
            CHECK_NEAR(e0, e3, 1e-12 * fabs(e3), "eps at u = 0 as at u = +1e-3");
            CHECK(fabs(1e-6 * propulsion_race_eps(p, 1e-6, 25.0)) < 1e-3 * fabs(e3) * 1e-3 * 1.001,
                  "u eps -> 0");
            /* continuity at the guard edge */
            const double ea = propulsion_race_eps(p, 1.0000001e-3, 25.0);
            CHECK_NEAR(ea, e3, 1e-5 * fabs(e3), "eps continuous at the guard edge");
            /* strong reverse: Ct + 1 < 0 is clamped, eps stays finite */
            CHECK(isfinite(propulsion_race_eps(p, 0.1, -25.0)), "eps finite in strong reverse");
            CHECK_NEAR(propulsion_race_eps(p, 0.1, -25.0), -1.0 + 1.0 / (sqrt(kL2 + 1.0) - 1.0), 1e-12,
                       "clamped reverse: Ct + 1 held at 0");
        }
        p->prop.race_model = 0;
        CHECK(propulsion_race_eps(p, 1.0, 25.0) == 0.0, "no race model: eps = 0");
    }

    /* --- steady speed of a run: RK4 until steady vs the analytic root of
       Xuu u^2 + (1-t) T_nU n (1-w) u + (1-t) T_nn n^2 = 0 */
    {
        char err[256];
        vehicle_params_init(p);
        p->m = 30.48; p->Ixx = 0.177; p->Iyy = 3.45; p->Izz = 3.45;
        p->MA[0][0] = 0.93; p->MA[1][1] = 35.5; p->MA[2][2] = 35.5;
        p->MA[3][3] = 0.0704; p->MA[4][4] = 4.88; p->MA[5][5] = 4.88;
        p->has_propeller = 1;
        p->prop.T_nn = 3.86 / 625.0; p->prop.T_nU = -0.02;
        p->prop.Q_nn = 0.543 / 625.0; p->prop.hand = -1.0;
        p->prop.wake = 0.1; p->prop.thrust_deduction = 0.08;
        p->prop.X_uu = -1.62;
        p->prop.n_max = 25.0;
        for (int f = 0; f < VF_COUNT; f++)
            p->enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS || f == VF_PROPULSION);
        p->enable[VF_PROPULSION] = 1;
        /* roll torque would spin the vehicle without hydrostatics: torque off here */
        p->prop.Q_nn = 0.0;
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        const double n = 25.0, t = 0.08, w = 0.1;
        const double a = -1.62, b = (1.0 - t) * p->prop.T_nU * n * (1.0 - w),
                     c = (1.0 - t) * p->prop.T_nn * n * n;
        const double u_exact = (-b - sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        in.n = 30.0;  /* above n_max: limited to 25 rev/s */
        double x[VEH_NSTATE];
        const double nu[6] = { 0.5, 0, 0, 0, 0, 0 };
        vehicle_state_from_euler(x, NULL, 0.0, 0.0, 0.0, nu);
        tu_rk4(p, x, &in, 150.0, 0.05, keep_u, NULL);
        printf("steady speed: RK4 %.10f m/s, analytic root %.10f m/s\n", final_u, u_exact);
        CHECK_NEAR(final_u, u_exact, 1e-6, "steady speed vs analytic root");
        CHECK_NEAR(x[S_V], 0.0, 1e-12, "no sway");
        /* reversed propeller: the vehicle ends going astern at the mirrored balance
           Xuu' u|u| + (1-t)(-T_nn n^2 + T_nU n (1-w) u) = 0 for u < 0, i.e.
           -Xuu u^2 + (1-t) T_nU n (1-w) u - (1-t) T_nn n^2 = 0 (root < 0) */
        in.n = -25.0;
        tu_rk4(p, x, &in, 200.0, 0.05, keep_u, NULL);
        const double a2 = 1.62, b2 = (1.0 - t) * p->prop.T_nU * 25.0 * (1.0 - w),
                     c2 = -(1.0 - t) * p->prop.T_nn * 625.0;
        const double u_rev = (-b2 - sqrt(b2 * b2 - 4.0 * a2 * c2)) / (2.0 * a2);
        CHECK(u_rev < 0.0, "reverse root is astern");
        CHECK_NEAR(final_u, u_rev, 1e-6, "steady astern speed with n < 0");
    }
    return tu_finish("test_propulsion");
}
