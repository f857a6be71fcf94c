/* manoeuvre_figures: ITTC-style figures of a manoeuvre run (a CSV of fmurun or of
 * fmurun --system), checks of those figures against bands, and the conversions the
 * manoeuvre targets need.
 *
 *   manoeuvre_figures turning  RUN.csv --execute T [--length L]        [FIGURE OPTIONS]
 *   manoeuvre_figures zigzag-h RUN.csv --execute T --angle DEG         [FIGURE OPTIONS]
 *   manoeuvre_figures zigzag-v RUN.csv --execute T --angle DEG         [FIGURE OPTIONS]
 *   manoeuvre_figures depth    RUN.csv --execute T --target Z          [FIGURE OPTIONS]
 *   manoeuvre_figures survey   RUN.csv --waypoints FILE --radius R     [FIGURE OPTIONS]
 *   manoeuvre_figures steady   RUN.csv --from T                        [FIGURE OPTIONS]
 *   manoeuvre_figures hold     RUN.csv --from T --heading DEG          [FIGURE OPTIONS]
 *     FIGURE OPTIONS: --out FIG.tsv (name, value, unit, meaning), --gp FIG.gp (gnuplot
 *     variables fig_NAME), --check SPEC (repeatable): NAME:LO:HI (either bound may be
 *     empty), A>B or A<B (figure names or numbers). Exit 1 if a check fails.
 *   manoeuvre_figures plain      SYS.csv OUT.csv      system CSV -> single-FMU names
 *   manoeuvre_figures crosscheck SYS.csv DIR MODEL [IN,IN...]  DIR/MODEL_in.csv, _ref.csv;
 *                                                     prints OutputIntervalLength of the ref
 *   manoeuvre_figures compare    REF.csv RUN.csv [POS_TOL ANG_TOL]
 *   manoeuvre_figures mirror     A.csv B.csv TOL      B is A mirrored in the x-z plane
 *   manoeuvre_figures table      OUT.md TITLE=FIG.tsv ...   markdown table of figure files
 *   manoeuvre_figures validate   ROWS.txt FIGDIR OUT.md     published vs ours, band check
 * Exit status: 0 fine, 1 a check failed, 2 usage or input error. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_convert.h"
#include "mf_csv.h"
#include "mf_figures.h"

#define PI 3.14159265358979323846
#define MAX_CHECKS 64

static int usage(void)
{
    fputs("usage: manoeuvre_figures turning|zigzag-h|zigzag-v|depth|survey|steady|hold RUN.csv "
          "[--execute T] [--angle DEG] [--target Z] [--waypoints F] [--radius R] [--from T] "
          "[--heading DEG] [--length L] [--out FIG.tsv] [--gp FIG.gp] [--check SPEC]...\n"
          "       manoeuvre_figures plain SYS.csv OUT.csv | crosscheck SYS.csv DIR MODEL [INPUTS] | "
          "compare REF RUN [POS_TOL ANG_TOL] | mirror A B TOL | table OUT.md TITLE=FIG.tsv... | "
          "validate ROWS.txt FIGDIR OUT.md\n",
          stderr);
    return 2;
}

static int num(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && errno == 0 && isfinite(*v) ? 0 : -1;
}

/* A check operand: a number or a figure's value. */
static int operand(const mf_figs *F, const char *s, double *v)
{
    if (num(s, v) == 0)
        return 0;
    const mf_fig *f = mf_find(F, s);
    if (!f) {
        fprintf(stderr, "manoeuvre: check: no figure '%s'\n", s);
        return -1;
    }
    *v = f->value;
    return 0;
}

/* Evaluates one SPEC; 0 pass, 1 fail, -1 malformed. */
static int check(const mf_figs *F, const char *spec)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", spec);
    char *op = strpbrk(buf, "<>");
    if (op) {
        const char c = *op;
        *op = '\0';
        double a, b;
        if (operand(F, buf, &a) || operand(F, op + 1, &b))
            return -1;
        const int ok = c == '>' ? a > b : a < b;
        printf("check %-40s %s (%.6g %c %.6g)\n", spec, ok ? "ok" : "FAILED", a, c, b);
        return !ok;
    }
    char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2) {
        fprintf(stderr, "manoeuvre: check '%s': expected NAME:LO:HI, A>B or A<B\n", spec);
        return -1;
    }
    *c1 = *c2 = '\0';
    const mf_fig *f = mf_find(F, buf);
    double lo = -INFINITY, hi = INFINITY;
    if (!f || (c1[1] && num(c1 + 1, &lo)) || (c2[1] && num(c2 + 1, &hi))) {
        fprintf(stderr, "manoeuvre: check '%s': unknown figure or bad bound\n", spec);
        return -1;
    }
    const int ok = f->value >= lo && f->value <= hi;
    printf("check %-40s %s (%.6g %s)\n", spec, ok ? "ok" : "FAILED", f->value, f->unit);
    return !ok;
}

