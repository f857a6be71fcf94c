/* Fuzz target: the harness's input-CSV reader (fr_input_load) against a fixed model
 * description with an input of every type, display units with offsets and extreme
 * factors, and a name holding brackets (fuzz_csv_model.h). Each input is written to a
 * scratch file. A file that loads must evaluate at and between its rows to finite values
 * with finite slopes, bounded by the row values. */
#include <math.h>
#include <string.h>

#include "fr_input.h"
#include "fr_md.h"
#include "fuzz_common.h"
#include "fuzz_csv_model.h"

/* The description is parsed once and only read afterwards. */
static fr_model_description model;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fr_error err;
    if (fr_md_load_memory(model_xml, sizeof model_xml - 1, "fuzzcsv.xml", &model, &err) != 0) {
        fprintf(stderr, "fuzz_csv: the built-in model description is refused: %s\n", err.msg);
        abort();
    }
    return 0;
}

/* Times to probe: the number that starts each data line (as far as it parses), so the
 * evaluation is checked at the rows' own times and between them. */
static size_t probe_times(const uint8_t *data, size_t size, double *t, size_t max)
{
    size_t n = 0, i = 0;
    int header = 1;
    char buf[128];
    while (i < size && n < max) {
        size_t j = i;
        while (j < size && data[j] != '\n') j++;
        size_t k = i;
        while (k < j && (data[k] == ' ' || data[k] == '\t' || data[k] == '"')) k++;
        if (k < j && data[k] != '#' && data[k] != '\r') {
            if (header) {
                header = 0;
            } else {
                size_t len = j - k < sizeof buf - 1 ? j - k : sizeof buf - 1;
                memcpy(buf, data + k, len);
                buf[len] = '\0';
                char *end;
                double x = strtod(buf, &end);
                if (end != buf && isfinite(x)) t[n++] = x;
            }
        }
        i = j + 1;
    }
    return n;
}

/* Value of a Real column at t, checked finite (with a finite slope). */
static double real_at(const fr_input *in, size_t c, double t)
{
    fr_value v;
    double slope = -1.0;
    fr_input_value(in, c, t, &v, &slope);
    FUZZ_CHECK(v.type == FR_REAL);
    if (!isfinite(v.real) || !isfinite(slope)) {
        fprintf(stderr, "column %s at t = %.17g: value %.17g, slope %.17g\n",
                fr_input_variable(in, c)->name, t, v.real, slope);
        abort();
    }
    if (!fr_input_interpolated(in, c)) FUZZ_CHECK(slope == 0.0);
    return v.real;
}

static void check_column(const fr_input *in, size_t c, const double *t, size_t nt)
{
    fr_value v;
    fr_type type = fr_base_type(fr_input_variable(in, c)->type);
    if (type != FR_REAL) {
        for (size_t i = 0; i < nt; i++) {
            fr_input_value(in, c, t[i], &v, NULL);
            FUZZ_CHECK(v.type == type);
            if (type == FR_STRING) FUZZ_CHECK(v.string != NULL);
        }
        fr_input_value(in, c, -1e300, &v, NULL);
        FUZZ_CHECK(type != FR_STRING || v.string != NULL);
        return;
    }
    /* row values bound everything in between: interpolation is a convex combination */
    double lo = real_at(in, c, -1e300), hi = lo;
    for (size_t i = 0; i < nt; i++) {
        double x = real_at(in, c, t[i]);
        lo = fmin(lo, x);
        hi = fmax(hi, x);
    }
    double x = real_at(in, c, 1e300);
    lo = fmin(lo, x);
    hi = fmax(hi, x);
    double slack = 1e-12 * fmax(fabs(lo), fabs(hi));
    if (nt != fr_input_rows(in)) return; /* some row's time was not probed: no bound */
    /* an event (or rows closer than the reader's time slack) hides a row's value from
       evaluation at the row times, though it still bounds the segment before it */
    for (size_t i = 0; i + 1 < nt; i++)
        if (!(t[i + 1] - t[i] > 1e-11 * fmax(1.0, fmax(fabs(t[i]), fabs(t[i + 1]))))) return;
    for (size_t i = 0; i + 1 < nt; i++) {
        double m = t[i] / 2 + t[i + 1] / 2;
        double y = real_at(in, c, m);
        if (y < lo - slack || y > hi + slack) {
            fprintf(stderr, "column %s at t = %.17g: %.17g outside the row values [%.17g, %.17g]\n",
                    fr_input_variable(in, c)->name, m, y, lo, hi);
            abort();
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!model.n_vars) LLVMFuzzerInitialize(NULL, NULL);
    char path[4200];
    snprintf(path, sizeof path, "%s/in.csv", fuzz_scratch_dir());
    fuzz_write_file(path, data, size);
    fr_error err;
    memset(&err, 'x', sizeof err);
    fr_input *in = fr_input_load(path, &model, &err);
    if (!in) {
        FUZZ_CHECK(memchr(err.msg, '\0', sizeof err.msg) != NULL && err.msg[0] != '\0');
        return 0;
    }
    FUZZ_CHECK(fr_input_rows(in) > 0);
    double t[256];
    size_t nt = probe_times(data, size, t, sizeof t / sizeof t[0]);
    for (size_t c = 0; c < fr_input_columns(in); c++) {
        const fr_variable *var = fr_input_variable(in, c);
        FUZZ_CHECK(var != NULL);
        FUZZ_CHECK(var->causality == FR_CAUS_INPUT || var->causality == FR_CAUS_PARAMETER);
        check_column(in, c, t, nt);
    }
    fr_input_free(in);
    return 0;
}
