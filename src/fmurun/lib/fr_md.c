/* modelDescription.xml reader (see fr_md.h). The document is parsed without network
 * access and without entity substitution; the whole tree is then checked element by
 * element in the schema's order, so later parts can rely on earlier ones (units before
 * types before variables). */
#include "fr_md.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

typedef struct simple_type {
    char *name;
    fr_type type;
    char *unit;
    char *display_unit;
    int line;
} simple_type;

typedef struct parse_ctx {
    fr_model_description *md;
    fr_error *err;
    const char *file;
    simple_type *types;
    size_t n_types;
    const char *text; /* the document, to find where a start tag begins */
    size_t len;
    bool *need_start; /* per variable; checked per alias set (one start serves the set) */
} parse_ctx;

static const char *const TYPE_NAMES[] = {"Real", "Integer", "Boolean", "String", "Enumeration"};
/* FMI 3.0's variable elements for the types above, in fr_type's order (no Enumeration: 3.0
 * gives it Int64 values) */
static const char *const TYPE_NAMES3[] = {"Float64", "Int32", "Boolean", "String"};
/* FMI 3.0's other variable elements: valid, but without a type of this host */
static const char *const UNSUPPORTED3[] = {"Float32", "Int8",   "UInt8",  "Int16",  "UInt16",     "UInt32",
                                           "Int64",   "UInt64", "Binary", "Clock",  "Enumeration"};
#define UNSUPPORTED3_TEXT "fmurun runs FMI 3.0 FMUs with Float64, Int32, Boolean and String variables"

static bool v3(const parse_ctx *c) { return c->md->fmi_major == 3; }

/* The index of name in the FMI 3.0 element names (with suffix, e.g. "Type"), or -1. */
static int index3(const char *const *names, size_t count, const char *name, const char *suffix)
{
    size_t ns = strlen(suffix), n = strlen(name);
    for (size_t i = 0; i < count; i++) {
        size_t k = strlen(names[i]);
        if (k + ns == n && strncmp(name, names[i], k) == 0 && strcmp(name + k, suffix) == 0) return (int)i;
    }
    return -1;
}
static const char *const CAUS_NAMES[] = {"parameter", "calculatedParameter", "input", "output", "local", "independent"};
static const char *const VAR_NAMES[] = {"constant", "fixed", "tunable", "discrete", "continuous"};
static const char *const INIT_NAMES[] = {"(none)", "exact", "approx", "calculated"};

const char *fr_type_name(fr_type t) { return TYPE_NAMES[t]; }
const char *fr_causality_name(fr_causality c) { return CAUS_NAMES[c]; }
const char *fr_variability_name(fr_variability v) { return VAR_NAMES[v]; }
const char *fr_initial_name(fr_initial i) { return INIT_NAMES[i]; }
fr_type fr_base_type(fr_type t) { return t == FR_ENUMERATION ? FR_INTEGER : t; }

static bool tag_delim(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '/' || c == '>'; }

/* libxml2 numbers an element by the line where its start tag ends; users look for the
 * line where it begins, so search back from there for "<name". */
static int line_of(const parse_ctx *c, const xmlNode *n)
{
    long rep = xmlGetLineNo(n);
    if (!c->text || rep <= 0 || n->type != XML_ELEMENT_NODE) return (int)rep;
    size_t i = 0;
    long line = 1;
    while (i < c->len && line < rep) line += c->text[i++] == '\n';
    while (i < c->len && c->text[i] != '\n') i++;
    const char *name = (const char *)n->name;
    size_t nl = strlen(name);
    for (size_t q = i; q-- > 0;) {
        if (c->text[q] == '<' && q + 1 + nl < c->len && memcmp(c->text + q + 1, name, nl) == 0 &&
            tag_delim(c->text[q + 1 + nl])) {
            int l = 1;
            for (size_t k = 0; k < q; k++) l += c->text[k] == '\n';
            return l;
        }
    }
    return (int)rep;
}

static int fail(parse_ctx *c, const xmlNode *n, const char *fmt, ...) PORT_PRINTF(3, 4);
static int fail(parse_ctx *c, const xmlNode *n, const char *fmt, ...)
{
    char msg[FR_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (n)
        fr_error_set(c->err, "%s:%d: %s", c->file, line_of(c, n), msg);
    else
        fr_error_set(c->err, "%s: %s", c->file, msg);
    return -1;
}

static bool is_elem(const xmlNode *n, const char *name)
{
    return n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, name) == 0;
}

/* A malloc'd copy of the attribute, or NULL if absent. */
static char *attr(const xmlNode *n, const char *name)
{
    xmlChar *v = xmlGetNoNsProp(n, (const xmlChar *)name);
    if (!v) return NULL;
    char *s = strdup((const char *)v);
    xmlFree(v);
    return s;
}

static const char *skip_ws(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') s++;
    return s;
}

static bool all_ws(const char *s) { return *skip_ws(s) == '\0'; }

static int parse_double_str(const char *s, double *out)
{
    s = skip_ws(s);
    if (!*s) return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || !all_ws(end)) return -1;
    if (errno == ERANGE && fabs(v) > 1.0) return -1;
    *out = v;
    return 0;
}

static int parse_int_str(const char *s, int *out)
{
    s = skip_ws(s);
    if (!*s) return -1;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || !all_ws(end) || errno == ERANGE || v < INT_MIN || v > INT_MAX) return -1;
    *out = (int)v;
    return 0;
}

static int parse_bool_str(const char *s, bool *out)
{
    s = skip_ws(s);
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r')) n--;
    if ((n == 4 && strncmp(s, "true", 4) == 0) || (n == 1 && s[0] == '1')) {
        *out = true;
        return 0;
    }
    if ((n == 5 && strncmp(s, "false", 5) == 0) || (n == 1 && s[0] == '0')) {
        *out = false;
        return 0;
    }
    return -1;
}