static int write_figs(const mf_figs *F, const char *tsv, const char *gp)
{
    if (tsv) {
        FILE *f = fopen(tsv, "w");
        if (!f) {
            fprintf(stderr, "manoeuvre: cannot write %s\n", tsv);
            return -1;
        }
        for (int i = 0; i < F->n; i++)
            fprintf(f, "%s\t%.10g\t%s\t%s\n", F->f[i].name, F->f[i].value, F->f[i].unit,
                    F->f[i].desc);
        if (fclose(f) != 0)
            return -1;
    }
    if (gp) {
        FILE *f = fopen(gp, "w");
        if (!f) {
            fprintf(stderr, "manoeuvre: cannot write %s\n", gp);
            return -1;
        }
        for (int i = 0; i < F->n; i++) {
            char nm[64];
            snprintf(nm, sizeof nm, "%s", F->f[i].name);
            for (char *p = nm; *p; p++)
                if (!isalnum((unsigned char)*p))
                    *p = '_';
            if (isfinite(F->f[i].value))
                fprintf(f, "fig_%s = %.10g\n", nm, F->f[i].value);
            else
                fprintf(f, "fig_%s = NaN\n", nm);
        }
        if (fclose(f) != 0)
            return -1;
    }
    return 0;
}

/* The figure commands. */
static int figures(const char *kind, int argc, char **argv)
{
    double execute = 0, angle = NAN, target = NAN, radius = NAN, from = 0, heading = NAN, length = 0;
    const char *wp = NULL, *tsv = NULL, *gp = NULL, *checks[MAX_CHECKS];
    int nchecks = 0;
    for (int i = 3; i < argc; i++) {
        const char *o = argv[i];
        if (i + 1 >= argc)
            return usage();
        const char *v = argv[++i];
        double d = 0;
        const int isnum = num(v, &d) == 0;
        if (!strcmp(o, "--execute") && isnum) execute = d;
        else if (!strcmp(o, "--angle") && isnum) angle = d * PI / 180.0;
        else if (!strcmp(o, "--target") && isnum) target = d;
        else if (!strcmp(o, "--radius") && isnum) radius = d;
        else if (!strcmp(o, "--from") && isnum) from = d;
        else if (!strcmp(o, "--heading") && isnum) heading = d * PI / 180.0;
        else if (!strcmp(o, "--length") && isnum) length = d;
        else if (!strcmp(o, "--waypoints")) wp = v;
        else if (!strcmp(o, "--out")) tsv = v;
        else if (!strcmp(o, "--gp")) gp = v;
        else if (!strcmp(o, "--check") && nchecks < MAX_CHECKS) checks[nchecks++] = v;
        else {
            fprintf(stderr, "manoeuvre: bad option %s %s\n", o, v);
            return usage();
        }
    }
    mf_csv c;
    if (mf_csv_read(argv[2], &c) != 0)
        return 2;
    static mf_figs F; /* large; one per process */
    memset(&F, 0, sizeof F);
    int rc;
    if (!strcmp(kind, "turning"))
        rc = mf_turning(&c, execute, length, &F);
    else if (!strcmp(kind, "zigzag-h") || !strcmp(kind, "zigzag-v"))
        rc = isfinite(angle) ? mf_zigzag(&c, kind[7] == 'v', execute, angle, &F) : -2;
    else if (!strcmp(kind, "depth"))
        rc = isfinite(target) ? mf_depth(&c, execute, target, &F) : -2;
    else if (!strcmp(kind, "survey"))
        rc = wp && isfinite(radius) ? mf_survey(&c, wp, radius, &F) : -2;
    else if (!strcmp(kind, "steady"))
        rc = mf_steady(&c, from, &F);
    else if (!strcmp(kind, "hold"))
        rc = isfinite(heading) ? mf_hold(&c, from, heading, &F) : -2;
    else
        rc = -2;
    mf_csv_free(&c);
    if (rc == -2)
        return usage();
    if (rc != 0)
        return 2;
    for (int i = 0; i < F.n; i++)
        printf("%-28s %14.6g %-6s %s\n", F.f[i].name, F.f[i].value, F.f[i].unit, F.f[i].desc);
    if (write_figs(&F, tsv, gp) != 0)
        return 2;
    int failed = 0;
    for (int i = 0; i < nchecks; i++) {
        const int r = check(&F, checks[i]);
        if (r < 0)
            return 2;
        failed += r;
    }
    if (failed)
        fprintf(stderr, "manoeuvre: %d of %d checks failed\n", failed, nchecks);
    return failed ? 1 : 0;
}

