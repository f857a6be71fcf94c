/* harness_check TEST FMURUN FMUDIR WORKDIR: one harness.* ctest case. Runs the fmurun
 * binary as a user would (fork/exec, stdout and stderr captured, a private TMPDIR that
 * must be empty again afterwards) and checks its exit status, its messages and the
 * numbers in its CSV against closed-form solutions of the test FMU's oscillator, never
 * against numbers fmurun printed. Hostile zips are crafted here at run time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "check_util.h"
#include "zipwrite.h"

#define PI 3.14159265358979323846

static const char *g_fmurun, *g_fmudir, *g_work; /* set once in main, read-only after */
static char *work_path(const char *name) { return cu_path(g_work, name); }

/* ---- running fmurun ---- */

/* Runs fmurun with args; path_env, if not NULL, replaces PATH. */
static cu_result run_env(const char *path_env, const char *const *args)
{
    const cu_fmurun how = {g_fmurun, g_work, path_env, 0};
    return cu_run(&how, args);
}

#define RUN(...) run_env(NULL, (const char *const[]){__VA_ARGS__, NULL})

/* Starts fmurun, sends SIGINT after delay_ms, and collects it like run_env. */
static cu_result run_interrupted(int delay_ms, const char *const *args)
{
    const cu_fmurun how = {g_fmurun, g_work, NULL, delay_ms};
    return cu_run(&how, args);
}

/* ---- reading the result CSV (plain: our outputs need no quoting here) ---- */

typedef struct csv {
    size_t ncols, nrows;
    char **names;
    char ***cells;
} csv;

static void csv_free(csv *c)
{
    for (size_t i = 0; i < c->ncols; i++) free(c->names[i]);
    free(c->names);
    for (size_t r = 0; r < c->nrows; r++) {
        for (size_t i = 0; i < c->ncols; i++) free(c->cells[r][i]);
        free(c->cells[r]);
    }
    free(c->cells);
    memset(c, 0, sizeof *c);
}

static size_t split(char *line, char **out, size_t max)
{
    size_t n = 0;
    for (char *save = NULL, *tok = strtok_r(line, ",", &save); tok && n < max; tok = strtok_r(NULL, ",", &save))
        out[n++] = tok;
    return n;
}

static int csv_read(const char *path, csv *c)
{
    memset(c, 0, sizeof *c);
    char *text = cu_read_text(path, NULL);
    if (!text) return -1;
    char *save = NULL;
    char *fields[256];
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        size_t n = split(line, fields, 256);
        if (!c->names) {
            c->ncols = n;
            c->names = calloc(n, sizeof *c->names);
            for (size_t i = 0; i < n; i++) c->names[i] = strdup(fields[i]);
            continue;
        }
        if (n != c->ncols) {
            free(text);
            return -1;
        }
        c->cells = realloc(c->cells, (c->nrows + 1) * sizeof *c->cells);
        c->cells[c->nrows] = calloc(n, sizeof(char *));
        for (size_t i = 0; i < n; i++) c->cells[c->nrows][i] = strdup(fields[i]);
        c->nrows++;
    }
    free(text);
    return c->names ? 0 : -1;
}

static int csv_col(const csv *c, const char *name)
{
    for (size_t i = 0; i < c->ncols; i++)
        if (strcmp(c->names[i], name) == 0) return (int)i;
    return -1;
}

static double csv_num(const csv *c, size_t row, const char *name)
{
    int k = csv_col(c, name);
    if (k < 0 || row >= c->nrows) return NAN;
    return strtod(c->cells[row][k], NULL);
}

static const char *csv_str(const csv *c, size_t row, const char *name)
{
    int k = csv_col(c, name);
    return k < 0 || row >= c->nrows ? "" : c->cells[row][k];
}

/* ---- closed forms of the oscillator x'' + 2 zeta w x' + w^2 x = F/m ---- */

/* Undamped, F = F0 + F1 t: particular a + c t plus the free oscillation. */
static double x_undamped(double t, double w, double m, double x0, double v0, double F0, double F1)
{
    double a = F0 / (m * w * w), c = F1 / (m * w * w);
    return a + c * t + (x0 - a) * cos(w * t) + (v0 - c) / w * sin(w * t);
}

/* Damped, F = 0: under-damped (zeta < 1) or critically damped (zeta == 1). */
static double x_damped(double t, double w, double zeta, double x0, double v0)
{
    if (zeta == 1.0) return exp(-w * t) * (x0 + (v0 + w * x0) * t);
    double wd = w * sqrt(1.0 - zeta * zeta);
    return exp(-zeta * w * t) * (x0 * cos(wd * t) + (v0 + zeta * w * x0) / wd * sin(wd * t));
}

static char *fmu(const char *id) { return cu_fmu_path(g_fmudir, id); }

/* ---- tests: command line ---- */

static void t_cli_help(void)
{
    cu_result r = RUN("--help");
    CHECK(r.code == 0, "--help exit %d", r.code);
    CHECK(strstr(r.out, "--system") && strstr(r.out, "--log-fmi-calls") && strstr(r.out, "Exit status"),
          "--help text incomplete");
    cu_free_result(&r);
    r = RUN("--version");
    CHECK(r.code == 0 && strncmp(r.out, "fmurun ", 7) == 0, "--version: exit %d, '%s'", r.code, r.out);
    cu_free_result(&r);
}

static void t_cli_usage_errors(void)
{
    char *f = fmu("Oscillator");
    cu_expect_fail(RUN(f, "--step", "-1"), 2, "must be > 0");
    cu_expect_fail(RUN(f, "--start", "2", "--stop", "1"), 2, "before the start time");
    cu_expect_fail(RUN(f, "--step", "abc"), 2, "not a finite number");
    cu_expect_fail(RUN(f, "--bogus"), 2, "unknown option");
    cu_expect_fail(RUN(f, "--output"), 2, "needs a value");
    cu_expect_fail(RUN("--stop", "1"), 2, "no FMU given");
    cu_expect_fail(RUN(f, f), 2, "exactly one FMU");
    cu_expect_fail(RUN(f, "--output-vars", "x,nosuch"), 2, "no variable 'nosuch'");
    cu_expect_fail(RUN(f, "--plot", "x.png"), 2, "--plot needs --output");
    char *missing = work_path("does-not-exist.fmu");
    cu_expect_fail(RUN(missing), 3, "cannot open");
    free(missing);
    free(f);
}

