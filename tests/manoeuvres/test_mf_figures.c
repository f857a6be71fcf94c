/* The manoeuvre figures (mf_figures.c) on synthetic runs whose figures are known in closed
 * form: an ideal turning circle (advance = transfer = R, tactical and steady diameter 2R,
 * rate U/R) to port and to starboard from an oblique approach course, a sinusoidal zig-zag
 * (overshoot = amplitude - angle, period 2 pi / w, initial time asin(angle/A)/w), first- and
 * second-order depth steps (rise time T ln 9, settling T ln(step/0.1), overshoot
 * exp(-zeta pi / sqrt(1 - zeta^2))), a survey track with known closest approaches and
 * cross-track error, and a heading hold with known ground velocity. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_csv.h"
#include "mf_figures.h"
#include "testcheck.h"

#define PI 3.14159265358979323846
#define DEG (180.0 / PI)

static int checks;

static void check_near(const mf_figs *F, const char *name, double want, double tol, const char *what)
{
    checks++;
    const mf_fig *f = mf_find(F, name);
    if (!f || !(fabs(f->value - want) <= tol)) {
        tu_failures++;
        printf("FAIL %s: %s = %.9g, expected %.9g +- %g\n", what, name, f ? f->value : NAN, want, tol);
    } else {
        printf("ok   %s: %s = %.9g (expected %.9g +- %g)\n", what, name, f->value, want, tol);
    }
}

static void check(int cond, const char *what)
{
    checks++;
    if (!cond) {
        tu_failures++;
        printf("FAIL %s\n", what);
    } else {
        printf("ok   %s\n", what);
    }
}

/* a run of nrows rows with the given columns, all zero */
static mf_csv *run_new(size_t nrows, const char *names)
{
    mf_csv *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", names);
    char *save = NULL;
    for (char *tok = strtok_r(buf, " ", &save); tok; tok = strtok_r(NULL, " ", &save))
        snprintf(c->names[c->ncols++], MF_MAX_NAME, "%s", tok);
    c->nrows = nrows;
    c->data = calloc(nrows * (size_t)c->ncols, sizeof *c->data);
    if (!c->data) {
        free(c);
        return NULL;
    }
    return c;
}

static void run_free(mf_csv *c)
{
    if (c) {
        mf_csv_free(c);
        free(c);
    }
}

static void put(mf_csv *c, size_t i, const char *name, double v)
{
    const int j = mf_csv_col(c, name);
    if (j < 0) {
        fprintf(stderr, "test: no column %s\n", name);
        exit(2);
    }
    c->data[i * (size_t)c->ncols + (size_t)j] = v;
}

/* ---- turning circle --------------------------------------------------------------------- */
/* Straight at U on course psi0 until te, then an ideal circle of radius R turning at
 * U/R to port (dir -1) or starboard (+1); the rudder steps at te. */
