/* The fixed-step master for systems of FMUs (see fr_system.h). Values move through
 * doubles (Integer and Boolean values are exact in a double); each component reads and
 * writes its connected variables in one fmi2Get/fmi2Set call per type. */
#include "fr_system.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fr_csv.h"
#include "fr_instance.h"
#include "fr_model.h"
#include "fr_ssp.h"
#include "fr_values.h"
#include "port.h"

enum { NT = 3 }; /* the base types a system moves: Real, Integer, Boolean */

/* One batched transfer between a component and double slots of the master. */
typedef struct xfer {
    size_t n[NT];
    fmi2ValueReference *vr[NT];
    double **slot[NT];
    fmi2Real *rb;
    fmi2Integer *ib;
    fmi2Boolean *bb;
} xfer;

typedef struct assign {
    const fr_variable *var;
    fr_value val;
} assign;

typedef struct comp {
    const fr_ssd_component *sc;
    fr_model m;
    bool opened;
    fr_instance *inst;
    bool stepping;             /* in step mode and no call failed hard: fmi2Terminate is legal */
    const fr_variable **cvar;  /* per declared connector */
    long *csig;                /* per connector: its signal index if a connection starts there, else -1 */
    long *clink;               /* per connector: the link ending there, else -1 */
    xfer out;                  /* connected outputs -> signals */
    xfer in;                   /* links -> connected inputs */
    xfer extra;                /* further output columns */
    size_t *links;             /* links ending here */
    size_t n_links;
    size_t *cols;              /* columns of this component */
    size_t n_cols;
    assign *sets;
    size_t n_sets;
    double tolerance;
    bool has_tolerance;
} comp;

typedef struct link {
    size_t sig;  /* source signal */
    fr_type type;
    double factor, offset;
    double value; /* last value given to the input */
} link;

typedef struct column {
    char *name;
    fr_type type;
    size_t comp;
    const double *src; /* live value: a signal, a link's value, or live */
    double live;
    double value;      /* snapshot for the row */
} column;

typedef struct sys {
    const fr_system_options *opt;
    FILE *log;
    fr_error *err;
    fr_ssp ssp;
    const fr_ssd *ssd;
    comp *c;
    size_t nc;
    double *sig;
    size_t nsig;
    link *links;
    size_t nlinks;
    column *cols;
    size_t ncols;
    size_t *order;
    FILE *out;
    bool out_is_stdout;
    unsigned long rows;
} sys;

fr_system_options fr_system_defaults(void)
{
    fr_system_options o;
    memset(&o, 0, sizeof o);
    o.run = fr_run_defaults();
    o.master = FR_MASTER_JACOBI;
    return o;
}

int fr_master_parse(const char *s, fr_master *out)
{
    if (strcmp(s, "jacobi") == 0) *out = FR_MASTER_JACOBI;
    else if (strcmp(s, "gauss-seidel") == 0 || strcmp(s, "gs") == 0) *out = FR_MASTER_GAUSS_SEIDEL;
    else return -1;
    return 0;
}

const char *fr_master_name(fr_master m) { return m == FR_MASTER_JACOBI ? "jacobi" : "gauss-seidel"; }

/* ---- batched transfers ---- */

static int xfer_add(xfer *x, const fr_variable *v, double *slot)
{
    int k = (int)fr_base_type(v->type);
    size_t n = x->n[k] + 1;
    fmi2ValueReference *vr = realloc(x->vr[k], n * sizeof *vr);
    if (!vr) return -1;
    x->vr[k] = vr;
    double **sl = realloc(x->slot[k], n * sizeof *sl);
    if (!sl) return -1;
    x->slot[k] = sl;
    vr[n - 1] = v->vr;
    sl[n - 1] = slot;
    x->n[k] = n;
    if (k == FR_REAL) {
        fmi2Real *b = realloc(x->rb, n * sizeof *b);
        if (!b) return -1;
        x->rb = b;
    } else if (k == FR_INTEGER) {
        fmi2Integer *b = realloc(x->ib, n * sizeof *b);
        if (!b) return -1;
        x->ib = b;
    } else {
        fmi2Boolean *b = realloc(x->bb, n * sizeof *b);
        if (!b) return -1;
        x->bb = b;
    }
    return 0;
}

static void xfer_free(xfer *x)
{
    for (int k = 0; k < NT; k++) {
        free(x->vr[k]);
        free(x->slot[k]);
    }
    free(x->rb);
    free(x->ib);
    free(x->bb);
}