/* Markdown table of several figure files. */
static int table(int argc, char **argv)
{
    if (argc < 4)
        return usage();
    FILE *out = fopen(argv[2], "w");
    if (!out) {
        fprintf(stderr, "manoeuvre: cannot write %s\n", argv[2]);
        return 2;
    }
    fprintf(out, "# Manoeuvre figures\n\nGenerated by `cmake --build build --target manoeuvres` "
                 "(tests/manoeuvres). Angles in degrees, times from the execute.\n");
    int rc = 0;
    for (int i = 3; i < argc; i++) {
        char title[512];
        snprintf(title, sizeof title, "%s", argv[i]);
        char *eq = strrchr(title, '='); /* titles may hold "=", paths do not */
        if (!eq) {
            rc = 2;
            break;
        }
        *eq = '\0';
        FILE *f = fopen(eq + 1, "r");
        if (!f) {
            fprintf(stderr, "manoeuvre: cannot open %s\n", eq + 1);
            rc = 2;
            break;
        }
        fprintf(out, "\n## %s\n\n| figure | value | unit | meaning |\n|---|---:|---|---|\n", title);
        char line[1024];
        while (fgets(line, sizeof line, f)) {
            line[strcspn(line, "\r\n")] = '\0';
            /* name, value, unit (may be empty), meaning */
            char *field[4] = {line, NULL, NULL, NULL};
            for (int k = 1; k < 4 && field[k - 1]; k++) {
                char *tab = strchr(field[k - 1], '\t');
                if (tab) {
                    *tab = '\0';
                    field[k] = tab + 1;
                }
            }
            if (!field[1])
                continue;
            fprintf(out, "| %s | %.4g | %s | %s |\n", field[0], strtod(field[1], NULL),
                    field[2] ? field[2] : "", field[3] ? field[3] : "");
        }
        fclose(f);
    }
    if (fclose(out) != 0)
        rc = 2;
    return rc;
}

/* Splits line at '|' into at most max trimmed fields; returns the count. */
static int split_bar(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    while (n < max) {
        char *bar = strchr(p, '|');
        if (bar)
            *bar = '\0';
        while (isspace((unsigned char)*p))
            p++;
        char *e = p + strlen(p);
        while (e > p && isspace((unsigned char)e[-1]))
            *--e = '\0';
        f[n++] = p;
        if (!bar)
            break;
        p = bar + 1;
    }
    return n;
}

/* The value of figure name in the figure file path; 0 or -1. */
static int figure_value(const char *path, const char *name, double *v)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "manoeuvre: validate: cannot open %s\n", path);
        return -1;
    }
    char line[1024];
    int rc = -1;
    while (rc && fgets(line, sizeof line, f)) {
        char *tab = strchr(line, '\t');
        if (tab && (size_t)(tab - line) == strlen(name) && !strncmp(line, name, strlen(name))) {
            *v = strtod(tab + 1, NULL);
            rc = 0;
        }
    }
    fclose(f);
    if (rc)
        fprintf(stderr, "manoeuvre: validate: %s has no figure %s\n", path, name);
    return rc;
}

/* Published figures against ours: the table (markdown) and the band check. Rows of FILE:
 * quantity | published | unit | source | scenario | figure | band | why the band. */
