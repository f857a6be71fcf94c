/* Manoeuvre figures (see mf_figures.h). Every figure is computed from the recorded motion
 * alone: the autopilot's own outputs are used only to name the waypoint being tracked. */
#include "mf_figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (180.0 / PI)
#define FIN_CHANGE 1e-3 /* rad: a fin command change that marks the execute */

void mf_add(mf_figs *F, const char *name, double value, const char *unit, const char *desc)
{
    if (F->n >= MF_MAX_FIGS)
        return;
    mf_fig *f = &F->f[F->n++];
    snprintf(f->name, sizeof f->name, "%s", name);
    f->value = value;
    snprintf(f->unit, sizeof f->unit, "%s", unit);
    snprintf(f->desc, sizeof f->desc, "%s", desc);
}

const mf_fig *mf_find(const mf_figs *F, const char *name)
{
    for (int i = 0; i < F->n; i++)
        if (strcmp(F->f[i].name, name) == 0)
            return &F->f[i];
    return NULL;
}

static double wrap(double a)
{
    return atan2(sin(a), cos(a));
}

/* A bundle of columns; every pointer is owned. */
typedef struct {
    size_t n;
    double *t, *x, *y, *z, *phi, *theta, *psi, *u, *v, *U, *r, *q, *dr, *ds, *nprop;
} cols;

static void cols_free(cols *k)
{
    double **p[] = {&k->t, &k->x, &k->y, &k->z, &k->phi, &k->theta, &k->psi, &k->u, &k->v,
                    &k->U, &k->r, &k->q, &k->dr, &k->ds, &k->nprop};
    for (size_t i = 0; i < sizeof p / sizeof p[0]; i++) {
        free(*p[i]);
        *p[i] = NULL;
    }
}

/* Loads the named columns; a fin or propeller command falls back to the vehicle's
 * actual position output (a single-FMU run records no inputs). -1 if one is missing. */