/* Optional attribute readers: absent leaves *out untouched and returns 0, *present tells. */
static int opt_double(parse_ctx *c, const xmlNode *n, const char *name, double *out, bool *present)
{
    char *s = attr(n, name);
    if (present) *present = s != NULL;
    if (!s) return 0;
    int r = parse_double_str(s, out);
    if (r != 0) fail(c, n, "<%s> attribute %s=\"%s\" is not a number", (const char *)n->name, name, s);
    free(s);
    return r;
}

static int opt_bool(parse_ctx *c, const xmlNode *n, const char *name, bool *out)
{
    char *s = attr(n, name);
    if (!s) return 0;
    int r = parse_bool_str(s, out);
    if (r != 0) fail(c, n, "<%s> attribute %s=\"%s\" is not a boolean (true/false)", (const char *)n->name, name, s);
    free(s);
    return r;
}

static int required_str(parse_ctx *c, const xmlNode *n, const char *name, char **out)
{
    *out = attr(n, name);
    if (!*out) return fail(c, n, "<%s> has no %s attribute", (const char *)n->name, name);
    if (!**out) return fail(c, n, "<%s> has an empty %s attribute", (const char *)n->name, name);
    return 0;
}

static int lookup(parse_ctx *c, const xmlNode *n, const char *attrname, const char *value,
                  const char *const *names, int count, int *out)
{
    for (int i = 0; i < count; i++) {
        if (strcmp(value, names[i]) == 0) {
            *out = i;
            return 0;
        }
    }
    char allowed[256] = "";
    for (int i = 0; i < count; i++) {
        if (names == INIT_NAMES && i == 0) continue;
        strncat(allowed, names[i], sizeof allowed - strlen(allowed) - 1);
        if (i + 1 < count) strncat(allowed, ", ", sizeof allowed - strlen(allowed) - 1);
    }
    return fail(c, n, "unknown %s \"%s\" (expected one of: %s)", attrname, value, allowed);
}

static bool valid_identifier(const char *s)
{
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) return false;
    for (s++; *s; s++)
        if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_'))
            return false;
    return true;
}

/* ---- UnitDefinitions ---- */

static int parse_units(parse_ctx *c, const xmlNode *defs)
{
    fr_model_description *md = c->md;
    size_t n = 0;
    for (const xmlNode *u = defs->children; u; u = u->next)
        if (u->type == XML_ELEMENT_NODE) n++;
    md->units = calloc(n ? n : 1, sizeof *md->units);
    if (!md->units) return fail(c, NULL, "out of memory");
    for (const xmlNode *u = defs->children; u; u = u->next) {
        if (u->type != XML_ELEMENT_NODE) continue;
        if (!is_elem(u, "Unit")) return fail(c, u, "unexpected <%s> in <UnitDefinitions>", (const char *)u->name);
        fr_unit *unit = &md->units[md->n_units++];
        if (required_str(c, u, "name", &unit->name) != 0) return -1;
        for (size_t i = 0; i + 1 < md->n_units; i++)
            if (strcmp(md->units[i].name, unit->name) == 0)
                return fail(c, u, "unit \"%s\" is defined twice", unit->name);
        size_t nd = 0;
        for (const xmlNode *d = u->children; d; d = d->next)
            if (is_elem(d, "DisplayUnit")) nd++;
        unit->display = calloc(nd ? nd : 1, sizeof *unit->display);
        if (!unit->display) return fail(c, NULL, "out of memory");
        for (const xmlNode *d = u->children; d; d = d->next) {
            if (d->type != XML_ELEMENT_NODE) continue;
            if (is_elem(d, "BaseUnit")) {
                static const char *const base[] = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};
                for (size_t i = 0; i < sizeof base / sizeof base[0]; i++) {
                    char *s = attr(d, base[i]);
                    int iv;
                    if (s && parse_int_str(s, &iv) != 0) {
                        fail(c, d, "<BaseUnit> exponent %s=\"%s\" is not an integer", base[i], s);
                        free(s);
                        return -1;
                    }
                    free(s);
                }
                double f = 1.0;
                if (opt_double(c, d, "factor", &f, NULL) != 0 || opt_double(c, d, "offset", &f, NULL) != 0) return -1;
                continue;
            }
            if (!is_elem(d, "DisplayUnit")) return fail(c, d, "unexpected <%s> in <Unit>", (const char *)d->name);
            fr_display_unit *du = &unit->display[unit->n_display++];
            du->factor = 1.0;
            du->offset = 0.0;
            if (required_str(c, d, "name", &du->name) != 0) return -1;
            if (opt_double(c, d, "factor", &du->factor, NULL) != 0) return -1;
            if (opt_double(c, d, "offset", &du->offset, NULL) != 0) return -1;
            bool inverse = false;
            if (opt_bool(c, d, "inverse", &inverse) != 0) return -1;
            if (inverse)
                return fail(c, d, "display unit \"%s\" of unit \"%s\" is inverse=\"true\", which fmurun does not support",
                            du->name, unit->name);
            if (du->factor == 0.0 || !isfinite(du->factor) || !isfinite(du->offset))
                return fail(c, d, "display unit \"%s\" of unit \"%s\" has an unusable factor/offset", du->name, unit->name);
            for (size_t i = 0; i + 1 < unit->n_display; i++)
                if (strcmp(unit->display[i].name, du->name) == 0)
                    return fail(c, d, "display unit \"%s\" is defined twice for unit \"%s\"", du->name, unit->name);
        }
    }
    return 0;
}

static const fr_unit *find_unit(const fr_model_description *md, const char *name)
{
    for (size_t i = 0; i < md->n_units; i++)
        if (strcmp(md->units[i].name, name) == 0) return &md->units[i];
    return NULL;
}

/* ---- TypeDefinitions ---- */

