/* Batch runs over a parameter table with a pool of threads (see fr_sweep.h). Everything a
 * row cannot change (options, --set values, input file, output columns, times) is checked
 * once before any thread starts, so a mistake is one message and exit 2/3, not N failed
 * rows. Each worker runs whole rows through fr_run_model, the same code as a single run. */
#include "fr_sweep.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fr_csv.h"
#include "fr_input.h"
#include "fr_linelog.h"
#include "fr_output.h"
#include "fr_table.h"
#include "fr_values.h"
#include "port.h"

typedef struct row_result {
    bool ran;
    int code;
    double end_time, wall;
    char *message; /* why it failed (malloc'd), NULL if it did not */
    char *values;  /* the final output values as CSV fields "a,b,..." (malloc'd), NULL if none */
} row_result;

typedef struct sweep {
    fr_model *m;
    const fr_sweep_options *opt;
    const fr_table *table;
    const char **base_sets; /* the --set values no column replaces */
    size_t n_base;
    const char *dir;
    const char *base_name;
    size_t n_vars; /* output columns besides time */
    fr_linelog log;
    size_t first, end;  /* the rows to run: first..end-1 (0-based) */
    atomic_size_t next; /* the queue: the next row to take */
    row_result *results;
} sweep;

fr_sweep_options fr_sweep_defaults(void)
{
    fr_sweep_options o;
    memset(&o, 0, sizeof o);
    o.run = fr_run_defaults();
    o.jobs = 1;
    return o;
}

unsigned fr_sweep_default_jobs(void)
{
    unsigned n = port_cpu_count();
    return n > FR_SWEEP_MAX_JOBS ? FR_SWEEP_MAX_JOBS : n;
}

static double now(void) { return port_seconds(); }

/* mkdir -p. */
static int make_dirs(const char *path, fr_error *err)
{
    char *p = strdup(path);
    if (!p) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    for (char *s = p + 1;; s++) {
        if (!port_is_sep(*s) && *s != '\0') continue;
        char c = *s;
        *s = '\0';
        /* a drive ("C:") or share cannot be made, but is there */
        int made = port_mkdir(p), why = errno;
        if (made != 0 && port_file_kind(p, 0) != PORT_DIR) {
            fr_error_set(err, "cannot create the output folder '%s': %s", p, strerror(why));
            free(p);
            return -1;
        }
        *s = c;
        if (!c) break;
    }
    free(p);
    if (port_file_kind(path, 0) != PORT_DIR) {
        fr_error_set(err, "the output folder '%s' is not a folder", path);
        return -1;
    }
    return 0;
}

/* The checks fr_run_model makes on --set, done once for the whole sweep; vars[i] is the
 * variable of sets[i]. */
static int check_sets(const fr_model_description *md, const char *const *sets, size_t n, const fr_variable **vars,
                      fr_error *err)
{
    for (size_t i = 0; i < n; i++) {
        char *name;
        const char *text;
        if (fr_split_assignment(sets[i], &name, &text) != 0) {
            fr_error_set(err, "--set '%s': expected NAME=VALUE", sets[i]);
            return -1;
        }
        const fr_variable *v = fr_md_find(md, name);
        if (!v) fr_error_set(err, "--set: the model has no variable '%s'", name);
        free(name);
        if (!v) return -1;
        fr_value val;
        if (fr_value_settable(v, err) != 0 || fr_value_parse(v, text, &val, err) != 0) {
            fr_error_prefix(err, "--set %s: ", sets[i]);
            return -1;
        }
        for (size_t k = 0; k < i; k++)
            if (vars[k] == v) {
                fr_error_set(err, "--set: '%s' is set twice", v->name);
                return -1;
            }
        vars[i] = v;
    }
    return 0;
}