/* fmi2Get of every variable of x into its slot; on failure *fn names the call. */
static fmi2Status xfer_get(xfer *x, fr_instance *in, fr_fn *fn)
{
    fmi2Status worst = fmi2OK;
    for (int k = 0; k < NT; k++) {
        size_t n = x->n[k];
        if (n == 0) continue;
        fmi2Status s = k == FR_REAL      ? fr_get_real(in, x->vr[k], n, x->rb)
                       : k == FR_INTEGER ? fr_get_integer(in, x->vr[k], n, x->ib)
                                         : fr_get_boolean(in, x->vr[k], n, x->bb);
        if (s > worst) worst = s;
        if (s > fmi2Warning) {
            *fn = fr_value_get_fn((fr_type)k);
            return s;
        }
        for (size_t i = 0; i < n; i++)
            *x->slot[k][i] = k == FR_REAL ? x->rb[i] : k == FR_INTEGER ? (double)x->ib[i] : (x->bb[i] ? 1.0 : 0.0);
    }
    return worst;
}

static fmi2Status xfer_set(xfer *x, fr_instance *in, fr_fn *fn)
{
    fmi2Status worst = fmi2OK;
    for (int k = 0; k < NT; k++) {
        size_t n = x->n[k];
        if (n == 0) continue;
        for (size_t i = 0; i < n; i++) {
            double v = *x->slot[k][i];
            if (k == FR_REAL) x->rb[i] = v;
            else if (k == FR_INTEGER) x->ib[i] = (fmi2Integer)v;
            else x->bb[i] = v != 0.0 ? fmi2True : fmi2False;
        }
        fmi2Status s = k == FR_REAL      ? fr_set_real(in, x->vr[k], n, x->rb)
                       : k == FR_INTEGER ? fr_set_integer(in, x->vr[k], n, x->ib)
                                         : fr_set_boolean(in, x->vr[k], n, x->bb);
        if (s > worst) worst = s;
        if (s > fmi2Warning) {
            *fn = fr_value_set_fn((fr_type)k);
            return s;
        }
    }
    return worst;
}

/* ---- building the system ---- */

static bool kind_matches(fr_ssd_kind k, fr_causality c)
{
    switch (k) {
    case FR_KIND_INPUT: return c == FR_CAUS_INPUT;
    case FR_KIND_OUTPUT: return c == FR_CAUS_OUTPUT;
    case FR_KIND_PARAMETER: return c == FR_CAUS_PARAMETER;
    case FR_KIND_CALCULATED_PARAMETER: return c == FR_CAUS_CALCULATED_PARAMETER;
    default: return false;
    }
}

/* The unit a connector carries: its declared one, else its FMU variable's. */
static const char *connector_unit(const comp *c, size_t k)
{
    const char *u = c->sc->connectors[k].unit;
    return u ? u : c->cvar[k]->unit;
}

/* Every declared connector must be a variable of the FMU with the same causality, type and unit. */
static int check_connectors(sys *S, comp *c)
{
    const fr_ssd_component *sc = c->sc;
    for (size_t k = 0; k < sc->n_connectors; k++) {
        const fr_ssd_connector *cn = &sc->connectors[k];
        const fr_variable *v = fr_md_find(&c->m.md, cn->name);
        if (!v) {
            fr_error_set(S->err, "%s:%d: connector '%s' of component '%s': %s has no variable '%s'", S->ssd->path,
                         cn->line, cn->name, sc->name, sc->source, cn->name);
            return -1;
        }
        if (!kind_matches(cn->kind, v->causality)) {
            fr_error_set(S->err, "%s:%d: connector '%s' of component '%s' is declared kind=\"%s\" but the FMU's variable "
                         "'%s' has causality=\"%s\" (causality mismatch)", S->ssd->path, cn->line, cn->name, sc->name,
                         fr_ssd_kind_name(cn->kind), v->name, fr_causality_name(v->causality));
            return -1;
        }
        if (cn->has_type && fr_base_type(cn->type) != fr_base_type(v->type)) {
            fr_error_set(S->err, "%s:%d: connector '%s' of component '%s' is declared %s but the FMU's variable is %s",
                         S->ssd->path, cn->line, cn->name, sc->name, fr_type_name(cn->type), fr_type_name(v->type));
            return -1;
        }
        if (cn->unit && v->unit && strcmp(cn->unit, v->unit) != 0) {
            fr_error_set(S->err, "%s:%d: connector '%s' of component '%s' is declared in unit '%s' but the FMU's "
                         "variable is in '%s'", S->ssd->path, cn->line, cn->name, sc->name, cn->unit, v->unit);
            return -1;
        }
        c->cvar[k] = v;
    }
    return 0;
}

