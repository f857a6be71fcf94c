/* sweep_check TEST FMURUN FMUDIR WORKDIR: one harness.sweep.* ctest case. Runs
 * `fmurun --sweep` as a user would (fork/exec, private TMPDIR that must be empty again
 * afterwards) on the Oscillator test FMU, whose step is exact, and checks:
 *   - every run_R.csv is byte-identical to the CSV of a separate single fmurun process
 *     given the same values with --set (a different code path: no threads, no table);
 *   - the same sweep with --jobs 1, 3 and 64 writes identical files;
 *   - x(t) of each row against the closed form of x'' + 2 zeta w0 x' + w0^2 x = F/m for
 *     that row's parameters, and unit columns against the unit definitions of the
 *     modelDescription (deg factor 57.29577951308232, rpm 60, degC offset -273.15);
 *   - --rows A-B: the parts of a table write the full sweep's run files, and with
 *     --no-timing their summaries' lines under one header are the full summary's bytes;
 *   - summary.csv against the runs' own last rows and the closed form; a row that fails
 *     (discard_at) is reported and the others complete; a bad table is refused before
 *     anything runs.
 * The remus case sweeps the project's REMUS100.fmu (SWEEP_CHECK_REMUS) over two threads
 * against single runs, and checks that a positive rudder turns the vehicle to port. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "check_util.h"

static const char *g_fmurun, *g_fmudir, *g_work; /* set once in main, read-only after */

/* The oscillator's display units as its modelDescription.xml defines them. */
#define DEG_FACTOR 57.29577951308232
#define RPM_FACTOR 60.0
#define DEGC_OFFSET (-273.15)

static char *wpath(const char *name) { return cu_path(g_work, name); }

/* ---- running fmurun ---- */

static cu_result run_args(const char *const *args)
{
    const cu_fmurun how = {g_fmurun, g_work, NULL, 0};
    return cu_run(&how, args);
}

/* Runs fmurun with args and checks its exit status; returns stderr (malloc'd). */
static char *run_expect(int code, const char *const *args)
{
    cu_result r = run_args(args);
    CHECK(r.code == code, "exit status %d, expected %d", r.code, code);
    free(r.out);
    return r.err;
}

#define RUN_OK(...) free(run_expect(0, (const char *const[]){__VA_ARGS__, NULL}))
#define RUN_EXPECT(code, ...) run_expect(code, (const char *const[]){__VA_ARGS__, NULL})

/* ---- CSV (numbers and plain words, no quoting in these files) ---- */

typedef struct csv {
    size_t ncols, nrows;
    char **head;
    char ***cells;
} csv;

/* Splits line at every comma in place, keeping empty fields (summary.csv has them). */
static size_t split(char *line, char **out, size_t max)
{
    size_t n = 0;
    for (char *p = line;;) {
        char *comma = strchr(p, ',');
        if (n < max) out[n++] = p;
        if (!comma) break;
        *comma = '\0';
        p = comma + 1;
    }
    return n;
}

static void csv_free(csv *c)
{
    for (size_t r = 0; r < c->nrows; r++) {
        for (size_t k = 0; k < c->ncols; k++) free(c->cells[r][k]);
        free(c->cells[r]);
    }
    for (size_t k = 0; k < c->ncols; k++) free(c->head[k]);
    free(c->cells);
    free(c->head);
    memset(c, 0, sizeof *c);
}

static int csv_read(const char *path, csv *c)
{
    memset(c, 0, sizeof *c);
    char *text = cu_read_text(path, NULL);
    if (!text) return -1;
    char *fields[256];
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        size_t n = split(line, fields, 256);
        if (!c->head) {
            c->ncols = n;
            c->head = calloc(n, sizeof *c->head);
            for (size_t k = 0; k < n; k++) c->head[k] = strdup(fields[k]);
            continue;
        }
        c->cells = realloc(c->cells, (c->nrows + 1) * sizeof *c->cells);
        char **row = calloc(c->ncols, sizeof *row);
        for (size_t k = 0; k < c->ncols; k++) row[k] = strdup(k < n ? fields[k] : "");
        c->cells[c->nrows++] = row;
        if (n != c->ncols) fprintf(stderr, "%s: a row of %zu fields, header has %zu\n", path, n, c->ncols);
    }
    free(text);
    return c->head ? 0 : -1;
}

static int csv_col(const csv *c, const char *name)
{
    for (size_t k = 0; k < c->ncols; k++)
        if (strcmp(c->head[k], name) == 0) return (int)k;
    return -1;
}

