/* fmurun --me against fmurun (co-simulation) on the REMUS 100 FMU: the same manoeuvre
 * (trimmed run, rudder step of 10 deg at t = 5 s through an input file with an event,
 * lagged fin actuators) integrated by fmurun's RK4 at steps h and h/2 and by the FMU's
 * CVODE (rtol 1e-10). The RK4 result at h/2 must agree with co-simulation within its own
 * error estimate from step halving (Richardson: |x_h - x_h/2| / 15, doubled for
 * margin) plus CVODE's tolerance, the error must fall by about 16 when the step is halved,
 * and explicit Euler by about 2. The call log shows event mode at the input jump. Usage
 * errors: --integrator without --me, --me on an FMU without Model Exchange.
 *
 *   me_check FMURUN REMUS100.fmu OSCILLATOR_FMU WORKDIR */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "check_util.h"

static const char *fmurun, *fmu, *osc, *work;

static int run(const char *args)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s %s", fmurun, args);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#define MAXC 256
#define MAXR 8192
typedef struct {
    int ncol, nrow;
    char names[MAXC][64];
    double *v; /* nrow x ncol */
} table;

static int load(const char *path, table *t)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    static char line[1 << 16];
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return -1;
    }
    for (char *tok = strtok(line, ",\r\n"); tok && t->ncol < MAXC; tok = strtok(NULL, ",\r\n"))
        snprintf(t->names[t->ncol++], 64, "%s", tok);
    t->v = calloc((size_t)MAXR * (size_t)t->ncol, sizeof *t->v);
    while (t->v && t->nrow < MAXR && fgets(line, sizeof line, f)) {
        char *p = line;
        for (int c = 0; c < t->ncol; c++) {
            t->v[t->nrow * t->ncol + c] = strtod(p, &p);
            if (*p == ',') p++;
        }
        t->nrow++;
    }
    fclose(f);
    return t->v ? 0 : -1;
}

/* Frees what load() allocated for the tables given. */
static void unload(table *t, int n)
{
    for (int k = 0; k < n; k++) {
        free(t[k].v);
        t[k].v = NULL;
    }
}

static int col(const table *t, const char *name)
{
    for (int c = 0; c < t->ncol; c++)
        if (strcmp(t->names[c], name) == 0) return c;
    return -1;
}

/* Value of column c at time tt (rows are on the grid; exact match of the time column). */
static double at(const table *t, int c, double tt)
{
    for (int r = 0; r < t->nrow; r++)
        if (fabs(t->v[r * t->ncol] - tt) < 1e-9) return t->v[r * t->ncol + c];
    return NAN;
}

static const char *const COLS[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
                                   "delta_r_actual", "U"};
