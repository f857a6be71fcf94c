/* The sweep's parameter table (see fr_table.h). */
#include "fr_table.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fr_csv.h"
#include "fr_values.h"
#include "port.h"

static bool blank(char c) { return c == ' ' || c == '\t'; }

/* Trims blanks in place; returns the new start. */
static char *trim(char *s)
{
    while (blank(*s)) s++;
    size_t n = strlen(s);
    while (n > 0 && blank(s[n - 1])) s[--n] = '\0';
    return s;
}

void fr_table_free(fr_table *t)
{
    if (t->cells)
        for (size_t i = 0; i < t->n_rows * t->n_cols; i++) free(t->cells[i]);
    free(t->cells);
    free(t->vars);
    free(t->line);
    memset(t, 0, sizeof *t);
}

const char *const *fr_table_row(const fr_table *t, size_t r) { return (const char *const *)t->cells + r * t->n_cols; }

/* Header cell -> variable and optional unit ("NAME [UNIT]"); cell is modified. */
static int header_column(const fr_model_description *md, char *cell, const fr_variable **var, char **unit,
                         fr_error *err)
{
    char *name = trim(cell);
    *unit = NULL;
    if (!*name) {
        fr_error_set(err, "a column has no name");
        return -1;
    }
    const fr_variable *v = fr_md_find(md, name);
    size_t n = strlen(name);
    char *open = strrchr(name, '[');
    if (!v && n >= 3 && name[n - 1] == ']' && open && open != name) {
        name[n - 1] = '\0';
        *unit = trim(open + 1);
        *open = '\0';
        name = trim(name);
        v = fr_md_find(md, name);
        if (v && !**unit) {
            fr_error_set(err, "column '%s []': the unit is empty", name);
            return -1;
        }
    }
    if (!v) {
        fr_error_set(err, "column '%s': the model has no variable '%s'", name, name);
        return -1;
    }
    if (fr_value_settable(v, err) != 0) {
        fr_error_prefix(err, "column '%s': ", name);
        return -1;
    }
    if (*unit) {
        double si;
        if (fr_base_type(v->type) != FR_REAL) {
            fr_error_set(err, "column '%s [%s]': '%s' is %s; only a Real has a unit", name, *unit, name,
                         fr_type_name(v->type));
            return -1;
        }
        if (fr_unit_to_si(v, *unit, 0.0, &si, err) != 0) {
            fr_error_prefix(err, "column '%s [%s]': ", name, *unit);
            return -1;
        }
    }
    *var = v;
    return 0;
}

/* One cell -> a malloc'd "NAME=VALUE" or NULL (err set). */
static char *cell_assignment(const fr_variable *v, const char *unit, char *cell, fr_error *err)
{
    char *text;
    size_t size;
    if (unit) {
        char *s = trim(cell), *end;
        errno = 0;
        double x = strtod(s, &end);
        if (end == s || *end || errno == ERANGE || !isfinite(x)) {
            fr_error_set(err, "'%s' is not a finite number in %s (column '%s [%s]' gives the unit; the cells are plain "
                         "numbers)", s, unit, v->name, unit);
            return NULL;
        }
        double si;
        if (fr_unit_to_si(v, unit, x, &si, err) != 0) return NULL;
        size = strlen(v->name) + 32;
        if (!(text = malloc(size))) goto oom;
        snprintf(text, size, "%s=%.17g", v->name, si);
        return text;
    }
    fr_value val;
    if (fr_value_parse(v, cell, &val, err) != 0) return NULL;
    if (val.type == FR_REAL && !isfinite(val.real)) {
        fr_error_set(err, "'%s' is not a finite number (variable '%s')", cell, v->name);
        return NULL;
    }
    size = strlen(v->name) + strlen(cell) + 2;
    if (!(text = malloc(size))) goto oom;
    snprintf(text, size, "%s=%s", v->name, cell);
    return text;
oom:
    fr_error_set(err, "out of memory");
    return NULL;
}