static void turning(double dir, double psi0)
{
    const double U = 1.5, R = 6.0, w = U / R, te = 10.0, dt = 0.01, tend = te + 3.2 * 2 * PI / w;
    const size_t n = (size_t)(tend / dt) + 1;
    mf_csv *c = run_new(n, "time x y z phi psi u v U r delta_r");
    if (!c) { tu_failures++; return; }
    const double ex = cos(psi0), ey = sin(psi0);
    /* towards the turn side: starboard of the course (-sin, cos) for dir +1, port for -1 */
    const double sx = -dir * sin(psi0), sy = dir * cos(psi0);
    for (size_t i = 0; i < n; i++) {
        const double t = (double)i * dt, tau = t - te;
        double x, y, psi, r, dr;
        if (tau < -1e-9) {
            x = U * t * ex;
            y = U * t * ey;
            psi = psi0;
            r = 0.0;
            dr = 0.0;
        } else {
            const double a = w * fmax(tau, 0.0); /* turned angle */
            const double xe = U * te * ex, ye = U * te * ey;
            /* along the approach course R sin a, towards the turn side R (1 - cos a) */
            x = xe + R * sin(a) * ex + R * (1 - cos(a)) * sx;
            y = ye + R * sin(a) * ey + R * (1 - cos(a)) * sy;
            psi = atan2(sin(psi0 + dir * a), cos(psi0 + dir * a)); /* clockwise = starboard */
            r = dir * w;
            dr = -dir * 0.2; /* positive rudder turns to port */
        }
        put(c, i, "time", t);
        put(c, i, "x", x);
        put(c, i, "y", y);
        put(c, i, "z", 10.0);
        put(c, i, "psi", psi);
        put(c, i, "u", U);
        put(c, i, "U", U);
        put(c, i, "r", r);
        put(c, i, "delta_r", dr);
    }
    mf_figs F = {0};
    char what[96];
    snprintf(what, sizeof what, "turning %s from course %.0f deg", dir < 0 ? "to port" : "to starboard",
             psi0 * DEG);
    check(mf_turning(c, te, 1.0, &F) == 0, what);
    /* the sampled track is a polygon inscribed in the circle; interpolation at 90 and 180 deg
       errs by at most R (w dt)^2 / 8 ~ 1e-5 m, the mean radius by R (w dt)^2 / 12 */
    check_near(&F, "turn_direction", dir, 0, what);
    check_near(&F, "advance", R, 1e-3, what);
    check_near(&F, "transfer", R, 1e-3, what);
    check_near(&F, "tactical_diameter", 2 * R, 1e-3, what);
    check_near(&F, "steady_diameter", 2 * R, 1e-3, what);
    check_near(&F, "steady_rate", w * DEG, 1e-3, what);
    check_near(&F, "time_to_90", (PI / 2) / w, dt, what);
    check_near(&F, "time_to_180", PI / w, dt, what);
    check_near(&F, "diameter_consistency", 0.0, 1e-3, what);
    check_near(&F, "circle_roundness", 0.0, 1e-3, what);
    check_near(&F, "speed_loss", 0.0, 1e-9, what);
    check_near(&F, "steady_rate_nondim", 2.0 * 1.0 / (2 * R), 1e-4, what);
    run_free(c);
}

/* ---- zig-zag ---------------------------------------------------------------------------- */
/* The angle deviates as A sin(w tau) in the direction the first deflection drives it; the
 * fin reverses on the first sample past each threshold, as an autopilot does. */
static void zigzag(int vertical)
{
    const double A = 15 / DEG, angle = 10 / DEG, w = 2 * PI / 8.0, te = 5.0, dt = 0.01;
    const double d = 10 / DEG, neutral = vertical ? -0.15 : 0.02, ref = vertical ? -0.04 : 0.3;
    const size_t n = (size_t)((te + 30.0) / dt) + 1;
    mf_csv *c = run_new(n, "time z theta psi U delta_r delta_s");
    if (!c) { tu_failures++; return; }
    double side = 1.0; /* fin neutral + side*d; positive fins drive the angle down */
    int reversals = 0;
    for (size_t i = 0; i < n; i++) {
        const double t = (double)i * dt, tau = t - te;
        const int on = tau > -1e-9; /* the first deflection is at te itself */
        const double e = on ? A * sin(w * fmax(tau, 0.0)) : 0.0;
        /* reversal j is due when e reaches +angle (j odd) or -angle (j even) */
        if (on && ((reversals % 2 == 0 && e >= angle) || (reversals % 2 == 1 && e <= -angle))) {
            side = -side;
            reversals++;
        }
        const double fin = on ? neutral + side * d : neutral;
        const double a = ref - e; /* first deflection positive: the angle goes down */
        put(c, i, "time", t);
        put(c, i, "z", 20.0);
        put(c, i, "U", 1.5);
        put(c, i, vertical ? "theta" : "psi", a);
        put(c, i, vertical ? "psi" : "theta", vertical ? 0.5 : ref * 0.1);
        put(c, i, vertical ? "delta_s" : "delta_r", fin);
        put(c, i, vertical ? "delta_r" : "delta_s", 0.01);
    }
    mf_figs F = {0};
    const char *what = vertical ? "vertical zig-zag" : "horizontal zig-zag";
    check(mf_zigzag(c, vertical, te, angle, &F) == 0, what);
    const double t1 = asin(angle / A) / w;
    check_near(&F, "overshoot_1", (A - angle) * DEG, 1e-3, what);
    check_near(&F, "overshoot_2", (A - angle) * DEG, 1e-3, what);
    check_near(&F, "initial_time", t1, dt + 1e-9, what);
    check_near(&F, "time_to_first_peak", PI / 2 / w, dt, what);
    check_near(&F, "period", 2 * PI / w, dt + 1e-9, what);
    check_near(&F, "first_deflection", d * DEG, 1e-9, what);
    check_near(&F, "second_deflection", -d * DEG, 1e-9, what);
    check_near(&F, "neutral_fin", neutral * DEG, 1e-9, what);
    check_near(&F, "reference_angle", ref * DEG, 1e-9, what);
    check_near(&F, "switch_lag", dt / 2, dt / 2 + 1e-9, what);
    check(mf_find(&F, "switch_lag_min") && mf_find(&F, "switch_lag_min")->value >= 0, "zig-zag: no early reversal");
    run_free(c);
}