static int cols_load(const mf_csv *c, cols *k, const char *need)
{
    memset(k, 0, sizeof *k);
    k->n = c->nrows;
    struct { const char *name, *alt; double **dst; } map[] = {
        {"time", NULL, &k->t}, {"x", NULL, &k->x}, {"y", NULL, &k->y}, {"z", NULL, &k->z},
        {"phi", NULL, &k->phi}, {"theta", NULL, &k->theta}, {"psi", NULL, &k->psi},
        {"u", NULL, &k->u}, {"v", NULL, &k->v}, {"U", NULL, &k->U}, {"r", NULL, &k->r},
        {"q", NULL, &k->q}, {"delta_r", "delta_r_actual", &k->dr},
        {"delta_s", "delta_s_actual", &k->ds}, {"n", "n_actual", &k->nprop}};
    char buf[512];
    snprintf(buf, sizeof buf, "%s", need);
    char *save = NULL;
    for (char *tok = strtok_r(buf, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
        size_t i = 0;
        while (i < sizeof map / sizeof map[0] && strcmp(map[i].name, tok) != 0)
            i++;
        if (i == sizeof map / sizeof map[0]) {
            fprintf(stderr, "manoeuvre: internal: unknown column %s\n", tok);
            cols_free(k);
            return -1;
        }
        const char *use = map[i].alt && mf_csv_col(c, tok) < 0 ? map[i].alt : tok;
        if (!(*map[i].dst = mf_csv_need(c, use))) {
            cols_free(k);
            return -1;
        }
    }
    return 0;
}

/* First index with t >= T (rounding slack), or n. */
static size_t index_at(const double *t, size_t n, double T)
{
    size_t i = 0;
    while (i < n && t[i] < T - 1e-9 * fmax(1.0, fabs(T)))
        i++;
    return i;
}

/* The execute row: the first row at or after T whose fin differs from the last row before
 * T. n if the fin never changes. */
static size_t execute_index(const double *t, const double *fin, size_t n, double T)
{
    const size_t i0 = index_at(t, n, T);
    if (i0 >= n)
        return n;
    const double before = fin[i0 > 0 ? i0 - 1 : 0];
    for (size_t i = i0; i < n; i++)
        if (fabs(fin[i] - before) > FIN_CHANGE)
            return i;
    return n;
}

/* Time at which sg*a first reaches level (rising through it) in [i0, n), linearly
 * interpolated; NAN if never. */
static double crossing_sg(const double *t, const double *a, double sg, size_t i0, size_t n,
                          double level)
{
    for (size_t i = i0; i < n; i++) {
        if (sg * a[i] >= level) {
            if (i == i0)
                return t[i];
            const double f = (level - sg * a[i - 1]) / (sg * a[i] - sg * a[i - 1]);
            return t[i - 1] + f * (t[i] - t[i - 1]);
        }
    }
    return NAN;
}

static double crossing(const double *t, const double *a, size_t i0, size_t n, double level)
{
    return crossing_sg(t, a, 1.0, i0, n, level);
}

/* Linear interpolation of series s at the time tc inside [t[i0], t[n-1]]. */
static double at_time(const double *t, const double *s, size_t i0, size_t n, double tc)
{
    for (size_t i = i0 + 1; i < n; i++) {
        if (t[i] >= tc) {
            const double f = (tc - t[i - 1]) / (t[i] - t[i - 1]);
            return s[i - 1] + f * (s[i] - s[i - 1]);
        }
    }
    return s[n - 1];
}

/* ---- turning circle ------------------------------------------------------------------ */

int mf_turning(const mf_csv *c, double execute, double length, mf_figs *F)
{
    cols k;
    if (cols_load(c, &k, "time x y z phi psi u v U r delta_r") != 0)
        return -1;
    int rc = -1;
    const size_t n = k.n;
    double *turn = malloc(n * sizeof *turn);
    if (!turn)
        goto out;
    const size_t ie = execute_index(k.t, k.dr, n, execute);
    if (ie + 2 >= n) {
        fprintf(stderr, "manoeuvre: turning: no rudder execute found at or after t = %g s\n",
                execute);
        goto out;
    }
    /* unwrapped heading change since execute; the turn's sign from its end */
    double acc = 0.0;
    for (size_t i = 0; i < n; i++)
        turn[i] = 0.0;
    for (size_t i = ie + 1; i < n; i++) {
        acc += wrap(k.psi[i] - k.psi[i - 1]);
        turn[i] = acc;
    }
    const double dir = acc < 0.0 ? -1.0 : 1.0; /* -1: to port */
    for (size_t i = ie; i < n; i++)
        turn[i] *= dir;                          /* now the turned angle, increasing */
    const double total = turn[n - 1];
    if (total < 1.5 * 2 * PI) {
        fprintf(stderr, "manoeuvre: turning: the run turns %.0f deg after execute; 540 deg are "
                "needed for the steady figures\n", total * DEG);
        goto out;
    }
    const double psi0 = k.psi[ie], x0 = k.x[ie], y0 = k.y[ie], t0 = k.t[ie];
    const double ex = cos(psi0), ey = sin(psi0);           /* approach course */
    /* unit vector towards the turn side: starboard (-sin, cos), port (sin, -cos) */
    const double tx = dir > 0 ? -sin(psi0) : sin(psi0);
    const double ty = dir > 0 ? cos(psi0) : -cos(psi0);
    const double t90 = crossing(k.t, turn, ie, n, PI / 2), t180 = crossing(k.t, turn, ie, n, PI);
    const double x90 = at_time(k.t, k.x, ie, n, t90), y90 = at_time(k.t, k.y, ie, n, t90);
    const double x180 = at_time(k.t, k.x, ie, n, t180), y180 = at_time(k.t, k.y, ie, n, t180);
    const double advance = (x90 - x0) * ex + (y90 - y0) * ey;
    const double transfer = (x90 - x0) * tx + (y90 - y0) * ty;
    const double tactical = (x180 - x0) * tx + (y180 - y0) * ty;
    /* steady: the last full turn. Uniform sampling of a steady circle is uniform in arc,
       so the time mean of the positions is the centre. */
    const double ts = crossing(k.t, turn, ie, n, total - 2 * PI);
    const size_t is = index_at(k.t, n, ts);
    double cx = 0, cy = 0, Um = 0, rm = 0, phim = 0, beta = 0;
    size_t m = 0;
    for (size_t i = is; i < n; i++, m++) {
        cx += k.x[i];
        cy += k.y[i];
        Um += k.U[i];
        rm += k.r[i];
        phim += k.phi[i];
        beta += atan2(k.v[i], k.u[i]);
    }
    cx /= (double)m; cy /= (double)m; Um /= (double)m; rm /= (double)m; phim /= (double)m;
    beta /= (double)m;
    double rad = 0, rmin = 1e300, rmax = 0;
    for (size_t i = is; i < n; i++) {
        const double d = hypot(k.x[i] - cx, k.y[i] - cy);
        rad += d;
        rmin = fmin(rmin, d);
        rmax = fmax(rmax, d);
    }
    rad /= (double)m;
    double zdev = 0.0;
    for (size_t i = ie; i < n; i++)
        zdev = fmax(zdev, fabs(k.z[i] - k.z[ie]));
    const double period = k.t[n - 1] - ts;
    mf_add(F, "execute_time", t0, "s", "time of the rudder execute (first changed rudder command)");
    mf_add(F, "approach_speed", k.U[ie], "m/s", "speed through the water at execute");
    mf_add(F, "rudder", k.dr[n - 1] * DEG, "deg", "rudder angle held in the turn (command)");
    mf_add(F, "turn_direction", dir, "", "-1 = to port, +1 = to starboard");
    mf_add(F, "advance", advance, "m", "advance: along the approach course from execute to 90 deg heading change");
    mf_add(F, "transfer", transfer, "m", "transfer: towards the turn side at 90 deg heading change");
    mf_add(F, "tactical_diameter", tactical, "m", "tactical diameter: towards the turn side at 180 deg heading change");
    mf_add(F, "time_to_90", t90 - t0, "s", "time from execute to 90 deg heading change");
    mf_add(F, "time_to_180", t180 - t0, "s", "time from execute to 180 deg heading change");
    mf_add(F, "steady_diameter", 2 * rad, "m", "steady turning diameter: twice the mean distance from the centre of the last full turn");
    const double omega = 2 * PI / period; /* heading rate of the steady turn */
    mf_add(F, "tactical_to_steady", tactical / (2 * rad), "", "tactical diameter / steady diameter");
    mf_add(F, "steady_diameter_kinematic", 2 * Um / omega, "m", "2 U / (heading rate) over the last full turn (consistency of track, speed and heading)");
    mf_add(F, "diameter_consistency", (2 * Um / omega) / (2 * rad) - 1.0, "", "steady_diameter_kinematic / steady_diameter - 1 (0 for a steady level turn in calm water)");
    mf_add(F, "circle_roundness", (rmax - rmin) / rad, "", "(max - min)/mean distance from the centre over the last turn (0 = circle)");
    mf_add(F, "steady_rate", 360.0 / period, "deg/s", "steady turning rate: 360 deg / time of the last full turn");
    mf_add(F, "steady_yaw_rate_r", fabs(rm) * DEG, "deg/s", "mean body yaw rate |r| over the last full turn (r = heading rate x cos(roll) in a level turn)");
    mf_add(F, "steady_period", period, "s", "time of the last full 360 deg turn");
    mf_add(F, "steady_speed", Um, "m/s", "speed through the water in the steady turn");
    mf_add(F, "speed_loss", 100.0 * (1.0 - Um / k.U[ie]), "%", "speed loss: 1 - U_steady/U_approach");
    mf_add(F, "drift_angle", beta * DEG, "deg", "steady drift angle atan2(v, u), body axes (positive: velocity to starboard)");
    mf_add(F, "steady_roll", phim * DEG, "deg", "steady roll angle in the turn (positive: starboard down)");
    mf_add(F, "depth_deviation", zdev, "m", "largest depth change from execute to the end");
    mf_add(F, "x_90", x90, "m", "north position at 90 deg heading change (for plots)");
    mf_add(F, "y_90", y90, "m", "east position at 90 deg heading change");
    mf_add(F, "x_180", x180, "m", "north position at 180 deg heading change");
    mf_add(F, "y_180", y180, "m", "east position at 180 deg heading change");
    mf_add(F, "centre_x", cx, "m", "north position of the centre of the last full turn");
    mf_add(F, "centre_y", cy, "m", "east position of the centre of the last full turn");
    if (length > 0.0) {
        mf_add(F, "advance_L", advance / length, "L", "advance / vehicle length");
        mf_add(F, "tactical_diameter_L", tactical / length, "L", "tactical diameter / vehicle length");
        mf_add(F, "steady_diameter_L", 2 * rad / length, "L", "steady diameter / vehicle length");
        mf_add(F, "steady_rate_nondim", omega * length / Um, "", "r' = (heading rate) L / U = 2 L / D in the steady turn");
    }
    rc = 0;
out:
    free(turn);
    cols_free(&k);
    return rc;
}

/* ---- zig-zag ------------------------------------------------------------------------- */

#define MAX_REV 64

int mf_zigzag(const mf_csv *c, int vertical, double execute, double angle, mf_figs *F)
{
    cols k;
    if (cols_load(c, &k, "time z theta psi U delta_r delta_s") != 0)
        return -1;
    int rc = -1;
    const size_t n = k.n;
    const double *a = vertical ? k.theta : k.psi, *fin = vertical ? k.ds : k.dr;
    const char *what = vertical ? "pitch" : "heading", *fname = vertical ? "stern plane" : "rudder";
    const size_t ie = execute_index(k.t, fin, n, execute);
    if (ie + 2 >= n || ie == 0) {
        fprintf(stderr, "manoeuvre: zig-zag: no %s execute at or after t = %g s\n", fname, execute);
        goto out;
    }
    const double neutral = fin[ie - 1], ref = a[ie], t0 = k.t[ie];
    const double s1 = fin[ie] > neutral ? 1.0 : -1.0; /* side of the first deflection */
    /* normalized deviation: positive the way the first deflection drives the angle
       (positive fins drive heading and pitch down) */
    double *e = malloc(n * sizeof *e);
    if (!e)
        goto out;
    for (size_t i = 0; i < n; i++)
        e[i] = -s1 * wrap(a[i] - ref);
    double trev[MAX_REV], tcross[MAX_REV];
    size_t irev[MAX_REV];
    int nrev = 0;
    double side = s1;
    size_t from = ie;
    for (size_t i = ie + 1; i < n && nrev < MAX_REV; i++) {
        const double d = fin[i] - neutral;
        if (fabs(d) > FIN_CHANGE && (d > 0 ? 1.0 : -1.0) != side) {
            side = -side;
            /* reversal j (1-based) is due when e reaches +angle (j odd) or -angle (j even) */
            const double sg = nrev % 2 == 0 ? 1.0 : -1.0;
            tcross[nrev] = crossing_sg(k.t, e, sg, from, n, angle);
            trev[nrev] = k.t[i];
            irev[nrev] = i;
            nrev++;
            from = i;
        }
    }
    if (nrev < 3) {
        fprintf(stderr, "manoeuvre: zig-zag: only %d %s reversals after execute (3 needed)\n", nrev,
                fname);
        free(e);
        goto out;
    }
    /* peaks between reversals */
    double peak1 = -1e300, peak2 = 1e300, tpeak1 = 0;
    for (size_t i = irev[0]; i < irev[1]; i++)
        if (e[i] > peak1) { peak1 = e[i]; tpeak1 = k.t[i]; }
    for (size_t i = irev[1]; i < irev[2]; i++)
        peak2 = fmin(peak2, e[i]);
    /* a reversal before the angle reaches the threshold shows as a negative lag */
    double lag = -1e300, lagmin = 1e300;
    for (int j = 0; j < nrev; j++) {
        const double l = isfinite(tcross[j]) ? trev[j] - tcross[j] : -INFINITY;
        lag = fmax(lag, l);
        lagmin = fmin(lagmin, l);
    }
    /* the excursions after execute: heading and depth, whichever plane the zig-zag is in */
    double psimax = 0.0, zmax = 0.0, speed_end = k.U[n - 1];
    for (size_t i = ie; i < n; i++) {
        psimax = fmax(psimax, fabs(wrap(k.psi[i] - k.psi[ie])));
        zmax = fmax(zmax, fabs(k.z[i] - k.z[ie]));
    }
    const double other = vertical ? psimax : zmax; /* the plane the autopilot holds */
    char d1[200];
    mf_add(F, "execute_time", t0, "s", "time of the first fin execute");
    snprintf(d1, sizeof d1, "%s at execute (neutral of the zig-zag)", fname);
    mf_add(F, "neutral_fin", neutral * DEG, "deg", d1);
    snprintf(d1, sizeof d1, "%s at execute (reference of the zig-zag angle)", what);
    mf_add(F, "reference_angle", ref * DEG, "deg", d1);
    mf_add(F, "first_deflection", (fin[ie] - neutral) * DEG, "deg", "first fin command minus neutral (after clamping)");
    mf_add(F, "second_deflection", (fin[irev[0]] - neutral) * DEG, "deg", "fin after the first reversal minus neutral (after clamping)");
    snprintf(d1, sizeof d1, "first overshoot angle: largest %s change beyond the zig-zag angle after the first reversal", what);
    mf_add(F, "overshoot_1", (peak1 - angle) * DEG, "deg", d1);
    mf_add(F, "overshoot_2", (-peak2 - angle) * DEG, "deg", "second overshoot angle (after the second reversal, other side)");
    snprintf(d1, sizeof d1, "initial turning time: execute to the first reversal (%s change = zig-zag angle)", what);
    mf_add(F, "initial_time", trev[0] - t0, "s", d1);
    mf_add(F, "time_to_first_peak", tpeak1 - t0, "s", "execute to the first overshoot peak");
    mf_add(F, "period", trev[2] - trev[0], "s", "zig-zag period: first to third reversal");
    mf_add(F, "reversals", nrev, "", "fin reversals in the run");
    mf_add(F, "switch_lag", lag, "s", "largest delay from the angle reaching the threshold to the fin reversal");
    mf_add(F, "switch_lag_min", lagmin, "s", "smallest such delay (negative: a reversal before the threshold)");
    mf_add(F, vertical ? "heading_deviation" : "depth_deviation", vertical ? other * DEG : other,
           vertical ? "deg" : "m", vertical ? "largest heading change after execute (held by the autopilot)"
                                            : "largest depth change after execute (held by the autopilot)");
    if (vertical)
        mf_add(F, "depth_excursion", zmax, "m", "largest depth change after execute");
    mf_add(F, "end_speed", speed_end, "m/s", "speed through the water at the end");
    free(e);
    rc = 0;
out:
    cols_free(&k);
    return rc;
}

/* ---- depth change -------------------------------------------------------------------- */

int mf_depth(const mf_csv *c, double execute, double target, mf_figs *F)
{
    cols k;
    if (cols_load(c, &k, "time z theta psi") != 0)
        return -1;
    int rc = -1;
    const size_t n = k.n, ie = index_at(k.t, n, execute);
    double *s = malloc(n * sizeof *s);
    if (!s || ie + 2 >= n)
        goto out;
    const double z0 = k.z[ie], step = target - z0, sg = step >= 0 ? 1.0 : -1.0;
    if (fabs(step) < 1e-6) {
        fprintf(stderr, "manoeuvre: depth: no depth change commanded\n");
        goto out;
    }
    for (size_t i = 0; i < n; i++)
        s[i] = (k.z[i] - z0) / step; /* 0 -> 1 */
    const double t10 = crossing(k.t, s, ie, n, 0.1), t90 = crossing(k.t, s, ie, n, 0.9);
    const double t100 = crossing(k.t, s, ie, n, 1.0);
    double over = 0.0, thmax = 0.0, psidev = 0.0, t_band = k.t[ie], t_band2 = k.t[ie];
    for (size_t i = ie; i < n; i++) {
        over = fmax(over, sg * (k.z[i] - target));
        thmax = fmax(thmax, fabs(k.theta[i] - k.theta[ie]));
        psidev = fmax(psidev, fabs(wrap(k.psi[i] - k.psi[ie])));
        if (fabs(k.z[i] - target) > 0.1)
            t_band = k.t[i];
        if (fabs(k.z[i] - target) > 0.02 * fabs(step))
            t_band2 = k.t[i];
    }
    if (t_band >= k.t[n - 1] || t_band2 >= k.t[n - 1]) {
        fprintf(stderr, "manoeuvre: depth: the depth has not settled by the end of the run\n");
        goto out;
    }
    mf_add(F, "depth_step", step, "m", "commanded depth change (target - depth at execute)");
    mf_add(F, "rise_time", t90 - t10, "s", "rise time: 10 % to 90 % of the step");
    mf_add(F, "time_to_target", t100 - k.t[ie], "s", "execute to the first arrival at the target depth");
    mf_add(F, "overshoot", over, "m", "largest depth beyond the target");
    mf_add(F, "overshoot_pct", 100.0 * over / fabs(step), "%", "overshoot / step");
    mf_add(F, "settling_time_0.1m", t_band - k.t[ie], "s", "settling time to +-0.1 m (the autopilot's promise band)");
    mf_add(F, "settling_time_2pct", t_band2 - k.t[ie], "s", "settling time to +-2 % of the step");
    mf_add(F, "final_error", k.z[n - 1] - target, "m", "depth - target at the end");
    mf_add(F, "max_pitch_change", thmax * DEG, "deg", "largest pitch change from execute");
    mf_add(F, "heading_deviation", psidev * DEG, "deg", "largest heading change (held by the autopilot)");
    rc = 0;
out:
    free(s);
    cols_free(&k);
    return rc;
}

/* ---- survey -------------------------------------------------------------------------- */

#define MAX_WP 64

static int read_waypoints(const char *path, double wx[MAX_WP], double wy[MAX_WP],
                          double wz[MAX_WP])
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "manoeuvre: cannot open %s\n", path);
        return -1;
    }
    char line[512];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        double a, b, cz;
        if (line[0] == '#')
            continue;
        if (sscanf(line, "%lf,%lf,%lf", &a, &b, &cz) == 3) {
            if (n == MAX_WP) {
                fclose(f);
                fprintf(stderr, "manoeuvre: %s: more than %d waypoints\n", path, MAX_WP);
                return -1;
            }
            wx[n] = a; wy[n] = b; wz[n] = cz;
            n++;
        }
    }
    fclose(f);
    if (n == 0)
        fprintf(stderr, "manoeuvre: %s: no waypoints\n", path);
    return n > 0 ? n : -1;
}

