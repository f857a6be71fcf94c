/* PID laws of the autopilot against closed-form discrete responses: P and PI on a
 * first-order plant (exact ZOH discretisation), derivative on measurement, saturation and
 * anti-windup, heading wrap and the fin/propeller signs of each loop. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "control.h"

static const double DEG = AP_PI / 180.0;

/* Plant y' = (-y + K u)/tau, exact for u held over dt: y+ = a y + (1-a) K u. */
typedef struct { double a, b; } plant1;
static plant1 plant_make(double K, double tau, double dt)
{
    plant1 p;
    p.a = exp(-dt / tau);
    p.b = (1.0 - p.a) * K;
    return p;
}

static void test_p_first_order(void)
{
    const double K = 2.0, tau = 3.0, dt = 0.1, kp = 1.5, r = 1.0;
    plant1 pl = plant_make(K, tau, dt);
    ap_pid_params p = {kp, 0.0, 0.0, -1e9, 1e9};
    ap_pid_state s;
    ap_pid_reset(&s);
    /* closed loop y+ = lam y + b kp r: y_k = y_inf (1 - lam^k) */
    const double lam = pl.a - pl.b * kp, y_inf = pl.b * kp * r / (1.0 - lam);
    CHECK_NEAR(y_inf, K * kp / (1.0 + K * kp) * r, 1e-12, "P steady state = K kp/(1+K kp)");
    double y = 0.0, maxerr = 0.0;
    for (int k = 0; k < 400; k++) {
        double u = ap_pid_update(&p, &s, r - y, 0.0, 0.0, dt);
        y = pl.a * y + pl.b * u;
        double exact = y_inf * (1.0 - pow(lam, k + 1));
        maxerr = fmax(maxerr, fabs(y - exact));
    }
    CHECK_NEAR(maxerr, 0.0, 1e-12, "P response vs closed form");
    CHECK_NEAR(y, y_inf, 1e-9, "P final value (steady-state error stays)");
}

static void test_pi_first_order(void)
{
    /* zero of C(z) = kp + ki dt z/(z-1) placed on the plant pole a: ki dt = kp (1-a)/a.
       Then T(z) = g/(z-1+g), g = kp b/a, and y_k = r (1 - (1-g)^k). */
    const double K = 0.8, tau = 5.0, dt = 0.05, kp = 2.0, r = 3.0;
    plant1 pl = plant_make(K, tau, dt);
    const double ki = kp * (1.0 - pl.a) / (pl.a * dt);
    const double g = kp * pl.b / pl.a;
    ap_pid_params p = {kp, ki, 0.0, -1e9, 1e9};
    ap_pid_state s;
    ap_pid_reset(&s);
    double y = 0.0, maxerr = 0.0;
    for (int k = 0; k < 4000; k++) {
        double u = ap_pid_update(&p, &s, r - y, 0.0, 0.0, dt);
        y = pl.a * y + pl.b * u;
        maxerr = fmax(maxerr, fabs(y - r * (1.0 - pow(1.0 - g, k + 1))));
    }
    CHECK_NEAR(maxerr, 0.0, 1e-11, "PI response vs closed form");
    CHECK_NEAR(y, r, 1e-9, "PI removes the steady-state error");
    CHECK_NEAR(s.integ, r / K, 1e-9, "integral holds the plant's steady input r/K");
}