/* An input file column that the table or --set also gives would be set twice. */
static int check_input(const fr_model_description *md, const char *path, const fr_table *t,
                       const fr_variable *const *set_vars, size_t n_sets, fr_error *err)
{
    fr_input *in = fr_input_load(path, md, err);
    if (!in) return FR_EXIT_LOAD_FAILED;
    int code = FR_EXIT_OK;
    for (size_t c = 0; c < fr_input_columns(in) && code == FR_EXIT_OK; c++) {
        const fr_variable *v = fr_input_variable(in, c);
        for (size_t k = 0; k < t->n_cols; k++)
            if (t->vars[k] == v) {
                fr_error_set(err, "'%s' is given both by the sweep table and by the input file", v->name);
                code = FR_EXIT_USAGE;
            }
        for (size_t k = 0; k < n_sets && code == FR_EXIT_OK; k++)
            if (set_vars[k] == v) {
                fr_error_set(err, "'%s' is given both by --set and by the input file", v->name);
                code = FR_EXIT_USAGE;
            }
    }
    fr_input_free(in);
    return code;
}

/* The columns of the result CSVs after time, as fr_output chooses them. */
static int output_columns(const fr_model_description *md, const char *vars, const fr_variable ***out, size_t *n,
                          fr_error *err)
{
    fr_output *probe = fr_output_open("/dev/null", md, vars, err);
    if (!probe) return -1;
    fr_output_close(probe, NULL);
    const fr_variable **list = calloc(md->n_vars + 1, sizeof *list);
    char *copy = vars ? strdup(vars) : NULL;
    if (!list || (vars && !copy)) {
        free(list);
        free(copy);
        fr_error_set(err, "out of memory");
        return -1;
    }
    *n = 0;
    if (vars) {
        for (char *save = NULL, *tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            while (*tok == ' ' || *tok == '\t') tok++;
            size_t len = strlen(tok);
            while (len > 0 && (tok[len - 1] == ' ' || tok[len - 1] == '\t')) tok[--len] = '\0';
            if (*tok) list[(*n)++] = fr_md_find(md, tok); /* fr_output_open accepted each */
        }
    } else {
        for (size_t i = 0; i < md->n_vars; i++)
            if (md->vars[i].causality == FR_CAUS_OUTPUT) list[(*n)++] = &md->vars[i];
    }
    free(copy);
    *out = list;
    return 0;
}

typedef struct buf {
    char *p;
    size_t n, cap;
} buf;

static int buf_push(buf *b, char c)
{
    if (b->n + 1 >= b->cap) {
        size_t cap = b->cap ? b->cap * 2 : 1024;
        char *q = realloc(b->p, cap);
        if (!q) return -1;
        b->p = q;
        b->cap = cap;
    }
    b->p[b->n++] = c;
    b->p[b->n] = '\0';
    return 0;
}

/* The last record of a result CSV (fields after time) re-joined as CSV fields, or NULL if
 * the file has no data row of 1 + n_vars fields. Quoted fields may hold line ends. */
static char *final_values(const char *path, size_t n_vars)
{
    FILE *f = port_fopen(path, "rb");
    if (!f) return NULL;
    buf cur = {0}, last = {0};
    size_t records = 0;
    bool quoted = false, oom = false;
    char chunk[65536];
    size_t k;
    while (!oom && (k = fread(chunk, 1, sizeof chunk, f)) > 0) {
        for (size_t i = 0; i < k && !oom; i++) {
            char c = chunk[i];
            if (c == '"') quoted = !quoted;
            if (c == '\n' && !quoted) {
                while (cur.n > 0 && cur.p[cur.n - 1] == '\r') cur.p[--cur.n] = '\0';
                if (cur.n > 0) {
                    buf t = last;
                    last = cur;
                    cur = t;
                    records++;
                }
                cur.n = 0;
                continue;
            }
            oom = buf_push(&cur, c) != 0;
        }
    }
    fclose(f);
    if (!oom && cur.n > 0) {
        buf t = last;
        last = cur;
        cur = t;
        records++;
    }
    free(cur.p);
    char *result = NULL;
    fr_csv_row row = {0};
    if (!oom && records >= 2 && fr_csv_split(last.p, &row) == 0 && row.n == n_vars + 1) {
        size_t size = 1;
        for (size_t c = 1; c < row.n; c++) size += 2 * strlen(row.fields[c]) + 3;
        if ((result = malloc(size))) {
            size_t used = 0;
            for (size_t c = 1; c < row.n; c++) {
                if (c > 1) result[used++] = ',';
                used += fr_csv_format_field(result + used, row.fields[c]);
            }
            result[used] = '\0';
        }
    }
    fr_csv_row_free(&row);
    free(last.p);
    return result;
}