static const char *csv_str(const csv *c, size_t row, const char *name)
{
    int k = csv_col(c, name);
    return k < 0 || row >= c->nrows ? "" : c->cells[row][k];
}

static double csv_num(const csv *c, size_t row, const char *name)
{
    int k = csv_col(c, name);
    return k < 0 || row >= c->nrows ? NAN : strtod(c->cells[row][k], NULL);
}

/* ---- closed forms of the oscillator (F constant, x(0) = x0, v(0) = v0) ---- */

typedef struct osc_case {
    double w, zeta, m, x0, v0, F;
    bool damped;
} osc_case;

static double x_exact(const osc_case *p, double t)
{
    if (!p->damped) {
        double a = p->F / (p->m * p->w * p->w);
        return a + (p->x0 - a) * cos(p->w * t) + p->v0 / p->w * sin(p->w * t);
    }
    /* damped runs here have F = 0 */
    if (p->zeta == 1.0) return exp(-p->w * t) * (p->x0 + (p->v0 + p->w * p->x0) * t);
    double wd = p->w * sqrt(1.0 - p->zeta * p->zeta);
    return exp(-p->zeta * p->w * t) * (p->x0 * cos(wd * t) + (p->v0 + p->zeta * p->w * p->x0) / wd * sin(wd * t));
}

/* Largest |x - exact| over every row of a result CSV; NAN if it has no x column. */
static double max_err_x(const csv *d, const osc_case *p)
{
    double e = csv_col(d, "x") < 0 || d->nrows == 0 ? NAN : 0.0;
    for (size_t r = 0; r < d->nrows; r++) e = fmax(e, fabs(csv_num(d, r, "x") - x_exact(p, csv_num(d, r, "time"))));
    return e;
}

static char *fmu(const char *id) { return cu_fmu_path(g_fmudir, id); }

static char *run_file(const char *dir, size_t row)
{
    char name[48];
    snprintf(name, sizeof name, "run_%zu.csv", row);
    return cu_path(dir, name);
}

/* 1 if both files exist and have the same bytes. */
static bool same_file(const char *a, const char *b)
{
    char *x = cu_read_text(a, NULL), *y = cu_read_text(b, NULL);
    bool same = x && y && strcmp(x, y) == 0;
    if (!same) fprintf(stderr, "%s and %s differ (or one is missing)\n", a, b);
    free(x);
    free(y);
    return same;
}

/* ---- the rows of the main table ---- */

/* w0 10 from --set is replaced by the table's column; m = 2 from --set applies to all. */
static const char MAIN_TABLE[] =
    "w0,zeta,damped,x,v,F\n"
    "2,0.1,false,1,0,0\n"
    "3,0.2,false,0.5,1,2\n"
    "1.5,0.3,true,1,0,0\n"
    "4,1,true,0.25,-1,0\n";
static const osc_case MAIN_CASES[] = {
    {2.0, 0.1, 2.0, 1.0, 0.0, 0.0, false},
    {3.0, 0.2, 2.0, 0.5, 1.0, 2.0, false},
    {1.5, 0.3, 2.0, 1.0, 0.0, 0.0, true},
    {4.0, 1.0, 2.0, 0.25, -1.0, 0.0, true},
};
static const char *const MAIN_SETS[][6] = {
    {"w0=2", "zeta=0.1", "damped=false", "x=1", "v=0", "F=0"},
    {"w0=3", "zeta=0.2", "damped=false", "x=0.5", "v=1", "F=2"},
    {"w0=1.5", "zeta=0.3", "damped=true", "x=1", "v=0", "F=0"},
    {"w0=4", "zeta=1", "damped=true", "x=0.25", "v=-1", "F=0"},
};
#define MAIN_ROWS (sizeof MAIN_CASES / sizeof MAIN_CASES[0])

/* Sweeps MAIN_TABLE into dir with jobs threads and the options extra (NULL: none);
 * returns stderr (malloc'd). */
static char *main_sweep_with(const char *dir, const char *jobs, const char *const *extra)
{
    char *table = wpath("main.csv"), *f = fmu("Oscillator");
    cu_write_text(table, MAIN_TABLE);
    cu_rm_tree(dir);
    const char *args[32] = {"--sweep", table, "--jobs", jobs, "--output-dir", dir, "--set", "w0=10", "--set",
                            "m=2", "--stop", "3", "--step", "0.01"};
    size_t n = 14;
    for (size_t i = 0; extra && extra[i] && n < 30; i++) args[n++] = extra[i];
    args[n++] = f;
    args[n] = NULL;
    char *err = run_expect(0, args);
    free(table);
    free(f);
    return err;
}

