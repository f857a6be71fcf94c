/* Checks the physics of a vehicle run written by fmurun (CSV with a header of variable names).
 * Every expectation comes from physics or published numbers given on the command line, never
 * from a previous run of the code:
 *   steady CSV SPEED             a trimmed run stays in its steady state: constant velocities
 *                                and depth, horizontal ground speed = SPEED
 *   speed CSV COLUMN VALUE TOL   the last value of COLUMN is VALUE within TOL
 *   mirror A.csv B.csv TOL       B is A mirrored in the vertical x-z plane (y, v, p, r, phi,
 *                                psi change sign; x, z, u, w, q, theta do not)
 *   circle CSV T_FROM SIGN       after T_FROM the plan-view track is a closed circle: constant
 *                                yaw rate of sign SIGN (-1 = to port), and the position one
 *                                turning period later coincides with the position now
 *   settle CSV COLUMN T_FROM TARGET TOL   after T_FROM, COLUMN stays within TOL of TARGET */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testcheck.h"

#define MAX_COLS 256
#define MAX_NAME 64

typedef struct {
    int ncols;
    char names[MAX_COLS][MAX_NAME];
    size_t nrows;
    double *data; /* nrows x ncols */
} run_csv;

/* Records a failed check (testcheck.h's counter) and returns 1 for the caller's flags. */
static int fail(const char *msg, double a, double b)
{
    tu_failures++;
    fprintf(stderr, "scenario_check: %s (%.12g vs %.12g)\n", msg, a, b);
    return 1;
}

/* Reads a CSV with a header line of names and numeric rows. */
static int csv_read(const char *path, run_csv *c)
{
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "scenario_check: cannot open %s\n", path);
        return -1;
    }
    char *line = NULL;
    size_t cap = 0;
    if (getline(&line, &cap, f) < 0) {
        fprintf(stderr, "scenario_check: %s is empty\n", path);
        fclose(f);
        free(line);
        return -1;
    }
    for (char *tok = strtok(line, ",\r\n"); tok && c->ncols < MAX_COLS; tok = strtok(NULL, ",\r\n"))
        snprintf(c->names[c->ncols++], MAX_NAME, "%s", tok);
    size_t rcap = 0;
    while (getline(&line, &cap, f) > 0) {
        if (c->nrows == rcap) {
            rcap = rcap ? 2 * rcap : 1024;
            double *d = realloc(c->data, rcap * (size_t)c->ncols * sizeof *d);
            if (!d) break;
            c->data = d;
        }
        char *p = line;
        for (int j = 0; j < c->ncols; j++) {
            char *end;
            c->data[c->nrows * (size_t)c->ncols + (size_t)j] = strtod(p, &end);
            p = (*end == ',') ? end + 1 : end;
        }
        c->nrows++;
    }
    free(line);
    fclose(f);
    if (c->nrows < 2) {
        fprintf(stderr, "scenario_check: %s has fewer than two rows\n", path);
        return -1;
    }
    return 0;
}

static int col(const run_csv *c, const char *name)
{
    for (int j = 0; j < c->ncols; j++)
        if (strcmp(c->names[j], name) == 0) return j;
    fprintf(stderr, "scenario_check: no column %s\n", name);
    exit(2);
}

static double at(const run_csv *c, size_t i, int j) { return c->data[i * (size_t)c->ncols + (size_t)j]; }

static double wrap_pi(double a) { return atan2(sin(a), cos(a)); }

/* Linear interpolation of column j at time t. */
static double interp(const run_csv *c, int j, double t)
{
    for (size_t i = 1; i < c->nrows; i++) {
        double t0 = at(c, i - 1, 0), t1 = at(c, i, 0);
        if (t <= t1) return at(c, i - 1, j) + (at(c, i, j) - at(c, i - 1, j)) * (t - t0) / (t1 - t0);
    }
    return at(c, c->nrows - 1, j);
}

static int check_steady(const run_csv *c, double speed)
{
    static const char *const still[] = {"z", "phi", "theta", "u", "v", "w", "p", "q", "r"};
    int bad = 0;
    for (size_t k = 0; k < sizeof still / sizeof still[0]; k++) {
        int j = col(c, still[k]);
        for (size_t i = 1; i < c->nrows; i++)
            if (fabs(at(c, i, j) - at(c, 0, j)) > 1e-6) {
                bad |= fail(still[k], at(c, i, j), at(c, 0, j));
                break;
            }
    }
    const int jx = col(c, "x"), jy = col(c, "y");
    const size_t last = c->nrows - 1;
    const double t = at(c, last, 0) - at(c, 0, 0);
    const double dist = hypot(at(c, last, jx) - at(c, 0, jx), at(c, last, jy) - at(c, 0, jy));
    if (fabs(dist / t - speed) > 1e-6 * speed) bad |= fail("ground speed", dist / t, speed);
    return bad;
}

