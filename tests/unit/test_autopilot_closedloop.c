/* The autopilot (ap_step, default gains) closing the loop around reduced REMUS 100 models
 * built here from Prestero's appendix coefficients (tests/unit/data/remus100_prestero.csv):
 * surge, vertical plane (w, q, theta, z) and horizontal plane (v, r, psi), each with its
 * quadratic damping, the 7 N positive buoyancy and the zg W righting moment. The fins act
 * with Prestero's signs (+delta_r turns to port, +delta_s dives), so a sign error in the
 * laws shows up as divergence. Numbers checked are the performance the default gains
 * promise (autopilot README): from trimmed level flight at 1.54 m/s a depth step is inside
 * +-0.1 m within 10 s (1 m), 20 s (5 m), 60 s (20 m, pitch-limited) with < 0.1 m overshoot;
 * a 90 deg heading change is inside +-1 deg within 12 s (170 deg: 18 s) with < 2 deg
 * overshoot. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "autopilot.h"

static const double DEG = AP_PI / 180.0;

/* Prestero Tables B.1/B.2, C.1-C.10 (adjusted values as in the CSV) */
static const double m = 30.48, W = 299.0, B = 306.0, zg = 0.0196, Iyy = 3.45, Izz = 3.45;
static const double Xudot = -0.93, Xuu = -1.62, Xprop = 3.86, n0 = 25.0;
static const double Zwdot = -35.5, Zqdot = -1.93, Mwdot = -1.93, Mqdot = -4.88;
static const double Zuw = -28.6, Zuq = -5.22, Zuuds = -9.64, Zww = -131.0, Zqq = -0.632;
static const double Muw = 24.0, Muq = -2.0, Muuds = -6.15, Mww = 3.18, Mqq = -188.0;
static const double Yvdot = -35.5, Yrdot = 1.93, Nvdot = 1.93, Nrdot = -4.88;
static const double Yuv = -28.6, Yur = 5.22, Yuudr = 9.64, Yvv = -1310.0, Yrr = 0.632;
static const double Nuv = -24.0, Nur = -2.0, Nuudr = -6.15, Nvv = -3.18, Nrr = -94.0;

enum { SU, SW, SQ, STH, SZ, SV, SR, SPSI, SX, SY, NS };

typedef struct { double dr, ds, n; } act;

static void rhs(const double *s, const act *a, double *d)
{
    const double u = s[SU], w = s[SW], q = s[SQ], th = s[STH], v = s[SV], r = s[SR];
    /* surge: n|n| thrust law that gives Prestero's 3.86 N at 1500 rpm */
    const double T = Xprop * (a->n / n0) * fabs(a->n / n0);
    d[SU] = (Xuu * u * fabs(u) + T) / (m - Xudot);
    /* vertical plane */
    const double Z = Zuw * u * w + (Zuq + m) * u * q + Zuuds * u * u * a->ds + Zww * w * fabs(w) +
                     Zqq * q * fabs(q) + (W - B) * cos(th);
    const double M = Muw * u * w + Muq * u * q + Muuds * u * u * a->ds + Mww * w * fabs(w) +
                     Mqq * q * fabs(q) - zg * W * sin(th);
    const double a11 = m - Zwdot, a12 = -Zqdot, a21 = -Mwdot, a22 = Iyy - Mqdot;
    const double det = a11 * a22 - a12 * a21;
    d[SW] = (a22 * Z - a12 * M) / det;
    d[SQ] = (-a21 * Z + a11 * M) / det;
    d[STH] = q;
    d[SZ] = -u * sin(th) + w * cos(th);
    /* horizontal plane */
    const double Y = Yuv * u * v + (Yur - m) * u * r + Yuudr * u * u * a->dr + Yvv * v * fabs(v) +
                     Yrr * r * fabs(r);
    const double N = Nuv * u * v + Nur * u * r + Nuudr * u * u * a->dr + Nvv * v * fabs(v) +
                     Nrr * r * fabs(r);
    const double b11 = m - Yvdot, b12 = -Yrdot, b21 = -Nvdot, b22 = Izz - Nrdot;
    const double detb = b11 * b22 - b12 * b21;
    d[SV] = (b22 * Y - b12 * N) / detb;
    d[SR] = (-b21 * Y + b11 * N) / detb;
    d[SPSI] = r;
    d[SX] = u * cos(s[SPSI]) - v * sin(s[SPSI]);
    d[SY] = u * sin(s[SPSI]) + v * cos(s[SPSI]);
}