/* --system runs SSP systems (tested by system_check.c); a missing file is refused. */
static void t_system_missing_file(void)
{
    cu_expect_fail(RUN("--system", "plant.ssd"), 3, "cannot open 'plant.ssd'");
}

/* Communication points are exactly start + k*step (and stop at the end): the FMU checks
 * each currentCommunicationPoint against its own time, and reports its time as time_out. */
static void t_timing_exact(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    static const struct { const char *start, *stop, *step; double t0, h, tend; size_t rows; } cases[] = {
        {"0", "10", "0.1", 0.0, 0.1, 10.0, 101},
        {"1", "2", "0.1", 1.0, 0.1, 2.0, 11},
        {"0", "1.05", "0.1", 0.0, 0.1, 1.05, 12}, /* last step shorter: ends at stop */
        {"0", "3", "0.003", 0.0, 0.003, 3.0, 1001},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        cu_result r = RUN(f, "--start", cases[c].start, "--stop", cases[c].stop, "--step", cases[c].step,
                           "--output", o, "--output-vars", "time_out,steps");
        CHECK(r.code == 0, "exit %d", r.code);
        cu_free_result(&r);
        csv d;
        CHECK(csv_read(o, &d) == 0, "cannot read %s", o);
        CHECK(d.nrows == cases[c].rows, "case %zu: %zu rows, expected %zu", c, d.nrows, cases[c].rows);
        size_t bad = 0, badfmu = 0;
        for (size_t k = 0; k < d.nrows; k++) {
            double t = csv_num(&d, k, "time");
            double want = k + 1 == cases[c].rows ? cases[c].tend : cases[c].t0 + (double)k * cases[c].h;
            if (t != want) bad++;
            if (csv_num(&d, k, "time_out") != t) badfmu++;
            if (csv_num(&d, k, "steps") != (double)k) badfmu++;
        }
        CHECK(bad == 0, "case %zu: %zu times differ from start + k*step", c, bad);
        CHECK(badfmu == 0, "case %zu: %zu rows where the FMU's time or step count disagree", c, badfmu);
        csv_free(&d);
    }
    /* The test can fail: summing the step drifts away from k*step. */
    double acc = 0.0;
    int drift = 0;
    for (int k = 1; k <= 100; k++) {
        acc += 0.1;
        drift += acc != (double)k * 0.1;
    }
    CHECK(drift > 0, "the accumulated sum never drifted: the timing test would not notice accumulation");
    free(f);
    free(o);
}

static void t_default_experiment(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    cu_result r = RUN(f, "--output", o, "--log-fmi-calls");
    CHECK(r.code == 0, "exit %d", r.code);
    CHECK(strstr(r.err, "toleranceDefined=fmi2True, tolerance=9.9999999999999995e-07, startTime=0, "
                        "stopTimeDefined=fmi2True, stopTime=2)"),
          "fmi2SetupExperiment does not carry the DefaultExperiment (tolerance 1e-6, stop 2)");
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    CHECK(d.nrows == 201, "%zu rows, expected 201 (stop 2, stepSize 0.01)", d.nrows);
    CHECK(csv_num(&d, d.nrows - 1, "time") == 2.0, "last time %.17g", csv_num(&d, d.nrows - 1, "time"));
    CHECK(csv_num(&d, 1, "time") == 0.01, "second time %.17g", csv_num(&d, 1, "time"));
    csv_free(&d);
    free(f);
    free(o);
}

static double max_err_x(const csv *d, double (*exact)(double, const double *), const double *p)
{
    double worst = 0.0;
    for (size_t k = 0; k < d->nrows; k++) {
        double e = fabs(csv_num(d, k, "x") - exact(csv_num(d, k, "time"), p));
        if (!(e <= worst)) worst = e; /* NaN propagates */
    }
    return worst;
}

static double ex_undamped(double t, const double *p) { return x_undamped(t, p[0], p[1], p[2], p[3], p[4], p[5]); }
static double ex_damped(double t, const double *p) { return x_damped(t, p[0], p[1], p[2], p[3]); }