static int type_of_element(parse_ctx *c, const xmlNode *parent, const xmlNode **elem, fr_type *t)
{
    *elem = NULL;
    for (const xmlNode *e = parent->children; e; e = e->next) {
        if (e->type != XML_ELEMENT_NODE) continue;
        if (is_elem(e, "Annotations")) continue;
        int k = -1;
        for (int i = 0; i < 5; i++)
            if (is_elem(e, TYPE_NAMES[i])) k = i;
        if (k < 0) return fail(c, e, "unexpected <%s> in <%s>", (const char *)e->name, (const char *)parent->name);
        if (*elem) return fail(c, e, "<%s> has more than one type element", (const char *)parent->name);
        *elem = e;
        *t = (fr_type)k;
    }
    if (!*elem) return fail(c, parent, "<%s> has no type element (Real, Integer, Boolean, String or Enumeration)",
                            (const char *)parent->name);
    return 0;
}

static int parse_types(parse_ctx *c, const xmlNode *defs)
{
    size_t n = 0;
    for (const xmlNode *t = defs->children; t; t = t->next)
        if (t->type == XML_ELEMENT_NODE) n++;
    c->types = calloc(n ? n : 1, sizeof *c->types);
    if (!c->types) return fail(c, NULL, "out of memory");
    for (const xmlNode *t = defs->children; t; t = t->next) {
        if (t->type != XML_ELEMENT_NODE) continue;
        simple_type *st = &c->types[c->n_types++];
        st->line = line_of(c, t);
        const xmlNode *e = t;
        if (v3(c)) {
            /* FMI 3.0: <Float64Type name=... unit=...> itself */
            const char *en = (const char *)t->name;
            int k = index3(TYPE_NAMES3, 4, en, "Type");
            if (k < 0 && index3(UNSUPPORTED3, sizeof UNSUPPORTED3 / sizeof UNSUPPORTED3[0], en, "Type") >= 0)
                return fail(c, t, "type definition <%s>: " UNSUPPORTED3_TEXT, en);
            if (k < 0) return fail(c, t, "unexpected <%s> in <TypeDefinitions>", en);
            st->type = (fr_type)k;
        } else if (!is_elem(t, "SimpleType")) {
            return fail(c, t, "unexpected <%s> in <TypeDefinitions>", (const char *)t->name);
        }
        if (required_str(c, t, "name", &st->name) != 0) return -1;
        for (size_t i = 0; i + 1 < c->n_types; i++)
            if (strcmp(c->types[i].name, st->name) == 0) return fail(c, t, "type \"%s\" is defined twice", st->name);
        if (!v3(c) && type_of_element(c, t, &e, &st->type) != 0) return -1;
        if (st->type == FR_REAL) {
            st->unit = attr(e, "unit");
            st->display_unit = attr(e, "displayUnit");
        }
    }
    return 0;
}

static const simple_type *find_type(const parse_ctx *c, const char *name)
{
    for (size_t i = 0; i < c->n_types; i++)
        if (strcmp(c->types[i].name, name) == 0) return &c->types[i];
    return NULL;
}

/* ---- ModelVariables ---- */

/* FMI 2.0 section 2.2.7: which causality/variability pairs exist, and the initial values
 * each allows (bit 1<<fr_initial) with its default. */
static int combination(fr_causality ca, fr_variability va, int fmi_major, unsigned *allowed, fr_initial *def)
{
    const unsigned E = 1u << FR_INIT_EXACT, A = 1u << FR_INIT_APPROX, C = 1u << FR_INIT_CALCULATED;
    switch (ca) {
    case FR_CAUS_PARAMETER:
        if (va != FR_VAR_FIXED && va != FR_VAR_TUNABLE) return -1;
        *allowed = E, *def = FR_INIT_EXACT;
        return 0;
    case FR_CAUS_CALCULATED_PARAMETER:
        if (va != FR_VAR_FIXED && va != FR_VAR_TUNABLE) return -1;
        *allowed = A | C, *def = FR_INIT_CALCULATED;
        return 0;
    case FR_CAUS_INPUT:
        if (va != FR_VAR_DISCRETE && va != FR_VAR_CONTINUOUS) return -1;
        *allowed = fmi_major == 3 ? E : 0, *def = FR_INIT_NONE; /* 3.0: an input may say initial="exact" */
        return 0;
    case FR_CAUS_OUTPUT:
        if (va == FR_VAR_CONSTANT) *allowed = E, *def = FR_INIT_EXACT;
        else if (va == FR_VAR_DISCRETE || va == FR_VAR_CONTINUOUS) *allowed = E | A | C, *def = FR_INIT_CALCULATED;
        else return -1;
        return 0;
    case FR_CAUS_LOCAL:
        if (va == FR_VAR_CONSTANT) *allowed = E, *def = FR_INIT_EXACT;
        else if (va == FR_VAR_FIXED || va == FR_VAR_TUNABLE) *allowed = A | C, *def = FR_INIT_CALCULATED;
        else *allowed = E | A | C, *def = FR_INIT_CALCULATED;
        return 0;
    case FR_CAUS_INDEPENDENT:
        if (va != FR_VAR_CONTINUOUS) return -1;
        *allowed = 0, *def = FR_INIT_NONE;
        return 0;
    }
    return -1;
}

static int parse_start(parse_ctx *c, const xmlNode *e, fr_variable *v, const char *s)
{
    switch (v->type) {
    case FR_REAL:
        if (parse_double_str(s, &v->start_real) != 0)
            return fail(c, e, "variable \"%s\": start=\"%s\" is not a Real", v->name, s);
        return 0;
    case FR_INTEGER:
    case FR_ENUMERATION:
        if (parse_int_str(s, &v->start_int) != 0)
            return fail(c, e, "variable \"%s\": start=\"%s\" is not an Integer", v->name, s);
        return 0;
    case FR_BOOLEAN:
        if (parse_bool_str(s, &v->start_bool) != 0)
            return fail(c, e, "variable \"%s\": start=\"%s\" is not a Boolean (true/false)", v->name, s);
        return 0;
    case FR_STRING:
        v->start_string = strdup(s);
        if (!v->start_string) return fail(c, NULL, "out of memory");
        return 0;
    }
    return 0;
}

