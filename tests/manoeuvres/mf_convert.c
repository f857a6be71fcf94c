/* Run CSV conversions and comparisons (see mf_convert.h). */
#include "mf_convert.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Name of column j without its "vehicle." prefix; "autopilot.X" -> "ap_X". */
static void plain_name(const char *in, char *out, size_t len)
{
    if (strncmp(in, "vehicle.", 8) == 0)
        snprintf(out, len, "%s", in + 8);
    else if (strncmp(in, "autopilot.", 10) == 0)
        snprintf(out, len, "ap_%s", in + 10);
    else
        snprintf(out, len, "%s", in);
}

static FILE *open_out(const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "manoeuvre: cannot write %s: %s\n", path, strerror(errno));
    return f;
}

static int close_out(FILE *f, const char *path)
{
    if (ferror(f) | (fclose(f) != 0)) {
        fprintf(stderr, "manoeuvre: error writing %s\n", path);
        return -1;
    }
    return 0;
}

int mf_write_plain(const mf_csv *c, const char *path)
{
    FILE *f = open_out(path);
    if (!f)
        return -1;
    for (int j = 0; j < c->ncols; j++) {
        char nm[MF_MAX_NAME + 8];
        plain_name(c->names[j], nm, sizeof nm);
        fprintf(f, "%s%s", j ? "," : "", nm);
    }
    fputc('\n', f);
    for (size_t i = 0; i < c->nrows; i++) {
        for (int j = 0; j < c->ncols; j++)
            fprintf(f, "%s%.17g", j ? "," : "", mf_csv_at(c, i, j));
        fputc('\n', f);
    }
    return close_out(f, path);
}

static const char *const INPUTS[] = {"delta_r", "delta_s", "delta_b", "n", "current_north",
                                     "current_east", "current_down"};
static const char *const OUTPUTS[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w",
                                      "p", "q", "r", "U"};
#define NIN (sizeof INPUTS / sizeof INPUTS[0])
#define NOUT (sizeof OUTPUTS / sizeof OUTPUTS[0])

static void write_row(FILE *f, const mf_csv *c, double t, size_t row, const int *cols, int n)
{
    fprintf(f, "%.17g", t);
    for (int j = 0; j < n; j++)
        fprintf(f, ",%.17g", mf_csv_at(c, row, cols[j]));
    fputc('\n', f);
}