static void t_free_response(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    cu_result r = RUN(f, "--stop", "10", "--step", "0.01", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    const double p1[] = {2.0, 1.0, 1.0, 0.0, 0.0, 0.0};
    double e = max_err_x(&d, ex_undamped, p1);
    fprintf(stderr, "free response x=cos(2t): max |error| %.3g over %zu rows\n", e, d.nrows);
    CHECK(d.nrows == 1001 && e < 1e-12, "rows %zu, error %.3g", d.nrows, e);
    csv_free(&d);
    r = RUN(f, "--stop", "10", "--step", "0.05", "--set", "x=0.5", "--set", "v=1", "--set", "w0=3", "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    CHECK(csv_read(o, &d) == 0, "no csv");
    const double p2[] = {3.0, 1.0, 0.5, 1.0, 0.0, 0.0};
    e = max_err_x(&d, ex_undamped, p2);
    fprintf(stderr, "x0=0.5 v0=1 w0=3: max |error| %.3g\n", e);
    CHECK(e < 1e-12, "error %.3g", e);
    csv_free(&d);
    free(f);
    free(o);
}

static void t_damped_response(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    static const char *zetas[] = {"0.1", "1"};
    for (int i = 0; i < 2; i++) {
        char zset[32];
        snprintf(zset, sizeof zset, "zeta=%s", zetas[i]);
        cu_result r = RUN(f, "--stop", "10", "--step", "0.1", "--set", "damped=true", "--set", zset, "--output", o);
        CHECK(r.code == 0, "exit %d", r.code);
        cu_free_result(&r);
        csv d;
        CHECK(csv_read(o, &d) == 0, "no csv");
        const double p[] = {2.0, strtod(zetas[i], NULL), 1.0, 0.0};
        double e = max_err_x(&d, ex_damped, p);
        fprintf(stderr, "damped zeta=%s: max |error| %.3g; x(10)=%.6g\n", zetas[i], e, csv_num(&d, d.nrows - 1, "x"));
        CHECK(e < 1e-12, "zeta %s: error %.3g", zetas[i], e);
        CHECK(csv_num(&d, 0, "damped_out") == 1.0, "damped_out is not 1");
        csv_free(&d);
    }
    free(f);
    free(o);
}

/* A linear input F(t) = 0.5 + 2t given as two CSV rows: the harness interpolates it and
 * passes dF/dt with fmi2SetRealInputDerivatives, so the FMU's exact step reproduces the
 * analytic forced response (a zero-order hold would be off by ~1e-2). */
static void t_input_ramp(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv"), *in = work_path("ramp.csv");
    cu_write_text(in, "time,F\n0,0.5\n10,20.5\n");
    cu_result r = RUN(f, "--stop", "10", "--step", "0.1", "--input", in, "--output", o, "--log-fmi-calls");
    CHECK(r.code == 0, "exit %d", r.code);
    CHECK(strstr(r.err, "fmi2SetRealInputDerivatives(vr=[2], nvr=1, order=[1], value=[2]) -> fmi2OK"),
          "no input derivative dF/dt = 2 was passed");
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    const double p[] = {2.0, 1.0, 1.0, 0.0, 0.5, 2.0};
    double e = max_err_x(&d, ex_undamped, p), ef = 0.0;
    for (size_t k = 0; k < d.nrows; k++) {
        double t = csv_num(&d, k, "time");
        ef = fmax(ef, fabs(csv_num(&d, k, "F_out") - (0.5 + 2.0 * t)));
    }
    fprintf(stderr, "forced response to F=0.5+2t: max |x error| %.3g, max |F error| %.3g, rows %zu\n", e, ef, d.nrows);
    CHECK(d.nrows == 101, "rows %zu", d.nrows);
    CHECK(e < 1e-10, "x error %.3g", e);
    CHECK(ef < 1e-12, "F error %.3g", ef);
    csv_free(&d);
    free(f);
    free(o);
    free(in);
}

/* Interpolation, holding and events from the CSV, read back through F_out and count_out
 * at each communication point (expected values worked out by hand from the rows). */
static void t_input_events(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv"), *in = work_path("events.csv");
    cu_write_text(in,
               "time,F,count\n"
               "0,0,0\n"
               "0.25,1,0\n"
               "0.5,1,3\n"
               "0.5,5,7\n"
               "0.75,5,7\n"
               "0.75,5,9\n"
               "1,3,9\n");
    cu_result r = RUN(f, "--stop", "1.2", "--step", "0.1", "--input", in, "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    static const double F[] = {0, 0.4, 0.8, 1, 1, 5, 5, 5, 4.6, 3.8, 3, 3, 3};
    static const int count[] = {0, 0, 0, 0, 0, 7, 7, 7, 9, 9, 9, 9, 9};
    CHECK(d.nrows == 13, "rows %zu", d.nrows);
    for (size_t k = 0; k < d.nrows && k < 13; k++) {
        double Fk = csv_num(&d, k, "F_out"), ck = csv_num(&d, k, "count_out");
        CHECK(fabs(Fk - F[k]) < 1e-12, "t=%s: F %.17g, expected %g", csv_str(&d, k, "time"), Fk, F[k]);
        CHECK(ck == count[k], "t=%s: count %g, expected %d", csv_str(&d, k, "time"), ck, count[k]);
    }
    csv_free(&d);
    /* malformed input files: the file, and what the error must say */
    static const char *const bad_inputs[][2] = {
        {"time,F\n0,1\n-1,2\n", "times must not decrease"},
        {"time,x\n0,1\n", "column 'x' is not an input"},
        {"time,nosuch\n0,1\n", "not a variable of the model"},
        {"time,F\n0,abc\n", "is not a finite number"},
        {"time,F,count\n0,1\n", "2 fields, the header has 3"},
        {"time,F\n", "no data rows"},
    };
    for (size_t k = 0; k < sizeof bad_inputs / sizeof bad_inputs[0]; k++) {
        cu_write_text(in, bad_inputs[k][0]);
        cu_expect_fail(RUN(f, "--input", in), 3, bad_inputs[k][1]);
    }
    free(f);
    free(o);
    free(in);
}

static void t_set_display_units(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    cu_result r = RUN(f, "--stop", "0.1", "--step", "0.1", "--set", "angle=90deg", "--set", "speed=1500rpm",
                       "--set", "temp=20degC", "--set", "x=0.25 m", "--set", "label=hello world", "--set", "damped=1",
                       "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    double a = csv_num(&d, 0, "angle_out"), s = csv_num(&d, 0, "speed_out"), T = csv_num(&d, 0, "temp_out");
    fprintf(stderr, "90deg -> %.17g rad, 1500rpm -> %.17g 1/s, 20degC -> %.17g K\n", a, s, T);
    CHECK(fabs(a - PI / 2) <= 2e-16 * PI, "angle %.17g, expected pi/2", a);
    CHECK(s == 25.0, "speed %.17g, expected 25 (1500 rpm = 25 rev/s)", s);
    CHECK(fabs(T - 293.15) < 1e-12, "temp %.17g, expected 293.15", T);
    CHECK(csv_num(&d, 0, "x") == 0.25, "x0 %.17g", csv_num(&d, 0, "x"));
    CHECK(strcmp(csv_str(&d, 0, "label_out"), "hello world") == 0, "label '%s'", csv_str(&d, 0, "label_out"));
    CHECK(csv_num(&d, 0, "damped_out") == 1.0, "damped_out");
    csv_free(&d);
    /* the same values in SI units give the same result */
    r = RUN(f, "--stop", "0.1", "--step", "0.1", "--set", "angle=1.5707963267948966 rad", "--set", "speed=25",
            "--output", o);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    CHECK(csv_read(o, &d) == 0, "no csv");
    CHECK(csv_num(&d, 0, "angle_out") == 1.5707963267948966 && csv_num(&d, 0, "speed_out") == 25.0, "SI values");
    csv_free(&d);
    free(f);
    free(o);
}

static void t_set_errors(void)
{
    char *f = fmu("Oscillator"), *in = work_path("in.csv");
    cu_expect_fail(RUN(f, "--set", "angle=90rpm"), 2, "'rpm' is neither that unit nor one of its display units");
    cu_expect_fail(RUN(f, "--set", "zeta=3deg"), 2, "has no unit");
    cu_expect_fail(RUN(f, "--set", "nosuch=1"), 2, "no variable 'nosuch'");
    cu_expect_fail(RUN(f, "--set", "angle_out=1"), 2, "cannot be set");
    cu_expect_fail(RUN(f, "--set", "damped=maybe"), 2, "is not a Boolean");
    cu_expect_fail(RUN(f, "--set", "count=1.5"), 2, "is not an Integer");
    cu_expect_fail(RUN(f, "--set", "w0"), 2, "expected NAME=VALUE");
    cu_expect_fail(RUN(f, "--set", "w0=1", "--set", "w0=2"), 2, "set twice");
    cu_write_text(in, "time,F\n0,1\n");
    cu_expect_fail(RUN(f, "--set", "F=2", "--input", in), 2, "both by --set and by the input file");
    /* the FMU itself refuses w0 = 0 when leaving initialization */
    cu_expect_fail(RUN(f, "--set", "w0=0"), 1, "fmi2ExitInitializationMode returned fmi2Error");
    free(f);
    free(in);
}

static void t_discard(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    cu_result r = RUN(f, "--stop", "1", "--step", "0.1", "--set", "discard_at=0.35", "--output", o);
    CHECK(r.code == 1, "exit %d, expected 1", r.code);
    CHECK(strstr(r.err, "[Oscillator] Discard logStatusWarning: "), "the FMU's message is not logged as [instance] status category: message");
    CHECK(strstr(r.err, "returned fmi2Discard; last successful time 0.34999999999999998"), "no Discard report");
    CHECK(strstr(r.err, "rows up to t=0.34999999999999998"), "no note on the rows written");
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    CHECK(d.nrows == 5, "%zu rows, expected 5 (0, 0.1, 0.2, 0.3 and the last good time 0.35)", d.nrows);
    double tl = csv_num(&d, d.nrows - 1, "time");
    CHECK(tl == 0.35, "last row at %.17g", tl);
    double e = fabs(csv_num(&d, d.nrows - 1, "x") - cos(2.0 * 0.35));
    CHECK(e < 1e-12, "x at the last good time off by %.3g", e);
    csv_free(&d);
    free(f);
    free(o);
}

static void t_log_fmi_calls(void)
{
    char *f = fmu("Oscillator");
    cu_result r = RUN(f, "--stop", "0.2", "--step", "0.1", "--set", "w0=3", "--log-fmi-calls", "--output", "-");
    CHECK(r.code == 0, "exit %d", r.code);
    static const char *const want[] = {
        "fmi2Instantiate(instanceName=\"Oscillator\", fmuType=fmi2CoSimulation, fmuGUID=\"{",
        "fmi2SetReal(vr=[3], nvr=1, value=[3]) -> fmi2OK",
        "fmi2SetupExperiment(toleranceDefined=fmi2True",
        "fmi2EnterInitializationMode() -> fmi2OK",
        "fmi2ExitInitializationMode() -> fmi2OK",
        "fmi2GetReal(vr=[0, 1, 9, 10, 11, 12, 13, 15], nvr=8, value=[1, 0,",
        "fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.10000000000000001, noSetFMUStatePriorToCurrentPoint=fmi2True) -> fmi2OK",
        "fmi2DoStep(currentCommunicationPoint=0.10000000000000001,",
        "fmi2Terminate() -> fmi2OK",
        "fmi2FreeInstance()",
    };
    const char *p = r.err;
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const char *q = strstr(p, want[i]);
        CHECK(q != NULL, "call log lacks (in order) \"%s\"", want[i]);
        if (q) p = q;
    }
    CHECK(strncmp(r.out, "time,x,v,", 9) == 0, "CSV on stdout: '%.40s'", r.out);
    cu_free_result(&r);
    free(f);
}

/* An unpacked FMU in a folder whose name needs percent-encoding: the FMU decodes the
 * resource URI with its own decoder and reads resources/value.txt (42.5). */
static void t_resource_uri(void)
{
    char *base = work_path("dir with space%#");
    mkdir(base, 0755);
    char *root = cu_path(base, "Osc");
    char *bin = cu_path(root, "binaries"), *lin = cu_path(bin, "linux64"), *res = cu_path(root, "resources");
    mkdir(root, 0755);
    mkdir(bin, 0755);
    mkdir(lin, 0755);
    mkdir(res, 0755);
    char *src = cu_path(g_fmudir, "Oscillator");
    const char *files[] = {"modelDescription.xml", "binaries/linux64/Oscillator.so", "resources/value.txt"};
    for (int i = 0; i < 3; i++) {
        char *a = cu_path(src, files[i]), *b = cu_path(root, files[i]);
        CHECK(cu_copy_file(a, b) == 0, "copy %s", a);
        free(a);
        free(b);
    }
    char *o = work_path("out.csv");
    cu_result r = RUN(root, "--stop", "0.1", "--step", "0.1", "--output", o, "--log-fmi-calls");
    CHECK(r.code == 0, "exit %d", r.code);
    CHECK(strstr(r.err, "/dir%20with%20space%25%23/Osc/resources/\""), "resource URI not percent-encoded");
    CHECK(strstr(r.err, "fmuResourceLocation=\"file:///"), "resource URI is not file:///");
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0, "no csv");
    CHECK(csv_num(&d, 0, "resource_value") == 42.5, "resource_value %g", csv_num(&d, 0, "resource_value"));
    csv_free(&d);
    char *md = cu_path(root, "modelDescription.xml");
    struct stat st;
    CHECK(stat(md, &st) == 0, "an unpacked FMU folder must not be removed");
    free(md);
    free(o);
    free(src);
    free(base);
    free(root);
    free(bin);
    free(lin);
    free(res);
}

static void t_plot(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv"), *png = work_path("out.png");
    unlink(png);
    cu_result r = RUN(f, "--stop", "1", "--step", "0.1", "--output", o, "--plot", png);
    CHECK(r.code == 0, "exit %d", r.code);
    cu_free_result(&r);
    size_t n = 0;
    char *data = cu_read_text(png, &n);
    CHECK(data && n > 1000 && memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0, "no PNG written (%zu bytes)", n);
    free(data);
    char *vcsv = work_path("vehicle.csv"), *vpng = work_path("vehicle.png");
    FILE *v = fopen(vcsv, "w");
    fprintf(v, "time,x,y,z,phi,theta,psi,U,delta_r,delta_s,n\n");
    for (int k = 0; k <= 100; k++) {
        double t = 0.5 * k;
        fprintf(v, "%g,%g,%g,%g,%g,%g,%g,%g,%g,%g,%g\n", t, 10 * sin(t / 10), 10 * (1 - cos(t / 10)), 2 + t / 50,
                0.01, -0.05, t / 10, 1.5, 0.26, -0.05, 25.0);
    }
    fclose(v);
    /* the script alone, as add_run_plot and users call it */
    unlink(vpng);
    char bindir[1024], cmd[4096];
    snprintf(bindir, sizeof bindir, "%s", g_fmurun);
    char *slash = strrchr(bindir, '/');
    if (slash) *slash = '\0';
    snprintf(cmd, sizeof cmd, "gnuplot -e \"csv='%s'; png='%s'\" '%s/../share/fmurun/plot_run.gp' 2>&1", vcsv, vpng,
             bindir);
    int rc = system(cmd);
    CHECK(rc == 0, "gnuplot on a vehicle-like CSV returned %d", rc);
    n = 0;
    data = cu_read_text(vpng, &n);
    CHECK(data && n > 1000 && memcmp(data, "\x89PNG", 4) == 0, "no vehicle PNG (%zu bytes)", n);
    free(data);
    r = run_env("/nonexistent", (const char *const[]){f, "--output", o, "--plot", png, NULL});
    cu_expect_fail(r, 2, "gnuplot is not on PATH");
    free(vcsv);
    free(vpng);
    free(f);
    free(o);
    free(png);
}

/* ---- tests: hostile and broken archives ---- */

static char *fixture_md(void)
{
    char *p = cu_path(g_fmudir, "Oscillator/modelDescription.xml");
    char *t = cu_read_text(p, NULL);
    free(p);
    return t;
}

/* A good FMU's entries, optionally with a replaced description, without the binary. */
static zw *base_zip(const char *path, const char *md, int with_md, int with_binary)
{
    zw *z = zw_open(path);
    if (!z) return NULL;
    char *src = cu_path(g_fmudir, "Oscillator");
    if (with_md) {
        if (md) {
            zw_add_bytes(z, "modelDescription.xml", md, strlen(md), ZW_MODE_FILE);
        } else {
            char *p = cu_path(src, "modelDescription.xml");
            zw_add_file(z, "modelDescription.xml", p);
            free(p);
        }
    }
    if (with_binary) {
        char *p = cu_path(src, "binaries/linux64/Oscillator.so");
        zw_add_file(z, "binaries/linux64/Oscillator.so", p);
        free(p);
    }
    char *p = cu_path(src, "resources/value.txt");
    zw_add_file(z, "resources/value.txt", p);
    free(p);
    free(src);
    return z;
}

static void zip_case(const char *entry, const void *data, size_t n, unsigned mode, const char *what)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 1, 1);
    CHECK(w && zw_add_bytes(w, entry, data, n, mode) == 0, "cannot craft %s", entry);
    CHECK(zw_close(w) == 0, "cannot close zip");
    cu_expect_fail(RUN(z, "--stop", "0.1"), 3, what);
    free(z);
}