static char *main_sweep(const char *dir, const char *jobs) { return main_sweep_with(dir, jobs, NULL); }

static void check_closed_forms(const char *dir)
{
    for (size_t r = 0; r < MAIN_ROWS; r++) {
        char *path = run_file(dir, r + 1);
        csv d;
        CHECK(csv_read(path, &d) == 0, "no %s", path);
        double e = max_err_x(&d, &MAIN_CASES[r]);
        fprintf(stderr, "row %zu: %zu rows, max |x - closed form| %.3g\n", r + 1, d.nrows, e);
        CHECK(d.nrows == 301 && e < 1e-12, "row %zu: %zu rows, error %.3g", r + 1, d.nrows, e);
        csv_free(&d);
        free(path);
    }
}

/* ---- tests ---- */

static void t_rows_match_single(void)
{
    char *dir = wpath("sweep"), *f = fmu("Oscillator");
    free(main_sweep(dir, "2"));
    CHECK(cu_count_entries(dir) == (int)MAIN_ROWS + 1, "%d files in %s, expected %zu runs + summary", cu_count_entries(dir),
          dir, MAIN_ROWS);
    check_closed_forms(dir);
    for (size_t r = 0; r < MAIN_ROWS; r++) {
        char *single = wpath("single.csv"), *path = run_file(dir, r + 1);
        const char *const *s = MAIN_SETS[r];
        RUN_OK("--set", "m=2", "--set", s[0], "--set", s[1], "--set", s[2], "--set", s[3], "--set", s[4], "--set", s[5],
               "--stop", "3", "--step", "0.01", "--output", single, f);
        CHECK(same_file(path, single), "row %zu differs from the single run", r + 1);
        free(single);
        free(path);
    }
    free(dir);
    free(f);
}

static void t_jobs_identical(void)
{
    char *d1 = wpath("jobs1"), *d3 = wpath("jobs3"), *d64 = wpath("jobs64");
    char *e1 = main_sweep(d1, "1"), *e3 = main_sweep(d3, "3"), *e64 = main_sweep(d64, "64");
    CHECK(strstr(e1, "; 1 threads,") != NULL, "--jobs 1 did not run one thread");
    CHECK(strstr(e3, "; 3 threads,") != NULL, "--jobs 3 did not run three threads");
    CHECK(strstr(e64, "; 4 threads,") != NULL, "--jobs 64 with 4 rows should use 4 threads");
    for (size_t r = 0; r < MAIN_ROWS; r++) {
        char *a = run_file(d1, r + 1), *b = run_file(d3, r + 1), *c = run_file(d64, r + 1);
        CHECK(same_file(a, b) && same_file(a, c), "row %zu differs between --jobs 1, 3 and 64", r + 1);
        free(a);
        free(b);
        free(c);
    }
    /* the summaries agree in everything but the wall time */
    csv s1, s3;
    char *p1 = cu_path(d1, "summary.csv"), *p3 = cu_path(d3, "summary.csv");
    CHECK(csv_read(p1, &s1) == 0 && csv_read(p3, &s3) == 0, "no summary");
    CHECK(s1.nrows == MAIN_ROWS && s3.nrows == MAIN_ROWS && s1.ncols == s3.ncols, "summary shapes differ");
    for (size_t r = 0; r < s1.nrows && r < s3.nrows; r++)
        for (size_t k = 0; k < s1.ncols && k < s3.ncols; k++)
            if (strcmp(s1.head[k], "wall_time_s") != 0)
                CHECK(strcmp(s1.cells[r][k], s3.cells[r][k]) == 0, "summary row %zu column %s: %s vs %s", r + 1,
                      s1.head[k], s1.cells[r][k], s3.cells[r][k]);
    csv_free(&s1);
    csv_free(&s3);
    check_closed_forms(d3);
    free(p1);
    free(p3);
    free(e1);
    free(e3);
    free(e64);
    free(d1);
    free(d3);
    free(d64);
}

