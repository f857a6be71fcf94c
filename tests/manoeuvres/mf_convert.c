/* Run CSV conversions and comparisons (see mf_convert.h). */
#include "mf_convert.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

/* the vehicle inputs when the caller names none */
static const char *const INPUTS[] = {"delta_r", "delta_s", "delta_b", "n", "current_north",
                                     "current_east", "current_down"};
/* The cross-check rules recommend at most 10 variables in the reference: position,
 * attitude, surge speed, the pitch and yaw rates (the manoeuvres' own signals) and U. */
static const char *const OUTPUTS[] = {"x", "y", "z", "phi", "theta", "psi", "u", "q", "r", "U"};
#define NIN_DEFAULT (sizeof INPUTS / sizeof INPUTS[0])
#define NIN 64
#define NOUT (sizeof OUTPUTS / sizeof OUTPUTS[0])
/* the rules' limit for a CSV file (1 MB), less a margin */
#define MF_XC_MAX_BYTES 950000

/* Shortest %g form that reads back as exactly v: a replay from the file then sees the very
 * doubles of the run, and the file stays small. Returns the length. */
static int fmt_exact(char *buf, size_t len, double v)
{
    int n = 0;
    for (int p = 1; p <= 17; p++) {
        n = snprintf(buf, len, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    return n;
}

/* One CSV row (time, then columns cols of row) into f; returns the bytes written. */
static size_t write_row(FILE *f, const mf_csv *c, size_t row, int jt, const int *cols, int n)
{
    char buf[40];
    size_t bytes = (size_t)fmt_exact(buf, sizeof buf, mf_csv_at(c, row, jt)) + 1;
    if (f)
        fputs(buf, f);
    for (int j = 0; j < n; j++) {
        bytes += (size_t)fmt_exact(buf, sizeof buf, mf_csv_at(c, row, cols[j])) + 1;
        if (f)
            fprintf(f, ",%s", buf);
    }
    if (f)
        fputc('\n', f);
    return bytes;
}

/* Header line with every name in double quotes, as the cross-check CSV rules ask. */
static void write_header(FILE *f, const char *const *names, int n)
{
    fprintf(f, "\"time\"");
    for (int j = 0; j < n; j++)
        fprintf(f, ",\"%s\"", names[j]);
    fputc('\n', f);
}

int mf_write_crosscheck(const mf_csv *c, const char *dir, const char *model, const char *inputs,
                        double *interval)
{
    const int jt = mf_csv_col(c, "time");
    int in[NIN], out[NOUT], nin = 0, nout = 0;
    const char *in_names[NIN], *out_names[NOUT];
    char list[NIN * MF_MAX_NAME];
    const char *names[NIN];
    size_t nnames = 0;
    if (inputs) {
        snprintf(list, sizeof list, "%s", inputs);
        char *save = NULL;
        for (char *tok = strtok_r(list, ",", &save); tok && nnames < NIN;
             tok = strtok_r(NULL, ",", &save))
            names[nnames++] = tok;
    } else {
        for (size_t k = 0; k < NIN_DEFAULT; k++)
            names[nnames++] = INPUTS[k];
    }
    for (size_t k = 0; k < nnames; k++) {
        const int j = mf_csv_col(c, names[k]);
        if (j >= 0) {
            in[nin] = j;
            in_names[nin++] = names[k];
        } else if (inputs) { /* a named input must be in the run, or the replay would guess */
            fprintf(stderr, "manoeuvre: crosscheck: the run did not record the input %s\n", names[k]);
            return -1;
        }
    }
    for (size_t k = 0; k < NOUT; k++) {
        const int j = mf_csv_col(c, OUTPUTS[k]);
        if (j >= 0) { out[nout] = j; out_names[nout++] = OUTPUTS[k]; }
    }
    if (jt < 0 || nin == 0 || nout < 6 || c->nrows < 2) {
        fprintf(stderr, "manoeuvre: crosscheck: the run lacks time, the inputs or the outputs\n");
        return -1;
    }
    /* The inputs of a co-simulation FMU are set at the communication points and held over
     * each step, so one row per communication point is the exact input; it cannot be
     * thinned without changing the run. */
    size_t in_bytes = 0, ref_bytes = 0;
    for (size_t i = 0; i < c->nrows; i++) {
        in_bytes += write_row(NULL, c, i, jt, in, nin);
        ref_bytes += write_row(NULL, c, i, jt, out, nout);
    }
    if (in_bytes > MF_XC_MAX_BYTES) {
        fprintf(stderr, "manoeuvre: crosscheck: %s_in.csv would have %zu bytes, over the "
                "cross-check limit of 1 MB: shorten the run or lengthen its step\n", model, in_bytes);
        return -1;
    }
    /* The reference may be thinned: every stride-th communication point, a stride that
     * divides the run where one does, and always the last row (the rules want StopTime). */
    const size_t last = c->nrows - 1;
    size_t stride = (ref_bytes + MF_XC_MAX_BYTES - 1) / MF_XC_MAX_BYTES;
    if (stride < 1)
        stride = 1;
    for (size_t s = stride; s <= 2 * stride; s++)
        if (last % s == 0) { stride = s; break; }
    *interval = mf_csv_at(c, stride, jt) - mf_csv_at(c, 0, jt);

    char path[4096];
    snprintf(path, sizeof path, "%s/%s_in.csv", dir, model);
    FILE *f = open_out(path);
    if (!f)
        return -1;
    write_header(f, in_names, nin);
    for (size_t i = 0; i < c->nrows; i++)
        write_row(f, c, i, jt, in, nin);
    if (close_out(f, path) != 0)
        return -1;
    snprintf(path, sizeof path, "%s/%s_ref.csv", dir, model);
    if (!(f = open_out(path)))
        return -1;
    write_header(f, out_names, nout);
    for (size_t i = 0; i <= last; i += stride)
        write_row(f, c, i, jt, out, nout);
    if (last % stride != 0)
        write_row(f, c, last, jt, out, nout);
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