static int build_links(sys *S)
{
    const fr_ssd *d = S->ssd;
    S->sig = calloc(d->n_connections ? d->n_connections : 1, sizeof *S->sig);
    S->links = calloc(d->n_connections ? d->n_connections : 1, sizeof *S->links);
    if (!S->sig || !S->links) goto oom;
    for (size_t i = 0; i < d->n_connections; i++) {
        const fr_ssd_connection *cn = &d->connections[i];
        comp *a = &S->c[cn->from], *b = &S->c[cn->to];
        const fr_variable *va = a->cvar[cn->from_conn], *vb = b->cvar[cn->to_conn];
        char desc[600];
        snprintf(desc, sizeof desc, "%s:%d: connection %s.%s -> %s.%s", d->path, cn->line, a->sc->name, va->name,
                 b->sc->name, vb->name);
        fr_type ta = fr_base_type(va->type), tb = fr_base_type(vb->type);
        if (ta != tb) {
            fr_error_set(S->err, "%s: type mismatch: the output is %s, the input is %s", desc, fr_type_name(va->type),
                         fr_type_name(vb->type));
            return -1;
        }
        if (ta == FR_STRING) {
            fr_error_set(S->err, "%s: String connections are not supported", desc);
            return -1;
        }
        link *l = &S->links[S->nlinks];
        l->type = ta;
        l->factor = 1.0;
        l->offset = 0.0;
        const char *ua = connector_unit(a, cn->from_conn), *ub = connector_unit(b, cn->to_conn);
        bool units_differ = ua && ub && strcmp(ua, ub) != 0 && !cn->suppress_unit_conversion;
        if (cn->has_linear) {
            if (ta != FR_REAL) {
                fr_error_set(S->err, "%s: a LinearTransformation needs Real connectors", desc);
                return -1;
            }
            if (units_differ) {
                fr_error_set(S->err, "%s: a LinearTransformation between units '%s' and '%s' is ambiguous; set "
                             "suppressUnitConversion=\"true\" and let the transformation convert", desc, ua, ub);
                return -1;
            }
            l->factor = cn->factor;
            l->offset = cn->offset;
        } else if (units_differ) {
            if (ta != FR_REAL) {
                fr_error_set(S->err, "%s: units '%s' and '%s' differ on a %s connection", desc, ua, ub, fr_type_name(ta));
                return -1;
            }
            if (fr_ssd_unit_conversion(d, ua, ub, &l->factor, &l->offset, S->err) != 0) {
                fr_error_prefix(S->err, "%s: ", desc);
                return -1;
            }
        }
        if (a->csig[cn->from_conn] < 0) {
            a->csig[cn->from_conn] = (long)S->nsig;
            if (xfer_add(&a->out, va, &S->sig[S->nsig]) != 0) goto oom;
            S->nsig++;
        }
        l->sig = (size_t)a->csig[cn->from_conn];
        b->clink[cn->to_conn] = (long)S->nlinks;
        if (xfer_add(&b->in, vb, &l->value) != 0) goto oom;
        size_t *nl = realloc(b->links, (b->n_links + 1) * sizeof *nl);
        if (!nl) goto oom;
        b->links = nl;
        b->links[b->n_links++] = S->nlinks;
        S->nlinks++;
    }
    return 0;
oom:
    fr_error_set(S->err, "out of memory");
    return -1;
}

/* The component whose "name." starts text (the longest such name), or -1. */
static long component_prefix(const sys *S, const char *text, size_t *skip)
{
    long best = -1;
    size_t bl = 0;
    for (size_t i = 0; i < S->nc; i++) {
        size_t n = strlen(S->c[i].sc->name);
        if (n > bl && strncmp(text, S->c[i].sc->name, n) == 0 && text[n] == '.') {
            best = (long)i;
            bl = n;
        }
    }
    *skip = best >= 0 ? bl + 1 : 0;
    return best;
}

/* Adds (or replaces) an assignment of var in component c. */
static int put_assign(sys *S, comp *c, const fr_variable *v, const fr_value *val)
{
    for (size_t i = 0; i < c->n_sets; i++)
        if (c->sets[i].var == v) {
            c->sets[i].val = *val;
            return 0;
        }
    assign *na = realloc(c->sets, (c->n_sets + 1) * sizeof *na);
    if (!na) {
        fr_error_set(S->err, "out of memory");
        return -1;
    }
    c->sets = na;
    c->sets[c->n_sets].var = v;
    c->sets[c->n_sets].val = *val;
    c->n_sets++;
    return 0;
}

static int build_bindings(sys *S, comp *c)
{
    const fr_ssd_component *sc = c->sc;
    for (size_t i = 0; i < sc->n_params; i++) {
        const fr_ssd_parameter *p = &sc->params[i];
        const fr_variable *v = fr_md_find(&c->m.md, p->name);
        if (!v) {
            fr_error_set(S->err, "%s: parameter binding of component '%s': %s has no variable '%s'", p->where, sc->name,
                         sc->source, p->name);
            return -1;
        }
        if (fr_base_type(p->type) != fr_base_type(v->type)) {
            fr_error_set(S->err, "%s: parameter '%s' of component '%s' is given as %s but the FMU's variable is %s",
                         p->where, p->name, sc->name, fr_type_name(p->type), fr_type_name(v->type));
            return -1;
        }
        char text[512];
        snprintf(text, sizeof text, "%s%s%s", p->value, p->unit ? " " : "", p->unit ? p->unit : "");
        fr_value val;
        if (fr_value_settable(v, S->err) != 0 ||
            fr_value_parse(v, p->type == FR_STRING ? p->value : text, &val, S->err) != 0) {
            fr_error_prefix(S->err, "%s: parameter binding of component '%s': ", p->where, sc->name);
            return -1;
        }
        if (put_assign(S, c, v, &val) != 0) return -1;
    }
    return 0;
}