/* ---- depth ------------------------------------------------------------------------------ */
static void depth(int second_order)
{
    const double z0 = 5.0, step = 5.0, te = 2.0, dt = 0.005, T = 4.0, zeta = 0.5, wn = 0.5;
    const size_t n = (size_t)((te + 80.0) / dt) + 1;
    mf_csv *c = run_new(n, "time z theta psi");
    if (!c) { tu_failures++; return; }
    for (size_t i = 0; i < n; i++) {
        const double t = (double)i * dt, tau = fmax(0.0, t - te);
        double s;
        if (!second_order) {
            s = 1 - exp(-tau / T);
        } else {
            const double wd = wn * sqrt(1 - zeta * zeta);
            s = 1 - exp(-zeta * wn * tau) * (cos(wd * tau) + zeta / sqrt(1 - zeta * zeta) * sin(wd * tau));
        }
        put(c, i, "time", t);
        put(c, i, "z", z0 + step * s);
        put(c, i, "psi", 0.1);
    }
    mf_figs F = {0};
    const char *what = second_order ? "depth step, second order" : "depth step, first order";
    check(mf_depth(c, te, z0 + step, &F) == 0, what);
    check_near(&F, "depth_step", step, 1e-12, what);
    if (!second_order) {
        check_near(&F, "rise_time", T * log(9.0), 2 * dt, what);
        check_near(&F, "settling_time_0.1m", T * log(step / 0.1), dt, what);
        check_near(&F, "settling_time_2pct", T * log(1 / 0.02), dt, what);
        check_near(&F, "overshoot", 0.0, 1e-12, what);
    } else {
        const double os = exp(-zeta * PI / sqrt(1 - zeta * zeta));
        check_near(&F, "overshoot", step * os, 1e-6, what);
        check_near(&F, "overshoot_pct", 100 * os, 1e-4, what);
        /* first arrival at the target: wd tau = pi - atan(sqrt(1 - zeta^2) / zeta) */
        const double wd = wn * sqrt(1 - zeta * zeta);
        check_near(&F, "time_to_target", (PI - atan(sqrt(1 - zeta * zeta) / zeta)) / wd, dt, what);
        check_near(&F, "heading_deviation", 0.0, 1e-12, what);
    }
    run_free(c);
}

/* ---- survey ----------------------------------------------------------------------------- */
/* Waypoints (100,0), (100,50), (0,50) from a start at the origin: the track runs through
 * the first, flies the second leg 1.5 m outside it (and so passes the second waypoint 1.5 m
 * abeam) and stops 20 m short of the third. */