static void test_derivative_on_measurement(void)
{
    ap_pid_params p = {1.0, 0.5, 4.0, -100, 100};
    ap_pid_state s;
    ap_pid_reset(&s);
    /* setpoint step with the measurement at rest: no derivative kick */
    double u = ap_pid_update(&p, &s, 2.0, 0.0, 0.0, 0.1);
    CHECK_NEAR(u, 1.0 * 2.0 + 0.5 * 2.0 * 0.1, 1e-15, "no kick on a setpoint step");
    /* a moving measurement is damped: -kd * rate */
    double u2 = ap_pid_update(&p, &s, 2.0, 0.25, 0.0, 0.1);
    CHECK_NEAR(u2, 2.0 + 0.2 - 4.0 * 0.25, 1e-15, "derivative acts on the measured rate");
    /* feed-forward enters before saturation */
    ap_pid_params q = {0.0, 0.0, 0.0, -1.0, 1.0};
    ap_pid_reset(&s);
    CHECK_NEAR(ap_pid_update(&q, &s, 0.0, 0.0, 0.7, 0.1), 0.7, 0, "feed-forward passes");
    CHECK_NEAR(ap_pid_update(&q, &s, 0.0, 0.0, 5.0, 0.1), 1.0, 0, "feed-forward saturates");
    CHECK(s.saturated == 1, "saturation flag");

    /* rate estimator: first sample 0, then exact differences; filter reaches steady rate */
    ap_diff_state d;
    ap_diff_reset(&d);
    CHECK_NEAR(ap_diff_update(&d, 5.0, 0.1, 0.0), 0.0, 0, "first rate is 0 (no kick)");
    CHECK_NEAR(ap_diff_update(&d, 5.3, 0.1, 0.0), 3.0, 1e-12, "difference quotient");
    ap_diff_reset(&d);
    double yv = 0.0, rate = 0.0;
    for (int k = 0; k < 2000; k++) {
        rate = ap_diff_update(&d, yv, 0.01, 0.5);
        yv += 0.02;   /* ramp of 2 per second */
    }
    CHECK_NEAR(rate, 2.0, 1e-9, "filtered rate of a ramp");
}

/* Naive PI (no anti-windup) for comparison. */
static double naive_pi(double kp, double ki, double lo, double hi, double *I, double e, double dt)
{
    *I += ki * e * dt;
    return ap_clamp(kp * e + *I, lo, hi);
}

static void test_saturation_antiwindup(void)
{
    const double K = 1.0, tau = 2.0, dt = 0.05, kp = 2.0, ki = 1.0, umax = 1.2;
    plant1 pl = plant_make(K, tau, dt);
    ap_pid_params p = {kp, ki, 0.0, -umax, umax};
    ap_pid_state s;
    ap_pid_reset(&s);
    /* phase 1: unreachable setpoint (y_max = K umax = 1.2 < 3) for 20 s */
    double y = 0.0, yn = 0.0, In = 0.0, maxu = 0.0, maxinteg = 0.0;
    int all_sat = 1;
    for (int k = 0; k < 400; k++) {
        double u = ap_pid_update(&p, &s, 3.0 - y, 0.0, 0.0, dt);
        maxu = fmax(maxu, fabs(u));
        maxinteg = fmax(maxinteg, fabs(s.integ));
        if (u != umax) all_sat = 0;
        y = pl.a * y + pl.b * u;
        yn = pl.a * yn + pl.b * naive_pi(kp, ki, -umax, umax, &In, 3.0 - yn, dt);
        /* saturated from the first sample: plant sees the constant u_max */
        if (k == 399)
            CHECK_NEAR(y, K * umax * (1.0 - pow(pl.a, 400)), 1e-12, "open-loop response at u_max");
    }
    CHECK(all_sat, "output held at the limit while the setpoint is unreachable");
    CHECK(maxu <= umax, "output never beyond the limit (max %g)", maxu);
    CHECK_NEAR(maxinteg, 0.0, 0.0, "conditional integration: integral frozen at saturation");
    CHECK(In > 30.0, "the naive integrator did wind up (%g)", In);
    /* phase 2: setpoint back to a reachable 0.5: the frozen integral lets the output
       leave the limit on the first sample; the wound-up naive one stays pinned */
    int leave = -1, leave_n = -1;
    for (int k = 0; k < 2000; k++) {
        double u = ap_pid_update(&p, &s, 0.5 - y, 0.0, 0.0, dt);
        double un = naive_pi(kp, ki, -umax, umax, &In, 0.5 - yn, dt);
        if (leave < 0 && u < umax) leave = k;
        if (leave_n < 0 && un < umax) leave_n = k;
        y = pl.a * y + pl.b * u;
        yn = pl.a * yn + pl.b * un;
    }
    printf("recovery after 20 s of saturation: output leaves the limit after %d sample(s) "
           "(naive PI: %.2f s)\n", leave + 1, (leave_n + 1) * dt);
    CHECK(leave == 0, "anti-windup: off the limit at the first sample (%d)", leave);
    CHECK(leave_n * dt > 10.0, "naive PI pinned for > 10 s (%g s)", leave_n * dt);
    CHECK_NEAR(y, 0.5, 1e-6, "final value");
    CHECK_NEAR(s.integ, 0.5 / K, 1e-6, "integral ends at the steady input");

    /* a reachable step that saturates during the rise: overshoot stays small */
    ap_pid_reset(&s);
    y = 0.0; yn = 0.0; In = 0.0;
    double ov = 0.0, ovn = 0.0;
    int t_in = -1;
    for (int k = 0; k < 1200; k++) {
        double u = ap_pid_update(&p, &s, 1.0 - y, 0.0, 0.0, dt);
        y = pl.a * y + pl.b * u;
        yn = pl.a * yn + pl.b * naive_pi(kp, ki, -umax, umax, &In, 1.0 - yn, dt);
        ov = fmax(ov, y - 1.0);
        ovn = fmax(ovn, yn - 1.0);
        if (fabs(y - 1.0) > 0.02) t_in = -1; else if (t_in < 0) t_in = k;
    }
    printf("step 0->1 with u saturated on the rise: overshoot %.4f (naive %.4f), 2%% band "
           "after %.2f s\n", ov, ovn, t_in * dt);
    CHECK(ov < 0.5 * ovn, "anti-windup halves the overshoot at least (%g vs %g)", ov, ovn);
    CHECK(t_in >= 0 && t_in * dt < 10.0, "settles within 10 s (%g)", t_in * dt);

    /* an increment back out of saturation is accepted at once */
    ap_pid_params p2 = {0.0, 1.0, 0.0, -1.0, 1.0};
    ap_pid_state s2;
    ap_pid_reset(&s2);
    s2.integ = 1.5; /* e.g. after a limit change */
    ap_pid_update(&p2, &s2, -1.0, 0.0, 0.0, 0.1);
    CHECK_NEAR(s2.integ, 1.4, 1e-15, "integrates towards the range while saturated");
}