/* --set COMPONENT.NAME=VALUE, over the bindings. Returns an FR_EXIT code. */
static int build_sets(sys *S)
{
    const fr_run_options *o = &S->opt->run;
    for (size_t i = 0; i < o->n_sets; i++) {
        char *name;
        const char *text;
        if (fr_split_assignment(o->sets[i], &name, &text) != 0) {
            fr_error_set(S->err, "--set '%s': expected COMPONENT.NAME=VALUE", o->sets[i]);
            return FR_EXIT_USAGE;
        }
        size_t skip;
        long ci = component_prefix(S, name, &skip);
        if (ci < 0) {
            fr_error_set(S->err, "--set '%s': with --system, name a variable as COMPONENT.NAME (no component of system "
                         "'%s' matches)", o->sets[i], S->ssd->name);
            free(name);
            return FR_EXIT_USAGE;
        }
        comp *c = &S->c[ci];
        const fr_variable *v = fr_md_find(&c->m.md, name + skip);
        if (!v) {
            fr_error_set(S->err, "--set: component '%s' has no variable '%s'", c->sc->name, name + skip);
            free(name);
            return FR_EXIT_USAGE;
        }
        free(name);
        fr_value val;
        if (fr_value_settable(v, S->err) != 0 || fr_value_parse(v, text, &val, S->err) != 0) {
            fr_error_prefix(S->err, "--set %s: ", o->sets[i]);
            return FR_EXIT_USAGE;
        }
        if (put_assign(S, c, v, &val) != 0) return FR_EXIT_SIM_FAILED;
    }
    return FR_EXIT_OK;
}

static int add_column(sys *S, size_t ci, const fr_variable *v)
{
    comp *c = &S->c[ci];
    for (size_t i = 0; i < S->ncols; i++)
        if (S->cols[i].comp == ci && strcmp(S->cols[i].name + strlen(c->sc->name) + 1, v->name) == 0) {
            fr_error_set(S->err, "--output-vars: '%s.%s' is listed twice", c->sc->name, v->name);
            return FR_EXIT_USAGE;
        }
    if (fr_base_type(v->type) == FR_STRING) {
        fr_error_set(S->err, "--output-vars: '%s.%s' is a String; a system run writes Real, Integer and Boolean "
                     "variables", c->sc->name, v->name);
        return FR_EXIT_USAGE;
    }
    column *col = &S->cols[S->ncols];
    size_t n = strlen(c->sc->name) + strlen(v->name) + 2;
    col->name = malloc(n);
    if (!col->name) goto oom;
    snprintf(col->name, n, "%s.%s", c->sc->name, v->name);
    col->type = fr_base_type(v->type);
    col->comp = ci;
    col->src = NULL;
    for (size_t k = 0; k < c->sc->n_connectors && !col->src; k++) {
        if (c->cvar[k] != v) continue;
        if (c->csig[k] >= 0) col->src = &S->sig[c->csig[k]];
        else if (c->clink[k] >= 0) col->src = &S->links[c->clink[k]].value;
    }
    if (!col->src) {
        col->src = &col->live;
        if (xfer_add(&c->extra, v, &col->live) != 0) goto oom;
    }
    size_t *nc = realloc(c->cols, (c->n_cols + 1) * sizeof *nc);
    if (!nc) goto oom;
    c->cols = nc;
    c->cols[c->n_cols++] = S->ncols;
    S->ncols++;
    return FR_EXIT_OK;
oom:
    fr_error_set(S->err, "out of memory");
    return FR_EXIT_SIM_FAILED;
}

