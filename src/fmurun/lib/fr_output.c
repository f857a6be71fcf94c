/* Result CSV (see fr_output.h). */
#include "fr_output.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fr_csv.h"
#include "fr_values.h"
#include "port.h"

struct fr_output {
    FILE *f;
    bool is_stdout;
    char *path;
    size_t n;
    const fr_variable **vars;
    /* per base type: value references and the column each value goes to */
    size_t count[4];
    fmi2ValueReference *vr[4];
    size_t *col[4];
    double *real;
    fmi2Integer *integer;
    fmi2Boolean *boolean;
    fmi2String *string;
    /* what one fmi2Get call per type returns, in the order of vr[k] */
    fmi2Real *got_real;
    fmi2Integer *got_integer;
    fmi2Boolean *got_boolean;
    fmi2String *got_string;
    unsigned long rows;
};

static void free_output(fr_output *o)
{
    if (!o) return;
    free(o->path);
    free(o->vars);
    for (int k = 0; k < 4; k++) {
        free(o->vr[k]);
        free(o->col[k]);
    }
    free(o->real);
    free(o->integer);
    free(o->boolean);
    free(o->string);
    free(o->got_real);
    free(o->got_integer);
    free(o->got_boolean);
    free(o->got_string);
    free(o);
}

fr_output *fr_output_open(const char *path, const fr_model_description *md, const char *vars, fr_error *err)
{
    fr_output *o = calloc(1, sizeof *o);
    if (!o) goto oom;
    o->vars = calloc(md->n_vars + 1, sizeof *o->vars);
    if (!o->vars) goto oom;
    if (vars) {
        char *copy = strdup(vars);
        if (!copy) goto oom;
        for (char *save = NULL, *tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            while (*tok == ' ' || *tok == '\t') tok++;
            size_t len = strlen(tok);
            while (len > 0 && (tok[len - 1] == ' ' || tok[len - 1] == '\t')) tok[--len] = '\0';
            if (!*tok) continue;
            const fr_variable *v = fr_md_find(md, tok);
            if (!v) {
                fr_error_set(err, "--output-vars: the model has no variable '%s'", tok);
                free(copy);
                free_output(o);
                return NULL;
            }
            bool twice = false;
            for (size_t k = 0; k < o->n; k++) twice = twice || o->vars[k] == v;
            if (twice || o->n >= md->n_vars) {
                fr_error_set(err, "--output-vars: variable '%s' is listed twice", tok);
                free(copy);
                free_output(o);
                return NULL;
            }
            o->vars[o->n++] = v;
        }
        free(copy);
    } else {
        for (size_t i = 0; i < md->n_vars; i++)
            if (md->vars[i].causality == FR_CAUS_OUTPUT) o->vars[o->n++] = &md->vars[i];
    }
    size_t n = o->n ? o->n : 1;
    for (int k = 0; k < 4; k++) {
        o->vr[k] = calloc(n, sizeof *o->vr[k]);
        o->col[k] = calloc(n, sizeof *o->col[k]);
        if (!o->vr[k] || !o->col[k]) goto oom;
    }
    o->real = calloc(n, sizeof *o->real);
    o->integer = calloc(n, sizeof *o->integer);
    o->boolean = calloc(n, sizeof *o->boolean);
    o->string = calloc(n, sizeof *o->string);
    o->got_real = calloc(n, sizeof *o->got_real);
    o->got_integer = calloc(n, sizeof *o->got_integer);
    o->got_boolean = calloc(n, sizeof *o->got_boolean);
    o->got_string = calloc(n, sizeof *o->got_string);
    if (!o->real || !o->integer || !o->boolean || !o->string || !o->got_real || !o->got_integer ||
        !o->got_boolean || !o->got_string)
        goto oom;
    for (size_t c = 0; c < o->n; c++) {
        int k = (int)fr_base_type(o->vars[c]->type);
        o->vr[k][o->count[k]] = o->vars[c]->vr;
        o->col[k][o->count[k]] = c;
        o->count[k]++;
    }
    if (!path || strcmp(path, "-") == 0) {
        o->f = stdout;
        o->is_stdout = true;
        (void)port_binary_stream(stdout); /* the same LF line ends as a file; else CR LF, still a CSV */
        o->path = strdup("(stdout)");
    } else {
        o->f = port_fopen(path, "wb");
        o->path = strdup(path);
        if (!o->f) {
            fr_error_set(err, "cannot create output file '%s': %s", path, strerror(errno));
            free_output(o);
            return NULL;
        }
    }
    if (!o->path) goto oom;
    fputs("time", o->f);
    for (size_t c = 0; c < o->n; c++) {
        fputc(',', o->f);
        fr_csv_write_field(o->f, o->vars[c]->name);
    }
    fputc('\n', o->f);
    if (fflush(o->f) != 0 || ferror(o->f)) {
        fr_error_set(err, "cannot write output file '%s': %s", o->path, strerror(errno));
        fr_output_close(o, NULL);
        return NULL;
    }
    return o;
oom:
    fr_error_set(err, "out of memory");
    free_output(o);
    return NULL;
}

