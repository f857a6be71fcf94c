/* Generic modelDescription generator core: see fmi_mdgen.h. */
#include "fmi_mdgen.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static void ferr(char *err, size_t errlen, const char *fmt, ...)
    PORT_PRINTF(3, 4);
static void ferr(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

char *fmic_xml_escape(const char *s)
{
    if (!s)
        s = "";
    size_t n = 1;
    for (const char *p = s; *p; p++)
        n += (*p == '&' || *p == '<' || *p == '>' || *p == '"' || *p == '\'') ? 6 : 1;
    char *o = malloc(n), *q = o;
    if (!o)
        return NULL;
    for (const char *p = s; *p; p++) {
        const char *rep = NULL;
        switch (*p) {
        case '&': rep = "&amp;"; break;
        case '<': rep = "&lt;"; break;
        case '>': rep = "&gt;"; break;
        case '"': rep = "&quot;"; break;
        case '\'': rep = "&apos;"; break;
        default: *q++ = *p; continue;
        }
        size_t l = strlen(rep);
        memcpy(q, rep, l);
        q += l;
    }
    *q = '\0';
    return o;
}

char *fmic_read_file(const char *path, size_t *len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        ferr(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 1 >= cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) { free(buf); buf = NULL; break; }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        ferr(err, errlen, "%s: read error", path);
        return NULL;
    }
    buf[n] = '\0';
    if (len)
        *len = n;
    return buf;
}

void fmic_hash_init(fmic_hash *h)
{
    h->a = 0xcbf29ce484222325ULL;
    h->b = 0x84222325cbf29ce4ULL;
}

void fmic_hash_add(fmic_hash *h, const void *data, size_t len)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < len; i++) {
        h->a = (h->a ^ p[i]) * 0x100000001b3ULL;
        h->b = (h->b ^ (unsigned char)(p[i] + 0x5bu)) * 0x100000001b3ULL;
        h->b ^= h->b >> 29;
    }
}

void fmic_hash_guid(const fmic_hash *h, char out[39])
{
    snprintf(out, 39, "{%08x-%04x-%04x-%04x-%04x%08x}", (unsigned)(h->a >> 32),
             (unsigned)((h->a >> 16) & 0xffff), (unsigned)(h->a & 0xffff),
             (unsigned)(h->b >> 48), (unsigned)((h->b >> 32) & 0xffff),
             (unsigned)(h->b & 0xffffffffu));
}

const char *fmic_arg(int argc, char **argv, const char *name)
{
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], name) == 0)
            return argv[i + 1];
    return NULL;
}

void fmic_hash_start(fmic_hash *h, const char *id, const char *flags, const char *tpl,
                     size_t tlen)
{
    fmic_hash_init(h);
    fmic_hash_add(h, id, strlen(id) + 1);
    if (flags)
        fmic_hash_add(h, flags, strlen(flags) + 1);
    fmic_hash_add(h, tpl, tlen);
}

int fmic_hash_file_list(fmic_hash *h, const char *list, char *err, size_t errlen)
{
    size_t len;
    char *names = fmic_read_file(list, &len, err, errlen);
    if (!names)
        return -1;
    for (char *line = strtok(names, "\n;"); line; line = strtok(NULL, "\n;")) {
        if (!line[0])
            continue;
        size_t n;
        char *data = fmic_read_file(line, &n, err, errlen);
        if (!data) {
            free(names);
            return -1;
        }
        const char *base = strrchr(line, '/');
        base = base ? base + 1 : line;
        fmic_hash_add(h, base, strlen(base) + 1);
        fmic_hash_add(h, data, n);
        free(data);
    }
    free(names);
    return 0;
}

void fmic_cosim_capabilities(char *out, size_t outlen, const char *id_xml, int max_order,
                             int directional)
{
    snprintf(out, outlen,
             "modelIdentifier=\"%s\"\n    needsExecutionTool=\"false\"\n"
             "    canHandleVariableCommunicationStepSize=\"true\"\n"
             "    canInterpolateInputs=\"false\"\n    maxOutputDerivativeOrder=\"%d\"\n"
             "    canRunAsynchronuously=\"false\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
             "    canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\n"
             "    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"%s\"",
             id_xml, max_order, directional ? "true" : "false");
}

void fmic_cosim_capabilities3(char *out, size_t outlen, const char *id_xml, int max_order,
                              int directional)
{
    const char *d = directional ? "true" : "false";
    snprintf(out, outlen,
             "modelIdentifier=\"%s\"\n    needsExecutionTool=\"false\"\n"
             "    canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
             "    canGetAndSetFMUState=\"true\"\n    canSerializeFMUState=\"true\"\n"
             "    providesDirectionalDerivatives=\"%s\"\n    providesAdjointDerivatives=\"%s\"\n"
             "    providesPerElementDependencies=\"false\"\n"
             "    canHandleVariableCommunicationStepSize=\"true\"\n"
             "    maxOutputDerivativeOrder=\"%d\"\n    providesIntermediateUpdate=\"false\"\n"
             "    mightReturnEarlyFromDoStep=\"false\"\n"
             "    canReturnEarlyAfterIntermediateUpdate=\"false\"\n"
             "    hasEventMode=\"false\"\n    providesEvaluateDiscreteStates=\"false\"",
             id_xml, d, d, max_order);
}

