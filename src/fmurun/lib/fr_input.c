/* Input CSV (see fr_input.h). Every cell is converted once at load time (to the
 * variable's unit), so evaluating at a communication point is a binary search and one
 * interpolation per column. */
#include "fr_input.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fr_csv.h"
#include "port.h"

typedef struct column {
    const fr_variable *var;
    bool interpolate;
    double *num; /* Real, Integer (exact in a double), Boolean 0/1 */
    char **str;  /* String */
} column;

struct fr_input {
    size_t nrows, ncols, cap;
    double *time;
    column *cols;
    /* scratch for fr_input_apply, sized ncols */
    fmi2ValueReference *vr;
    double *real;
    fmi2Integer *integer;
    fmi2Boolean *boolean;
    fmi2String *string;
    fmi2Integer *order;
};

static void trim(char **s)
{
    char *p = *s;
    while (*p == ' ' || *p == '\t') p++;
    size_t n = strlen(p);
    while (n > 0 && (p[n - 1] == ' ' || p[n - 1] == '\t' || p[n - 1] == '\r')) p[--n] = '\0';
    *s = p;
}

void fr_input_free(fr_input *in)
{
    if (!in) return;
    for (size_t c = 0; c < in->ncols; c++) {
        free(in->cols[c].num);
        if (in->cols[c].str) {
            for (size_t r = 0; r < in->nrows; r++) free(in->cols[c].str[r]);
            free(in->cols[c].str);
        }
    }
    free(in->cols);
    free(in->time);
    free(in->vr);
    free(in->real);
    free(in->integer);
    free(in->boolean);
    free(in->string);
    free(in->order);
    free(in);
}

/* Resolves a header cell: the exact variable name, else "NAME [UNIT]". */
static const fr_variable *header_variable(const fr_model_description *md, char *cell, char **unit)
{
    *unit = NULL;
    const fr_variable *v = fr_md_find(md, cell);
    if (v) return v;
    size_t n = strlen(cell);
    char *open = strrchr(cell, '[');
    if (n < 3 || cell[n - 1] != ']' || !open || open == cell) return NULL;
    cell[n - 1] = '\0';
    *unit = open + 1;
    trim(unit);
    char *end = open;
    while (end > cell && (end[-1] == ' ' || end[-1] == '\t')) end--;
    *end = '\0';
    return fr_md_find(md, cell);
}

/* Slope of a segment; the difference of two finite values can overflow where the slope
 * itself does not. Non-finite only when the slope is beyond a double (refused at load). */
static double segment_slope(double x0, double x1, double dt)
{
    double s = (x1 - x0) / dt;
    return isfinite(s) ? s : x1 / dt - x0 / dt;
}

static int grow(fr_input *in)
{
    size_t cap = in->cap ? in->cap * 2 : 256;
    double *t = realloc(in->time, cap * sizeof *t);
    if (!t) return -1;
    in->time = t;
    for (size_t c = 0; c < in->ncols; c++) {
        column *col = &in->cols[c];
        if (col->num) {
            double *p = realloc(col->num, cap * sizeof *p);
            if (!p) return -1;
            col->num = p;
        } else {
            char **p = realloc(col->str, cap * sizeof *p);
            if (!p) return -1;
            col->str = p;
        }
    }
    in->cap = cap;
    return 0;
}