static int build_columns(sys *S)
{
    const char *vars = S->opt->run.output_vars;
    size_t cap = 2 * S->ssd->n_connections + 1;
    for (const char *p = vars; p && *p; p++) cap += *p == ',';
    S->cols = calloc(cap, sizeof *S->cols);
    if (!S->cols) {
        fr_error_set(S->err, "out of memory");
        return FR_EXIT_SIM_FAILED;
    }
    if (!vars) {
        for (size_t ci = 0; ci < S->nc; ci++) {
            comp *c = &S->c[ci];
            for (size_t k = 0; k < c->sc->n_connectors; k++)
                if (c->csig[k] >= 0 || c->clink[k] >= 0) {
                    int rc = add_column(S, ci, c->cvar[k]);
                    if (rc != FR_EXIT_OK) return rc;
                }
        }
        return FR_EXIT_OK;
    }
    char *copy = strdup(vars);
    if (!copy) {
        fr_error_set(S->err, "out of memory");
        return FR_EXIT_SIM_FAILED;
    }
    int rc = FR_EXIT_OK;
    for (char *save = NULL, *tok = strtok_r(copy, ",", &save); tok && rc == FR_EXIT_OK; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ' || *tok == '\t') tok++;
        size_t len = strlen(tok);
        while (len > 0 && (tok[len - 1] == ' ' || tok[len - 1] == '\t')) tok[--len] = '\0';
        if (!*tok) continue;
        size_t skip;
        long ci = component_prefix(S, tok, &skip);
        if (ci < 0) {
            fr_error_set(S->err, "--output-vars: '%s': with --system, name variables as COMPONENT.NAME", tok);
            rc = FR_EXIT_USAGE;
            break;
        }
        const fr_variable *v = fr_md_find(&S->c[ci].m.md, tok + skip);
        if (!v) {
            fr_error_set(S->err, "--output-vars: component '%s' has no variable '%s'", S->c[ci].sc->name, tok + skip);
            rc = FR_EXIT_USAGE;
            break;
        }
        rc = add_column(S, (size_t)ci, v);
    }
    free(copy);
    return rc;
}

/* Gauss-Seidel: a component goes after every component that feeds it; in a loop the one
 * listed first in the .ssd goes first. Jacobi: the .ssd order. */
static int build_order(sys *S)
{
    size_t n = S->nc;
    S->order = calloc(n, sizeof *S->order);
    size_t *indeg = calloc(n, sizeof *indeg);
    bool *done = calloc(n, sizeof *done);
    if (!S->order || !indeg || !done) {
        free(indeg);
        free(done);
        fr_error_set(S->err, "out of memory");
        return -1;
    }
    const fr_ssd *d = S->ssd;
    if (S->opt->master == FR_MASTER_JACOBI) {
        for (size_t i = 0; i < n; i++) S->order[i] = i;
    } else {
        for (size_t i = 0; i < d->n_connections; i++)
            if (d->connections[i].from != d->connections[i].to) indeg[d->connections[i].to]++;
        for (size_t pos = 0; pos < n; pos++) {
            size_t pick = n;
            for (size_t i = 0; i < n && pick == n; i++)
                if (!done[i] && indeg[i] == 0) pick = i;
            for (size_t i = 0; i < n && pick == n; i++)
                if (!done[i]) pick = i;
            done[pick] = true;
            S->order[pos] = pick;
            for (size_t i = 0; i < d->n_connections; i++) {
                const fr_ssd_connection *cn = &d->connections[i];
                if (cn->from == pick && cn->to != pick && !done[cn->to]) indeg[cn->to]--;
            }
        }
    }
    free(indeg);
    free(done);
    return 0;
}

/* ---- running ---- */

static int fmi_fail(sys *S, const comp *c, const char *what, fr_fn fn, fmi2Status s, double t)
{
    fr_error_set(S->err, "component '%s': %s at t=%.17g: %s returned %s", c->sc->name, what, t,
                 fr_instance_fn_name(c->inst, fn), fr_instance_status_name(c->inst, s));
    return -1;
}

/* Gives c its connected inputs from the current signal values. */
static int set_inputs(sys *S, comp *c, double t)
{
    for (size_t i = 0; i < c->n_links; i++) {
        link *l = &S->links[c->links[i]];
        double v = S->sig[l->sig];
        if (l->type == FR_REAL) v = l->factor * v + l->offset;
        l->value = v;
    }
    fr_fn fn = FR_FN_COUNT;
    fmi2Status s = xfer_set(&c->in, c->inst, &fn);
    if (s > fmi2Warning) {
        if (s >= fmi2Error) c->stepping = false;
        return fmi_fail(S, c, "setting its connected inputs", fn, s, t);
    }
    return 0;
}

static int read_outputs(sys *S, comp *c, double t)
{
    fr_fn fn = FR_FN_COUNT;
    fmi2Status s = xfer_get(&c->out, c->inst, &fn);
    if (s > fmi2Warning) {
        if (s >= fmi2Error) c->stepping = false;
        return fmi_fail(S, c, "reading its connected outputs", fn, s, t);
    }
    return 0;
}

/* Reads c's further output columns and takes the row's snapshot of all its columns. */
static int snapshot(sys *S, comp *c, double t)
{
    fr_fn fn = FR_FN_COUNT;
    fmi2Status s = xfer_get(&c->extra, c->inst, &fn);
    if (s > fmi2Warning) {
        if (s >= fmi2Error) c->stepping = false;
        return fmi_fail(S, c, "reading its output columns", fn, s, t);
    }
    for (size_t i = 0; i < c->n_cols; i++) S->cols[c->cols[i]].value = *S->cols[c->cols[i]].src;
    return 0;
}