static void t_summary(void)
{
    char *dir = wpath("sweep");
    char *err = main_sweep(dir, "2");
    CHECK(strstr(err, "fmurun: 4 runs: 4 ok, 0 failed; 2 threads,") != NULL, "no closing line");
    free(err);
    char *path = cu_path(dir, "summary.csv"), *text = cu_read_text(path, NULL);
    const char *head = "row,status,exit_code,end_time,wall_time_s,x,v,angle_out,speed_out,F_out,time_out,"
                       "resource_value,temp_out,count_out,steps,damped_out,label_out,message\n";
    CHECK(text && strncmp(text, head, strlen(head)) == 0, "summary header:\n%s", text ? text : "(none)");
    free(text);
    csv s;
    CHECK(csv_read(path, &s) == 0, "no summary");
    CHECK(s.nrows == MAIN_ROWS, "%zu summary rows", s.nrows);
    for (size_t r = 0; r < s.nrows && r < MAIN_ROWS; r++) {
        char want[16];
        snprintf(want, sizeof want, "%zu", r + 1);
        CHECK(strcmp(csv_str(&s, r, "row"), want) == 0, "row number %s", csv_str(&s, r, "row"));
        CHECK(strcmp(csv_str(&s, r, "status"), "ok") == 0, "row %zu status %s", r + 1, csv_str(&s, r, "status"));
        CHECK(strcmp(csv_str(&s, r, "exit_code"), "0") == 0, "row %zu exit code", r + 1);
        CHECK(csv_num(&s, r, "end_time") == 3.0, "row %zu end_time %s", r + 1, csv_str(&s, r, "end_time"));
        CHECK(csv_num(&s, r, "wall_time_s") >= 0.0, "row %zu wall time", r + 1);
        CHECK(strcmp(csv_str(&s, r, "message"), "") == 0, "row %zu message %s", r + 1, csv_str(&s, r, "message"));
        double e = fabs(csv_num(&s, r, "x") - x_exact(&MAIN_CASES[r], 3.0));
        CHECK(e < 1e-12, "row %zu: final x %s, closed form %.17g", r + 1, csv_str(&s, r, "x"),
              x_exact(&MAIN_CASES[r], 3.0));
        CHECK(csv_num(&s, r, "steps") == 300.0, "row %zu steps %s", r + 1, csv_str(&s, r, "steps"));
        CHECK(strcmp(csv_str(&s, r, "damped_out"), MAIN_CASES[r].damped ? "1" : "0") == 0, "row %zu damped_out %s",
              r + 1, csv_str(&s, r, "damped_out"));
        /* every output column is the run file's last row, as text */
        char *rp = run_file(dir, r + 1);
        csv d;
        CHECK(csv_read(rp, &d) == 0 && d.nrows > 0, "no %s", rp);
        for (size_t k = 1; k < d.ncols && d.nrows > 0; k++)
            CHECK(strcmp(csv_str(&s, r, d.head[k]), d.cells[d.nrows - 1][k]) == 0, "row %zu %s: summary %s, run %s",
                  r + 1, d.head[k], csv_str(&s, r, d.head[k]), d.cells[d.nrows - 1][k]);
        csv_free(&d);
        free(rp);
    }
    csv_free(&s);
    free(path);
    free(dir);
}

/* --rows A-B runs a part of the table with the rows' numbers in the whole table, and
 * --no-timing leaves the wall time out of the summary: the parts' run files are the full
 * sweep's, and their summaries' lines, under one header, are the full summary's bytes. */