void fmic_subst_set(fmic_subst *subst, size_t nsubst, const char *key, const char *value)
{
    for (size_t k = 0; k < nsubst; k++)
        if (strcmp(subst[k].key, key) == 0)
            subst[k].value = value;
}

int fmic_mdgen_write_file(const char *path, int version, const char *tpl,
                          const fmic_subst *subst, size_t nsubst, const fmic_var *vars,
                          size_t nvars, const fmic_unit *units, size_t nunits, char *err,
                          size_t errlen)
{
    FILE *out = fopen(path, "w");
    if (!out) {
        ferr(err, errlen, "cannot write the modelDescription");
        return -1;
    }
    int rc = fmic_mdgen_write(out, version, tpl, subst, nsubst, vars, nvars, units, nunits, err,
                              errlen);
    if (fclose(out) != 0 && rc == 0) {
        ferr(err, errlen, "write error on the modelDescription");
        return -1;
    }
    if (rc != 0)
        remove(path);
    return rc;
}

int fmic_write_text_file(const char *path, const char *text, const char *what, char *err,
                         size_t errlen)
{
    FILE *out = fopen(path, "w");
    if (!out) {
        ferr(err, errlen, "cannot write the %s", what);
        return -1;
    }
    fputs(text, out);
    if (fclose(out) != 0) {
        ferr(err, errlen, "write error on the %s", what);
        return -1;
    }
    return 0;
}

/* Shortest "%.Ng" that reads back as the same double. */
static void fmt_real(char *buf, size_t n, double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* Index (1-based) of the variable called name, or 0. */
static size_t index_of(const fmic_var *vars, size_t nvars, const char *name)
{
    for (size_t i = 0; i < nvars; i++)
        if (strcmp(vars[i].name, name) == 0)
            return i + 1;
    return 0;
}

/* 1 when vars[i] is a continuous state: some variable is its derivative. */
static int is_state(const fmic_var *vars, size_t nvars, size_t i)
{
    for (size_t k = 0; k < nvars; k++)
        if (vars[k].derivative && strcmp(vars[k].derivative, vars[i].name) == 0)
            return 1;
    return 0;
}

/* A dependency must be a known of continuous-time mode / a communication point: an input
 * or a continuous state (FMI 2.0 section 2.2.8). */
static int is_output_dep_ok(const fmic_var *vars, size_t nvars, const char *name, size_t *index)
{
    size_t i = index_of(vars, nvars, name);
    if (i && (vars[i - 1].causality == FMIC_INPUT || is_state(vars, nvars, i - 1))) {
        *index = i;
        return 1;
    }
    return 0;
}

/* A known of Initialization Mode: an input or a variable with initial="exact" (FMI 2.0
 * section 2.2.8, FMI 3.0 section 2.4.8). */
static int is_init_known(const fmic_var *v)
{
    return v->causality == FMIC_INPUT || v->initial == FMIC_EXACT;
}

/* 1 when the space-separated list holds name. */
static int list_has(const char *list, const char *name)
{
    const size_t n = strlen(name);
    for (const char *p = list; p && *p;) {
        while (*p == ' ')
            p++;
        const char *e = strchr(p, ' ');
        const size_t l = e ? (size_t)(e - p) : strlen(p);
        if (l == n && l && strncmp(p, name, n) == 0)
            return 1;
        p += l;
    }
    return 0;
}

/* Checks v's init_depends and init_constant: each name a known of Initialization Mode, each
 * constant one a dependency. 0, or -1 with err. */
static int check_init_deps(const fmic_var *vars, size_t nvars, const fmic_var *v, char *err,
                           size_t errlen)
{
    const char *lists[2] = {v->init_depends, v->init_constant};
    for (int l = 0; l < 2; l++) {
        if (!lists[l] || !lists[l][0])
            continue;
        char *buf = strdup(lists[l]);
        if (!buf) {
            ferr(err, errlen, "out of memory");
            return -1;
        }
        for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) {
            const size_t i = index_of(vars, nvars, tok);
            const char *why = !i ? "is not a variable"
                              : !is_init_known(&vars[i - 1]) ? "is not a known of Initialization "
                                                               "Mode (an input or initial=\"exact\")"
                              : (l == 1 && !list_has(v->init_depends, tok))
                                  ? "is constant but not a dependency" : NULL;
            if (why) {
                ferr(err, errlen, "the initial value of %s depends on %s, which %s", v->name, tok,
                     why);
                free(buf);
                return -1;
            }
        }
        free(buf);
    }
    return 0;
}