static int step(sys *S, comp *c, double t, double h)
{
    fmi2Status s = fr_do_step(c->inst, t, h, fmi2True);
    if (s <= fmi2Warning) return 0;
    if (s == fmi2Discard) {
        fmi2Real last = t;
        bool have = fr_get_real_status(c->inst, fmi2LastSuccessfulTime, &last) <= fmi2Warning;
        char extra[96] = "";
        if (have) snprintf(extra, sizeof extra, "; its last successful time is %.17g", last);
        fr_error_set(S->err, "component '%s': %s from t=%.17g to t=%.17g returned %s%s; the system stops at t=%.17g",
                     c->sc->name, fr_instance_fn_name(c->inst, FR_FN_DO_STEP), t, t + h,
                     fr_instance_status_name(c->inst, s), extra, t);
        return -1; /* fmi2Terminate is still allowed */
    }
    c->stepping = false;
    fr_error_set(S->err, "component '%s': %s from t=%.17g to t=%.17g returned %s%s", c->sc->name,
                 fr_instance_fn_name(c->inst, FR_FN_DO_STEP), t, t + h, fr_instance_status_name(c->inst, s),
                 s == fmi2Pending ? " (asynchronous steps are not supported)" : "");
    return -1;
}

static int write_header(sys *S)
{
    fputs("time", S->out);
    for (size_t i = 0; i < S->ncols; i++) {
        fputc(',', S->out);
        fr_csv_write_field(S->out, S->cols[i].name);
    }
    fputc('\n', S->out);
    if (fflush(S->out) != 0 || ferror(S->out)) {
        fr_error_set(S->err, "cannot write the output file: %s", strerror(errno));
        return -1;
    }
    return 0;
}

static int write_row(sys *S, double t)
{
    fprintf(S->out, "%.17g", t);
    for (size_t i = 0; i < S->ncols; i++) {
        const column *c = &S->cols[i];
        if (c->type == FR_REAL) fprintf(S->out, ",%.17g", c->value);
        else if (c->type == FR_INTEGER) fprintf(S->out, ",%d", (int)c->value);
        else fprintf(S->out, ",%c", c->value != 0.0 ? '1' : '0');
    }
    fputc('\n', S->out);
    if (fflush(S->out) != 0 || ferror(S->out)) {
        fr_error_set(S->err, "cannot write the output file: %s", strerror(errno));
        return -1;
    }
    S->rows++;
    return 0;
}

static int apply_sets(sys *S, comp *c, bool inputs)
{
    for (size_t i = 0; i < c->n_sets; i++) {
        const assign *a = &c->sets[i];
        if ((a->var->causality == FR_CAUS_INPUT) != inputs) continue;
        fmi2Status s = fr_value_set(c->inst, a->var, &a->val);
        if (s > fmi2Warning) {
            fr_error_set(S->err, "component '%s': setting '%s' failed: %s returned %s", c->sc->name, a->var->name,
                         fr_instance_fn_name(c->inst, fr_value_set_fn(a->var->type)),
                         fr_instance_status_name(c->inst, s));
            return -1;
        }
    }
    return 0;
}

/* Instantiation and initialization; every connected input gets its source's initial
 * output (one pass in master order) before the components leave initialization mode. */
static int initialize(sys *S, double start, double stop)
{
    const fr_run_options *o = &S->opt->run;
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[i];
        fr_instance_options io = {c->sc->name, false, o->fmu_logging, o->log_fmi_calls, S->log, false};
        c->inst = fr_instance_new(&c->m.fmu, &c->m.md, &io, S->err);
        if (!c->inst) {
            fr_error_prefix(S->err, "component '%s': ", c->sc->name);
            return -1;
        }
        if (apply_sets(S, c, false) != 0) return -1;
        fmi2Status s = fr_setup_experiment(c->inst, c->has_tolerance, c->tolerance, start, fmi2True, stop);
        if (s > fmi2Warning) return fmi_fail(S, c, "setting up the experiment", FR_FN_SETUP_EXPERIMENT, s, start);
        s = fr_enter_initialization_mode(c->inst);
        if (s > fmi2Warning)
            return fmi_fail(S, c, "entering initialization mode", FR_FN_ENTER_INITIALIZATION_MODE, s, start);
        if (apply_sets(S, c, true) != 0) return -1;
    }
    for (size_t i = 0; i < S->nc; i++)
        if (read_outputs(S, &S->c[i], start) != 0) return -1;
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[S->order[i]];
        if (set_inputs(S, c, start) != 0 || read_outputs(S, c, start) != 0) return -1;
    }
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[i];
        fmi2Status s = fr_exit_initialization_mode(c->inst);
        if (s > fmi2Warning) return fmi_fail(S, c, "leaving initialization mode", FR_FN_EXIT_INITIALIZATION_MODE, s, start);
        c->stepping = true;
    }
    for (size_t i = 0; i < S->nc; i++)
        if (read_outputs(S, &S->c[i], start) != 0) return -1;
    return 0;
}