static void t_zip_traversal(void)
{
    zip_case("../x", "evil", 4, ZW_MODE_FILE, "'..' component (path traversal refused)");
    zip_case("resources/../../../x", "evil", 4, ZW_MODE_FILE, "path traversal refused");
    zip_case("resources/./x", "evil", 4, ZW_MODE_FILE, "'.' component");
    char *x = work_path("x"), *x2 = work_path("tmp/x");
    struct stat st;
    CHECK(stat(x, &st) != 0 && stat(x2, &st) != 0, "a traversal target was written");
    free(x);
    free(x2);
}

static void t_zip_absolute(void)
{
    zip_case("/etc/x", "evil", 4, ZW_MODE_FILE, "'/etc/x' has an absolute path (refused)");
    char *target = work_path("abs-target");
    unlink(target);
    zip_case(target, "evil", 4, ZW_MODE_FILE, "has an absolute path (refused)");
    struct stat st;
    CHECK(stat(target, &st) != 0, "the absolute target %s was written", target);
    free(target);
    zip_case("C:/x", "evil", 4, ZW_MODE_FILE, "drive letter");
}

static void t_zip_symlink(void)
{
    zip_case("resources/link", "/etc/passwd", 11, ZW_MODE_LINK, "'resources/link' is a symbolic link (refused)");
    zip_case("resources/fifo", "", 0, 0010644u, "special file");
}