/* FMI 3.0: the variable's type is its element's name; arrays are refused. */
static int variable3(parse_ctx *c, const xmlNode *sv, fr_variable *v)
{
    const char *en = (const char *)sv->name;
    int k = index3(TYPE_NAMES3, 4, en, "");
    if (k < 0) return fail(c, sv, "variable \"%s\" is a <%s>: " UNSUPPORTED3_TEXT, v->name, en);
    v->type = (fr_type)k;
    for (const xmlNode *n = sv->children; n; n = n->next) {
        if (is_elem(n, "Dimension"))
            return fail(c, n, "variable \"%s\" is an array (<Dimension>): fmurun runs scalar variables only", v->name);
        if (n->type == XML_ELEMENT_NODE && !is_elem(n, "Start") && !is_elem(n, "Alias") && !is_elem(n, "Annotations"))
            return fail(c, n, "unexpected <%s> in <%s>", (const char *)n->name, en);
    }
    return 0;
}

/* FMI 3.0 String start: <Start value="..."/>, a malloc'd copy in *out (NULL if none); -1 (err
 * set) if malformed. */
static int start3(parse_ctx *c, const xmlNode *sv, const fr_variable *v, char **out)
{
    *out = NULL;
    for (const xmlNode *n = sv->children; n; n = n->next) {
        if (!is_elem(n, "Start")) continue;
        if (*out) {
            free(*out);
            *out = NULL;
            return fail(c, n, "variable \"%s\" has more than one <Start> (it is not an array)", v->name);
        }
        *out = attr(n, "value");
        if (!*out) return fail(c, n, "variable \"%s\": <Start> has no value attribute", v->name);
    }
    return 0;
}

static int parse_variable(parse_ctx *c, const xmlNode *sv, fr_variable *v)
{
    v->line = line_of(c, sv);
    if (required_str(c, sv, "name", &v->name) != 0) return -1;
    char *s = attr(sv, "valueReference");
    if (!s) return fail(c, sv, "variable \"%s\" has no valueReference", v->name);
    const char *p = skip_ws(s);
    char *end;
    errno = 0;
    unsigned long long vr = strtoull(p, &end, 10);
    if (!(*p >= '0' && *p <= '9') || !all_ws(end) || errno == ERANGE || vr > UINT32_MAX) {
        fail(c, sv, "variable \"%s\": valueReference=\"%s\" is not an unsigned 32-bit integer", v->name, s);
        free(s);
        return -1;
    }
    free(s);
    v->vr = (fmi2ValueReference)vr;
    v->description = attr(sv, "description");

    const xmlNode *e = sv;
    if (v3(c)) {
        if (variable3(c, sv, v) != 0) return -1;
    } else if (type_of_element(c, sv, &e, &v->type) != 0) {
        return -1;
    }

    int k = FR_CAUS_LOCAL;
    if ((s = attr(sv, "causality"))) {
        if (v3(c) && strcmp(s, "structuralParameter") == 0) {
            free(s);
            return fail(c, sv, "variable \"%s\" is a structural parameter (causality=\"structuralParameter\"), "
                               "which fmurun does not support", v->name);
        }
        int r = lookup(c, sv, "causality", s, CAUS_NAMES, 6, &k);
        free(s);
        if (r) return -1;
    }
    v->causality = (fr_causality)k;
    k = v->type == FR_REAL ? FR_VAR_CONTINUOUS : FR_VAR_DISCRETE; /* lenient default for non-Real */
    if ((s = attr(sv, "variability"))) {
        int r = lookup(c, sv, "variability", s, VAR_NAMES, 5, &k);
        free(s);
        if (r) return -1;
    }
    v->variability = (fr_variability)k;
    if (v->variability == FR_VAR_CONTINUOUS && v->type != FR_REAL)
        return fail(c, sv, "variable \"%s\": only Real variables can be continuous (it is %s)", v->name,
                    fr_type_name(v->type));
    unsigned allowed;
    fr_initial def;
    if (combination(v->causality, v->variability, c->md->fmi_major, &allowed, &def) != 0)
        return fail(c, sv, "variable \"%s\": causality=\"%s\" with variability=\"%s\" is not allowed by FMI %s",
                    v->name, fr_causality_name(v->causality), fr_variability_name(v->variability),
                    v3(c) ? "3.0" : "2.0");
    if (v->causality == FR_CAUS_INDEPENDENT && v->type != FR_REAL)
        return fail(c, sv, "variable \"%s\": the independent variable must be Real", v->name);
    v->initial = def;
    if ((s = attr(sv, "initial"))) {
        k = 0;
        int r = lookup(c, sv, "initial", s, INIT_NAMES, 4, &k);
        free(s);
        if (r) return -1;
        if (k == FR_INIT_NONE || !(allowed & (1u << k)))
            return fail(c, sv, "variable \"%s\": initial=\"%s\" is not allowed with causality=\"%s\", variability=\"%s\"",
                        v->name, fr_initial_name((fr_initial)k), fr_causality_name(v->causality),
                        fr_variability_name(v->variability));
        v->initial = (fr_initial)k;
    }

    char *dt = attr(e, "declaredType");
    v->declared_type = dt;
    const simple_type *st = NULL;
    if (dt) {
        st = find_type(c, dt);
        if (!st) return fail(c, e, "variable \"%s\": declaredType \"%s\" is not in <TypeDefinitions>", v->name, dt);
        if (st->type != v->type)
            return fail(c, e, "variable \"%s\" is %s but its declaredType \"%s\" is %s", v->name,
                        fr_type_name(v->type), dt, fr_type_name(st->type));
    } else if (v->type == FR_ENUMERATION) {
        return fail(c, e, "Enumeration variable \"%s\" has no declaredType", v->name);
    }

    char *start = attr(e, "start");
    if (!start && v3(c) && v->type == FR_STRING && start3(c, sv, v, &start) != 0) return -1;
    v->has_start = start != NULL;
    if (start) {
        int r = parse_start(c, e, v, start);
        free(start);
        if (r) return -1;
    }
    bool need_start = v->causality == FR_CAUS_INPUT || v->initial == FR_INIT_EXACT || v->initial == FR_INIT_APPROX;
    bool forbid_start = v->initial == FR_INIT_CALCULATED || v->causality == FR_CAUS_INDEPENDENT;
    c->need_start[v - c->md->vars] = need_start;
    if (forbid_start && v->has_start)
        return fail(c, sv, "variable \"%s\" (causality=\"%s\", initial=\"%s\") must not have a start value", v->name,
                    fr_causality_name(v->causality), fr_initial_name(v->initial));

    if (v->type == FR_REAL) {
        v->unit = attr(e, "unit");
        if (!v->unit && st && st->unit && !(v->unit = strdup(st->unit))) return fail(c, NULL, "out of memory");
        char *du = attr(e, "displayUnit");
        if (!du && st && st->display_unit && !(du = strdup(st->display_unit))) return fail(c, NULL, "out of memory");
        if (v->unit) v->unit_def = find_unit(c->md, v->unit);
        if (du) {
            int r = 0;
            if (!v->unit)
                r = fail(c, e, "variable \"%s\" has displayUnit \"%s\" but no unit", v->name, du);
            else if (!v->unit_def)
                r = fail(c, e, "variable \"%s\": unit \"%s\" (with displayUnit \"%s\") is not in <UnitDefinitions>",
                         v->name, v->unit, du);
            else if (!(v->display_unit = fr_md_find_display_unit(v, du)))
                r = fail(c, e, "variable \"%s\": displayUnit \"%s\" is not defined for unit \"%s\"", v->name, du, v->unit);
            free(du);
            if (r) return -1;
        }
        double tmp;
        if (opt_double(c, e, "min", &tmp, NULL) || opt_double(c, e, "max", &tmp, NULL) ||
            opt_double(c, e, "nominal", &tmp, NULL))
            return -1;
    } else if (v->type == FR_INTEGER || v->type == FR_ENUMERATION) {
        static const char *const mm[] = {"min", "max"};
        for (int i = 0; i < 2; i++) {
            char *m = attr(e, mm[i]);
            int iv;
            if (m && parse_int_str(m, &iv) != 0) {
                fail(c, e, "variable \"%s\": %s=\"%s\" is not an Integer", v->name, mm[i], m);
                free(m);
                return -1;
            }
            free(m);
        }
    }
    return 0;
}