static void t_rows(void)
{
    char *full = wpath("full"), *full1 = wpath("full1");
    free(main_sweep_with(full, "2", (const char *const[]){"--no-timing", NULL}));
    free(main_sweep_with(full1, "1", (const char *const[]){"--no-timing", NULL}));
    check_closed_forms(full);
    char *sum = cu_path(full, "summary.csv"), *text = cu_read_text(sum, NULL);
    const char *head = "row,status,exit_code,end_time,x,v,angle_out,speed_out,F_out,time_out,"
                       "resource_value,temp_out,count_out,steps,damped_out,label_out,message\n";
    CHECK(text && strncmp(text, head, strlen(head)) == 0, "--no-timing summary header:\n%s", text ? text : "(none)");
    char *sum1 = cu_path(full1, "summary.csv");
    CHECK(same_file(sum, sum1), "--no-timing summaries of --jobs 2 and --jobs 1 differ");
    /* the parts 1, 2-3, 4 */
    const char *ranges[] = {"1", "2-3", "4"};
    const size_t firsts[] = {1, 2, 4}, lasts[] = {1, 3, 4};
    size_t size = strlen(head) + 1, used = strlen(head);
    char *merged = malloc(size);
    CHECK(merged != NULL, "out of memory");
    memcpy(merged, head, used + 1);
    for (size_t k = 0; k < 3; k++) {
        char name[16];
        snprintf(name, sizeof name, "part%zu", k + 1);
        char *dir = wpath(name);
        char *err = main_sweep_with(dir, "2", (const char *const[]){"--no-timing", "--rows", ranges[k], NULL});
        char line[80];
        size_t n = lasts[k] - firsts[k] + 1;
        snprintf(line, sizeof line, "fmurun: %zu runs: %zu ok, 0 failed; %zu threads,", n, n, n);
        CHECK(strstr(err, line) != NULL, "--rows %s: no \"%s\" in\n%s", ranges[k], line, err);
        free(err);
        CHECK(cu_count_entries(dir) == (int)n + 1, "--rows %s: %d files, expected %zu runs + summary", ranges[k],
              cu_count_entries(dir), n);
        for (size_t r = firsts[k]; r <= lasts[k]; r++) {
            char *a = run_file(full, r), *b = run_file(dir, r);
            CHECK(same_file(a, b), "--rows %s: run_%zu differs from the full sweep's", ranges[k], r);
            free(a);
            free(b);
        }
        char *ps = cu_path(dir, "summary.csv"), *pt = cu_read_text(ps, NULL);
        CHECK(pt && strncmp(pt, head, strlen(head)) == 0, "--rows %s: summary header", ranges[k]);
        if (pt && strlen(pt) >= strlen(head)) {
            size_t add = strlen(pt) - strlen(head);
            char *grown = realloc(merged, size + add);
            CHECK(grown != NULL, "out of memory");
            merged = grown;
            size += add;
            memcpy(merged + used, pt + strlen(head), add + 1);
            used += add;
        }
        free(pt);
        free(ps);
        free(dir);
    }
    CHECK(text && strcmp(merged, text) == 0, "the parts' summaries do not add up to the full summary:\n%s\nvs\n%s",
          merged, text ? text : "(none)");
    free(merged);
    free(text);
    free(sum);
    free(sum1);
    free(full);
    free(full1);
}

static void t_failing_row(void)
{
    char *table = wpath("fail.csv"), *dir = wpath("sweep"), *f = fmu("Oscillator");
    cu_write_text(table, "w0,discard_at\n2,-1\n3,0.5\n1.5,-1\n4,1.25\n");
    char *err = RUN_EXPECT(1, "--sweep", table, "--jobs", "2", "--output-dir", dir, "--stop", "2", "--step", "0.01", f);
    CHECK(strstr(err, "fmurun: 4 runs: 2 ok, 2 failed (run_2, run_4); 2 threads,") != NULL, "closing line");
    CHECK(strstr(err, "[run_2] ") != NULL && strstr(err, "[run_4] ") != NULL, "failed rows' lines not prefixed");
    free(err);
    char *path = cu_path(dir, "summary.csv");
    csv s;
    CHECK(csv_read(path, &s) == 0 && s.nrows == 4, "summary");
    static const double end[] = {2.0, 0.5, 2.0, 1.25};
    static const double w[] = {2.0, 3.0, 1.5, 4.0};
    for (size_t r = 0; r < s.nrows && r < 4; r++) {
        bool fails = r == 1 || r == 3;
        CHECK(strcmp(csv_str(&s, r, "status"), fails ? "failed" : "ok") == 0, "row %zu status %s", r + 1,
              csv_str(&s, r, "status"));
        CHECK(strcmp(csv_str(&s, r, "exit_code"), fails ? "1" : "0") == 0, "row %zu exit code %s", r + 1,
              csv_str(&s, r, "exit_code"));
        CHECK(fabs(csv_num(&s, r, "end_time") - end[r]) < 1e-12, "row %zu end_time %s", r + 1,
              csv_str(&s, r, "end_time"));
        CHECK(fails == (strstr(csv_str(&s, r, "message"), "fmi2Discard") != NULL), "row %zu message '%s'", r + 1,
              csv_str(&s, r, "message"));
        /* every row, failed or not, holds the exact solution up to where it stopped */
        const osc_case p = {w[r], 0.1, 1.0, 1.0, 0.0, 0.0, false};
        char *rp = run_file(dir, r + 1);
        csv d;
        CHECK(csv_read(rp, &d) == 0, "no %s", rp);
        size_t rows = (size_t)lround(end[r] / 0.01) + 1;
        double e = max_err_x(&d, &p);
        CHECK(d.nrows == rows && e < 1e-12, "row %zu: %zu rows (expected %zu), error %.3g", r + 1, d.nrows, rows, e);
        CHECK(fabs(csv_num(&s, r, "x") - x_exact(&p, end[r])) < 1e-12, "row %zu: summary x %s", r + 1,
              csv_str(&s, r, "x"));
        csv_free(&d);
        free(rp);
    }
    csv_free(&s);
    free(path);
    free(table);
    free(dir);
    free(f);
}