#define NCOLS (sizeof COLS / sizeof COLS[0])

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: me_check FMURUN REMUS100.fmu OSCILLATOR_FMU WORKDIR\n");
        return 2;
    }
    fmurun = argv[1];
    fmu = argv[2];
    osc = argv[3];
    work = argv[4];
    cu_make_dirs(work);
    char path[4096], args[8192];
    snprintf(path, sizeof path, "%s/rudder_step.csv", work);
    FILE *f = fopen(path, "w");
    CHECK(f != NULL, "write %s", path);
    if (!f) return 1;
    fprintf(f, "time,delta_r [deg]\n0,0\n5,0\n5,10\n20,10\n");
    fclose(f);
    const char *common = "--stop 20 --set trim_speed=1.54 --set fin_time_constant=0.1";
    snprintf(args, sizeof args, "%s --step 0.04 --set rtol=1e-10 --set atol=1e-12 --input %s --output %s/cs.csv %s",
             common, path, work, fmu);
    CHECK(run(args) == 0, "CS run");
    const double steps[3] = {0.04, 0.02, 0.01};
    for (int k = 0; k < 3; k++) {
        snprintf(args, sizeof args, "--me %s --step %g --input %s --output %s/me_%d.csv %s%s", common, steps[k],
                 path, work, k, fmu, k == 2 ? " --log-fmi-calls > /dev/null 2> " : "");
        if (k == 2) {
            char tail[4200];
            snprintf(tail, sizeof tail, "%s/me_calls.log", work);
            strncat(args, tail, sizeof args - strlen(args) - 1);
        }
        CHECK(run(args) == 0, "ME run with step %g", steps[k]);
    }
    for (int k = 0; k < 2; k++) {
        snprintf(args, sizeof args, "--me --integrator euler %s --step %g --input %s --output %s/eu_%d.csv %s", common,
                 k ? 0.005 : 0.01, path, work, k, fmu);
        CHECK(run(args) == 0, "Euler run %d", k);
    }
    table cs, me[3], eu[2];
    char p2[4200];
    snprintf(p2, sizeof p2, "%s/cs.csv", work);
    CHECK(load(p2, &cs) == 0 && cs.nrow == 501, "CS table (%d rows)", cs.nrow);
    for (int k = 0; k < 3; k++) {
        snprintf(p2, sizeof p2, "%s/me_%d.csv", work, k);
        CHECK(load(p2, &me[k]) == 0 && me[k].nrow == (int)lround(20 / steps[k]) + 1, "ME table %d", k);
    }
    for (int k = 0; k < 2; k++) {
        snprintf(p2, sizeof p2, "%s/eu_%d.csv", work, k);
        CHECK(load(p2, &eu[k]) == 0, "Euler table %d", k);
    }
    if (tu_failures) {
        unload(&cs, 1);
        unload(me, 3);
        unload(eu, 2);
        return 1;
    }
    double worst = 0.0, ratio_min = 1e300, ratio_max = 0.0, eratio_min = 1e300, eratio_max = 0.0;
    for (size_t j = 0; j < NCOLS; j++) {
        const int c = col(&cs, COLS[j]);
        CHECK(c >= 0 && col(&me[2], COLS[j]) == c && col(&eu[1], COLS[j]) == c, "column %s", COLS[j]);
        if (c < 0) continue;
        double e0 = 0, e1 = 0, e2 = 0, est = 0, scale = 0, f0 = 0, f1 = 0;
        for (int r = 0; r < cs.nrow; r++) {
            const double t = cs.v[r * cs.ncol], ref = cs.v[r * cs.ncol + c];
            const double a = at(&me[0], c, t), b = at(&me[1], c, t), d = at(&me[2], c, t);
            e0 = fmax(e0, fabs(a - ref));
            e1 = fmax(e1, fabs(b - ref));
            e2 = fmax(e2, fabs(d - ref));
            est = fmax(est, fabs(b - d) / 15.0); /* Richardson: the error of the h/2 run */
            scale = fmax(scale, fabs(ref));
            if (fmod(t + 1e-9, 0.04) < 1e-6) {
                f0 = fmax(f0, fabs(at(&eu[0], c, t) - ref));
                f1 = fmax(f1, fabs(at(&eu[1], c, t) - ref));
            }
        }
        const double floor_ = 1e-8 * fmax(scale, 1.0); /* CVODE at rtol 1e-10 */
        CHECK(e2 <= 2.0 * est + floor_, "%s: ME (h=0.01) vs CS %.3g, RK4 error estimate %.3g", COLS[j], e2, est);
        worst = fmax(worst, e2 / fmax(scale, 1.0));
        if (e1 > 100 * floor_) {
            ratio_min = fmin(ratio_min, e0 / e1);
            ratio_max = fmax(ratio_max, e0 / e1);
        }
        if (f1 > 100 * floor_) {
            eratio_min = fmin(eratio_min, f0 / f1);
            eratio_max = fmax(eratio_max, f0 / f1);
        }
    }
    CHECK(ratio_min > 10 && ratio_max < 24, "RK4 error ratio on halving %.1f..%.1f (4th order: 16)", ratio_min,
          ratio_max);
    /* first order: 2, approached from above while h is not small against the 0.1 s fin lag */
    CHECK(eratio_min > 1.6 && eratio_max < 3.6, "Euler error ratio on halving %.2f..%.2f (1st order: 2)",
          eratio_min, eratio_max);
    printf("ME RK4 h=0.01 vs CS: largest difference %.2e relative to max(|value|,1); RK4 halving ratio %.1f..%.1f; "
           "Euler %.2f..%.2f\n", worst, ratio_min, ratio_max, eratio_min, eratio_max);
    /* the call log: event mode at the input jump, states re-read only when changed */
    snprintf(p2, sizeof p2, "%s/me_calls.log", work);
    f = fopen(p2, "r");
    CHECK(f != NULL, "call log");
    int n_event = 0, n_completed = 0, n_inst = 0;
    static char line[1 << 16];
    while (f && fgets(line, sizeof line, f)) {
        n_event += strncmp(line, "fmi2EnterEventMode(", 19) == 0;
        n_completed += strncmp(line, "fmi2CompletedIntegratorStep(", 28) == 0;
        n_inst += strstr(line, "fmuType=fmi2ModelExchange") != NULL;
    }
    if (f) fclose(f);
    CHECK(n_inst == 1 && n_event == 1 && n_completed == 2000,
          "one ME instance (%d), one event (the input jump, %d), 2000 completed steps (%d)", n_inst, n_event,
          n_completed);
    /* usage */
    snprintf(args, sizeof args, "--integrator euler %s > /dev/null 2>&1", fmu);
    CHECK(run(args) == 2, "--integrator without --me");
    snprintf(args, sizeof args, "--me %s > /dev/null 2>&1", osc);
    CHECK(run(args) == 2, "--me on an FMU without Model Exchange");
    snprintf(args, sizeof args, "--interface xx %s > /dev/null 2>&1", fmu);
    CHECK(run(args) == 2, "--interface xx");
    unload(&cs, 1);
    unload(me, 3);
    unload(eu, 2);
    if (tu_failures) fprintf(stderr, "harness.me_remus: %d check(s) failed\n", tu_failures);
    else printf("harness.me_remus: all checks passed\n");
    return tu_failures ? 1 : 0;
}