/* Header says 1000 bytes; the deflate stream holds 100 MiB of zeros. */
static void t_zip_lying_size(void)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 1, 1);
    CHECK(w && zw_add_zeros(w, "resources/big.bin", 100u << 20, 1000) == 0, "cannot craft");
    CHECK(zw_close(w) == 0, "close");
    struct stat st;
    stat(z, &st);
    fprintf(stderr, "crafted zip: %lld bytes for 100 MiB of zeros\n", (long long)st.st_size);
    CHECK(st.st_size < (1 << 20), "the crafted zip is too large");
    cu_expect_fail(RUN(z), 3, "'resources/big.bin' inflates beyond its declared size of 1000 bytes");
    free(z);
}

static void t_zip_declared_huge(void)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 1, 1);
    CHECK(w && zw_add_zeros(w, "resources/huge.bin", 1024, 600ull << 20) == 0, "cannot craft");
    CHECK(zw_close(w) == 0, "close");
    cu_expect_fail(RUN(z), 3, "declares 629145600 bytes, beyond the limit of 536870912 bytes per entry");
    free(z);
}

/* An honest entry of 100 MiB of zeros (~1000:1): under the size limits, over the ratio. */
static void t_zip_ratio_bomb(void)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 1, 1);
    CHECK(w && zw_add_zeros(w, "resources/zeros.bin", 100u << 20, 100u << 20) == 0, "cannot craft");
    CHECK(zw_close(w) == 0, "close");
    cu_expect_fail(RUN(z), 3, "'resources/zeros.bin' has a compression ratio beyond 200:1 (zip bomb refused)");
    free(z);
}

static void t_zip_too_many_entries(void)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 1, 1);
    for (int i = 0; i < 10000 && w; i++) {
        char name[64];
        snprintf(name, sizeof name, "resources/many/f%05d", i);
        if (zw_add_bytes(w, name, "", 0, ZW_MODE_FILE) != 0) {
            CHECK(0, "cannot craft entry %d", i);
            break;
        }
    }
    CHECK(zw_close(w) == 0, "close");
    cu_expect_fail(RUN(z), 3, "has 10003 entries, more than the limit of 10000");
    free(z);
}

static void t_zip_duplicate(void)
{
    zip_case("resources/value.txt", "1", 1, ZW_MODE_FILE, "'resources/value.txt' appears twice (refused)");
}

static void t_zip_backslash(void)
{
    zip_case("..\\evil", "x", 1, ZW_MODE_FILE, "contains a backslash");
}

static void t_zip_not_a_zip(void)
{
    char *z = work_path("bad.fmu");
    cu_write_text(z, "this is not a zip archive\n");
    cu_expect_fail(RUN(z), 3, "is not a readable zip archive");
    free(z);
}

