/* bench_rhs: cost of one vehicle_derivatives() call for each shipped coefficient set, with
 * REMUS 100's cross-flow integral also switched on (issue 2's target: < 1 us; a hand-written
 * 12-state probe of the same size costs about 0.17 us).
 *
 * Usage: bench_rhs [--quick] [--resources DIR]
 * The state is fixed (trim at 1.54 m/s plus small sway, heave and rates), so every call
 * does the same work; each repetition times a batch of calls and the table shows the median
 * over the repetitions. Exit status 0 unless a set fails to load or a derivative is not
 * finite. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_common.h"
#include "coeffs/coeffset.h"
#include "model/vehicle.h"

#define TARGET_NS 1000.0   /* issue 2: < 1 us per RHS evaluation */
#define PROBE_NS 170.0     /* issue 2: the hand-written 12-state probe */
#define TRIM_SPEED 1.54    /* m/s, REMUS 100 nominal; the NPS set trims there too */
#define MAX_REPS 15

typedef struct {
    const char *label;
    const char *file;      /* in the resources directory */
    int crossflow;         /* -1 keep the set's default, 0 off, 1 on */
    int forces_eval;       /* time vehicle_forces_eval() instead (the FMU's output path) */
} rhs_case;

static const rhs_case cases[] = {
    {"REMUS100 (set default: cross-flow off)", "remus100.xml", -1, 0},
    {"REMUS100 + cross-flow integral (16 pts)", "remus100.xml", 1, 0},
    {"REMUS100 lift/drag fins", "remus100_liftdrag.xml", -1, 0},
    {"REMUS100 lift/drag + cross-flow", "remus100_liftdrag.xml", 1, 0},
    {"NPSAUV2 (cross-flow table on)", "npsauv2.xml", -1, 0},
    {"REMUS100 + cross-flow: vehicle_forces_eval", "remus100.xml", 1, 1},
};

/* Seconds per call, timing `calls` evaluations at the fixed state. */
static double time_batch(const vehicle_params *p, const double x[VEH_NSTATE],
                         const vehicle_inputs *in, long calls, int forces_eval)
{
    double dx[VEH_NSTATE], acc = 0.0;
    vehicle_forces F;
    const double t0 = bench_now();
    if (forces_eval) {
        for (long i = 0; i < calls; i++) {
            vehicle_forces_eval(p, x, in, &F);
            acc += F.nu_dot[0];
        }
    } else {
        for (long i = 0; i < calls; i++) {
            vehicle_derivatives(p, x, in, dx);
            acc += dx[S_U];
        }
    }
    const double t1 = bench_now();
    volatile double sink = acc; /* keeps the calls' results alive */
    (void)sink;
    return (t1 - t0) / (double)calls;
}

/* Loads, prepares and times one case; 0 or -1. */
static int run_case(const rhs_case *c, const char *resdir, int quick)
{
    char path[4096], err[1024];
    snprintf(path, sizeof path, "%s/%s", resdir, c->file);
    coeffset *cs = coeffset_load(path, NULL, err, sizeof err);
    if (!cs) {
        fprintf(stderr, "bench_rhs: %s\n", err);
        return -1;
    }
    vehicle_params *p = malloc(sizeof *p); /* large: keep it off the stack */
    int rc = -1;
    if (!p || coeffset_to_params(cs, p, err, sizeof err) != 0) {
        fprintf(stderr, "bench_rhs: %s: %s\n", c->file, p ? err : "out of memory");
        goto done;
    }
    if (c->crossflow >= 0)
        p->enable[VF_CROSSFLOW] = c->crossflow;
    if (vehicle_prepare(p, err, sizeof err) != 0) {
        fprintf(stderr, "bench_rhs: %s: %s\n", c->file, err);
        goto done;
    }
    double x[VEH_NSTATE], dx[VEH_NSTATE];
    vehicle_inputs in;
    const int trimmed = bench_trim_like_state(p, TRIM_SPEED, x, &in);
    vehicle_derivatives(p, x, &in, dx);
    for (int i = 0; i < VEH_NSTATE; i++)
        if (!isfinite(dx[i])) {
            fprintf(stderr, "bench_rhs: %s: derivative %d is not finite\n", c->label, i);
            goto done;
        }
    /* batch size: about 20 ms per repetition (2 ms in quick mode) */
    long calls = 1000;
    for (;;) {
        const double s = time_batch(p, x, &in, calls, c->forces_eval) * (double)calls;
        if (s > (quick ? 2e-3 : 2e-2) || calls > 100000000L)
            break;
        calls *= 2;
    }
    const int reps = quick ? 3 : MAX_REPS;
    double ns[MAX_REPS];
    for (int r = 0; r < reps; r++)
        ns[r] = 1e9 * time_batch(p, x, &in, calls, c->forces_eval);
    double lo = ns[0], hi = ns[0];
    for (int r = 1; r < reps; r++) {
        lo = fmin(lo, ns[r]);
        hi = fmax(hi, ns[r]);
    }
    const double med = bench_median(ns, (size_t)reps);
    const int cf = p->enable[VF_CROSSFLOW] && p->crossflow.kind != CF_NONE;
    printf("  %-44s %5s %3d %9.1f %7.1f-%-7.1f %8.3f %8.2f %s\n", c->label, cf ? "on" : "off",
           cf ? p->crossflow.ngauss : 0, med, lo, hi, med / TARGET_NS, med / PROBE_NS,
           trimmed ? "" : "(no trim: level flight)");
    rc = 0;
done:
    free(p);
    coeffset_free(cs);
    return rc;
}

int main(int argc, char **argv)
{
    int quick = 0;
    const char *resdir = AUV_RESOURCES_DIR;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--resources") == 0 && i + 1 < argc)
            resdir = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--quick] [--resources DIR]\n", argv[0]);
            return 2;
        }
    }
    printf("bench_rhs: one RHS evaluation (vehicle_derivatives), fixed state near trim at "
           "%.2f m/s%s\n", TRIM_SPEED, quick ? " [quick mode: numbers are not meaningful]" : "");
    if (!bench_optimised_build())
        printf("  WARNING: not an optimised build (configure with -DCMAKE_BUILD_TYPE=Release)\n");
    printf("  %-44s %5s %3s %9s %15s %8s %8s\n", "case", "cflow", "pts", "median ns",
           "min-max ns", "/1000ns", "/170ns");
    int rc = 0;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        if (run_case(&cases[k], resdir, quick) != 0)
            rc = 1;
    printf("  target: < %.0f ns for REMUS100 + cross-flow (ratio column /1000ns < 1 meets); "
           "/170ns compares with the 12-state probe\n", TARGET_NS);
    return rc;
}