int mf_survey(const mf_csv *c, const char *wp_file, double radius, mf_figs *F)
{
    double wx[MAX_WP], wy[MAX_WP], wz[MAX_WP];
    const int nw = read_waypoints(wp_file, wx, wy, wz);
    if (nw < 0)
        return -1;
    cols k;
    if (cols_load(c, &k, "time x y z") != 0)
        return -1;
    const size_t n = k.n;
    /* pass 1: when each waypoint came within the radius, in order */
    size_t hit[MAX_WP];
    int reached = 0;
    size_t from = 0;
    for (int w = 0; w < nw; w++) {
        hit[w] = n;
        for (size_t i = from; i < n && hit[w] == n; i++)
            if (hypot(k.x[i] - wx[w], k.y[i] - wy[w]) <= radius)
                hit[w] = i;
        if (hit[w] == n)
            break;
        reached++;
        from = hit[w];
    }
    /* pass 2: closest approach to waypoint w while it was the one to reach or had just
       been reached (from reaching w-1 to reaching w+1), and the errors along the legs */
    double worst = 0.0, xte_max = 0.0, xte_sq = 0.0, zerr_max = 0.0;
    size_t xte_n = 0;
    for (int w = 0; w < nw; w++) {
        const size_t a = w == 0 ? 0 : (w - 1 < reached ? hit[w - 1] : n);
        const size_t b = w + 1 < reached ? hit[w + 1] : n;
        double best = INFINITY;
        for (size_t i = a; i < b && i < n; i++)
            best = fmin(best, hypot(k.x[i] - wx[w], k.y[i] - wy[w]));
        char name[48], desc[200];
        snprintf(name, sizeof name, "wp%d_closest", w + 1);
        snprintf(desc, sizeof desc, "closest horizontal approach to waypoint %d (%.0f, %.0f) m", w + 1, wx[w], wy[w]);
        mf_add(F, name, best, "m", desc);
        snprintf(name, sizeof name, "wp%d_time", w + 1);
        snprintf(desc, sizeof desc, "time waypoint %d came within the %.1f m radius (NaN: never)", w + 1, radius);
        mf_add(F, name, w < reached ? k.t[hit[w]] : NAN, "s", desc);
        worst = fmax(worst, w < reached ? best : INFINITY);
        if (w >= reached)
            continue;
        /* the leg into w: from the previous waypoint (the start for the first), on the part
           more than one radius from both ends */
        const double px = w ? wx[w - 1] : k.x[0], py = w ? wy[w - 1] : k.y[0];
        const double lx = wx[w] - px, ly = wy[w] - py, L = hypot(lx, ly);
        for (size_t i = a; i <= hit[w] && L > 0; i++) {
            const double sx = k.x[i] - px, sy = k.y[i] - py;
            const double along = (sx * lx + sy * ly) / L;
            if (along > radius && along < L - radius) {
                const double e = (sx * ly - sy * lx) / L;
                xte_max = fmax(xte_max, fabs(e));
                xte_sq += e * e;
                xte_n++;
            }
            if (along > radius)
                zerr_max = fmax(zerr_max, fabs(k.z[i] - wz[w]));
        }
    }
    mf_add(F, "waypoints", nw, "", "waypoints in the survey");
    mf_add(F, "waypoints_reached", reached, "", "waypoints reached in order within the radius");
    mf_add(F, "worst_closest", worst, "m", "largest closest approach over the waypoints");
    mf_add(F, "mission_time", reached == nw ? k.t[hit[nw - 1]] : NAN, "s", "time the last waypoint was reached");
    mf_add(F, "cross_track_max", xte_max, "m", "largest distance from the leg (leg ends excluded by one radius)");
    mf_add(F, "cross_track_rms", xte_n ? sqrt(xte_sq / (double)xte_n) : NAN, "m", "rms distance from the leg on the same parts");
    mf_add(F, "depth_error_max", zerr_max, "m", "largest depth error on the legs (after the first radius)");
    cols_free(&k);
    return 0;
}