static void t_zip_missing_description(void)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 0, 1);
    CHECK(w && zw_close(w) == 0, "craft");
    cu_expect_fail(RUN(z), 3, "has no modelDescription.xml at its top level");
    /* a description in a subfolder does not count */
    w = base_zip(z, NULL, 0, 1);
    char *md = fixture_md();
    zw_add_bytes(w, "sub/modelDescription.xml", md, strlen(md), ZW_MODE_FILE);
    CHECK(zw_close(w) == 0, "close");
    cu_expect_fail(RUN(z), 3, "has no modelDescription.xml at its top level");
    free(md);
    free(z);
}

static void t_zip_missing_binary(void)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, NULL, 1, 0);
    CHECK(w && zw_close(w) == 0, "craft");
    cu_expect_fail(RUN(z), 3, "has no binary for this platform, binaries/linux64/Oscillator.so (it has no binaries/ folder)");
    w = base_zip(z, NULL, 1, 0);
    zw_add_bytes(w, "binaries/win64/Oscillator.dll", "MZ", 2, ZW_MODE_FILE);
    CHECK(zw_close(w) == 0, "close");
    cu_expect_fail(RUN(z), 3, "(it has binaries for: win64)");
    w = base_zip(z, NULL, 1, 0);
    zw_add_bytes(w, "binaries/linux64/Oscillator.so", "not an ELF file", 15, ZW_MODE_FILE);
    CHECK(zw_close(w) == 0, "close");
    cu_expect_fail(RUN(z), 3, "cannot load binaries/linux64/Oscillator.so");
    free(z);
}

/* ---- tests: malformed descriptions ---- */

/* Replaces the first occurrence of from by to (from must occur). */
static char *replace(const char *text, const char *from, const char *to)
{
    const char *p = strstr(text, from);
    CHECK(p != NULL, "fixture lacks '%s'", from);
    if (!p) return strdup(text);
    size_t a = (size_t)(p - text), nf = strlen(from), nt = strlen(to), n = strlen(text);
    char *out = malloc(n - nf + nt + 1);
    memcpy(out, text, a);
    memcpy(out + a, to, nt);
    memcpy(out + a + nt, p + nf, n - a - nf + 1);
    return out;
}

/* 1-based line of the first occurrence of needle. */
static int line_of(const char *text, const char *needle)
{
    const char *p = strstr(text, needle);
    if (!p) return -1;
    int line = 1;
    for (const char *c = text; c < p; c++) line += *c == '\n';
    return line;
}

/* Runs an FMU whose description is md; expects exit 3 and "modelDescription.xml:LINE: what". */
static void md_case(const char *md, int line, const char *what)
{
    char *z = work_path("bad.fmu");
    zw *w = base_zip(z, md, 1, 1);
    CHECK(w && zw_close(w) == 0, "craft");
    char want[512];
    if (line > 0) snprintf(want, sizeof want, "modelDescription.xml:%d: %s", line, what);
    else snprintf(want, sizeof want, "%s", what);
    cu_expect_fail(RUN(z), 3, want);
    free(z);
}

static void t_md_not_xml(void)
{
    char *md = fixture_md();
    char *cut = strdup(md);
    int line = line_of(md, "<!-- 5 -->");
    cut[strstr(md, "<!-- 5 -->") - md] = '\0'; /* ends inside <ModelVariables> */
    md_case(cut, 0, "modelDescription.xml:");
    md_case(cut, 0, "not a valid XML document");
    (void)line;
    md_case("plain text, not XML", 0, "not a valid XML document");
    md_case("", 0, "not a valid XML document");
    char *bad = replace(md, "<DefaultExperiment ", "<DefaultExperiment <");
    md_case(bad, line_of(md, "<DefaultExperiment"), "not a valid XML document");
    free(bad);
    free(cut);
    free(md);
}