static void run_row(sweep *s, size_t r, const char **sets)
{
    row_result *res = &s->results[r];
    const size_t number = r + 1;
    size_t n = s->n_base;
    const char *const *cells = fr_table_row(s->table, r);
    for (size_t c = 0; c < s->table->n_cols; c++) sets[n++] = cells[c];
    size_t plen = strlen(s->dir) + 48, nlen = strlen(s->base_name) + 24;
    char *path = malloc(plen), *name = malloc(nlen), prefix[48];
    snprintf(prefix, sizeof prefix, "[run_%zu] ", number);
    fr_error err;
    fr_error_clear(&err);
    fr_linelog_stream *ls = path && name ? fr_linelog_open(&s->log, prefix, &err) : NULL;
    FILE *log = ls ? fr_linelog_file(ls) : NULL;
    res->ran = true;
    if (!log) {
        res->code = FR_EXIT_SIM_FAILED;
        res->message = strdup(path && name ? err.msg : "out of memory");
        fr_linelog_printf(&s->log, "%sfmurun: %s", prefix, res->message ? res->message : "out of memory");
        free(path);
        free(name);
        return;
    }
    snprintf(path, plen, "%s/run_%zu.csv", s->dir, number);
    snprintf(name, nlen, "%s#%zu", s->base_name, number);
    fr_run_options o = s->opt->run;
    o.sets = sets;
    o.n_sets = n;
    o.output_path = path;
    o.instance_name = name;
    o.log = log;
    fr_run_result rr;
    double t0 = now();
    res->code = fr_run_model(s->m, &o, &rr, &err);
    res->wall = now() - t0;
    res->end_time = rr.end_time;
    if (res->code != FR_EXIT_OK) {
        fprintf(log, "fmurun: %s\n", err.msg);
        res->message = strdup(err.msg);
    }
    fr_linelog_close(ls);
    if (rr.rows > 0) res->values = final_values(path, s->n_vars);
    free(path);
    free(name);
}

static void worker(void *arg)
{
    sweep *s = arg;
    const char **sets = calloc(s->n_base + s->table->n_cols + 1, sizeof *sets);
    if (sets) memcpy(sets, s->base_sets, s->n_base * sizeof *sets);
    for (;;) {
        if (s->opt->run.interrupted && *s->opt->run.interrupted) break;
        size_t r = atomic_fetch_add(&s->next, 1);
        if (r >= s->end) break;
        if (!sets) {
            s->results[r].ran = true;
            s->results[r].code = FR_EXIT_SIM_FAILED;
            s->results[r].message = strdup("out of memory");
            continue;
        }
        run_row(s, r, sets);
    }
    free(sets);
}