typedef struct sort_key {
    const fr_variable *v;
} sort_key;

static int cmp_name(const void *a, const void *b)
{
    return strcmp(((const sort_key *)a)->v->name, ((const sort_key *)b)->v->name);
}

static int cmp_vr(const void *a, const void *b)
{
    const fr_variable *x = ((const sort_key *)a)->v, *y = ((const sort_key *)b)->v;
    int tx = fr_base_type(x->type), ty = fr_base_type(y->type);
    if (tx != ty) return tx < ty ? -1 : 1;
    if (x->vr != y->vr) return x->vr < y->vr ? -1 : 1;
    return x->line < y->line ? -1 : (x->line > y->line);
}

/* Names must be unique; a value reference may be shared within a base type only by an
 * alias set (FMI 2.0: variables with identical values), of which at most one has a start. */
static int check_uniqueness(parse_ctx *c)
{
    fr_model_description *md = c->md;
    if (md->n_vars == 0) return 0;
    sort_key *k = malloc(md->n_vars * sizeof *k);
    if (!k) return fail(c, NULL, "out of memory");
    for (size_t i = 0; i < md->n_vars; i++) k[i].v = &md->vars[i];
    qsort(k, md->n_vars, sizeof *k, cmp_name);
    for (size_t i = 1; i < md->n_vars; i++) {
        if (strcmp(k[i - 1].v->name, k[i].v->name) == 0) {
            fr_error_set(c->err, "%s:%d: variable name \"%s\" is used twice (also at line %d)", c->file,
                         k[i].v->line > k[i - 1].v->line ? k[i].v->line : k[i - 1].v->line, k[i].v->name,
                         k[i].v->line > k[i - 1].v->line ? k[i - 1].v->line : k[i].v->line);
            free(k);
            return -1;
        }
    }
    qsort(k, md->n_vars, sizeof *k, cmp_vr);
    size_t i = 0;
    while (i < md->n_vars) {
        size_t j = i + 1;
        while (j < md->n_vars && fr_base_type(k[j].v->type) == fr_base_type(k[i].v->type) && k[j].v->vr == k[i].v->vr) j++;
        const fr_variable *first_start = NULL;
        int n_independent = 0;
        for (size_t m = i; m < j; m++)
            if (k[m].v->has_start) first_start = k[m].v;
        for (size_t m = i; m < j && !first_start; m++) {
            const fr_variable *v = k[m].v;
            if (!c->need_start[v - md->vars]) continue;
            fr_error_set(c->err, "%s:%d: variable \"%s\" (causality=\"%s\", initial=\"%s\") needs a start value",
                         c->file, v->line, v->name, fr_causality_name(v->causality), fr_initial_name(v->initial));
            free(k);
            return -1;
        }
        first_start = NULL;
        for (size_t m = i; m < j; m++) {
            const fr_variable *v = k[m].v;
            if (v->causality == FR_CAUS_INDEPENDENT) n_independent++;
            if (!v->has_start) continue;
            if (first_start) {
                fr_error_set(c->err,
                             "%s:%d: duplicate valueReference %u for %s variables \"%s\" (line %d) and \"%s\": "
                             "both have a start value, so they are not a valid alias set",
                             c->file, v->line, (unsigned)v->vr, fr_type_name(fr_base_type(v->type)),
                             first_start->name, first_start->line, v->name);
                free(k);
                return -1;
            }
            first_start = v;
        }
        if (j - i > 1 && (n_independent > 0)) {
            fr_error_set(c->err, "%s:%d: the independent variable \"%s\" shares valueReference %u with \"%s\"",
                         c->file, k[i + 1].v->line, k[i].v->name, (unsigned)k[i].v->vr, k[i + 1].v->name);
            free(k);
            return -1;
        }
        i = j;
    }
    int n_indep = 0;
    for (size_t m = 0; m < md->n_vars; m++)
        if (md->vars[m].causality == FR_CAUS_INDEPENDENT && ++n_indep > 1) {
            free(k);
            return fail(c, NULL, "more than one variable has causality=\"independent\" (line %d)", md->vars[m].line);
        }
    free(k);
    return 0;
}