static void t_md_wrong_version(void)
{
    char *md = fixture_md();
    char *bad = replace(md, "fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
    md_case(bad, line_of(md, "<fmiModelDescription"),
            "fmiVersion is \"1.0\"; fmurun runs FMI 2.0 (fmiVersion=\"2.0\") and FMI 3.0 (fmiVersion=\"3.0\") FMUs");
    free(bad);
    bad = replace(md, "fmiVersion=\"2.0\"", "fmiVersion=\"3.1\"");
    md_case(bad, line_of(md, "<fmiModelDescription"), "fmiVersion is \"3.1\"; fmurun runs FMI 2.0");
    free(bad);
    bad = replace(md, "fmiVersion=\"2.0\"", "");
    md_case(bad, line_of(md, "<fmiModelDescription"), "<fmiModelDescription> has no fmiVersion attribute");
    free(bad);
    free(md);
}

static void t_md_missing_model_identifier(void)
{
    char *md = fixture_md();
    char *bad = replace(md, "modelIdentifier=\"Oscillator\"", "");
    md_case(bad, line_of(md, "<CoSimulation"), "<CoSimulation> has no modelIdentifier attribute");
    free(bad);
    bad = replace(md, "modelIdentifier=\"Oscillator\"", "modelIdentifier=\"../../evil\"");
    md_case(bad, line_of(md, "<CoSimulation"), "modelIdentifier \"../../evil\" is not a valid C identifier");
    free(bad);
    free(md);
}

static void t_md_duplicate_vr(void)
{
    char *md = fixture_md();
    char *bad = replace(md, "name=\"v\" valueReference=\"1\"", "name=\"v\" valueReference=\"0\"");
    md_case(bad, line_of(md, "name=\"v\""), "duplicate valueReference 0 for Real variables \"x\"");
    free(bad);
    /* a proper alias (no start on the second) is accepted */
    char *alias = replace(md, "<!-- 18 --><ScalarVariable name=\"count_out\" valueReference=\"1\"",
                          "<!-- 18 --><ScalarVariable name=\"count_out\" valueReference=\"0\"");
    char *z = work_path("alias.fmu");
    zw *w = base_zip(z, alias, 1, 1);
    CHECK(w && zw_close(w) == 0, "craft");
    cu_result r = RUN(z, "--stop", "0.1", "--step", "0.1", "--output", "-");
    CHECK(r.code == 0, "an alias set with one start value was rejected (exit %d)", r.code);
    cu_free_result(&r);
    free(z);
    free(alias);
    bad = replace(md, "name=\"v\"", "name=\"x\"");
    md_case(bad, line_of(md, "name=\"v\""), "variable name \"x\" is used twice");
    free(bad);
    free(md);
}

static void t_md_unknown_causality(void)
{
    char *md = fixture_md();
    char *bad = replace(md, "name=\"x\" valueReference=\"0\" causality=\"output\"",
                        "name=\"x\" valueReference=\"0\" causality=\"sideways\"");
    md_case(bad, line_of(md, "name=\"x\""), "unknown causality \"sideways\" (expected one of: parameter,");
    free(bad);
    bad = replace(md, "variability=\"continuous\" initial=\"exact\"", "variability=\"often\" initial=\"exact\"");
    md_case(bad, line_of(md, "name=\"x\""), "unknown variability \"often\"");
    free(bad);
    free(md);
}

static void t_md_bad_combination(void)
{
    char *md = fixture_md();
    char *bad = replace(md, "name=\"w0\" valueReference=\"3\" causality=\"parameter\" variability=\"fixed\"",
                        "name=\"w0\" valueReference=\"3\" causality=\"parameter\" variability=\"continuous\"");
    md_case(bad, line_of(md, "name=\"w0\""), "variable \"w0\": causality=\"parameter\" with variability=\"continuous\" is not allowed");
    free(bad);
    bad = replace(md, "<Integer start=\"0\"/>", "<Integer/>");
    md_case(bad, line_of(md, "name=\"count\""), "variable \"count\" (causality=\"input\", initial=\"(none)\") needs a start value");
    free(bad);
    bad = replace(md, "declaredType=\"Angle\" start=\"0\"", "declaredType=\"Angel\" start=\"0\"");
    md_case(bad, line_of(md, "name=\"angle\""), "variable \"angle\": declaredType \"Angel\" is not in <TypeDefinitions>");
    free(bad);
    bad = replace(md, "displayUnit=\"rpm\" start=\"0\"", "displayUnit=\"rps\" start=\"0\"");
    md_case(bad, line_of(md, "name=\"speed\""), "variable \"speed\": displayUnit \"rps\" is not defined for unit \"1/s\"");
    free(bad);
    bad = replace(md, "<Real unit=\"m\" start=\"1\"/>", "<Real unit=\"m\" start=\"one\"/>");
    md_case(bad, line_of(md, "name=\"x\""), "variable \"x\": start=\"one\" is not a Real");
    free(bad);
    free(md);
}

/* A Model Exchange only FMU loads; without --me fmurun says how to run it (the --me run of
 * such an FMU: harness.me_only). */
static void t_md_no_cosimulation(void)
{
    char *md = fixture_md();
    char *bad = replace(md, "<CoSimulation", "<ModelExchange");
    char *z = work_path("me_only.fmu");
    zw *w = base_zip(z, bad, 1, 1);
    CHECK(w && zw_close(w) == 0, "craft");
    cu_expect_fail(RUN(z), 2, "the FMU has no <CoSimulation> interface (it is Model Exchange only: run it with --me)");
    free(z);
    free(bad);
    char *none = replace(md, "<CoSimulation", "<VendorAnnotations");
    md_case(none, line_of(md, "<fmiModelDescription"), "neither <CoSimulation> nor <ModelExchange>");
    free(none);
    free(md);
}

static void t_missing_symbol(void)
{
    char *f = fmu("NoDoStep");
    cu_expect_fail(RUN(f), 3, "binaries/linux64/NoDoStep.so does not export fmi2DoStep (required for every co-simulation FMU)");
    free(f);
}

static void t_wrong_version(void)
{
    char *f = fmu("WrongVersion");
    cu_expect_fail(RUN(f), 3, "fmi2GetVersion() returned \"1.0\", expected \"2.0\"");
    free(f);
}

/* Ctrl-C during a long run: the run stops at the next point, terminates the FMU, keeps
 * the rows and removes the temporary folder; exit 1. */
static void t_interrupt(void)
{
    char *f = fmu("Oscillator"), *o = work_path("out.csv");
    cu_result r = run_interrupted(400, (const char *const[]){f, "--stop", "1e9", "--step", "0.001", "--output", o,
                                                             "--output-vars", "x", "--log-fmi-calls", NULL});
    CHECK(r.code == 1, "exit %d, expected 1", r.code);
    CHECK(strstr(r.err, "fmurun: interrupted by a signal at t="), "no interruption message");
    CHECK(strstr(r.err, "fmi2Terminate() -> fmi2OK") && strstr(r.err, "fmi2FreeInstance()"),
          "the FMU was not terminated and freed");
    cu_free_result(&r);
    csv d;
    CHECK(csv_read(o, &d) == 0 && d.nrows > 10, "rows before the signal were lost");
    fprintf(stderr, "%zu rows written before SIGINT\n", d.nrows);
    csv_free(&d);
    unlink(o);
    free(f);
    free(o);
}

/* ---- FMI 3.0: Oscillator3 is Oscillator as an FMI 3.0 FMU (same binary code) ---- */

/* The CSV of one run of testfmu id with args, or NULL (checked). */
static char *run_csv(const char *id, const char *out_name, const char *const *args, size_t n, int code)
{
    char *f = fmu(id), *o = work_path(out_name);
    const char *argv[32];
    size_t k = 0;
    argv[k++] = f;
    for (size_t i = 0; i < n && k < 28; i++) argv[k++] = args[i];
    argv[k++] = "--output";
    argv[k++] = o;
    argv[k] = NULL;
    cu_result r = run_env(NULL, argv);
    CHECK(r.code == code, "%s: exit %d, expected %d:\n%s", id, r.code, code, r.err);
    cu_free_result(&r);
    char *text = cu_read_text(o, NULL);
    CHECK(text != NULL, "%s wrote no CSV", id);
    free(f);
    free(o);
    return text;
}

/* Values of every type, units, an input file with events: the 3.0 FMU's CSV is the 2.0 one's. */
static void t_fmi3_same_as_fmi2(void)
{
    char *in = work_path("in.csv");
    /* F piecewise constant (its jumps as events), so 2.0's input derivative is 0 and
       FMI 3.0, which has none, sees the same input */
    cu_write_text(in, "time,F,count\n0,1,0\n0.5,1,0\n0.5,-2,3\n1.2,-2,3\n1.2,0.5,-1\n2,0.5,-1\n");
    const char *args[] = {"--stop", "2", "--step", "0.05", "--set", "w0=3", "--set", "damped=true",
                          "--set", "zeta=0.2", "--set", "angle=30deg", "--set", "speed=600rpm",
                          "--set", "label=three", "--set", "temp=25degC", "--input", in};
    const size_t n = sizeof args / sizeof args[0];
    char *a = run_csv("Oscillator", "fmi2.csv", args, n, 0), *b = run_csv("Oscillator3", "fmi3.csv", args, n, 0);
    CHECK(a && b && strlen(a) > 2000, "too little output");
    CHECK(a && b && strcmp(a, b) == 0, "the FMI 3.0 FMU's CSV differs from the FMI 2.0 FMU's");
    CHECK(b && strstr(b, ",42.5,") && strstr(b, ",three") && strstr(b, ",1,three"),
          "resource_value (read through resourcePath), the String or the Boolean output is missing");
    free(a);
    free(b);
    free(in);
}

/* A discarded fmi3DoStep: the message names it, the rows end at lastSuccessfulTime as in 2.0. */
static void t_fmi3_discard(void)
{
    const char *args[] = {"--stop", "1", "--step", "0.1", "--set", "discard_at=0.35"};
    char *a = run_csv("Oscillator", "fmi2.csv", args, 6, 1), *b = run_csv("Oscillator3", "fmi3.csv", args, 6, 1);
    CHECK(a && b && strcmp(a, b) == 0, "the rows of the discarded runs differ");
    free(a);
    free(b);
    char *f = fmu("Oscillator3");
    cu_result r = RUN(f, "--stop", "1", "--step", "0.1", "--set", "discard_at=0.35", "--output", "-");
    CHECK(r.code == 1, "exit %d, expected 1", r.code);
    CHECK(strstr(r.err, "[Oscillator3] Discard logStatusWarning: "), "the FMU's message is not logged");
    CHECK(strstr(r.err, "fmurun: fmi3DoStep from t=0.30000000000000004 to t=0.40000000000000002 returned "
                        "fmi3Discard; last successful time 0.34999999999999998; the output ends with a row"),
          "no Discard report naming fmi3DoStep:\n%s", r.err);
    cu_free_result(&r);
    free(f);
}

/* The call log of an FMI 3.0 FMU: its own functions, arguments and statuses. */
static void t_fmi3_log_fmi_calls(void)
{
    char *f = fmu("Oscillator3");
    cu_result r = RUN(f, "--stop", "0.2", "--step", "0.1", "--set", "w0=3", "--log-fmi-calls", "--output", "-");
    CHECK(r.code == 0, "exit %d", r.code);
    static const char *const want[] = {
        "fmi3InstantiateCoSimulation(instanceName=\"Oscillator3\", instantiationToken=\"{5c8a3f0e-",
        "fmi3SetFloat64(vr=[3], nvr=1, value=[3]) -> fmi3OK",
        "fmi3EnterInitializationMode(toleranceDefined=true, tolerance=9.9999999999999995e-07, startTime=0, "
        "stopTimeDefined=true, stopTime=0.20000000000000001) -> fmi3OK",
        "fmi3ExitInitializationMode() -> fmi3OK",
        "fmi3GetFloat64(vr=[0, 1, 9, 10, 11, 12, 13, 15], nvr=8, value=[1, 0,",
        "fmi3GetBoolean(vr=[1], nvr=1, value=[false]) -> fmi3OK",
        "fmi3DoStep(currentCommunicationPoint=0, communicationStepSize=0.10000000000000001, "
        "noSetFMUStatePriorToCurrentPoint=true) -> fmi3OK",
        "fmi3Terminate() -> fmi3OK",
        "fmi3FreeInstance()",
    };
    const char *p = r.err;
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const char *q = strstr(p, want[i]);
        CHECK(q != NULL, "call log lacks (in order) \"%s\"", want[i]);
        if (q) p = q;
    }
    CHECK(!strstr(r.err, "fmi2"), "an FMI 2.0 name in the FMI 3.0 call log:\n%s", r.err);
    cu_free_result(&r);
    free(f);
}