static void test_wrap(void)
{
    CHECK_NEAR(ap_wrap_pi(10 * DEG - 350 * DEG), 20 * DEG, 1e-12, "10 - 350 deg -> +20 deg");
    CHECK_NEAR(ap_wrap_pi(350 * DEG - 10 * DEG), -20 * DEG, 1e-12, "350 - 10 deg -> -20 deg");
    CHECK_NEAR(ap_wrap_pi(7 * AP_PI + 0.1), -AP_PI + 0.1, 1e-9, "many turns");
    CHECK_NEAR(ap_wrap_pi(-0.3), -0.3, 0, "inside the range unchanged");
    CHECK(fabs(ap_wrap_pi(AP_PI)) <= AP_PI, "pi stays in range");
}

static void test_loop_signs(void)
{
    ap_gains g;
    ap_gains_default(&g);
    ap_loops_state s;
    ap_actuation a;
    const double dt = 0.05;

    /* heading 350 deg, command 10 deg: the short way is +20 deg (to starboard), which
       needs NEGATIVE rudder because positive rudder turns to port */
    ap_loops_reset(&s);
    ap_meas m = {0.0, 0.0, 350 * DEG, 1.54, 0.0, 0.0};
    ap_loops_step(&g, &s, &m, 0.0, 10 * DEG, 1.54, dt, &a);
    double e = 20 * DEG;
    double expect = ap_clamp(-(g.heading_kp * e + g.heading_ki * e * dt), -g.delta_r_max, g.delta_r_max);
    CHECK(a.delta_r < 0.0, "350->10 deg: starboard turn needs negative rudder (%g)", a.delta_r);
    CHECK_NEAR(a.delta_r, expect, 1e-15, "350->10 deg rudder value");
    ap_loops_reset(&s);
    m.psi = 10 * DEG;
    ap_loops_step(&g, &s, &m, 0.0, 350 * DEG, 1.54, dt, &a);
    CHECK(a.delta_r > 0.0, "10->350 deg: port turn needs positive rudder (%g)", a.delta_r);
    /* small error: unsaturated value, and yaw rate to starboard is damped by +rudder */
    ap_loops_reset(&s);
    m.psi = 0.0;
    m.r = 0.0;
    ap_loops_step(&g, &s, &m, 0.0, 1 * DEG, 1.54, dt, &a);
    CHECK_NEAR(a.delta_r, -(g.heading_kp + g.heading_ki * dt) * DEG, 1e-15, "heading P+I");
    ap_loops_reset(&s);
    m.r = 0.01;
    ap_loops_step(&g, &s, &m, 0.0, 0.0, 1.54, dt, &a);
    CHECK_NEAR(a.delta_r, g.heading_kd * 0.01, 1e-15, "yaw rate to starboard -> positive rudder");

    /* depth: command deeper -> nose-down pitch command -> positive stern plane */
    ap_loops_reset(&s);
    ap_meas md = {0.0, 0.0, 0.0, 1.54, 0.0, 0.0};
    ap_loops_step(&g, &s, &md, 0.1, 0.0, 1.54, dt, &a);
    double thc = -(g.depth_kp * 0.1 + g.depth_ki * 0.1 * dt);
    CHECK_NEAR(a.theta_cmd, thc, 1e-15, "deeper -> negative pitch command");
    double ds = -(g.pitch_kp * thc + g.pitch_ki * thc * dt);
    CHECK(a.delta_s > 0.0, "deeper -> positive (diving) stern plane (%g)", a.delta_s);
    CHECK_NEAR(a.delta_s, ds, 1e-15, "stern plane value");
    /* nose rising (q > 0) at zero errors -> positive stern plane pushes it down */
    ap_loops_reset(&s);
    md.q = 0.02;
    ap_loops_step(&g, &s, &md, 0.0, 0.0, 1.54, dt, &a);
    CHECK_NEAR(a.delta_s, g.pitch_kd * 0.02, 1e-15, "pitch rate damping sign");
    /* big depth error: pitch command saturated at theta_max */
    ap_loops_reset(&s);
    md.q = 0.0;
    ap_loops_step(&g, &s, &md, 50.0, 0.0, 1.54, dt, &a);
    CHECK_NEAR(a.theta_cmd, -g.theta_max, 0, "pitch command saturated");
    CHECK(fabs(a.delta_s) <= g.delta_s_max, "stern plane within its limit");

    /* speed: feed-forward alone at zero error */
    ap_loops_reset(&s);
    ap_meas ms = {0.0, 0.0, 0.0, 1.2, 0.0, 0.0};
    ap_loops_step(&g, &s, &ms, 0.0, 0.0, 1.2, dt, &a);
    CHECK_NEAR(a.n, 1.2 * g.n_nominal / g.u_nominal, 1e-12, "n feed-forward");
    ap_loops_step(&g, &s, &ms, 0.0, 0.0, 10.0, dt, &a);
    CHECK_NEAR(a.n, g.n_max, 0, "n saturated at n_max");
    ap_loops_step(&g, &s, &ms, 0.0, 0.0, -1.0, dt, &a);
    CHECK_NEAR(a.n, g.n_min, 0, "n saturated at n_min");
}

static void test_gain_check(void)
{
    ap_gains g;
    char err[128];
    ap_gains_default(&g);
    CHECK(ap_gains_check(&g, err, sizeof err) == 0, "defaults valid");
    g.n_min = 40.0;
    CHECK(ap_gains_check(&g, err, sizeof err) != 0, "n_min > n_max rejected");
    ap_gains_default(&g);
    g.pitch_kp = NAN;
    CHECK(ap_gains_check(&g, err, sizeof err) != 0, "NaN gain rejected");
    ap_gains_default(&g);
    g.u_nominal = 0.0;
    CHECK(ap_gains_check(&g, err, sizeof err) != 0, "u_nominal 0 rejected");
}

int main(void)
{
    test_p_first_order();
    test_pi_first_order();
    test_derivative_on_measurement();
    test_saturation_antiwindup();
    test_wrap();
    test_loop_signs();
    test_gain_check();
    return tu_finish("test_autopilot_control");
}