static void survey(const char *dir)
{
    char wp[4096];
    snprintf(wp, sizeof wp, "%s/synthetic_waypoints.csv", dir);
    FILE *f = fopen(wp, "w");
    if (!f) {
        tu_failures++;
        printf("FAIL cannot write %s\n", wp);
        return;
    }
    fputs("x,y,z\n100,0,4\n100,50,4\n0,50,4\n", f);
    if (fclose(f) != 0) {
        tu_failures++;
        return;
    }
    const double dt = 0.1, U = 1.0;
    /* piecewise: (0,0) -> (101.5,0) -> (101.5,51.5) -> (20,51.5) */
    const double px[] = {0, 101.5, 101.5, 20}, py[] = {0, 0, 51.5, 51.5};
    double len[3], total = 0;
    for (int k = 0; k < 3; k++) {
        len[k] = hypot(px[k + 1] - px[k], py[k + 1] - py[k]);
        total += len[k];
    }
    const size_t n = (size_t)(total / U / dt) + 1;
    mf_csv *c = run_new(n, "time x y z");
    if (!c) { tu_failures++; return; }
    for (size_t i = 0; i < n; i++) {
        double s = (double)i * dt * U;
        int k = 0;
        while (k < 2 && s > len[k]) {
            s -= len[k];
            k++;
        }
        const double fr = fmin(1.0, s / len[k]);
        put(c, i, "time", (double)i * dt);
        put(c, i, "x", px[k] + fr * (px[k + 1] - px[k]));
        put(c, i, "y", py[k] + fr * (py[k + 1] - py[k]));
        put(c, i, "z", 4.0);
    }
    mf_figs F = {0};
    check(mf_survey(c, wp, 5.0, &F) == 0, "survey");
    check_near(&F, "waypoints", 3, 0, "survey");
    check_near(&F, "waypoints_reached", 2, 0, "survey");
    check_near(&F, "wp1_closest", 0.0, 1e-9, "survey");
    check_near(&F, "wp2_closest", 1.5, 1e-9, "survey"); /* abeam on the second leg */
    check_near(&F, "wp3_closest", hypot(20.0, 1.5), 1e-9, "survey");
    /* on the second leg (away from its ends) the track is 1.5 m off, on the first 0 */
    check_near(&F, "cross_track_max", 1.5, 1e-9, "survey");
    check(mf_find(&F, "worst_closest") && !isfinite(mf_find(&F, "worst_closest")->value),
          "survey: a missed waypoint makes worst_closest infinite");
    run_free(c);
}

/* ---- heading hold --------------------------------------------------------------------- */
static void hold(void)
{
    const double dt = 0.05, from = 20.0;
    const size_t n = (size_t)(60.0 / dt) + 1;
    mf_csv *c = run_new(n, "time x y z psi");
    if (!c) { tu_failures++; return; }
    for (size_t i = 0; i < n; i++) {
        const double t = (double)i * dt;
        put(c, i, "time", t);
        put(c, i, "x", 1.54 * t);
        put(c, i, "y", 0.5 * t);
        put(c, i, "z", 10.0 + 0.01 * sin(t));
        /* a 5 deg disturbance decaying with 3 s */
        put(c, i, "psi", 5 / DEG * exp(-t / 3.0));
    }
    mf_figs F = {0};
    check(mf_hold(c, from, 0.0, &F) == 0, "heading hold");
    check_near(&F, "heading_error_max", 5.0, 1e-9, "heading hold");
    check_near(&F, "heading_error_late", 5.0 * exp(-from / 3.0), 1e-6, "heading hold");
    check_near(&F, "ground_north", 1.54, 1e-9, "heading hold");
    check_near(&F, "ground_east", 0.5, 1e-9, "heading hold");
    run_free(c);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fputs("usage: test_mf_figures WORKDIR\n", stderr);
        return 2;
    }
    turning(-1.0, 0.0);
    turning(+1.0, 0.0);
    turning(-1.0, 1.0);
    turning(+1.0, -2.5);
    zigzag(0);
    zigzag(1);
    depth(0);
    depth(1);
    survey(argv[1]);
    hold();
    printf("test_mf_figures: %d checks\n", checks);
    return tu_finish("manoeuvre.figures_synthetic");
}