/* An FMI 3.0 <Alias> of md->vars[base]: another name (with its own description and display
 * unit) of the same value, a variable of its own here as a 2.0 alias is; the start value
 * stays the variable's. */
static int alias3(parse_ctx *c, const xmlNode *a, size_t base)
{
    fr_model_description *md = c->md;
    fr_variable *x = &md->vars[md->n_vars++];
    const fr_variable *v = &md->vars[base];
    x->line = line_of(c, a);
    if (required_str(c, a, "name", &x->name) != 0) return -1;
    x->description = attr(a, "description");
    x->vr = v->vr;
    x->type = v->type;
    x->causality = v->causality;
    x->variability = v->variability;
    x->initial = v->initial;
    x->unit_def = v->unit_def;
    x->display_unit = v->display_unit;
    if ((v->declared_type && !(x->declared_type = strdup(v->declared_type))) || (v->unit && !(x->unit = strdup(v->unit))))
        return fail(c, NULL, "out of memory");
    char *du = attr(a, "displayUnit");
    if (du) {
        int r = 0;
        if (!x->unit_def)
            r = fail(c, a, "alias \"%s\" of \"%s\" has displayUnit \"%s\" but the variable has no unit in "
                           "<UnitDefinitions>", x->name, v->name, du);
        else if (!(x->display_unit = fr_md_find_display_unit(x, du)))
            r = fail(c, a, "alias \"%s\": displayUnit \"%s\" is not defined for unit \"%s\"", x->name, du, x->unit);
        free(du);
        if (r) return -1;
    }
    return 0;
}

static int parse_variables(parse_ctx *c, const xmlNode *mv)
{
    fr_model_description *md = c->md;
    size_t n = 0;
    for (const xmlNode *s = mv->children; s; s = s->next) {
        if (s->type == XML_ELEMENT_NODE) n++;
        for (const xmlNode *a = s->children; v3(c) && a; a = a->next) n += is_elem(a, "Alias");
    }
    md->vars = calloc(n ? n : 1, sizeof *md->vars);
    c->need_start = calloc(n ? n : 1, sizeof *c->need_start);
    if (!md->vars || !c->need_start) return fail(c, NULL, "out of memory");
    for (const xmlNode *s = mv->children; s; s = s->next) {
        if (s->type != XML_ELEMENT_NODE) continue;
        if (!v3(c) && !is_elem(s, "ScalarVariable"))
            return fail(c, s, "unexpected <%s> in <ModelVariables>", (const char *)s->name);
        const size_t base = md->n_vars;
        if (parse_variable(c, s, &md->vars[md->n_vars++]) != 0) return -1;
        for (const xmlNode *a = s->children; v3(c) && a; a = a->next)
            if (is_elem(a, "Alias") && alias3(c, a, base) != 0) return -1;
    }
    return check_uniqueness(c);
}

/* ---- CoSimulation, DefaultExperiment ---- */

static int parse_cosim(parse_ctx *c, const xmlNode *cs)
{
    fr_model_description *md = c->md;
    if (required_str(c, cs, "modelIdentifier", &md->model_identifier) != 0) return -1;
    if (!valid_identifier(md->model_identifier))
        return fail(c, cs, "modelIdentifier \"%s\" is not a valid C identifier", md->model_identifier);
    fr_cs_capabilities *k = &md->cs;
    k->present = true;
    if (opt_bool(c, cs, "needsExecutionTool", &k->needs_execution_tool) ||
        opt_bool(c, cs, "canHandleVariableCommunicationStepSize", &k->can_handle_variable_step) ||
        opt_bool(c, cs, "canInterpolateInputs", &k->can_interpolate_inputs) ||
        opt_bool(c, cs, "canRunAsynchronuously", &k->can_run_asynchronuously) ||
        opt_bool(c, cs, "canBeInstantiatedOnlyOncePerProcess", &k->can_be_instantiated_only_once_per_process) ||
        opt_bool(c, cs, "canNotUseMemoryManagementFunctions", &k->can_not_use_memory_management_functions) ||
        opt_bool(c, cs, v3(c) ? "canGetAndSetFMUState" : "canGetAndSetFMUstate", &k->can_get_and_set_fmu_state) ||
        opt_bool(c, cs, v3(c) ? "canSerializeFMUState" : "canSerializeFMUstate", &k->can_serialize_fmu_state) ||
        opt_bool(c, cs, v3(c) ? "providesDirectionalDerivatives" : "providesDirectionalDerivative",
                 &k->provides_directional_derivative))
        return -1;
    if (v3(c)) {
        /* FMI 3.0 has no input derivatives and no asynchronous steps: the 2.0 attributes mean nothing */
        k->can_interpolate_inputs = false;
        k->can_run_asynchronuously = false;
        k->can_not_use_memory_management_functions = false;
    }
    char *s = attr(cs, "maxOutputDerivativeOrder");
    if (s) {
        int r = parse_int_str(s, &k->max_output_derivative_order);
        if (r != 0 || k->max_output_derivative_order < 0)
            r = fail(c, cs, "maxOutputDerivativeOrder=\"%s\" is not a non-negative integer", s);
        free(s);
        if (r) return -1;
    }
    return 0;
}