static int write_summary(const sweep *s, const fr_variable *const *cols, fr_error *err)
{
    size_t plen = strlen(s->dir) + 16;
    char *path = malloc(plen);
    if (!path) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    snprintf(path, plen, "%s/summary.csv", s->dir);
    FILE *f = port_fopen(path, "wb");
    if (!f) {
        fr_error_set(err, "cannot create '%s': %s", path, strerror(errno));
        free(path);
        return -1;
    }
    fputs(s->opt->no_timing ? "row,status,exit_code,end_time" : "row,status,exit_code,end_time,wall_time_s", f);
    for (size_t c = 0; c < s->n_vars; c++) {
        fputc(',', f);
        fr_csv_write_field(f, cols[c]->name);
    }
    fputs(",message\n", f);
    for (size_t r = s->first; r < s->end; r++) {
        const row_result *x = &s->results[r];
        if (!x->ran) {
            fprintf(f, s->opt->no_timing ? "%zu,not run,," : "%zu,not run,,,", r + 1);
        } else {
            fprintf(f, "%zu,%s,%d,%.17g", r + 1, x->code == FR_EXIT_OK ? "ok" : "failed", x->code, x->end_time);
            if (!s->opt->no_timing) fprintf(f, ",%.6f", x->wall);
        }
        if (x->values) {
            fprintf(f, ",%s", x->values);
        } else {
            for (size_t c = 0; c < s->n_vars; c++) fputc(',', f);
        }
        fputc(',', f);
        fr_csv_write_field(f, x->message ? x->message : x->ran ? "" : "stopped by a signal before it started");
        fputc('\n', f);
    }
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fr_error_set(err, "cannot write '%s': %s", path, strerror(errno));
        free(path);
        return -1;
    }
    free(path);
    return 0;
}