/* A bad table or bad options: exit 2 (3 for an unusable folder) with the message, and
 * nothing written. */
static void expect_refused(const char *table_text, int code, const char *what, const char *const *extra)
{
    char *table = wpath("bad.csv"), *dir = wpath("refused"), *f = fmu("Oscillator");
    if (table_text) cu_write_text(table, table_text);
    else unlink(table);
    cu_rm_tree(dir);
    const char *args[32] = {"--sweep", table, "--output-dir", dir};
    size_t n = 4;
    for (size_t i = 0; extra && extra[i] && n < 30; i++) args[n++] = extra[i];
    args[n++] = f;
    args[n] = NULL;
    cu_result r = run_args(args);
    CHECK(r.code == code, "exit status %d, expected %d", r.code, code);
    CHECK(strstr(r.err, what) != NULL, "stderr lacks \"%s\"", what);
    CHECK(!strstr(r.err, " runs: "), "something ran");
    CHECK(cu_count_entries(dir) <= 0, "%d files written to %s", cu_count_entries(dir), dir);
    cu_free_result(&r);
    free(table);
    free(dir);
    free(f);
}

static void t_bad_table(void)
{
    expect_refused(NULL, 2, "cannot open the sweep table", NULL);
    expect_refused("", 2, "the sweep table is empty", NULL);
    expect_refused("w0\n", 2, "has a header but no rows", NULL);
    expect_refused("nosuch\n1\n", 2, "bad.csv:1: column 'nosuch': the model has no variable 'nosuch'", NULL);
    expect_refused("w0,time_out\n1,2\n", 2, "column 'time_out': variable 'time_out' (causality=output", NULL);
    expect_refused("w0,zeta,w0\n1,2,3\n", 2, "bad.csv:1: column 'w0' is given twice", NULL);
    expect_refused("w0,zeta\n1,0.1\n2\n", 2, "bad.csv:3: 1 cells, but the header has 2 columns", NULL);
    expect_refused("w0\n2\nabc\n", 2, "bad.csv:3: column 1: 'abc' is not a number", NULL);
    expect_refused("w0\ninf\n", 2, "'inf' is not a finite number", NULL);
    expect_refused("count\n1.5\n", 2, "'1.5' is not an Integer", NULL);
    expect_refused("damped\nmaybe\n", 2, "bad.csv:2: column 1:", NULL);
    expect_refused("damped [deg]\n1\n", 2, "'damped' is Boolean; only a Real has a unit", NULL);
    expect_refused("angle [furlong]\n1\n", 2, "'furlong' is neither that unit nor one of its display units", NULL);
    expect_refused("angle []\n1\n", 2, "column 'angle []': the unit is empty", NULL);
    expect_refused("angle [deg]\n10deg\n", 2, "'10deg' is not a finite number in deg", NULL);
    expect_refused("w0\n\"1\n", 2, "bad.csv:2: an unterminated quote", NULL);
    /* options the table cannot change are checked once, before any row */
    expect_refused("w0\n1\n", 2, "--set: the model has no variable 'nosuch'",
                   (const char *const[]){"--set", "nosuch=1", NULL});
    expect_refused("w0\n1\n", 2, "--jobs '0': expected a whole number", (const char *const[]){"--jobs", "0", NULL});
    expect_refused("w0\n1\n", 2, "--sweep cannot be combined with --output",
                   (const char *const[]){"--output", "x.csv", NULL});
    char *in = wpath("in.csv");
    cu_write_text(in, "time,F\n0,1\n1,2\n");
    expect_refused("F,w0\n1,2\n", 2, "'F' is given both by the sweep table and by the input file",
                   (const char *const[]){"--input", in, NULL});
    free(in);
    char *err = RUN_EXPECT(2, "--jobs", "2", "x.fmu");
    CHECK(strstr(err, "--jobs needs --sweep TABLE.csv") != NULL, "--jobs alone");
    free(err);
    /* --rows outside the table or not a range */
    const char *table3 = "w0\n1\n2\n3\n";
    expect_refused(table3, 2, "--rows 2-4: the table has rows 1-3", (const char *const[]){"--rows", "2-4", NULL});
    expect_refused(table3, 2, "--rows 4-4: the table has rows 1-3", (const char *const[]){"--rows", "4", NULL});
    const char *bad_rows[] = {"0-2", "3-2", "0", "-1", "2-", "x", "1-2x", " 1", "1--2", "1-+2"};
    for (size_t i = 0; i < sizeof bad_rows / sizeof bad_rows[0]; i++)
        expect_refused(table3, 2, "expected A-B or A, whole row numbers from 1 with A <= B",
                       (const char *const[]){"--rows", bad_rows[i], NULL});
    err = RUN_EXPECT(2, "--rows", "1-2", "x.fmu");
    CHECK(strstr(err, "--rows needs --sweep TABLE.csv") != NULL, "--rows alone");
    free(err);
    err = RUN_EXPECT(2, "--no-timing", "x.fmu");
    CHECK(strstr(err, "--no-timing needs --sweep TABLE.csv") != NULL, "--no-timing alone");
    free(err);
}