static const fmic_unit *find_unit(const fmic_unit *units, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(units[i].name, name) == 0)
            return &units[i];
    return NULL;
}

/* Merges units of the same name: equal exponents and factors required; display units are
 * united (same name must mean the same factor). Returns the merged count or -1. */
static long merge_units(const fmic_unit *in, size_t n, fmic_unit *out, char *err, size_t errlen)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j;
        for (j = 0; j < m; j++)
            if (strcmp(out[j].name, in[i].name) == 0)
                break;
        if (j == m) {
            out[m++] = in[i];
            continue;
        }
        if (memcmp(out[j].exp, in[i].exp, sizeof in[i].exp) != 0 ||
            out[j].factor != in[i].factor || out[j].offset != in[i].offset) {
            ferr(err, errlen, "unit %s is defined twice with different base units", in[i].name);
            return -1;
        }
        for (int d = 0; d < in[i].ndisplay; d++) {
            const fmic_display_unit *du = &in[i].display[d];
            int k, found = 0;
            for (k = 0; k < out[j].ndisplay; k++)
                if (strcmp(out[j].display[k].name, du->name) == 0) {
                    found = 1;
                    if (fabs(out[j].display[k].factor - du->factor) >
                            1e-12 * fabs(du->factor) ||
                        out[j].display[k].offset != du->offset) {
                        ferr(err, errlen, "display unit %s of %s is defined twice, differently",
                             du->name, in[i].name);
                        return -1;
                    }
                }
            if (!found) {
                if (out[j].ndisplay == FMIC_MAX_DISPLAY) {
                    ferr(err, errlen, "unit %s has too many display units", in[i].name);
                    return -1;
                }
                out[j].display[out[j].ndisplay++] = *du;
            }
        }
    }
    return (long)m;
}

/* FMI 2.0 section 2.2.7: legal causality / variability / initial and start rules. */
static int check_var(const fmic_var *v, char *err, size_t errlen)
{
    const fmic_causality c = v->causality;
    const fmic_variability va = v->variability;
    const fmic_initial in = v->initial;
    int ok_cv = 0;
    switch (c) {
    case FMIC_PARAMETER:
    case FMIC_CALCULATED_PARAMETER: ok_cv = va == FMIC_FIXED || va == FMIC_TUNABLE; break;
    case FMIC_INPUT: ok_cv = va == FMIC_DISCRETE || va == FMIC_CONTINUOUS; break;
    case FMIC_OUTPUT: ok_cv = va != FMIC_FIXED && va != FMIC_TUNABLE; break;
    case FMIC_LOCAL: ok_cv = 1; break;
    }
    if (!ok_cv) {
        ferr(err, errlen, "variable %s: causality %s with variability %s is not allowed", v->name,
             fmic_causality_name(c), fmic_variability_name(va));
        return -1;
    }
    if (va == FMIC_CONTINUOUS && v->type != FMIC_REAL) {
        ferr(err, errlen, "variable %s: only Real variables can be continuous", v->name);
        return -1;
    }
    int ok_init = 0;
    switch (c) {
    case FMIC_PARAMETER: ok_init = in == FMIC_EXACT; break;
    case FMIC_CALCULATED_PARAMETER: ok_init = in == FMIC_CALCULATED || in == FMIC_APPROX; break;
    case FMIC_INPUT: ok_init = in == FMIC_INITIAL_NONE; break;
    case FMIC_OUTPUT:
        ok_init = va == FMIC_CONSTANT ? in == FMIC_EXACT
                                      : (in == FMIC_CALCULATED || in == FMIC_EXACT || in == FMIC_APPROX);
        break;
    case FMIC_LOCAL: ok_init = in != FMIC_INITIAL_NONE || va == FMIC_CONSTANT; break;
    }
    if (!ok_init) {
        ferr(err, errlen, "variable %s: initial=\"%s\" is not allowed for causality %s", v->name,
             fmic_initial_name(in) ? fmic_initial_name(in) : "(none)", fmic_causality_name(c));
        return -1;
    }
    if (v->type == FMIC_REAL && (in == FMIC_EXACT || in == FMIC_APPROX || c == FMIC_INPUT) &&
        !isfinite(v->start)) {
        ferr(err, errlen, "variable %s: start value is not finite", v->name);
        return -1;
    }
    if (v->depends && v->depends[0] && c != FMIC_OUTPUT && !v->derivative) {
        ferr(err, errlen, "variable %s: only outputs and state derivatives have dependencies",
             v->name);
        return -1;
    }
    if (v->derivative && (v->type != FMIC_REAL || va != FMIC_CONTINUOUS)) {
        ferr(err, errlen, "variable %s: a state derivative must be a continuous Real", v->name);
        return -1;
    }
    for (const char *p = v->name; *p; p++)
        if (*p == '\n' || *p == '\r' || *p == '\t') {
            ferr(err, errlen, "variable name \"%s\" contains a control character", v->name);
            return -1;
        }
    if (!v->name[0]) {
        ferr(err, errlen, "empty variable name");
        return -1;
    }
    return 0;
}