static void rk4(double *s, const act *a, double h)
{
    double k1[NS], k2[NS], k3[NS], k4[NS], t[NS];
    rhs(s, a, k1);
    for (int i = 0; i < NS; i++) t[i] = s[i] + 0.5 * h * k1[i];
    rhs(t, a, k2);
    for (int i = 0; i < NS; i++) t[i] = s[i] + 0.5 * h * k2[i];
    rhs(t, a, k3);
    for (int i = 0; i < NS; i++) t[i] = s[i] + h * k3[i];
    rhs(t, a, k4);
    for (int i = 0; i < NS; i++) s[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* Level-flight trim of the vertical plane at speed u: theta, delta_s with w = u tan(theta)
 * (Newton on Z = M = 0 with a finite-difference Jacobian). */
static void trim_vertical(double u, double *theta, double *ds)
{
    double th = 0.0, d = 0.0;
    for (int it = 0; it < 60; it++) {
        double F[2] = {0.0, 0.0}, J[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
        for (int c = 0; c < 3; c++) {
            double s[NS] = {0}, dd[NS];
            double tt = th + (c == 1 ? 1e-7 : 0.0), de = d + (c == 2 ? 1e-7 : 0.0);
            s[SU] = u;
            s[STH] = tt;
            s[SW] = u * tan(tt);
            act a = {0.0, de, n0};
            rhs(s, &a, dd);
            if (c == 0) { F[0] = dd[SW]; F[1] = dd[SQ]; }
            else { J[0][c - 1] = (dd[SW] - F[0]) / 1e-7; J[1][c - 1] = (dd[SQ] - F[1]) / 1e-7; }
        }
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        th -= (J[1][1] * F[0] - J[0][1] * F[1]) / det;
        d -= (-J[1][0] * F[0] + J[0][0] * F[1]) / det;
    }
    *theta = th;
    *ds = d;
}

typedef struct {
    double t_end, dt, h;
    double zmax, zmin, psimax, psimin;
} runinfo;

/* Runs the loop: autopilot sample of dt, plant RK4 substeps of h; calls cb each sample. */
static void run(const ap_params *p, double *s, double t_end, double dt,
                void (*cb)(double t, const double *s, const ap_state *st, void *u), void *user)
{
    ap_state st;
    ap_reset(p, &st);
    const int sub = 5;
    for (double t = 0.0; t < t_end - 1e-9; t += dt) {
        ap_inputs in = {s[SX], s[SY], s[SZ], s[STH], s[SPSI],
                        sqrt(s[SU] * s[SU] + s[SV] * s[SV] + s[SW] * s[SW]), s[SQ], s[SR]};
        ap_step(p, &st, &in, dt);
        act a = {st.out.delta_r, st.out.delta_s, st.out.n};
        for (int k = 0; k < sub; k++) rk4(s, &a, dt / sub);
        if (cb) cb(t + dt, s, &st, user);
    }
}

typedef struct {
    double target, band, last_out, over, maxact, t_end;
    int sign;
    double psi_min_unwrapped;
} track;

static void cb_depth(double t, const double *s, const ap_state *st, void *u)
{
    track *k = u;
    if (fabs(s[SZ] - k->target) > k->band) k->last_out = t;
    k->over = fmax(k->over, k->sign * (s[SZ] - k->target));
    k->maxact = fmax(k->maxact, fabs(st->out.delta_s));
}

static void cb_heading(double t, const double *s, const ap_state *st, void *u)
{
    track *k = u;
    double e = ap_wrap_pi(s[SPSI] - k->target);
    if (fabs(e) > k->band) k->last_out = t;
    k->over = fmax(k->over, k->sign * e);
    k->maxact = fmax(k->maxact, fabs(st->out.delta_r));
    k->psi_min_unwrapped = fmin(k->psi_min_unwrapped, s[SPSI]);
}

static void init_state(double *s, double u, int trimmed, ap_params *p)
{
    memset(s, 0, NS * sizeof *s);
    s[SU] = u;
    if (trimmed) {
        double th, ds;
        trim_vertical(u, &th, &ds);
        s[STH] = th;
        s[SW] = u * tan(th);
        p->theta_trim = th;
        p->delta_s_trim = ds;
    }
}

static void test_depth(void)
{
    const double steps[] = {1.0, 5.0, -3.0, 20.0};
    for (int i = 0; i < 4; i++) {
        ap_params p;
        ap_params_default(&p);
        double s[NS];
        init_state(s, 1.54, 1, &p);
        p.depth_cmd = steps[i];
        p.heading_cmd = 0.0;
        track k = {steps[i], 0.1, 0.0, -1e9, 0.0, 0.0, steps[i] > 0 ? 1 : -1, 0.0};
        run(&p, s, 120.0, 0.05, cb_depth, &k);
        printf("depth step %+5.1f m from trim: inside +-0.1 m after %5.2f s, overshoot %.3f m, "
               "max |delta_s| %.2f deg, final %.4f m\n", steps[i], k.last_out, k.over,
               k.maxact / DEG, s[SZ]);
        /* steps beyond 5 m run at the 20 deg pitch limit (about 0.5 m/s of depth rate):
           the promise for 20 m is 60 s */
        double limit = fabs(steps[i]) <= 1.0 ? 10.0 : fabs(steps[i]) <= 5.0 ? 20.0 : 60.0;
        CHECK(k.last_out < limit, "depth step %g settles in time (%g s)", steps[i], k.last_out);
        CHECK(k.over < 0.1, "depth step %g overshoot (%g m)", steps[i], k.over);
        CHECK_NEAR(s[SZ], steps[i], 0.02, "depth final value");
        CHECK(k.maxact <= p.gains.delta_s_max + 1e-15, "stern plane within limit");
    }
    /* from level flight at rest of the integrators (no trim given): still converges */
    ap_params p;
    ap_params_default(&p);
    double s[NS];
    init_state(s, 1.54, 0, &p);
    p.depth_cmd = 5.0;
    track k = {5.0, 0.1, 0.0, -1e9, 0.0, 0.0, 1, 0.0};
    run(&p, s, 150.0, 0.05, cb_depth, &k);
    printf("depth step 5 m, untrimmed start: inside +-0.1 m after %.2f s, overshoot %.3f m\n",
           k.last_out, k.over);
    CHECK(k.last_out < 40.0, "untrimmed depth step settles (%g s)", k.last_out);
    double th, ds;
    trim_vertical(1.54, &th, &ds);
    printf("trim at 1.54 m/s (reduced model): theta %.3f deg, delta_s %.3f deg\n", th / DEG, ds / DEG);
    CHECK_NEAR(s[STH], th, 1e-3, "integrators found the trim pitch");
}

static void test_heading(void)
{
    const double cmds[] = {10.0, 90.0, -170.0};
    for (int i = 0; i < 3; i++) {
        ap_params p;
        ap_params_default(&p);
        double s[NS];
        init_state(s, 1.54, 1, &p);
        p.depth_cmd = 0.0;
        p.heading_cmd = cmds[i] * DEG;
        track k = {cmds[i] * DEG, 1.0 * DEG, 0.0, -1e9, 0.0, 0.0, cmds[i] > 0 ? 1 : -1, 0.0};
        run(&p, s, 60.0, 0.05, cb_heading, &k);
        printf("heading step %+6.1f deg: inside +-1 deg after %5.2f s, overshoot %.2f deg, "
               "max |delta_r| %.2f deg\n", cmds[i], k.last_out, k.over / DEG, k.maxact / DEG);
        CHECK(k.last_out < (fabs(cmds[i]) <= 90.0 ? 12.0 : 18.0), "heading settles (%g s)", k.last_out);
        CHECK(k.over < 2.0 * DEG, "heading overshoot (%g deg)", k.over / DEG);
        /* the integral picked up on the approach unwinds with Kp/Ki = 40 s */
        CHECK_NEAR(ap_wrap_pi(s[SPSI] - cmds[i] * DEG), 0.0, 0.25 * DEG, "heading final");
    }
    /* 350 deg -> 10 deg turns the short way: through north, never past 340 deg to port */
    ap_params p;
    ap_params_default(&p);
    double s[NS];
    init_state(s, 1.54, 1, &p);
    p.depth_cmd = 0.0;
    s[SPSI] = -10.0 * DEG;       /* 350 deg */
    p.heading_cmd = 10.0 * DEG;
    track k = {10.0 * DEG, 1.0 * DEG, 0.0, -1e9, 0.0, 0.0, 1, 1e9};
    run(&p, s, 40.0, 0.05, cb_heading, &k);
    printf("350 -> 10 deg: lowest heading %.2f deg (start -10), settled after %.2f s\n",
           k.psi_min_unwrapped / DEG, k.last_out);
    CHECK(k.psi_min_unwrapped > -10.5 * DEG, "never turns the long way (%g deg)",
          k.psi_min_unwrapped / DEG);
    CHECK_NEAR(s[SPSI], 10.0 * DEG, 0.25 * DEG, "reaches 10 deg through north");
}

static void cb_speed(double t, const double *s, const ap_state *st, void *u)
{
    track *k = u;
    (void)st;
    if (fabs(s[SU] - k->target) > k->band) k->last_out = t;
}

static void test_speed(void)
{
    ap_params p;
    ap_params_default(&p);
    double s[NS];
    init_state(s, 1.0, 0, &p);
    p.depth_cmd = 0.0;
    p.speed_cmd = 1.54;
    track k = {1.54, 0.02 * 1.54, 0, 0, 0, 0, 1, 0};
    run(&p, s, 120.0, 0.05, cb_speed, &k);
    printf("speed 1.0 -> 1.54 m/s: inside 2%% after %.2f s, final %.5f m/s\n", k.last_out, s[SU]);
    CHECK(k.last_out < 30.0, "speed settles within 30 s (%g)", k.last_out);
    CHECK_NEAR(s[SU], 1.54, 2e-3, "speed final value");
    /* with the loop gains at zero the feed-forward alone sets n = U_cmd n0/u_nom; the
       n|n| thrust law against u|u| drag gives u = (n/n0) sqrt(Xprop/-Xuu), and Prestero's
       1.54 m/s is that root (1.5436) rounded, so u comes out 0.23 % high */
    p.gains.speed_kp = 0.0;
    p.gains.speed_ki = 0.0;
    p.speed_cmd = 1.2;
    init_state(s, 1.0, 0, &p);
    run(&p, s, 200.0, 0.05, NULL, NULL);
    CHECK_NEAR(s[SU], 1.2 / 1.54 * sqrt(Xprop / -Xuu), 1e-5, "feed-forward alone: straight-run speed");
}

typedef struct { double mind[AP_MAX_WAYPOINTS]; const ap_waypoints *w; double t_done, zerr; } survey;

static void cb_survey(double t, const double *s, const ap_state *st, void *u)
{
    survey *v = u;
    for (int i = 0; i < v->w->count; i++)
        v->mind[i] = fmin(v->mind[i], hypot(v->w->x[i] - s[SX], v->w->y[i] - s[SY]));
    if (st->out.mission_complete && v->t_done < 0) v->t_done = t;
    if (t > 60.0) v->zerr = fmax(v->zerr, fabs(s[SZ] - st->out.z_cmd));
}

static void test_survey(void)
{
    ap_params p;
    ap_params_default(&p);
    double s[NS];
    init_state(s, 1.54, 1, &p);
    p.mode = AP_MODE_WAYPOINT;
    const double xs[] = {80, 80, 0, 0, 80}, ys[] = {0, 25, 25, 50, 50};
    p.wp.count = 5;
    for (int i = 0; i < 5; i++) { p.wp.x[i] = xs[i]; p.wp.y[i] = ys[i]; p.wp.z[i] = 4.0; }
    char err[128];
    CHECK(ap_params_check(&p, err, sizeof err) == 0, "survey parameters: %s", err);
    survey v = {{0}, &p.wp, -1.0, 0.0};
    for (int i = 0; i < 5; i++) v.mind[i] = 1e9;
    run(&p, s, 600.0, 0.05, cb_survey, &v);
    printf("survey (5 waypoints, 4 m): complete at %.1f s; closest approach", v.t_done);
    for (int i = 0; i < 5; i++) printf(" %.2f", v.mind[i]);
    printf(" m; |z - z_cmd| after 60 s <= %.3f m\n", v.zerr);
    CHECK(v.t_done > 0, "mission completes");
    for (int i = 0; i < 5; i++)
        CHECK(v.mind[i] <= p.los.acceptance_radius, "waypoint %d within radius (%g)", i + 1, v.mind[i]);
    CHECK(v.zerr < 0.1, "depth held during the survey (%g)", v.zerr);
}

int main(void)
{
    test_depth();
    test_heading();
    test_speed();
    test_survey();
    return tu_finish("test_autopilot_closedloop");
}