int mf_write_crosscheck(const mf_csv *c, const char *dir, const char *model)
{
    const int jt = mf_csv_col(c, "time");
    int in[NIN], out[NOUT], nin = 0, nout = 0;
    const char *in_names[NIN], *out_names[NOUT];
    for (size_t k = 0; k < NIN; k++) {
        const int j = mf_csv_col(c, INPUTS[k]);
        if (j >= 0) { in[nin] = j; in_names[nin++] = INPUTS[k]; }
    }
    for (size_t k = 0; k < NOUT; k++) {
        const int j = mf_csv_col(c, OUTPUTS[k]);
        if (j >= 0) { out[nout] = j; out_names[nout++] = OUTPUTS[k]; }
    }
    if (jt < 0 || nin == 0 || nout < 6) {
        fprintf(stderr, "manoeuvre: crosscheck: the run lacks time, the inputs or the outputs\n");
        return -1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/%s_in.csv", dir, model);
    FILE *f = open_out(path);
    if (!f)
        return -1;
    fprintf(f, "time");
    for (int j = 0; j < nin; j++)
        fprintf(f, ",%s", in_names[j]);
    fputc('\n', f);
    for (size_t i = 0; i < c->nrows; i++) {
        const double t = mf_csv_at(c, i, jt);
        int changed = 0;
        for (int j = 0; j < nin && i > 0; j++)
            changed |= mf_csv_at(c, i, in[j]) != mf_csv_at(c, i - 1, in[j]);
        if (changed) /* the previous value holds up to t, the new one from t on */
            write_row(f, c, t, i - 1, in, nin);
        write_row(f, c, t, i, in, nin);
    }
    if (close_out(f, path) != 0)
        return -1;
    snprintf(path, sizeof path, "%s/%s_ref.csv", dir, model);
    if (!(f = open_out(path)))
        return -1;
    fprintf(f, "time");
    for (int j = 0; j < nout; j++)
        fprintf(f, ",%s", out_names[j]);
    fputc('\n', f);
    for (size_t i = 0; i < c->nrows; i++)
        write_row(f, c, mf_csv_at(c, i, jt), i, out, nout);
    return close_out(f, path);
}

static double wrapd(double a)
{
    return atan2(sin(a), cos(a));
}

int mf_mirror(const mf_csv *a, const mf_csv *b, double tol)
{
    static const char *const same[] = {"x", "z", "u", "w", "q", "theta", "U", "delta_s", "n"};
    static const char *const flip[] = {"y", "v", "p", "r", "phi", "delta_r"};
    const int ta = mf_csv_col(a, "time"), tb = mf_csv_col(b, "time");
    if (ta < 0 || tb < 0 || a->nrows != b->nrows) {
        fprintf(stderr, "manoeuvre: mirror: runs differ in length (%zu vs %zu rows)\n", a->nrows,
                b->nrows);
        return -1;
    }
    for (size_t i = 0; i < a->nrows; i++)
        if (fabs(mf_csv_at(a, i, ta) - mf_csv_at(b, i, tb)) > 1e-9) {
            fprintf(stderr, "manoeuvre: mirror: times differ at row %zu\n", i + 1);
            return -1;
        }
    int bad = 0, compared = 0;
    for (int pass = 0; pass < 3; pass++) {
        const char *const *list = pass == 0 ? same : pass == 1 ? flip : NULL;
        const size_t cnt = pass == 0 ? sizeof same / sizeof same[0]
                         : pass == 1 ? sizeof flip / sizeof flip[0] : 1;
        for (size_t k = 0; k < cnt; k++) {
            const char *nm = list ? list[k] : "psi";
            const int ja = mf_csv_col(a, nm), jb = mf_csv_col(b, nm);
            if (ja < 0 || jb < 0)
                continue;
            double d = 0.0;
            for (size_t i = 0; i < a->nrows; i++) {
                const double va = mf_csv_at(a, i, ja), vb = mf_csv_at(b, i, jb);
                const double e = pass == 0 ? vb - va : pass == 1 ? vb + va : wrapd(vb + va);
                d = fmax(d, fabs(e));
            }
            printf("mirror %-8s max |difference| %.3e%s\n", nm, d, d > tol ? "  > tolerance" : "");
            bad |= d > tol;
            compared++;
        }
    }
    if (compared < 8 || mf_csv_col(a, "y") < 0 || mf_csv_col(a, "psi") < 0) {
        fprintf(stderr, "manoeuvre: mirror: too few comparable columns (%d)\n", compared);
        return -1;
    }
    return bad;
}

int mf_compare(const mf_csv *ref, const mf_csv *run, double *pos_max, double *ang_max)
{
    const int tr = mf_csv_col(ref, "time"), tu = mf_csv_col(run, "time");
    if (tr < 0 || tu < 0) {
        fprintf(stderr, "manoeuvre: compare: a file has no time column\n");
        return -1;
    }
    *pos_max = *ang_max = 0.0;
    for (int j = 0; j < ref->ncols; j++) {
        if (j == tr)
            continue;
        const int k = mf_csv_col(run, ref->names[j]);
        if (k < 0) {
            fprintf(stderr, "manoeuvre: compare: the run has no column %s\n", ref->names[j]);
            return -1;
        }
        double d = 0.0;
        size_t m = 0, matched = 0;
        for (size_t i = 0; i < ref->nrows; i++) {
            const double t = mf_csv_at(ref, i, tr);
            while (m + 1 < run->nrows && mf_csv_at(run, m, tu) < t - 1e-9)
                m++;
            if (fabs(mf_csv_at(run, m, tu) - t) > 1e-9)
                continue;
            matched++;
            double e = mf_csv_at(run, m, k) - mf_csv_at(ref, i, j);
            if (!strcmp(ref->names[j], "psi"))
                e = wrapd(e);
            d = fmax(d, fabs(e));
        }
        if (matched != ref->nrows) {
            fprintf(stderr, "manoeuvre: compare: only %zu of %zu reference times in the run\n",
                    matched, ref->nrows);
            return -1;
        }
        printf("compare %-6s max |run - ref| %.3e\n", ref->names[j], d);
        const char *nm = ref->names[j];
        if (!strcmp(nm, "x") || !strcmp(nm, "y") || !strcmp(nm, "z"))
            *pos_max = fmax(*pos_max, d);
        if (!strcmp(nm, "phi") || !strcmp(nm, "theta") || !strcmp(nm, "psi"))
            *ang_max = fmax(*ang_max, d);
    }
    return 0;
}