/* One communication point: rows and steps as described in fr_system.h. last: no step. */
static int master_point(sys *S, double t, double h, bool last)
{
    if (S->opt->master == FR_MASTER_JACOBI) {
        for (size_t i = 0; i < S->nc; i++)
            if (set_inputs(S, &S->c[i], t) != 0) return -1;
        for (size_t i = 0; i < S->nc; i++)
            if (read_outputs(S, &S->c[i], t) != 0 || snapshot(S, &S->c[i], t) != 0) return -1;
        if (write_row(S, t) != 0) return -1;
        if (last) return 0;
        for (size_t i = 0; i < S->nc; i++)
            if (step(S, &S->c[i], t, h) != 0) return -1;
        for (size_t i = 0; i < S->nc; i++)
            if (read_outputs(S, &S->c[i], t + h) != 0) return -1;
        return 0;
    }
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[S->order[i]];
        if (set_inputs(S, c, t) != 0 || read_outputs(S, c, t) != 0 || snapshot(S, c, t) != 0) return -1;
        if (last) continue;
        if (step(S, c, t, h) != 0 || read_outputs(S, c, t + h) != 0) return -1;
    }
    return write_row(S, t);
}

static void teardown(sys *S, int *code)
{
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[i];
        if (c->inst && c->stepping && !fr_instance_fatal(c->inst)) {
            fmi2Status s = fr_terminate(c->inst);
            if (s > fmi2Warning && *code == FR_EXIT_OK) {
                fr_error_set(S->err, "component '%s': %s returned %s", c->sc->name,
                             fr_instance_fn_name(c->inst, FR_FN_TERMINATE), fr_instance_status_name(c->inst, s));
                *code = FR_EXIT_SIM_FAILED;
            }
        }
        fr_instance_free(c->inst);
        c->inst = NULL;
    }
    if (S->out) {
        int bad = S->out_is_stdout ? fflush(S->out) != 0 : fclose(S->out) != 0;
        if (bad && *code == FR_EXIT_OK) {
            fr_error_set(S->err, "cannot write the output file: %s", strerror(errno));
            *code = FR_EXIT_SIM_FAILED;
        }
        S->out = NULL;
    }
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[i];
        if (c->opened) fr_model_close(&c->m);
        free(c->cvar);
        free(c->csig);
        free(c->clink);
        xfer_free(&c->out);
        xfer_free(&c->in);
        xfer_free(&c->extra);
        free(c->links);
        free(c->cols);
        free(c->sets);
    }
    free(S->c);
    for (size_t i = 0; i < S->ncols; i++) free(S->cols[i].name);
    free(S->cols);
    free(S->sig);
    free(S->links);
    free(S->order);
    fr_ssp_close(&S->ssp);
}

static int open_components(sys *S)
{
    const fr_ssd *d = S->ssd;
    S->c = calloc(d->n_components, sizeof *S->c);
    if (!S->c) {
        fr_error_set(S->err, "out of memory");
        return -1;
    }
    S->nc = d->n_components;
    for (size_t i = 0; i < S->nc; i++) {
        comp *c = &S->c[i];
        c->sc = &d->components[i];
        size_t nk = c->sc->n_connectors ? c->sc->n_connectors : 1;
        c->cvar = calloc(nk, sizeof *c->cvar);
        c->csig = malloc(nk * sizeof *c->csig);
        c->clink = malloc(nk * sizeof *c->clink);
        if (!c->cvar || !c->csig || !c->clink) {
            fr_error_set(S->err, "out of memory");
            return -1;
        }
        for (size_t k = 0; k < nk; k++) c->csig[k] = c->clink[k] = -1;
        if (fr_model_open(&c->m, c->sc->path, S->opt->run.limits, S->err) != 0) {
            fr_error_prefix(S->err, "%s:%d: component '%s' (source \"%s\"): ", d->path, c->sc->line, c->sc->name,
                            c->sc->source);
            return -1;
        }
        c->opened = true;
        /* an unpacked folder named twice loads one binary: two instances in one process */
        for (size_t j = 0; j < i; j++)
            if (c->m.md.cs.can_be_instantiated_only_once_per_process &&
                strcmp(S->c[j].m.fmu.binary_path, c->m.fmu.binary_path) == 0) {
                fr_error_set(S->err, "%s:%d: components '%s' and '%s' share %s, which can be instantiated only once "
                             "per process (name the .fmu file instead: each component then gets its own copy)",
                             d->path, c->sc->line, S->c[j].sc->name, c->sc->name, c->m.fmu.binary_path);
                return -1;
            }
        if (check_connectors(S, c) != 0) return -1;
    }
    return 0;
}