static void t_units(void)
{
    char *table = wpath("units.csv"), *dir = wpath("sweep"), *f = fmu("Oscillator");
    /* column units (display units, an offset unit, the base unit) and units in plain cells */
    cu_write_text(table, "angle [deg],speed [rpm],temp [degC],w0 [rad/s],F\n"
                      "30,1500,25,3,0 N\n"
                      "-90,60,-273.15,1.5,0\n");
    cu_rm_tree(dir);
    RUN_OK("--sweep", table, "--jobs", "2", "--output-dir", dir, "--stop", "1", "--step", "0.1", f);
    static const double angle[] = {30.0, -90.0}, rpm[] = {1500.0, 60.0}, degc[] = {25.0, -273.15}, w[] = {3.0, 1.5};
    static const char *const single[][5] = {
        {"angle=30deg", "speed=1500rpm", "temp=25degC", "w0=3", "F=0"},
        {"angle=-90deg", "speed=60rpm", "temp=-273.15degC", "w0=1.5", "F=0"},
    };
    for (size_t r = 0; r < 2; r++) {
        char *rp = run_file(dir, r + 1);
        csv d;
        CHECK(csv_read(rp, &d) == 0 && d.nrows == 11, "no %s", rp);
        const double want_angle = angle[r] / DEG_FACTOR, want_speed = rpm[r] / RPM_FACTOR,
                     want_temp = degc[r] - DEGC_OFFSET;
        const double got_angle = csv_num(&d, 0, "angle_out"), got_speed = csv_num(&d, 0, "speed_out"),
                     got_temp = csv_num(&d, 0, "temp_out");
        fprintf(stderr, "row %zu: angle %.17g rad (%.17g), speed %.17g 1/s (%.17g), temp %.17g K (%.17g)\n", r + 1,
                got_angle, want_angle, got_speed, want_speed, got_temp, want_temp);
        CHECK(fabs(got_angle - want_angle) <= 1e-15 * fabs(want_angle), "row %zu angle", r + 1);
        CHECK(fabs(got_speed - want_speed) <= 1e-15 * fabs(want_speed), "row %zu speed", r + 1);
        CHECK(fabs(got_temp - want_temp) <= 1e-13, "row %zu temp", r + 1);
        const osc_case p = {w[r], 0.1, 1.0, 1.0, 0.0, 0.0, false};
        CHECK(max_err_x(&d, &p) < 1e-12, "row %zu: w0 [rad/s] not applied", r + 1);
        csv_free(&d);
        /* the same values through --set with units give the same bytes */
        char *sp = wpath("single.csv");
        const char *const *s = single[r];
        RUN_OK("--set", s[0], "--set", s[1], "--set", s[2], "--set", s[3], "--set", s[4], "--stop", "1", "--step",
               "0.1", "--output", sp, f);
        CHECK(same_file(rp, sp), "row %zu differs from --set with units", r + 1);
        free(sp);
        free(rp);
    }
    /* a unit in a cell of a plain column, as --set takes it */
    cu_write_text(table, "angle,speed\n10deg,120rpm\n0.5,2\n");
    cu_rm_tree(dir);
    RUN_OK("--sweep", table, "--jobs", "1", "--output-dir", dir, "--stop", "1", "--step", "0.5", f);
    static const double cell_angle[] = {10.0 / DEG_FACTOR, 0.5}, cell_speed[] = {2.0, 2.0};
    for (size_t r = 0; r < 2; r++) {
        char *rp = run_file(dir, r + 1);
        csv d;
        CHECK(csv_read(rp, &d) == 0 && d.nrows == 3, "no %s", rp);
        CHECK(fabs(csv_num(&d, 2, "angle_out") - cell_angle[r]) <= 1e-15 * cell_angle[r], "row %zu angle %s", r + 1,
              csv_str(&d, 2, "angle_out"));
        CHECK(fabs(csv_num(&d, 2, "speed_out") - cell_speed[r]) <= 1e-15 * cell_speed[r], "row %zu speed %s", r + 1,
              csv_str(&d, 2, "speed_out"));
        csv_free(&d);
        free(rp);
    }
    free(table);
    free(dir);
    free(f);
}