/* ---- steady straight run and heading hold -------------------------------------------- */

int mf_steady(const mf_csv *c, double from, mf_figs *F)
{
    cols k;
    if (cols_load(c, &k, "time z phi theta u U delta_r delta_s n") != 0)
        return -1;
    const size_t n = k.n, i0 = index_at(k.t, n, from);
    if (i0 + 2 >= n) {
        fprintf(stderr, "manoeuvre: steady: the run ends before t = %g s\n", from);
        cols_free(&k);
        return -1;
    }
    double s[8] = {0}, lo[8], hi[8];
    const double *v[8] = {k.U, k.u, k.phi, k.theta, k.nprop, k.ds, k.dr, k.z};
    for (int j = 0; j < 8; j++) {
        lo[j] = 1e300;
        hi[j] = -1e300;
    }
    for (size_t i = i0; i < n; i++)
        for (int j = 0; j < 8; j++) {
            s[j] += v[j][i];
            lo[j] = fmin(lo[j], v[j][i]);
            hi[j] = fmax(hi[j], v[j][i]);
        }
    const double m = (double)(n - i0);
    mf_add(F, "U", s[0] / m, "m/s", "mean speed through the water");
    mf_add(F, "u", s[1] / m, "m/s", "mean surge velocity");
    mf_add(F, "phi", s[2] / m * DEG, "deg", "mean roll angle");
    mf_add(F, "theta", s[3] / m * DEG, "deg", "mean pitch angle");
    mf_add(F, "n", s[4] / m * 60.0, "rpm", "mean propeller speed");
    mf_add(F, "delta_s", s[5] / m * DEG, "deg", "mean stern plane");
    mf_add(F, "delta_r", s[6] / m * DEG, "deg", "mean rudder");
    mf_add(F, "U_spread", hi[0] - lo[0], "m/s", "max - min of U in the window (steadiness)");
    mf_add(F, "phi_spread", (hi[2] - lo[2]) * DEG, "deg", "max - min of roll in the window");
    mf_add(F, "z_spread", hi[7] - lo[7], "m", "max - min of depth in the window");
    cols_free(&k);
    return 0;
}