fmi2Status fr_output_write(fr_output *o, fr_instance *inst, double t, fr_error *err)
{
    fmi2Status worst = fmi2OK, s = fmi2OK;
    /* Fetch everything first so a failing get writes no half row. */
    fmi2Real *real = o->got_real;
    fmi2Integer *integer = o->got_integer;
    fmi2Boolean *boolean = o->got_boolean;
    fmi2String *string = o->got_string;
    for (int k = 0; k < 4; k++) {
        if (o->count[k] == 0) continue;
        switch (k) {
        case FR_REAL: s = fr_get_real(inst, o->vr[k], o->count[k], real); break;
        case FR_INTEGER: s = fr_get_integer(inst, o->vr[k], o->count[k], integer); break;
        case FR_BOOLEAN: s = fr_get_boolean(inst, o->vr[k], o->count[k], boolean); break;
        default: s = fr_get_string(inst, o->vr[k], o->count[k], string); break;
        }
        if (s > worst) worst = s;
        if (s > fmi2Warning) {
            fr_error_set(err, "%s for the output row at t=%.17g returned %s",
                         fr_instance_fn_name(inst, fr_value_get_fn((fr_type)k)), t, fr_instance_status_name(inst, s));
            return worst;
        }
    }
    for (int k = 0; k < 4; k++) {
        for (size_t j = 0; j < o->count[k]; j++) {
            size_t c = o->col[k][j];
            o->real[c] = k == FR_REAL ? real[j] : 0.0;
            o->integer[c] = k == FR_INTEGER ? integer[j] : 0;
            o->boolean[c] = k == FR_BOOLEAN ? boolean[j] : 0;
            o->string[c] = k == FR_STRING ? string[j] : NULL;
        }
    }
    fprintf(o->f, "%.17g", t);
    for (size_t c = 0; c < o->n; c++) {
        fputc(',', o->f);
        switch (fr_base_type(o->vars[c]->type)) {
        case FR_REAL: fprintf(o->f, "%.17g", o->real[c]); break;
        case FR_INTEGER: fprintf(o->f, "%d", o->integer[c]); break;
        case FR_BOOLEAN: fputc(o->boolean[c] ? '1' : '0', o->f); break;
        default: fr_csv_write_field(o->f, o->string[c] ? o->string[c] : ""); break;
        }
    }
    fputc('\n', o->f);
    if (fflush(o->f) != 0 || ferror(o->f)) {
        fr_error_set(err, "cannot write output file '%s': %s", o->path, strerror(errno));
        return fmi2Error;
    }
    o->rows++;
    return worst;
}

unsigned long fr_output_rows(const fr_output *o) { return o->rows; }

int fr_output_close(fr_output *o, fr_error *err)
{
    if (!o) return 0;
    int rc = 0;
    if (o->is_stdout) {
        if (fflush(o->f) != 0) rc = -1;
    } else if (fclose(o->f) != 0) {
        rc = -1;
    }
    if (rc != 0) fr_error_set(err, "cannot write output file '%s': %s", o->path, strerror(errno));
    free_output(o);
    return rc;
}