int fr_sweep_model(fr_model *m, const fr_sweep_options *opt, fr_sweep_result *res, fr_error *err)
{
    const fr_model_description *md = &m->md;
    fr_sweep_result local;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (opt->jobs < 1 || opt->jobs > FR_SWEEP_MAX_JOBS) {
        fr_error_set(err, "--jobs must be between 1 and %d (got %u)", FR_SWEEP_MAX_JOBS, opt->jobs);
        return FR_EXIT_USAGE;
    }
    if (opt->run.output_path) {
        fr_error_set(err, "a sweep writes one CSV per row into --output-dir; --output is not used");
        return FR_EXIT_USAGE;
    }
    fr_run_times times;
    if (fr_run_resolve_times(md, &opt->run, &times, err) != 0) return FR_EXIT_USAGE;

    int code = FR_EXIT_USAGE;
    fr_table table;
    const fr_variable **set_vars = calloc(opt->run.n_sets + 1, sizeof *set_vars), **cols = NULL;
    const char **base = calloc(opt->run.n_sets + 1, sizeof *base);
    row_result *results = NULL;
    bool have_table = false, have_log = false;
    sweep s;
    memset(&s, 0, sizeof s);
    if (!set_vars || !base) {
        fr_error_set(err, "out of memory");
        code = FR_EXIT_SIM_FAILED;
        goto done;
    }
    if (fr_table_load(opt->table_path, md, &table, err) != 0) goto done;
    have_table = true;
    size_t first = 0, end = table.n_rows;
    if (opt->first_row || opt->last_row) {
        if (opt->first_row < 1 || opt->last_row < opt->first_row || opt->last_row > table.n_rows) {
            fr_error_set(err, "--rows %zu-%zu: the table has rows 1-%zu", opt->first_row, opt->last_row, table.n_rows);
            goto done;
        }
        first = opt->first_row - 1;
        end = opt->last_row;
    }
    if (check_sets(md, opt->run.sets, opt->run.n_sets, set_vars, err) != 0) goto done;
    size_t n_base = 0;
    for (size_t i = 0; i < opt->run.n_sets; i++) {
        bool replaced = false;
        for (size_t c = 0; c < table.n_cols; c++) replaced = replaced || table.vars[c] == set_vars[i];
        if (!replaced) base[n_base++] = opt->run.sets[i];
    }
    if (opt->run.input_path) {
        code = check_input(md, opt->run.input_path, &table, set_vars, opt->run.n_sets, err);
        if (code != FR_EXIT_OK) goto done;
        code = FR_EXIT_USAGE;
    }
    size_t n_vars = 0;
    if (output_columns(md, opt->run.output_vars, &cols, &n_vars, err) != 0) goto done;
    const char *dir = opt->output_dir && *opt->output_dir ? opt->output_dir : "sweep_out";
    if (make_dirs(dir, err) != 0) {
        code = FR_EXIT_LOAD_FAILED;
        goto done;
    }
    code = FR_EXIT_SIM_FAILED;
    results = calloc(table.n_rows, sizeof *results);
    if (!results) {
        fr_error_set(err, "out of memory");
        goto done;
    }
    if (fr_linelog_init(&s.log, opt->run.log, err) != 0) goto done;
    have_log = true;
    unsigned jobs = opt->jobs;
    if ((size_t)jobs > end - first) jobs = (unsigned)(end - first);
    if (jobs > 1 && md->cs.can_be_instantiated_only_once_per_process) {
        fr_linelog_printf(&s.log, "fmurun: the FMU can be instantiated only once per process "
                                  "(canBeInstantiatedOnlyOncePerProcess): running the rows one after another");
        jobs = 1;
    }
    s.m = m;
    s.opt = opt;
    s.table = &table;
    s.base_sets = base;
    s.n_base = n_base;
    s.dir = dir;
    s.base_name = opt->run.instance_name ? opt->run.instance_name : md->model_identifier;
    s.n_vars = n_vars;
    s.results = results;
    s.first = first;
    s.end = end;
    atomic_init(&s.next, first);

    double t0 = now();
    void *args[FR_SWEEP_MAX_JOBS];
    for (unsigned j = 0; j < jobs; j++) args[j] = &s;
    unsigned started = jobs;
    if (port_run_threads((int)jobs, worker, args) != 0) {
        /* the threads that did start have taken rows from the queue; this one takes the rest */
        fr_linelog_printf(&s.log, "fmurun: could not start all %u worker threads; the rows left run here", jobs);
        worker(&s);
        started = 1;
    }
    res->wall = now() - t0;
    res->jobs = started ? started : 1;
    res->rows = end - first;
    char failed_list[256] = "";
    size_t used = 0;
    for (size_t r = first; r < end; r++) {
        if (!results[r].ran) {
            res->not_run++;
        } else if (results[r].code == FR_EXIT_OK) {
            res->ok++;
        } else {
            res->failed++;
            if (used < sizeof failed_list - 40) /* room for one more and ", ..." */
                used += (size_t)snprintf(failed_list + used, sizeof failed_list - used, "%srun_%zu",
                                         res->failed > 1 ? ", " : "", r + 1);
            else if (!strstr(failed_list, "..."))
                used += (size_t)snprintf(failed_list + used, sizeof failed_list - used, ", ...");
        }
    }
    fr_error sum_err;
    bool summary_ok = write_summary(&s, cols, &sum_err) == 0;
    char not_run[64] = "";
    if (res->not_run) snprintf(not_run, sizeof not_run, ", %zu not run", res->not_run);
    fr_linelog_printf(&s.log, "fmurun: %zu runs: %zu ok, %zu failed%s%s%s%s; %u threads, %.3f s; summary: %s/summary.csv",
                      res->rows, res->ok, res->failed, not_run, res->failed ? " (" : "", failed_list,
                      res->failed ? ")" : "", res->jobs, res->wall, dir);
    if (!summary_ok) {
        *err = sum_err;
    } else if (res->ok == res->rows) {
        code = FR_EXIT_OK;
    } else {
        fr_error_set(err, "%zu of %zu runs did not complete (see %s/summary.csv)", res->rows - res->ok, res->rows, dir);
    }
done:
    if (results)
        for (size_t r = 0; have_table && r < table.n_rows; r++) {
            free(results[r].message);
            free(results[r].values);
        }
    free(results);
    if (have_log) fr_linelog_destroy(&s.log);
    if (have_table) fr_table_free(&table);
    free(cols);
    free(set_vars);
    free(base);
    return code;
}

int fr_sweep_path(const char *path, const fr_sweep_options *opt, fr_sweep_result *res, fr_error *err)
{
    fr_model m;
    if (res) memset(res, 0, sizeof *res);
    if (fr_model_open(&m, path, opt->run.limits, err) != 0) return FR_EXIT_LOAD_FAILED;
    int code = fr_sweep_model(&m, opt, res, err);
    fr_model_close(&m);
    return code;
}