int fr_system_run_path(const char *path, const fr_system_options *opt, fr_run_result *res, fr_error *err)
{
    fr_run_result local;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    const fr_run_options *o = &opt->run;
    if (o->input_path) {
        fr_error_set(err, "--input is not supported with --system (bind values in the .ssd, or --set COMPONENT.NAME=VALUE)");
        return FR_EXIT_USAGE;
    }
    if (o->instance_name) {
        fr_error_set(err, "--instance-name is not used with --system (each instance is named after its component)");
        return FR_EXIT_USAGE;
    }
    sys S;
    memset(&S, 0, sizeof S);
    S.opt = opt;
    S.err = err;
    S.log = o->log ? o->log : stderr;
    int code = FR_EXIT_LOAD_FAILED;
    if (fr_ssp_open(&S.ssp, path, o->limits, err) != 0) return FR_EXIT_LOAD_FAILED;
    S.ssd = &S.ssp.ssd;
    const fr_ssd *d = S.ssd;
    if (open_components(&S) != 0 || build_links(&S) != 0) goto done;
    for (size_t i = 0; i < S.nc; i++)
        if (build_bindings(&S, &S.c[i]) != 0) goto done;
    if ((code = build_sets(&S)) != FR_EXIT_OK || (code = build_columns(&S)) != FR_EXIT_OK) goto done;
    code = FR_EXIT_SIM_FAILED;
    if (build_order(&S) != 0) goto done;

    /* the common grid: options, then the .ssd, then the components' own experiments */
    code = FR_EXIT_USAGE;
    double start = o->has_start ? o->start : d->has_start ? d->start : 0.0;
    double stop = o->has_stop ? o->stop : d->has_stop && d->stop >= start ? d->stop : start + 1.0;
    double step_size = 0.0;
    bool variable_ok = true;
    for (size_t i = 0; i < S.nc; i++) {
        const fr_default_experiment *de = &S.c[i].m.md.experiment;
        if (de->has_step && (step_size == 0.0 || de->step < step_size)) step_size = de->step;
        variable_ok = variable_ok && S.c[i].m.md.cs.can_handle_variable_step;
        S.c[i].has_tolerance = o->has_tolerance || de->has_tolerance;
        S.c[i].tolerance = o->has_tolerance ? o->tolerance : de->has_tolerance ? de->tolerance : 0.0;
        if (S.c[i].has_tolerance && !(S.c[i].tolerance > 0.0 && isfinite(S.c[i].tolerance))) {
            fr_error_set(err, "the tolerance must be > 0 (got %.17g)", S.c[i].tolerance);
            goto done;
        }
    }
    if (o->has_step) step_size = o->step;
    else if (d->has_step) step_size = d->step;
    else if (step_size == 0.0) step_size = stop > start ? (stop - start) / 500.0 : 1.0;
    unsigned long long n_steps;
    if (fr_time_grid(start, stop, step_size, variable_ok, &n_steps, err) != 0) goto done;
    res->start = start;
    res->stop = stop;
    res->step = step_size;
    res->end_time = start;

    code = FR_EXIT_LOAD_FAILED;
    if (!o->output_path || strcmp(o->output_path, "-") == 0) {
        S.out = stdout;
        S.out_is_stdout = true;
        (void)port_binary_stream(stdout); /* the same LF line ends as a file; else CR LF, still a CSV */
    } else if (!(S.out = port_fopen(o->output_path, "wb"))) {
        fr_error_set(err, "cannot create output file '%s': %s", o->output_path, strerror(errno));
        goto done;
    }
    code = FR_EXIT_SIM_FAILED;
    if (write_header(&S) != 0) goto done;
    if (opt->master == FR_MASTER_GAUSS_SEIDEL) {
        fprintf(S.log, "fmurun: system '%s': Gauss-Seidel order", d->name);
        for (size_t i = 0; i < S.nc; i++) fprintf(S.log, "%s %s", i ? "," : ":", S.c[S.order[i]].sc->name);
        fputc('\n', S.log);
    }
    if (initialize(&S, start, stop) != 0) goto done;
    for (unsigned long long k = 0;; k++) {
        double t = fr_time_at(start, stop, step_size, n_steps, k);
        bool last = k == n_steps;
        if (!last && o->interrupted && *o->interrupted) {
            fr_error_set(err, "interrupted by a signal at t=%.17g", t);
            goto done;
        }
        double h = last ? 0.0 : fr_time_at(start, stop, step_size, n_steps, k + 1) - t;
        int rc = master_point(&S, t, h, last);
        res->rows = S.rows;
        if (rc != 0) goto done;
        if (last) break;
        res->steps_done++;
        res->end_time = t + h;
    }
    code = FR_EXIT_OK;
done:
    teardown(&S, &code);
    return code;
}