fr_input *fr_input_load(const char *path, const fr_model_description *md, fr_error *err)
{
    FILE *f = port_fopen(path, "rb");
    if (!f) {
        fr_error_set(err, "cannot open input file '%s': %s", path, strerror(errno));
        return NULL;
    }
    fr_input *in = calloc(1, sizeof *in);
    char *line = NULL;
    size_t linecap = 0;
    fr_csv_row row = {0};
    double *factor = NULL, *offset = NULL;
    long lineno = 0;
    bool have_header = false;
    if (!in) goto oom;
    for (;;) {
        errno = 0;
        ssize_t len = port_getline(&line, &linecap, f);
        if (len < 0) {
            if (ferror(f)) {
                fr_error_set(err, "%s: read error: %s", path, strerror(errno));
                goto fail;
            }
            break;
        }
        lineno++;
        while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
        char *p = line;
        while (*p == ' ' || *p == '\t') p++;
        if (*p == '\0' || *p == '#') continue;
        if (fr_csv_split(line, &row) != 0) {
            fr_error_set(err, "%s:%ld: malformed CSV line (unterminated quote?)", path, lineno);
            goto fail;
        }
        if (!have_header) {
            have_header = true;
            if (row.n < 1) {
                fr_error_set(err, "%s:%ld: empty header", path, lineno);
                goto fail;
            }
            in->ncols = row.n - 1;
            in->cols = calloc(in->ncols ? in->ncols : 1, sizeof *in->cols);
            factor = calloc(in->ncols ? in->ncols : 1, sizeof *factor);
            offset = calloc(in->ncols ? in->ncols : 1, sizeof *offset);
            if (!in->cols || !factor || !offset) goto oom;
            for (size_t c = 0; c < in->ncols; c++) {
                char *cell = row.fields[c + 1];
                trim(&cell);
                char shown[128];
                snprintf(shown, sizeof shown, "%s", cell);
                char *unit;
                const fr_variable *v = header_variable(md, cell, &unit);
                if (!v) {
                    fr_error_set(err, "%s:%ld: column '%s' is not a variable of the model", path, lineno, shown);
                    goto fail;
                }
                bool tunable = v->causality == FR_CAUS_PARAMETER && v->variability == FR_VAR_TUNABLE;
                if (v->causality != FR_CAUS_INPUT && !tunable) {
                    fr_error_set(err, "%s:%ld: column '%s' is not an input (causality=%s, variability=%s)", path,
                                 lineno, shown, fr_causality_name(v->causality), fr_variability_name(v->variability));
                    goto fail;
                }
                for (size_t k = 0; k < c; k++)
                    if (in->cols[k].var == v) {
                        fr_error_set(err, "%s:%ld: variable '%s' has two columns", path, lineno, v->name);
                        goto fail;
                    }
                in->cols[c].var = v;
                in->cols[c].interpolate = v->type == FR_REAL && v->variability == FR_VAR_CONTINUOUS &&
                                          v->causality == FR_CAUS_INPUT;
                factor[c] = 1.0;
                offset[c] = 0.0;
                if (unit) {
                    if (v->type != FR_REAL) {
                        fr_error_set(err, "%s:%ld: column '%s': only Real columns can have a unit", path, lineno, shown);
                        goto fail;
                    }
                    /* Keep the display unit's own factor and offset (si = (x - offset) / factor,
                       as fr_unit_to_si computes it): an affine map fitted through two points
                       loses everything when offset/factor dwarfs 1/factor. */
                    double s0;
                    if (fr_unit_to_si(v, unit, 0.0, &s0, err) != 0) {
                        fr_error_prefix(err, "%s:%ld: ", path, lineno);
                        goto fail;
                    }
                    const fr_display_unit *du = strcmp(unit, v->unit) == 0 ? NULL : fr_md_find_display_unit(v, unit);
                    if (du) {
                        factor[c] = du->factor;
                        offset[c] = du->offset;
                    }
                }
                if (v->type == FR_STRING) in->cols[c].str = calloc(1, sizeof(char *));
                else in->cols[c].num = calloc(1, sizeof(double));
                if (!in->cols[c].str && !in->cols[c].num) goto oom;
            }
            continue;
        }
        if (row.n != in->ncols + 1) {
            fr_error_set(err, "%s:%ld: %zu fields, the header has %zu", path, lineno, row.n, in->ncols + 1);
            goto fail;
        }
        if (in->nrows == in->cap && grow(in) != 0) goto oom;
        size_t r = in->nrows;
        char *cell = row.fields[0];
        trim(&cell);
        char *end;
        double t = strtod(cell, &end);
        if (end == cell || *end || !isfinite(t)) {
            fr_error_set(err, "%s:%ld: time '%s' is not a finite number", path, lineno, cell);
            goto fail;
        }
        if (r > 0 && t < in->time[r - 1]) {
            fr_error_set(err, "%s:%ld: time %.17g is before the previous row's %.17g (times must not decrease)",
                         path, lineno, t, in->time[r - 1]);
            goto fail;
        }
        in->time[r] = t;
        for (size_t c = 0; c < in->ncols; c++)
            if (in->cols[c].str) in->cols[c].str[r] = NULL;
        in->nrows++; /* counted now so a failure below frees this row's strings */
        for (size_t c = 0; c < in->ncols; c++) {
            column *col = &in->cols[c];
            cell = row.fields[c + 1];
            if (col->var->type != FR_STRING) trim(&cell);
            if (col->var->type == FR_STRING) {
                if (!(col->str[r] = strdup(cell))) goto oom;
                continue;
            }
            fr_value val;
            if (col->var->type == FR_REAL) {
                double x = strtod(cell, &end);
                if (end == cell || *end || !isfinite(x)) {
                    fr_error_set(err, "%s:%ld: column '%s': '%s' is not a finite number", path, lineno,
                                 col->var->name, cell);
                    goto fail;
                }
                /* a finite cell can still overflow in the variable's unit (tiny factors) */
                double si = (x - offset[c]) / factor[c];
                if (!isfinite(si)) {
                    fr_error_set(err, "%s:%ld: column '%s': '%s' is out of range once converted to %s", path,
                                 lineno, col->var->name, cell, col->var->unit ? col->var->unit : "its unit");
                    goto fail;
                }
                col->num[r] = si;
                continue;
            }
            if (fr_value_parse(col->var, cell, &val, err) != 0) {
                fr_error_prefix(err, "%s:%ld: ", path, lineno);
                goto fail;
            }
            col->num[r] = val.type == FR_BOOLEAN ? (val.boolean ? 1.0 : 0.0) : (double)val.integer;
        }
    }
    if (!have_header) {
        fr_error_set(err, "%s: the file is empty (expected a header line)", path);
        goto fail;
    }
    if (in->nrows == 0) {
        fr_error_set(err, "%s: no data rows after the header", path);
        goto fail;
    }
    /* the derivative handed to fmi2SetRealInputDerivatives must exist */
    for (size_t c = 0; c < in->ncols; c++) {
        if (!in->cols[c].interpolate) continue;
        for (size_t r = 0; r + 1 < in->nrows; r++) {
            double dt = in->time[r + 1] - in->time[r];
            if (dt > 0 && !isfinite(segment_slope(in->cols[c].num[r], in->cols[c].num[r + 1], dt))) {
                fr_error_set(err, "%s: column '%s': the slope between t = %.17g and t = %.17g is beyond the range of a double",
                             path, in->cols[c].var->name, in->time[r], in->time[r + 1]);
                goto fail;
            }
        }
    }
    size_t n = in->ncols ? in->ncols : 1;
    in->vr = calloc(n, sizeof *in->vr);
    in->real = calloc(n, sizeof *in->real);
    in->integer = calloc(n, sizeof *in->integer);
    in->boolean = calloc(n, sizeof *in->boolean);
    in->string = calloc(n, sizeof *in->string);
    in->order = calloc(n, sizeof *in->order);
    if (!in->vr || !in->real || !in->integer || !in->boolean || !in->string || !in->order) goto oom;
    free(line);
    free(factor);
    free(offset);
    fr_csv_row_free(&row);
    fclose(f);
    return in;
oom:
    fr_error_set(err, "%s: out of memory", path);
fail:
    free(line);
    free(factor);
    free(offset);
    fr_csv_row_free(&row);
    fclose(f);
    fr_input_free(in);
    return NULL;
}