static int validate(int argc, char **argv)
{
    if (argc != 5)
        return usage();
    FILE *in = fopen(argv[2], "r");
    if (!in) {
        fprintf(stderr, "manoeuvre: cannot open %s\n", argv[2]);
        return 2;
    }
    char md[16384];
    size_t len = 0;
    len += (size_t)snprintf(md + len, sizeof md - len,
        "| quantity | published | ours | difference | band | source of the published figure |\n"
        "|---|---:|---:|---:|---:|---|\n");
    char notes[8192];
    size_t nlen = 0;
    notes[0] = '\0';
    char line[2048];
    int rows = 0, bad = 0, err = 0;
    while (fgets(line, sizeof line, in)) {
        line[strcspn(line, "\r\n")] = '\0';
        if (!line[0] || line[0] == '#')
            continue;
        char *f[8];
        double pub, band, ours;
        if (split_bar(line, f, 8) != 8 || num(f[1], &pub) || num(f[6], &band)) {
            fprintf(stderr, "manoeuvre: %s: bad row '%s'\n", argv[2], line);
            err = 1;
            continue;
        }
        char path[4096];
        snprintf(path, sizeof path, "%s/%s_figures.tsv", argv[3], f[4]);
        if (figure_value(path, f[5], &ours) != 0) {
            err = 1;
            continue;
        }
        const double d = ours - pub;
        const int ok = fabs(d) <= band;
        rows++;
        bad += !ok;
        if (len < sizeof md)
            len += (size_t)snprintf(md + len, sizeof md - len,
                                    "| %s | %.4g %s | %.4g %s | %+.3g %s (%+.1f %%) | +-%.3g %s%s | %s |\n",
                                    f[0], pub, f[2], ours, f[2], d, f[2], 100.0 * d / fabs(pub), band,
                                    f[2], ok ? "" : " **OUT**", f[3]);
        if (nlen < sizeof notes)
            nlen += (size_t)snprintf(notes + nlen, sizeof notes - nlen, "- %s: band +-%.3g %s: %s\n",
                                     f[0], band, f[2], f[7]);
    }
    fclose(in);
    FILE *out = fopen(argv[4], "w");
    if (!out) {
        fprintf(stderr, "manoeuvre: cannot write %s\n", argv[4]);
        return 2;
    }
    fprintf(out, "%s\nBands:\n%s", md, notes);
    if (fclose(out) != 0)
        return 2;
    printf("%s\nBands:\n%s", md, notes);
    if (err || rows == 0)
        return 2;
    if (bad)
        fprintf(stderr, "manoeuvre: %d of %d validation figures outside their band\n", bad, rows);
    return bad ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc < 3)
        return usage();
    const char *cmd = argv[1];
    if (!strcmp(cmd, "table"))
        return table(argc, argv);
    if (!strcmp(cmd, "validate"))
        return validate(argc, argv);
    if (!strcmp(cmd, "plain") || !strcmp(cmd, "crosscheck") || !strcmp(cmd, "compare") ||
        !strcmp(cmd, "mirror")) {
        if (argc < 4)
            return usage();
        mf_csv a;
        if (mf_csv_read(argv[2], &a) != 0)
            return 2;
        int rc = 2;
        if (!strcmp(cmd, "plain")) {
            rc = mf_write_plain(&a, argv[3]) ? 2 : 0;
        } else if (!strcmp(cmd, "crosscheck")) {
            double interval = 0.0;
            rc = (argc == 5 || argc == 6) &&
                         mf_write_crosscheck(&a, argv[3], argv[4], argc == 6 ? argv[5] : NULL,
                                             &interval) == 0
                     ? 0
                     : 2;
            if (rc == 0) /* for the _ref.opt (run_manoeuvre.cmake) */
                printf("OutputIntervalLength %.15g\n", interval);
        } else {
            mf_csv b;
            if (mf_csv_read(argv[3], &b) == 0) {
                if (!strcmp(cmd, "mirror")) {
                    double tol;
                    if (argc == 5 && num(argv[4], &tol) == 0) {
                        const int m = mf_mirror(&a, &b, tol);
                        rc = m < 0 ? 2 : m;
                    }
                } else {
                    double pos, ang, ptol = INFINITY, atol = INFINITY;
                    if ((argc == 4 || (argc == 6 && !num(argv[4], &ptol) && !num(argv[5], &atol))) &&
                        mf_compare(&a, &b, &pos, &ang) == 0) {
                        printf("compare: largest position difference %.3e m, angle %.3e rad\n", pos, ang);
                        rc = pos <= ptol && ang <= atol ? 0 : 1;
                        if (rc)
                            fprintf(stderr, "manoeuvre: replay differs beyond %g m / %g rad\n", ptol, atol);
                    }
                }
                mf_csv_free(&b);
            }
        }
        mf_csv_free(&a);
        return rc;
    }
    return figures(cmd, argc, argv);
}