static int check_mirror(const run_csv *a, const run_csv *b, double tol)
{
    static const char *const same[] = {"x", "z", "u", "w", "q", "theta"};
    static const char *const flip[] = {"y", "v", "p", "r", "phi", "psi"};
    if (a->nrows != b->nrows) return fail("row counts differ", (double)a->nrows, (double)b->nrows);
    int bad = 0;
    for (int pass = 0; pass < 2; pass++)
        for (size_t k = 0; k < 6; k++) {
            const char *name = pass ? flip[k] : same[k];
            int ja = col(a, name), jb = col(b, name);
            for (size_t i = 0; i < a->nrows; i++) {
                double va = at(a, i, ja), vb = pass ? -at(b, i, jb) : at(b, i, jb);
                double d = strcmp(name, "psi") == 0 ? wrap_pi(va - vb) : va - vb;
                if (fabs(d) > tol) {
                    fprintf(stderr, "at t = %g: ", at(a, i, 0));
                    bad |= fail(name, va, vb);
                    break;
                }
            }
        }
    return bad;
}

static int check_circle(const run_csv *c, double t_from, double sign)
{
    const int jp = col(c, "p"), jq = col(c, "q"), jr = col(c, "r"), jx = col(c, "x"),
              jy = col(c, "y");
    double rmin = 1e300, rmax = -1e300, rsum = 0.0, wsum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < c->nrows; i++) {
        if (at(c, i, 0) < t_from) continue;
        double r = at(c, i, jr);
        rmin = fmin(rmin, r);
        rmax = fmax(rmax, r);
        rsum += r;
        /* constant body rates: the body turns about a fixed axis at |omega| */
        wsum += sqrt(at(c, i, jp) * at(c, i, jp) + at(c, i, jq) * at(c, i, jq) + r * r);
        n++;
    }
    if (n < 2) return fail("no rows after T_FROM", (double)n, 2.0);
    const double rmean = rsum / (double)n;
    int bad = 0;
    if (!(rmean * sign > 0.0)) bad |= fail("turn direction (mean yaw rate)", rmean, sign);
    if (rmax - rmin > 1e-3 * fabs(rmean)) bad |= fail("yaw rate not steady (spread)", rmax - rmin, fabs(rmean));
    const double period = 2.0 * 3.14159265358979323846 / (wsum / (double)n);
    const double t0 = t_from, t1 = t_from + period;
    if (t1 > at(c, c->nrows - 1, 0)) return fail("run shorter than one turning period after T_FROM", t1, at(c, c->nrows - 1, 0));
    /* radius from the track itself: half the largest chord over one period */
    double diam = 0.0;
    for (size_t i = 0; i < c->nrows; i++) {
        double t = at(c, i, 0);
        if (t < t0 || t > t1) continue;
        diam = fmax(diam, hypot(at(c, i, jx) - interp(c, jx, t0), at(c, i, jy) - interp(c, jy, t0)));
    }
    const double gap = hypot(interp(c, jx, t1) - interp(c, jx, t0), interp(c, jy, t1) - interp(c, jy, t0));
    if (!(gap < 1e-3 * diam)) bad |= fail("circle does not close (gap vs diameter)", gap, diam);
    printf("circle: yaw rate %.6g rad/s, period %.4g s, diameter %.4g m, closing gap %.3g m\n",
           rmean, period, diam, gap);
    return bad;
}

static int check_settle(const run_csv *c, const char *name, double t_from, double target, double tol)
{
    const int j = col(c, name);
    for (size_t i = 0; i < c->nrows; i++)
        if (at(c, i, 0) >= t_from && fabs(at(c, i, j) - target) > tol) {
            fprintf(stderr, "at t = %g: ", at(c, i, 0));
            return fail(name, at(c, i, j), target);
        }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: scenario_check steady|speed|mirror|circle|settle ...\n");
        return 2;
    }
    run_csv a, b;
    if (csv_read(argv[2], &a)) return 2;
    /* every failed check goes through fail(), which counts it */
    if (strcmp(argv[1], "steady") == 0 && argc == 4) {
        check_steady(&a, atof(argv[3]));
    } else if (strcmp(argv[1], "speed") == 0 && argc == 6) {
        double v = at(&a, a.nrows - 1, col(&a, argv[3]));
        if (fabs(v - atof(argv[4])) > atof(argv[5])) fail(argv[3], v, atof(argv[4]));
    } else if (strcmp(argv[1], "mirror") == 0 && argc == 5) {
        if (csv_read(argv[3], &b)) return 2;
        check_mirror(&a, &b, atof(argv[4]));
        free(b.data);
    } else if (strcmp(argv[1], "circle") == 0 && argc == 5) {
        check_circle(&a, atof(argv[3]), atof(argv[4]));
    } else if (strcmp(argv[1], "settle") == 0 && argc == 7) {
        check_settle(&a, argv[3], atof(argv[4]), atof(argv[5]), atof(argv[6]));
    } else {
        fprintf(stderr, "scenario_check: bad arguments for %s\n", argv[1]);
        return 2;
    }
    free(a.data);
    printf("scenario_check %s %s\n", argv[1], argv[2]);
    return tu_finish("scenario_check");
}