/* The project's vehicle FMU: instances in two threads at once give the bytes of separate
 * single-run processes; a positive rudder turns to port (psi falls), a negative one to
 * starboard. */
static void t_remus(void)
{
    const char *remus = getenv("SWEEP_CHECK_REMUS");
    CHECK(remus && access(remus, R_OK) == 0, "SWEEP_CHECK_REMUS (the REMUS100.fmu) is not readable");
    if (!remus || access(remus, R_OK) != 0) return;
    char *table = wpath("remus.csv"), *d1 = wpath("remus1"), *d2 = wpath("remus2");
    cu_write_text(table, "delta_r [deg],trim_speed\n5,1.54\n-5,1.54\n10,2.0\n-10,1.3\n");
    static const char *const sets[][2] = {{"delta_r=5deg", "trim_speed=1.54"},
                                          {"delta_r=-5deg", "trim_speed=1.54"},
                                          {"delta_r=10deg", "trim_speed=2.0"},
                                          {"delta_r=-10deg", "trim_speed=1.3"}};
    const char *opts[] = {"--stop", "6", "--step", "0.05", "--output-vars", "x,y,z,psi,u,r"};
    cu_rm_tree(d1);
    cu_rm_tree(d2);
    RUN_OK("--sweep", table, "--jobs", "2", "--output-dir", d2, opts[0], opts[1], opts[2], opts[3], opts[4], opts[5],
           remus);
    RUN_OK("--sweep", table, "--jobs", "1", "--output-dir", d1, opts[0], opts[1], opts[2], opts[3], opts[4], opts[5],
           remus);
    double psi_end[4] = {NAN, NAN, NAN, NAN};
    for (size_t r = 0; r < 4; r++) {
        char *a = run_file(d1, r + 1), *b = run_file(d2, r + 1), *sp = wpath("single.csv");
        RUN_OK("--set", sets[r][0], "--set", sets[r][1], opts[0], opts[1], opts[2], opts[3], opts[4], opts[5],
               "--output", sp, remus);
        CHECK(same_file(b, sp), "REMUS row %zu (2 threads) differs from a single run", r + 1);
        CHECK(same_file(a, b), "REMUS row %zu differs between --jobs 1 and 2", r + 1);
        csv d;
        CHECK(csv_read(b, &d) == 0 && d.nrows == 121, "no %s", b);
        psi_end[r] = csv_num(&d, d.nrows - 1, "psi");
        csv_free(&d);
        free(a);
        free(b);
        free(sp);
    }
    fprintf(stderr, "psi at 6 s: %+.4f (+5 deg) %+.4f (-5 deg) %+.4f (+10 deg) %+.4f (-10 deg) rad\n", psi_end[0],
            psi_end[1], psi_end[2], psi_end[3]);
    CHECK(psi_end[0] < -0.05 && psi_end[2] < -0.05, "a positive rudder must turn to port");
    CHECK(psi_end[1] > 0.05 && psi_end[3] > 0.05, "a negative rudder must turn to starboard");
    free(table);
    free(d1);
    free(d2);
}

static const cu_case TESTS[] = {
    {"rows_match_single", t_rows_match_single},
    {"jobs_identical", t_jobs_identical},
    {"summary", t_summary},
    {"rows", t_rows},
    {"failing_row", t_failing_row},
    {"bad_table", t_bad_table},
    {"units", t_units},
    {"remus", t_remus},
};

int main(int argc, char **argv)
{
    return cu_main(argc, argv, "sweep_check", TESTS, sizeof TESTS / sizeof TESTS[0], &g_fmurun, &g_fmudir,
                   &g_work);
}