static void t_fmi3_missing_symbol(void)
{
    char *f = fmu("NoDoStep3");
    cu_expect_fail(RUN(f), 3,
                   "binaries/x86_64-linux/NoDoStep3.so does not export fmi3DoStep (required for every co-simulation FMU)");
    free(f);
}

static const cu_case TESTS[] = {
    {"cli_help", t_cli_help},
    {"cli_usage_errors", t_cli_usage_errors},
    {"system_missing_file", t_system_missing_file},
    {"timing_exact", t_timing_exact},
    {"default_experiment", t_default_experiment},
    {"free_response", t_free_response},
    {"damped_response", t_damped_response},
    {"input_ramp", t_input_ramp},
    {"input_events", t_input_events},
    {"set_display_units", t_set_display_units},
    {"set_errors", t_set_errors},
    {"discard", t_discard},
    {"fmi3_same_as_fmi2", t_fmi3_same_as_fmi2},
    {"fmi3_discard", t_fmi3_discard},
    {"fmi3_log_fmi_calls", t_fmi3_log_fmi_calls},
    {"fmi3_missing_symbol", t_fmi3_missing_symbol},
    {"log_fmi_calls", t_log_fmi_calls},
    {"resource_uri", t_resource_uri},
    {"plot", t_plot},
    {"zip_traversal", t_zip_traversal},
    {"zip_absolute", t_zip_absolute},
    {"zip_symlink", t_zip_symlink},
    {"zip_lying_size", t_zip_lying_size},
    {"zip_declared_huge", t_zip_declared_huge},
    {"zip_ratio_bomb", t_zip_ratio_bomb},
    {"zip_too_many_entries", t_zip_too_many_entries},
    {"zip_duplicate", t_zip_duplicate},
    {"zip_backslash", t_zip_backslash},
    {"zip_not_a_zip", t_zip_not_a_zip},
    {"zip_missing_description", t_zip_missing_description},
    {"zip_missing_binary", t_zip_missing_binary},
    {"md_not_xml", t_md_not_xml},
    {"md_wrong_version", t_md_wrong_version},
    {"md_missing_model_identifier", t_md_missing_model_identifier},
    {"md_duplicate_vr", t_md_duplicate_vr},
    {"md_unknown_causality", t_md_unknown_causality},
    {"md_bad_combination", t_md_bad_combination},
    {"md_no_cosimulation", t_md_no_cosimulation},
    {"missing_symbol", t_missing_symbol},
    {"wrong_version", t_wrong_version},
    {"interrupt", t_interrupt},
};

int main(int argc, char **argv)
{
    return cu_main(argc, argv, "harness_check", TESTS, sizeof TESTS / sizeof TESTS[0], &g_fmurun,
                   &g_fmudir, &g_work);
}