size_t fr_input_columns(const fr_input *in) { return in->ncols; }
size_t fr_input_rows(const fr_input *in) { return in->nrows; }
const fr_variable *fr_input_variable(const fr_input *in, size_t col) { return in->cols[col].var; }
bool fr_input_interpolated(const fr_input *in, size_t col) { return in->cols[col].interpolate; }

/* Index of the last row at or before t (a few ulps of slack, so a communication point
 * computed as k*h lands on a row written as a decimal), or -1 before the first row. */
static long last_row_at(const fr_input *in, double t)
{
    double slack = 1e-12 * fmax(1.0, fabs(t));
    size_t lo = 0, hi = in->nrows; /* answer in [lo, hi) + 1 */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (in->time[mid] <= t + slack) lo = mid + 1;
        else hi = mid;
    }
    return (long)lo - 1;
}

void fr_input_value(const fr_input *in, size_t c, double t, fr_value *out, double *slope)
{
    const column *col = &in->cols[c];
    memset(out, 0, sizeof *out);
    out->type = fr_base_type(col->var->type);
    if (slope) *slope = 0.0;
    long i = last_row_at(in, t);
    size_t r = i < 0 ? 0 : (size_t)i;
    if (out->type == FR_STRING) {
        out->string = col->str[r];
        return;
    }
    double x = col->num[r];
    if (col->interpolate && i >= 0 && r + 1 < in->nrows) {
        double t0 = in->time[r], t1 = in->time[r + 1];
        double x1 = col->num[r + 1];
        double s = segment_slope(x, x1, t1 - t0);
        if (t > t0) {
            double w = (t - t0) / (t1 - t0), d = x1 - x;
            double y = isfinite(d) ? x + d * w : x * (1.0 - w) + x1 * w;
            /* stay within the segment's ends despite rounding */
            x = fmin(fmax(y, fmin(x, x1)), fmax(x, x1));
        }
        if (slope) *slope = s;
    }
    switch (out->type) {
    case FR_REAL: out->real = x; break;
    case FR_INTEGER: out->integer = (int)x; break;
    case FR_BOOLEAN: out->boolean = x != 0.0; break;
    default: break;
    }
}

