/* CSV reader of the manoeuvre tools (see mf_csv.h). */
#include "mf_csv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mf_csv_free(mf_csv *c)
{
    free(c->data);
    memset(c, 0, sizeof *c);
}

/* Splits the header line into names (quotes and CR stripped). */
static int read_header(char *line, mf_csv *c)
{
    char *save = NULL;
    for (char *tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save)) {
        if (c->ncols == MF_MAX_COLS)
            return -1;
        while (*tok == '"' || *tok == ' ')
            tok++;
        size_t n = strlen(tok);
        while (n > 0 && (tok[n - 1] == '"' || tok[n - 1] == ' '))
            tok[--n] = '\0';
        snprintf(c->names[c->ncols++], MF_MAX_NAME, "%s", tok);
    }
    return c->ncols > 0 ? 0 : -1;
}

int mf_csv_read(const char *path, mf_csv *c)
{
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "manoeuvre: cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    char *line = NULL;
    size_t cap = 0;
    int rc = -1;
    if (getline(&line, &cap, f) < 0 || read_header(line, c) != 0) {
        fprintf(stderr, "manoeuvre: %s: no usable header line\n", path);
        goto out;
    }
    size_t rcap = 0, lineno = 1;
    while (getline(&line, &cap, f) > 0) {
        lineno++;
        if (line[0] == '\n' || line[0] == '\r' || line[0] == '#')
            continue;
        if (c->nrows == rcap) {
            rcap = rcap ? 2 * rcap : 4096;
            double *d = realloc(c->data, rcap * (size_t)c->ncols * sizeof *d);
            if (!d) {
                fprintf(stderr, "manoeuvre: %s: out of memory\n", path);
                goto out;
            }
            c->data = d;
        }
        char *p = line;
        double *row = c->data + c->nrows * (size_t)c->ncols;
        for (int j = 0; j < c->ncols; j++) {
            char *end;
            errno = 0;
            row[j] = strtod(p, &end);
            if (end == p || errno == ERANGE) {
                fprintf(stderr, "manoeuvre: %s:%zu: column %d (%s) is not a number\n", path,
                        lineno, j + 1, c->names[j]);
                goto out;
            }
            p = end;
            if (j + 1 < c->ncols) {
                if (*p != ',') {
                    fprintf(stderr, "manoeuvre: %s:%zu: %d columns expected\n", path, lineno,
                            c->ncols);
                    goto out;
                }
                p++;
            }
        }
        c->nrows++;
    }
    if (c->nrows < 2) {
        fprintf(stderr, "manoeuvre: %s has fewer than two rows\n", path);
        goto out;
    }
    rc = 0;
out:
    free(line);
    fclose(f);
    if (rc != 0)
        mf_csv_free(c);
    return rc;
}

static int exact(const mf_csv *c, const char *name)
{
    for (int j = 0; j < c->ncols; j++)
        if (strcmp(c->names[j], name) == 0)
            return j;
    return -1;
}

int mf_csv_col(const mf_csv *c, const char *name)
{
    int j = exact(c, name);
    if (j >= 0)
        return j;
    char alt[MF_MAX_NAME + 16];
    snprintf(alt, sizeof alt, "vehicle.%s", name);
    if ((j = exact(c, alt)) >= 0)
        return j;
    if (strncmp(name, "ap_", 3) == 0) {
        snprintf(alt, sizeof alt, "autopilot.%s", name + 3);
        return exact(c, alt);
    }
    return -1;
}

double mf_csv_at(const mf_csv *c, size_t i, int j)
{
    return c->data[i * (size_t)c->ncols + (size_t)j];
}

double *mf_csv_column(const mf_csv *c, int j)
{
    double *v = malloc(c->nrows * sizeof *v);
    if (!v)
        return NULL;
    for (size_t i = 0; i < c->nrows; i++)
        v[i] = mf_csv_at(c, i, j);
    return v;
}

double *mf_csv_need(const mf_csv *c, const char *name)
{
    const int j = mf_csv_col(c, name);
    if (j < 0) {
        fprintf(stderr, "manoeuvre: the CSV has no column '%s' (nor vehicle.%s)\n", name, name);
        return NULL;
    }
    double *v = mf_csv_column(c, j);
    if (!v)
        fprintf(stderr, "manoeuvre: out of memory\n");
    return v;
}