static int check_vars(const fmic_var *vars, size_t nvars, const fmic_unit *units, size_t nunits,
                      char *err, size_t errlen)
{
    for (size_t i = 0; i < nvars; i++) {
        const fmic_var *v = &vars[i];
        if (check_var(v, err, errlen))
            return -1;
        for (size_t j = 0; j < i; j++) {
            if (strcmp(vars[j].name, v->name) == 0) {
                ferr(err, errlen, "variable name %s is not unique", v->name);
                return -1;
            }
            if (vars[j].vr == v->vr && vars[j].type == v->type) {
                ferr(err, errlen, "value reference %u of %s is already used by %s", v->vr,
                     v->name, vars[j].name);
                return -1;
            }
        }
        if (v->unit && v->unit[0]) {
            if (v->type != FMIC_REAL) {
                ferr(err, errlen, "variable %s: only Real variables carry units", v->name);
                return -1;
            }
            const fmic_unit *u = find_unit(units, nunits, v->unit);
            if (!u) {
                ferr(err, errlen, "variable %s: unit %s is not defined", v->name, v->unit);
                return -1;
            }
            if (v->display_unit && v->display_unit[0]) {
                int found = 0;
                for (int d = 0; d < u->ndisplay; d++)
                    found |= strcmp(u->display[d].name, v->display_unit) == 0;
                if (!found) {
                    ferr(err, errlen, "variable %s: display unit %s is not defined for unit %s",
                         v->name, v->display_unit, v->unit);
                    return -1;
                }
            }
        } else if (v->display_unit && v->display_unit[0]) {
            ferr(err, errlen, "variable %s: display unit without a unit", v->name);
            return -1;
        }
        if (v->depends && v->depends[0]) {
            char buf[4096];
            snprintf(buf, sizeof buf, "%s", v->depends);
            for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) {
                size_t idx;
                if (!is_output_dep_ok(vars, nvars, tok, &idx)) {
                    ferr(err, errlen, "%s depends on %s, which is neither an input nor a state",
                         v->name, tok);
                    return -1;
                }
            }
        }
        if (check_init_deps(vars, nvars, v, err, errlen))
            return -1;
        if (v->derivative) {
            size_t s = index_of(vars, nvars, v->derivative);
            if (!s || vars[s - 1].type != FMIC_REAL || vars[s - 1].variability != FMIC_CONTINUOUS ||
                vars[s - 1].derivative) {
                ferr(err, errlen, "%s: its state %s is not a continuous Real variable", v->name,
                     v->derivative);
                return -1;
            }
            for (size_t j = 0; j < i; j++)
                if (vars[j].derivative && strcmp(vars[j].derivative, v->derivative) == 0) {
                    ferr(err, errlen, "state %s has two derivatives, %s and %s", v->derivative,
                         vars[j].name, v->name);
                    return -1;
                }
        }
    }
    return 0;
}