static int parse_me(parse_ctx *c, const xmlNode *me)
{
    fr_me_capabilities *k = &c->md->me;
    k->present = true;
    if (required_str(c, me, "modelIdentifier", &k->model_identifier) != 0) return -1;
    if (!valid_identifier(k->model_identifier))
        return fail(c, me, "modelIdentifier \"%s\" is not a valid C identifier", k->model_identifier);
    if (v3(c)) {
        bool needs = false; /* FMI 3.0 says the opposite, false by default */
        if (opt_bool(c, me, "needsExecutionTool", &k->needs_execution_tool) ||
            opt_bool(c, me, "needsCompletedIntegratorStep", &needs) ||
            opt_bool(c, me, "canGetAndSetFMUState", &k->can_get_and_set_fmu_state) ||
            opt_bool(c, me, "providesDirectionalDerivatives", &k->provides_directional_derivative))
            return -1;
        k->completed_integrator_step_not_needed = !needs;
        return 0;
    }
    return opt_bool(c, me, "needsExecutionTool", &k->needs_execution_tool) ||
                   opt_bool(c, me, "completedIntegratorStepNotNeeded", &k->completed_integrator_step_not_needed) ||
                   opt_bool(c, me, "canGetAndSetFMUstate", &k->can_get_and_set_fmu_state) ||
                   opt_bool(c, me, "providesDirectionalDerivative", &k->provides_directional_derivative)
               ? -1
               : 0;
}

/* The number of continuous states: the <Derivatives> entries of <ModelStructure>; in FMI 3.0
 * its <ContinuousStateDerivative> elements, and <EventIndicator> the event indicators. */
static void count_states(parse_ctx *c, const xmlNode *ms)
{
    for (const xmlNode *n = ms->children; n; n = n->next) {
        if (v3(c) && is_elem(n, "ContinuousStateDerivative")) c->md->n_states++;
        if (v3(c) && is_elem(n, "EventIndicator")) c->md->n_event_indicators++;
    }
    for (const xmlNode *n = ms->children; n; n = n->next)
        if (!v3(c) && is_elem(n, "Derivatives"))
            for (const xmlNode *u = n->children; u; u = u->next)
                if (is_elem(u, "Unknown")) c->md->n_states++;
}

static int parse_experiment(parse_ctx *c, const xmlNode *de)
{
    fr_default_experiment *x = &c->md->experiment;
    if (opt_double(c, de, "startTime", &x->start, &x->has_start) ||
        opt_double(c, de, "stopTime", &x->stop, &x->has_stop) ||
        opt_double(c, de, "tolerance", &x->tolerance, &x->has_tolerance) ||
        opt_double(c, de, "stepSize", &x->step, &x->has_step))
        return -1;
    if (x->has_start && !isfinite(x->start)) return fail(c, de, "startTime is not finite");
    if (x->has_stop && !isfinite(x->stop)) return fail(c, de, "stopTime is not finite");
    if (x->has_start && x->has_stop && x->stop < x->start) return fail(c, de, "stopTime is before startTime");
    if (x->has_tolerance && !(x->tolerance > 0.0 && isfinite(x->tolerance))) return fail(c, de, "tolerance must be > 0");
    if (x->has_step && !(x->step > 0.0 && isfinite(x->step))) return fail(c, de, "stepSize must be > 0");
    return 0;
}

/* ---- document ---- */

static int parse_root(parse_ctx *c, const xmlNode *root)
{
    fr_model_description *md = c->md;
    if (!root || !is_elem(root, "fmiModelDescription"))
        return fail(c, root, "the root element is <%s>, not <fmiModelDescription>", root ? (const char *)root->name : "");
    md->fmi_version = attr(root, "fmiVersion");
    if (!md->fmi_version) return fail(c, root, "<fmiModelDescription> has no fmiVersion attribute");
    /* 3.0 with a patch number ("3.0.1") is still 3.0; a later minor version may add what this host ignores */
    if (strcmp(md->fmi_version, "2.0") == 0)
        md->fmi_major = 2;
    else if (strncmp(md->fmi_version, "3.0", 3) == 0 && (md->fmi_version[3] == '\0' || md->fmi_version[3] == '.'))
        md->fmi_major = 3;
    else
        return fail(c, root, "fmiVersion is \"%s\"; fmurun runs FMI 2.0 (fmiVersion=\"2.0\") and FMI 3.0 "
                             "(fmiVersion=\"3.0\") FMUs", md->fmi_version);
    if (required_str(c, root, "modelName", &md->model_name) ||
        required_str(c, root, v3(c) ? "instantiationToken" : "guid", &md->guid))
        return -1;
    md->generation_tool = attr(root, "generationTool");
    /* the same slots for both versions; FMI 3.0 renamed VendorAnnotations and added ScheduledExecution */
    const char *const known[] = {"UnitDefinitions", "TypeDefinitions", "LogCategories", "DefaultExperiment",
                                 v3(c) ? "Annotations" : "VendorAnnotations", "ModelVariables", "ModelStructure",
                                 "CoSimulation", "ModelExchange", "ScheduledExecution"};
    const size_t nk = sizeof known / sizeof known[0] - (v3(c) ? 0 : 1);
    const xmlNode *found[sizeof known / sizeof known[0]] = {0};
    for (const xmlNode *n = root->children; n; n = n->next) {
        if (n->type != XML_ELEMENT_NODE) continue;
        size_t i = 0;
        while (i < nk && !is_elem(n, known[i])) i++;
        if (i == nk) return fail(c, n, "unexpected element <%s> in <fmiModelDescription>", (const char *)n->name);
        if (found[i]) return fail(c, n, "<%s> appears twice (first at line %d)", known[i], line_of(c, found[i]));
        found[i] = n;
    }
    if (!found[7] && !found[8])
        return fail(c, root, found[9] ? "only <ScheduledExecution>, which fmurun does not run: it needs "
                                        "<CoSimulation> or <ModelExchange>"
                                      : "neither <CoSimulation> nor <ModelExchange>: the FMU offers no interface");
    if (!found[5]) return fail(c, root, "no <ModelVariables> element");
    if (found[0] && parse_units(c, found[0])) return -1;
    if (found[1] && parse_types(c, found[1])) return -1;
    if (found[7] && parse_cosim(c, found[7])) return -1;
    if (found[8] && parse_me(c, found[8])) return -1;
    if (!found[7]) {
        /* Model Exchange only: its binary is the one to load (run with --me) */
        md->model_identifier = strdup(md->me.model_identifier);
        if (!md->model_identifier) return fail(c, root, "out of memory");
    }
    if (found[6]) count_states(c, found[6]);
    char *nev = v3(c) ? NULL : attr(root, "numberOfEventIndicators");
    if (nev) {
        int n = 0;
        int r = parse_int_str(nev, &n);
        if (r != 0 || n < 0) r = fail(c, root, "numberOfEventIndicators=\"%s\" is not a non-negative integer", nev);
        free(nev);
        if (r) return -1;
        md->n_event_indicators = (size_t)n;
    }
    if (found[3] && parse_experiment(c, found[3])) return -1;
    return parse_variables(c, found[5]);
}