fmi2Status fr_input_apply(fr_input *in, fr_instance *inst, double t, bool derivatives)
{
    fmi2Status worst = fmi2OK;
    static const fr_type kinds[] = {FR_REAL, FR_INTEGER, FR_BOOLEAN, FR_STRING};
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        size_t n = 0;
        for (size_t c = 0; c < in->ncols; c++) {
            if (fr_base_type(in->cols[c].var->type) != kinds[k]) continue;
            fr_value v;
            fr_input_value(in, c, t, &v, NULL);
            in->vr[n] = in->cols[c].var->vr;
            in->real[n] = v.real;
            in->integer[n] = v.integer;
            in->boolean[n] = v.boolean ? fmi2True : fmi2False;
            in->string[n] = v.string;
            n++;
        }
        if (n == 0) continue;
        fmi2Status s;
        switch (kinds[k]) {
        case FR_REAL: s = fr_set_real(inst, in->vr, n, in->real); break;
        case FR_INTEGER: s = fr_set_integer(inst, in->vr, n, in->integer); break;
        case FR_BOOLEAN: s = fr_set_boolean(inst, in->vr, n, in->boolean); break;
        default: s = fr_set_string(inst, in->vr, n, in->string); break;
        }
        if (s > worst) worst = s;
        if (worst > fmi2Warning) return worst;
    }
    if (!derivatives) return worst;
    size_t n = 0;
    for (size_t c = 0; c < in->ncols; c++) {
        if (!in->cols[c].interpolate) continue;
        fr_value v;
        double slope;
        fr_input_value(in, c, t, &v, &slope);
        in->vr[n] = in->cols[c].var->vr;
        in->order[n] = 1;
        in->real[n] = slope;
        n++;
    }
    if (n > 0) {
        fmi2Status s = fr_set_real_input_derivatives(inst, in->vr, n, in->order, in->real);
        if (s > worst) worst = s;
    }
    return worst;
}

bool fr_input_next_event(const fr_input *in, double after, double *te)
{
    for (size_t r = 1; r < in->nrows; r++) {
        if (!(in->time[r] > after)) continue;
        bool jump = in->time[r] == in->time[r - 1];
        for (size_t c = 0; c < in->ncols && !jump; c++) {
            const column *col = &in->cols[c];
            if (col->interpolate) continue;
            jump = col->str ? strcmp(col->str[r] ? col->str[r] : "", col->str[r - 1] ? col->str[r - 1] : "") != 0
                            : memcmp(&col->num[r], &col->num[r - 1], sizeof(double)) != 0;
        }
        if (jump) {
            *te = in->time[r];
            return true;
        }
    }
    return false;
}