int mf_hold(const mf_csv *c, double from, double heading_cmd, mf_figs *F)
{
    cols k;
    if (cols_load(c, &k, "time x y z psi") != 0)
        return -1;
    const size_t n = k.n, i0 = index_at(k.t, n, from);
    if (i0 + 2 >= n) {
        fprintf(stderr, "manoeuvre: hold: the run ends before t = %g s\n", from);
        cols_free(&k);
        return -1;
    }
    double all = 0.0, late = 0.0, zdev = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double e = fabs(wrap(k.psi[i] - heading_cmd));
        all = fmax(all, e);
        if (i >= i0)
            late = fmax(late, e);
        zdev = fmax(zdev, fabs(k.z[i] - k.z[0]));
    }
    const double dt = k.t[n - 1] - k.t[i0];
    mf_add(F, "heading_error_max", all * DEG, "deg", "largest |heading - command| over the run");
    mf_add(F, "heading_error_late", late * DEG, "deg", "largest |heading - command| after the settling window");
    mf_add(F, "ground_north", (k.x[n - 1] - k.x[i0]) / dt, "m/s", "mean north ground velocity after the window");
    mf_add(F, "ground_east", (k.y[n - 1] - k.y[i0]) / dt, "m/s", "mean east ground velocity after the window");
    mf_add(F, "depth_deviation", zdev, "m", "largest depth change over the run");
    cols_free(&k);
    return 0;
}