static int load(const char *buf, size_t len, const char *name, fr_model_description *md, fr_error *err)
{
    memset(md, 0, sizeof *md);
    if (len > INT_MAX) {
        fr_error_set(err, "%s: too large", name);
        return -1;
    }
    md->path = strdup(name);
    if (!md->path) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    parse_ctx c = {md, err, md->path, NULL, 0, buf, len, NULL};
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    if (!ctxt) {
        fr_error_set(err, "%s: cannot create an XML parser", name);
        fr_md_free(md);
        return -1;
    }
    int rc = -1;
    xmlDocPtr doc = xmlCtxtReadMemory(ctxt, buf, (int)len, "modelDescription.xml", NULL,
                                      XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_NOCDATA);
    if (!doc || !ctxt->wellFormed) {
        const xmlError *e = xmlCtxtGetLastError(ctxt);
        char msg[512] = "not well-formed XML";
        int line = 0;
        if (e && e->message) {
            snprintf(msg, sizeof msg, "%s", e->message);
            size_t n = strlen(msg);
            while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == ' ')) msg[--n] = '\0';
            line = e->line;
        }
        fr_error_set(err, "%s:%d: not a valid XML document: %s", name, line, msg);
    } else if (doc->intSubset || doc->extSubset) {
        fr_error_set(err, "%s: a <!DOCTYPE> is not allowed in modelDescription.xml", name);
    } else {
        rc = parse_root(&c, xmlDocGetRootElement(doc));
    }
    if (doc) xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctxt);
    for (size_t i = 0; i < c.n_types; i++) {
        free(c.types[i].name);
        free(c.types[i].unit);
        free(c.types[i].display_unit);
    }
    free(c.types);
    free(c.need_start);
    if (rc != 0) fr_md_free(md);
    return rc;
}

int fr_md_load_file(const char *path, fr_model_description *md, fr_error *err)
{
    return fr_md_load_file_as(path, path, md, err);
}

/* Descriptions beyond this are refused rather than read into memory. */
#define MD_MAX_BYTES (256L << 20)

int fr_md_load_file_as(const char *path, const char *name, fr_model_description *md, fr_error *err)
{
    memset(md, 0, sizeof *md);
    FILE *f = port_fopen(path, "rb");
    if (!f) {
        fr_error_set(err, "cannot open '%s': %s", path, strerror(errno));
        return -1;
    }
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (cap - n < 65536) {
            if (cap >= (size_t)MD_MAX_BYTES) {
                fr_error_set(err, "%s is larger than %ld MiB", name, MD_MAX_BYTES >> 20);
                free(buf);
                fclose(f);
                return -1;
            }
            cap = cap ? cap * 2 : 262144;
            char *p = realloc(buf, cap);
            if (!p) {
                fr_error_set(err, "out of memory");
                free(buf);
                fclose(f);
                return -1;
            }
            buf = p;
        }
        size_t k = fread(buf + n, 1, cap - n, f);
        n += k;
        if (k == 0) break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        fr_error_set(err, "cannot read '%s'", path);
        free(buf);
        return -1;
    }
    int rc = load(buf, n, name, md, err);
    free(buf);
    return rc;
}

int fr_md_load_memory(const char *buf, size_t len, const char *name, fr_model_description *md, fr_error *err)
{
    return load(buf, len, name, md, err);
}

void fr_md_free(fr_model_description *md)
{
    if (!md) return;
    for (size_t i = 0; i < md->n_vars; i++) {
        fr_variable *v = &md->vars[i];
        free(v->name);
        free(v->description);
        free(v->start_string);
        free(v->declared_type);
        free(v->unit);
    }
    free(md->vars);
    for (size_t i = 0; i < md->n_units; i++) {
        for (size_t j = 0; j < md->units[i].n_display; j++) free(md->units[i].display[j].name);
        free(md->units[i].display);
        free(md->units[i].name);
    }
    free(md->units);
    free(md->path);
    free(md->fmi_version);
    free(md->model_name);
    free(md->guid);
    free(md->generation_tool);
    free(md->model_identifier);
    free(md->me.model_identifier);
    memset(md, 0, sizeof *md);
}

const fr_variable *fr_md_find(const fr_model_description *md, const char *name)
{
    for (size_t i = 0; i < md->n_vars; i++)
        if (strcmp(md->vars[i].name, name) == 0) return &md->vars[i];
    return NULL;
}

const fr_display_unit *fr_md_find_display_unit(const fr_variable *v, const char *name)
{
    if (!v->unit_def) return NULL;
    for (size_t i = 0; i < v->unit_def->n_display; i++)
        if (strcmp(v->unit_def->display[i].name, name) == 0) return &v->unit_def->display[i];
    return NULL;
}