static int grow_rows(fr_table *t, size_t *cap)
{
    if (t->n_rows < *cap) return 0;
    size_t c = *cap ? *cap * 2 : 64;
    char **cells = realloc(t->cells, c * t->n_cols * sizeof *cells);
    if (!cells) return -1;
    t->cells = cells;
    size_t *line = realloc(t->line, c * sizeof *line);
    if (!line) return -1;
    t->line = line;
    *cap = c;
    return 0;
}

int fr_table_load(const char *path, const fr_model_description *md, fr_table *t, fr_error *err)
{
    memset(t, 0, sizeof *t);
    FILE *f = port_fopen(path, "rb");
    if (!f) {
        fr_error_set(err, "cannot open the sweep table '%s': %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL, **units = NULL;
    size_t line_cap = 0, lineno = 0, cap = 0;
    fr_csv_row row = {0};
    int rc = -1;
    ssize_t got;
    errno = 0;
    while ((got = port_getline(&line, &line_cap, f)) >= 0) {
        lineno++;
        size_t len = (size_t)got;
        while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
        char *text = line;
        if (lineno == 1 && strncmp(text, "\xEF\xBB\xBF", 3) == 0) text += 3;
        if (strlen(text) != len - (size_t)(text - line)) {
            fr_error_set(err, "%s:%zu: a NUL byte (not a text file?)", path, lineno);
            goto done;
        }
        char *p = text;
        while (blank(*p)) p++;
        if (!*p) continue;
        if (fr_csv_split(text, &row) != 0) {
            fr_error_set(err, "%s:%zu: an unterminated quote (or out of memory)", path, lineno);
            goto done;
        }
        if (!t->vars) {
            t->n_cols = row.n;
            t->vars = calloc(row.n, sizeof *t->vars);
            units = calloc(row.n, sizeof *units);
            if (!t->vars || !units) goto oom;
            for (size_t c = 0; c < row.n; c++) {
                char *unit;
                if (header_column(md, row.fields[c], &t->vars[c], &unit, err) != 0) {
                    fr_error_prefix(err, "%s:%zu: ", path, lineno);
                    goto done;
                }
                for (size_t k = 0; k < c; k++)
                    if (t->vars[k] == t->vars[c]) {
                        fr_error_set(err, "%s:%zu: column '%s' is given twice", path, lineno, t->vars[c]->name);
                        goto done;
                    }
                if (unit && !(units[c] = strdup(unit))) goto oom;
            }
            continue;
        }
        if (row.n != t->n_cols) {
            fr_error_set(err, "%s:%zu: %zu cells, but the header has %zu columns", path, lineno, row.n, t->n_cols);
            goto done;
        }
        if (grow_rows(t, &cap) != 0) goto oom;
        char **cells = t->cells + t->n_rows * t->n_cols;
        for (size_t c = 0; c < t->n_cols; c++) {
            cells[c] = cell_assignment(t->vars[c], units[c], row.fields[c], err);
            if (!cells[c]) {
                for (size_t k = 0; k < c; k++) free(cells[k]);
                fr_error_prefix(err, "%s:%zu: column %zu: ", path, lineno, c + 1);
                goto done;
            }
        }
        t->line[t->n_rows++] = lineno;
    }
    if (ferror(f)) {
        fr_error_set(err, "%s: read error: %s", path, strerror(errno));
        goto done;
    }
    if (!t->vars) {
        fr_error_set(err, "%s: the sweep table is empty (expected a header of variable names and one row per run)",
                     path);
        goto done;
    }
    if (t->n_rows == 0) {
        fr_error_set(err, "%s: the sweep table has a header but no rows (one row per run)", path);
        goto done;
    }
    rc = 0;
    goto done;
oom:
    fr_error_set(err, "%s: out of memory", path);
done:
    if (units)
        for (size_t c = 0; c < t->n_cols; c++) free(units[c]);
    free(units);
    free(line);
    fr_csv_row_free(&row);
    fclose(f);
    if (rc != 0) fr_table_free(t);
    return rc;
}