#define DEG 57.29577951308232
/* exponents: kg m s A K mol cd rad */
static const fmic_unit units[] = {
    {"m", {0, 1, 0, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
    {"s", {0, 0, 1, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
    {"m/s", {0, 1, -1, 0, 0, 0, 0, 0}, 1, 0, {{"km/h", 3.6, 0}, {"kn", 3600.0 / 1852.0, 0}}, 2},
    {"rad", {0, 0, 0, 0, 0, 0, 0, 1}, 1, 0, {{"deg", DEG, 0}}, 1},
    {"rad/s", {0, 0, -1, 0, 0, 0, 0, 1}, 1, 0, {{"deg/s", DEG, 0}}, 1},
    {"m/s2", {0, 1, -2, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
    {"rad/s2", {0, 0, -2, 0, 0, 0, 0, 1}, 1, 0, {{"deg/s2", DEG, 0}}, 1},
    {"1/s", {0, 0, -1, 0, 0, 0, 0, 0}, 1, 0, {{"rpm", 60.0, 0}}, 1},
    {"N", {1, 1, -2, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
    {"N.m", {1, 2, -2, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
    {"rad/m", {0, -1, 0, 0, 0, 0, 0, 1}, 1, 0, {{"deg/m", DEG, 0}}, 1},
    {"rad/(m.s)", {0, -1, -1, 0, 0, 0, 0, 1}, 1, 0, {{0}}, 0},
    {"rad.s/m", {0, -1, 1, 0, 0, 0, 0, 1}, 1, 0, {{0}}, 0},
    {"1/m", {0, -1, 0, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
    {"1/(m.s)", {0, -1, -1, 0, 0, 0, 0, 0}, 1, 0, {{0}}, 0},
};
#undef DEG

const fmic_unit *fmic_units(size_t *n)
{
    *n = sizeof units / sizeof units[0];
    return units;
}

static int write_units(FILE *out, const fmic_var *vars, size_t nvars, const fmic_unit *units,
                       size_t nunits)
{
    static const char *const base_names[FMIC_NBASE] = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};
    int any = 0;
    for (size_t i = 0; i < nunits; i++) {
        const fmic_unit *u = &units[i];
        int used = 0, dup = 0;
        for (size_t j = 0; j < i; j++)
            dup |= strcmp(units[j].name, u->name) == 0;
        for (size_t k = 0; k < nvars && !used && !dup; k++)
            used = vars[k].unit && strcmp(vars[k].unit, u->name) == 0;
        if (!used || dup)
            continue;
        if (!any)
            fprintf(out, "<UnitDefinitions>\n");
        any = 1;
        char *name = fmic_xml_escape(u->name);
        if (!name)
            return -1;
        fprintf(out, "    <Unit name=\"%s\">\n      <BaseUnit", name);
        free(name);
        for (int b = 0; b < FMIC_NBASE; b++)
            if (u->exp[b])
                fprintf(out, " %s=\"%d\"", base_names[b], u->exp[b]);
        char num[40];
        if (u->factor != 1.0) { fmt_real(num, sizeof num, u->factor); fprintf(out, " factor=\"%s\"", num); }
        if (u->offset != 0.0) { fmt_real(num, sizeof num, u->offset); fprintf(out, " offset=\"%s\"", num); }
        fprintf(out, "/>\n");
        for (int d = 0; d < u->ndisplay; d++) {
            char *dn = fmic_xml_escape(u->display[d].name);
            if (!dn)
                return -1;
            fprintf(out, "      <DisplayUnit name=\"%s\"", dn);
            free(dn);
            fmt_real(num, sizeof num, u->display[d].factor);
            fprintf(out, " factor=\"%s\"", num);
            if (u->display[d].offset != 0.0) {
                fmt_real(num, sizeof num, u->display[d].offset);
                fprintf(out, " offset=\"%s\"", num);
            }
            fprintf(out, "/>\n");
        }
        fprintf(out, "    </Unit>\n");
    }
    if (any)
        fprintf(out, "  </UnitDefinitions>");
    return 0;
}

static void write_log_categories(FILE *out)
{
    fprintf(out, "<LogCategories>\n");
    for (int c = 0; c < FMIC_LOG_NCAT; c++)
        fprintf(out, "    <Category name=\"%s\" description=\"%s\"/>\n", fmic_log_category_name(c),
                fmic_log_category_description(c));
    fprintf(out, "  </LogCategories>");
}

static int write_variables(FILE *out, const fmic_var *vars, size_t nvars)
{
    fprintf(out, "<ModelVariables>\n");
    for (size_t i = 0; i < nvars; i++) {
        const fmic_var *v = &vars[i];
        char *name = fmic_xml_escape(v->name), *descr = fmic_xml_escape(v->description);
        if (!name || !descr) {
            free(name);
            free(descr);
            return -1;
        }
        fprintf(out, "    <!-- %zu -->\n    <ScalarVariable name=\"%s\" valueReference=\"%u\"", i + 1,
                name, v->vr);
        if (v->description && v->description[0])
            fprintf(out, " description=\"%s\"", descr);
        free(name);
        free(descr);
        fprintf(out, " causality=\"%s\" variability=\"%s\"", fmic_causality_name(v->causality),
                fmic_variability_name(v->variability));
        if (v->initial != FMIC_INITIAL_NONE)
            fprintf(out, " initial=\"%s\"", fmic_initial_name(v->initial));
        fprintf(out, ">\n      <%s", fmic_type_name(v->type));
        if (v->unit && v->unit[0]) {
            char *u = fmic_xml_escape(v->unit);
            if (!u)
                return -1;
            fprintf(out, " unit=\"%s\"", u);
            free(u);
        }
        if (v->display_unit && v->display_unit[0]) {
            char *u = fmic_xml_escape(v->display_unit);
            if (!u)
                return -1;
            fprintf(out, " displayUnit=\"%s\"", u);
            free(u);
        }
        if (v->derivative)
            fprintf(out, " derivative=\"%zu\"", index_of(vars, nvars, v->derivative));
        int has_start = v->initial == FMIC_EXACT || v->initial == FMIC_APPROX ||
                        v->causality == FMIC_INPUT;
        if (has_start) {
            char num[40];
            switch (v->type) {
            case FMIC_REAL: fmt_real(num, sizeof num, v->start); fprintf(out, " start=\"%s\"", num); break;
            case FMIC_INTEGER: fprintf(out, " start=\"%d\"", (int)v->start); break;
            case FMIC_BOOLEAN: fprintf(out, " start=\"%s\"", v->start != 0.0 ? "true" : "false"); break;
            case FMIC_STRING: {
                char *s = fmic_xml_escape(v->start_string);
                if (!s)
                    return -1;
                fprintf(out, " start=\"%s\"", s);
                free(s);
                break;
            }
            }
        }
        fprintf(out, "/>\n    </ScalarVariable>\n");
    }
    fprintf(out, "  </ModelVariables>");
    return 0;
}

static int cmp_size(const void *a, const void *b)
{
    size_t x = *(const size_t *)a, y = *(const size_t *)b;
    return x < y ? -1 : x > y;
}

/* Writes dependencies="..." of v: its inputs and states, ascending, by index (FMI 2.0) or
 * by value reference (by_vr, FMI 3.0). */
static void write_dependencies(FILE *out, const fmic_var *vars, size_t nvars, const fmic_var *v,
                               int by_vr)
{
    size_t idx[512], n = 0;
    if (v->depends && v->depends[0]) {
        char buf[4096];
        snprintf(buf, sizeof buf, "%s", v->depends);
        for (char *tok = strtok(buf, " "); tok && n < 512; tok = strtok(NULL, " "))
            if (is_output_dep_ok(vars, nvars, tok, &idx[n])) {
                if (by_vr)
                    idx[n] = vars[idx[n] - 1].vr;
                n++;
            }
    }
    qsort(idx, n, sizeof idx[0], cmp_size);
    fprintf(out, " dependencies=\"");
    for (size_t k = 0; k < n; k++)
        if (k == 0 || idx[k] != idx[k - 1])
            fprintf(out, "%s%zu", k ? " " : "", idx[k]);
    fprintf(out, "\"");
}

typedef struct {
    size_t key;   /* index (FMI 2.0) or value reference (FMI 3.0) */
    int constant;
} init_dep;

static int cmp_init_dep(const void *a, const void *b)
{
    const size_t x = ((const init_dep *)a)->key, y = ((const init_dep *)b)->key;
    return x < y ? -1 : x > y;
}

/* Writes the dependencies="..." and dependenciesKind="..." of initial unknown v (nothing
 * when v->init_depends is NULL: it may depend on every known), ascending by index (FMI 2.0)
 * or by value reference (by_vr, FMI 3.0). -1 when out of memory. */
static int write_init_dependencies(FILE *out, const fmic_var *vars, size_t nvars,
                                   const fmic_var *v, int by_vr)
{
    if (!v->init_depends)
        return 0;
    char *buf = strdup(v->init_depends);
    init_dep *d = calloc(nvars ? nvars : 1, sizeof *d);
    if (!buf || !d) {
        free(buf);
        free(d);
        return -1;
    }
    size_t n = 0;
    for (char *tok = strtok(buf, " "); tok && n < nvars; tok = strtok(NULL, " ")) {
        const size_t i = index_of(vars, nvars, tok); /* checked: a known */
        if (!i)
            continue;
        d[n].key = by_vr ? vars[i - 1].vr : i;
        d[n].constant = list_has(v->init_constant, tok);
        n++;
    }
    qsort(d, n, sizeof *d, cmp_init_dep);
    fprintf(out, " dependencies=\"");
    for (size_t k = 0; k < n; k++)
        if (k == 0 || d[k].key != d[k - 1].key)
            fprintf(out, "%s%zu", k ? " " : "", d[k].key);
    fprintf(out, "\" dependenciesKind=\"");
    for (size_t k = 0; k < n; k++)
        if (k == 0 || d[k].key != d[k - 1].key)
            fprintf(out, "%s%s", k ? " " : "", d[k].constant ? "constant" : "dependent");
    fprintf(out, "\"");
    free(buf);
    free(d);
    return 0;
}

/* FMI 2.0 section 2.2.8: outputs and calculated parameters, plus the continuous states and
 * state derivatives, whose initial value is calculated or approximate. */
static int is_initial_unknown(const fmic_var *vars, size_t nvars, size_t i)
{
    const fmic_var *v = &vars[i];
    const int calc = v->initial == FMIC_APPROX || v->initial == FMIC_CALCULATED;
    return (v->causality == FMIC_OUTPUT && calc) || v->causality == FMIC_CALCULATED_PARAMETER ||
           (calc && (v->derivative || is_state(vars, nvars, i)));
}

static int write_structure(FILE *out, const fmic_var *vars, size_t nvars)
{
    size_t nout = 0, ninit = 0, nder = 0;
    for (size_t i = 0; i < nvars; i++) {
        nout += vars[i].causality == FMIC_OUTPUT;
        nder += vars[i].derivative != NULL;
        ninit += is_initial_unknown(vars, nvars, i) != 0;
    }
    if (!nout && !ninit) {
        fprintf(out, "<ModelStructure/>");
        return 0;
    }
    fprintf(out, "<ModelStructure>\n");
    if (nout) {
        fprintf(out, "    <Outputs>\n");
        for (size_t i = 0; i < nvars; i++) {
            const fmic_var *v = &vars[i];
            if (v->causality != FMIC_OUTPUT)
                continue;
            fprintf(out, "      <Unknown index=\"%zu\"", i + 1);
            write_dependencies(out, vars, nvars, v, 0);
            fprintf(out, "/>\n");
        }
        fprintf(out, "    </Outputs>\n");
    }
    if (nder) {
        fprintf(out, "    <Derivatives>\n");
        for (size_t i = 0; i < nvars; i++) {
            if (!vars[i].derivative)
                continue;
            fprintf(out, "      <Unknown index=\"%zu\"", i + 1);
            write_dependencies(out, vars, nvars, &vars[i], 0);
            fprintf(out, "/>\n");
        }
        fprintf(out, "    </Derivatives>\n");
    }
    if (ninit) {
        fprintf(out, "    <InitialUnknowns>\n");
        for (size_t i = 0; i < nvars; i++) {
            if (!is_initial_unknown(vars, nvars, i))
                continue;
            fprintf(out, "      <Unknown index=\"%zu\"", i + 1);
            if (write_init_dependencies(out, vars, nvars, &vars[i], 0))
                return -1;
            fprintf(out, "/>\n");
        }
        fprintf(out, "    </InitialUnknowns>\n");
    }
    fprintf(out, "  </ModelStructure>");
    return 0;
}

/* ---- FMI 3.0: variables by type element, structure by value reference ---------------- */

/* FMI 3.0 section 2.4.7: value references are unique over all variables, whatever type. */
static int check_vrs3(const fmic_var *vars, size_t nvars, char *err, size_t errlen)
{
    for (size_t i = 0; i < nvars; i++)
        for (size_t j = 0; j < i; j++)
            if (vars[j].vr == vars[i].vr) {
                ferr(err, errlen, "FMI 3.0: value reference %u of %s is already used by %s",
                     vars[i].vr, vars[i].name, vars[j].name);
                return -1;
            }
    return 0;
}

static const char *type_name3(fmic_type t)
{
    switch (t) {
    case FMIC_REAL: return "Float64";
    case FMIC_INTEGER: return "Int32";
    case FMIC_BOOLEAN: return "Boolean";
    case FMIC_STRING: return "String";
    }
    return "Float64";
}

/* Writes name="escaped value" (nothing for NULL or ""). -1 when out of memory. */
static int write_attr(FILE *out, const char *name, const char *value)
{
    if (!value || !value[0])
        return 0;
    char *x = fmic_xml_escape(value);
    if (!x)
        return -1;
    fprintf(out, " %s=\"%s\"", name, x);
    free(x);
    return 0;
}

static int write_variables3(FILE *out, const fmic_var *vars, size_t nvars)
{
    fprintf(out, "<ModelVariables>\n");
    for (size_t i = 0; i < nvars; i++) {
        const fmic_var *v = &vars[i];
        fprintf(out, "    <%s", type_name3(v->type));
        if (write_attr(out, "name", v->name))
            return -1;
        fprintf(out, " valueReference=\"%u\"", v->vr);
        if (write_attr(out, "description", v->description))
            return -1;
        fprintf(out, " causality=\"%s\" variability=\"%s\"", fmic_causality_name(v->causality),
                fmic_variability_name(v->variability));
        if (v->initial != FMIC_INITIAL_NONE)
            fprintf(out, " initial=\"%s\"", fmic_initial_name(v->initial));
        if (write_attr(out, "unit", v->unit) || write_attr(out, "displayUnit", v->display_unit))
            return -1;
        if (v->derivative)
            fprintf(out, " derivative=\"%u\"",
                    vars[index_of(vars, nvars, v->derivative) - 1].vr);
        const int has_start = v->initial == FMIC_EXACT || v->initial == FMIC_APPROX ||
                              v->causality == FMIC_INPUT;
        char num[40];
        if (has_start && v->type == FMIC_STRING) {
            /* a String's start is an element of its own */
            char *s = fmic_xml_escape(v->start_string);
            if (!s)
                return -1;
            fprintf(out, ">\n      <Start value=\"%s\"/>\n    </String>\n", s);
            free(s);
            continue;
        }
        if (has_start) {
            switch (v->type) {
            case FMIC_REAL: fmt_real(num, sizeof num, v->start); fprintf(out, " start=\"%s\"", num); break;
            case FMIC_INTEGER: fprintf(out, " start=\"%d\"", (int)v->start); break;
            case FMIC_BOOLEAN: fprintf(out, " start=\"%s\"", v->start != 0.0 ? "true" : "false"); break;
            case FMIC_STRING: break;
            }
        }
        fprintf(out, "/>\n");
    }
    fprintf(out, "  </ModelVariables>");
    return 0;
}

/* FMI 3.0 section 2.4.8: Output, ContinuousStateDerivative and InitialUnknown elements in
 * this order, each naming its variable and its dependencies by value reference. */
static int write_structure3(FILE *out, const fmic_var *vars, size_t nvars)
{
    fprintf(out, "<ModelStructure>\n");
    for (size_t i = 0; i < nvars; i++)
        if (vars[i].causality == FMIC_OUTPUT) {
            fprintf(out, "    <Output valueReference=\"%u\"", vars[i].vr);
            write_dependencies(out, vars, nvars, &vars[i], 1);
            fprintf(out, "/>\n");
        }
    for (size_t i = 0; i < nvars; i++)
        if (vars[i].derivative) {
            fprintf(out, "    <ContinuousStateDerivative valueReference=\"%u\"", vars[i].vr);
            write_dependencies(out, vars, nvars, &vars[i], 1);
            fprintf(out, "/>\n");
        }
    for (size_t i = 0; i < nvars; i++) {
        if (!is_initial_unknown(vars, nvars, i))
            continue;
        fprintf(out, "    <InitialUnknown valueReference=\"%u\"", vars[i].vr);
        if (write_init_dependencies(out, vars, nvars, &vars[i], 1))
            return -1;
        fprintf(out, "/>\n");
    }
    fprintf(out, "  </ModelStructure>");
    return 0;
}

static int write_all(FILE *out, int version, const char *tpl, const fmic_subst *subst,
                     size_t nsubst, const fmic_var *vars, size_t nvars, const fmic_unit *units,
                     size_t nunits, char *err, size_t errlen);

int fmic_mdgen_write(FILE *out, int version, const char *tpl, const fmic_subst *subst,
                     size_t nsubst, const fmic_var *vars, size_t nvars, const fmic_unit *units,
                     size_t nunits, char *err, size_t errlen)
{
    fmic_unit *merged = calloc(nunits ? nunits : 1, sizeof *merged);
    if (!merged) {
        ferr(err, errlen, "out of memory");
        return -1;
    }
    long nm = merge_units(units, nunits, merged, err, errlen);
    if (version != 2 && version != 3) {
        ferr(err, errlen, "FMI version %d: only 2 and 3 are written", version);
        nm = -1;
    }
    int rc = nm < 0 ? -1 : write_all(out, version, tpl, subst, nsubst, vars, nvars, merged,
                                     (size_t)nm, err, errlen);
    free(merged);
    return rc;
}

static int write_all(FILE *out, int version, const char *tpl, const fmic_subst *subst,
                     size_t nsubst, const fmic_var *vars, size_t nvars, const fmic_unit *units,
                     size_t nunits, char *err, size_t errlen)
{
    if (check_vars(vars, nvars, units, nunits, err, errlen))
        return -1;
    if (version == 3 && check_vrs3(vars, nvars, err, errlen))
        return -1;
    const char *p = tpl;
    while (*p) {
        const char *at = strchr(p, '@');
        if (!at) {
            fputs(p, out);
            break;
        }
        fwrite(p, 1, (size_t)(at - p), out);
        const char *end = at + 1;
        while (*end && (isupper((unsigned char)*end) || isdigit((unsigned char)*end) || *end == '_'))
            end++;
        if (*end != '@' || end == at + 1) {
            fputc('@', out);
            p = at + 1;
            continue;
        }
        size_t klen = (size_t)(end - at - 1);
        char key[64];
        if (klen >= sizeof key) {
            ferr(err, errlen, "template placeholder too long");
            return -1;
        }
        memcpy(key, at + 1, klen);
        key[klen] = '\0';
        int rc = 0;
        if (strcmp(key, "MODEL_VARIABLES") == 0)
            rc = version == 3 ? write_variables3(out, vars, nvars)
                              : write_variables(out, vars, nvars);
        else if (strcmp(key, "MODEL_STRUCTURE") == 0)
            rc = version == 3 ? write_structure3(out, vars, nvars)
                              : write_structure(out, vars, nvars);
        else if (strcmp(key, "UNIT_DEFINITIONS") == 0)
            rc = write_units(out, vars, nvars, units, nunits);
        else if (strcmp(key, "LOG_CATEGORIES") == 0)
            write_log_categories(out);
        else {
            size_t k;
            for (k = 0; k < nsubst; k++)
                if (strcmp(subst[k].key, key) == 0)
                    break;
            if (k == nsubst) {
                ferr(err, errlen, "template placeholder @%s@ has no value", key);
                return -1;
            }
            fputs(subst[k].value, out);
        }
        if (rc) {
            ferr(err, errlen, "out of memory while writing @%s@", key);
            return -1;
        }
        p = end + 1;
    }
    if (ferror(out)) {
        ferr(err, errlen, "write error");
        return -1;
    }
    return 0;
}
