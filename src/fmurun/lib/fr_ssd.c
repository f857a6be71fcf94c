/* SystemStructure.ssd reader (see fr_ssd.h). Parsed like modelDescription.xml: no
 * network, no DOCTYPE, elements matched by local name inside the SSP namespaces, and
 * anything this host cannot honour (nested systems, parameter mappings, signal
 * dictionaries, connections to the system's own connectors) refused by name rather than
 * silently ignored, so a run never differs quietly from what the file describes. */
#include "fr_ssd.h"
#include "port.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#define NS_SSD "http://ssp-standard.org/SSP1/SystemStructureDescription"
#define NS_SSC "http://ssp-standard.org/SSP1/SystemStructureCommon"
#define NS_SSV "http://ssp-standard.org/SSP1/SystemStructureParameterValues"

/* Files beyond this are refused rather than read into memory. */
#define SSD_MAX_BYTES (64L << 20)

typedef struct ctx {
    fr_ssd *s;
    fr_error *err;
    const fr_ssd_resolve *res;
    const char *file; /* display name of the document being read */
    const char *text; /* its bytes, to find where a start tag begins */
    size_t len;
} ctx;

static const char *const KIND_NAMES[] = {"input", "output", "inout", "parameter", "calculatedParameter"};

const char *fr_ssd_kind_name(fr_ssd_kind k) { return KIND_NAMES[k]; }

static bool tag_delim(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '/' || c == '>'; }

/* libxml2 numbers an element by the line where its start tag ends; report the line where
 * it begins ("<ssd:Component" on a tag spread over several lines). */
static int line_of(const ctx *c, const xmlNode *n)
{
    long rep = xmlGetLineNo(n);
    if (!c->text || rep <= 0 || n->type != XML_ELEMENT_NODE) return (int)rep;
    char qname[256];
    if (n->ns && n->ns->prefix)
        snprintf(qname, sizeof qname, "%s:%s", (const char *)n->ns->prefix, (const char *)n->name);
    else
        snprintf(qname, sizeof qname, "%s", (const char *)n->name);
    size_t i = 0;
    long line = 1;
    while (i < c->len && line < rep) line += c->text[i++] == '\n';
    while (i < c->len && c->text[i] != '\n') i++;
    size_t nl = strlen(qname);
    for (size_t q = i; q-- > 0;) {
        if (c->text[q] == '<' && q + 1 + nl < c->len && memcmp(c->text + q + 1, qname, nl) == 0 &&
            tag_delim(c->text[q + 1 + nl])) {
            int l = 1;
            for (size_t k = 0; k < q; k++) l += c->text[k] == '\n';
            return l;
        }
    }
    return (int)rep;
}

static int fail(ctx *c, const xmlNode *n, const char *fmt, ...) PORT_PRINTF(3, 4);
static int fail(ctx *c, const xmlNode *n, const char *fmt, ...)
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

static int oom(ctx *c)
{
    fr_error_set(c->err, "out of memory");
    return -1;
}

static bool in_ssp_ns(const xmlNode *n)
{
    if (!n->ns || !n->ns->href) return false;
    const char *h = (const char *)n->ns->href;
    return strcmp(h, NS_SSD) == 0 || strcmp(h, NS_SSC) == 0 || strcmp(h, NS_SSV) == 0;
}

/* An element of the SSP namespaces with this local name. */
static bool is_el(const xmlNode *n, const char *name)
{
    return n->type == XML_ELEMENT_NODE && in_ssp_ns(n) && strcmp((const char *)n->name, name) == 0;
}

/* An element with this local name in any namespace (the OSP annotations). */
static bool is_any(const xmlNode *n, const char *name)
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

static int required(ctx *c, const xmlNode *n, const char *name, char **out)
{
    *out = attr(n, name);
    if (!*out) return fail(c, n, "<%s> has no %s attribute", (const char *)n->name, name);
    if (!**out) {
        free(*out);
        *out = NULL;
        return fail(c, n, "<%s> has an empty %s attribute", (const char *)n->name, name);
    }
    return 0;
}

static int parse_double(ctx *c, const xmlNode *n, const char *name, const char *text, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    while (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r') end++;
    if (end == text || *end || errno == ERANGE || !isfinite(v))
        return fail(c, n, "%s=\"%s\" is not a finite number", name, text);
    *out = v;
    return 0;
}

/* Reads an optional double attribute: 1 if present, 0 if absent, -1 on error. */
static int opt_double(ctx *c, const xmlNode *n, const char *name, double *out)
{
    char *v = attr(n, name);
    if (!v) return 0;
    int rc = parse_double(c, n, name, v, out);
    free(v);
    return rc == 0 ? 1 : -1;
}

static int opt_bool(ctx *c, const xmlNode *n, const char *name, bool *out)
{
    char *v = attr(n, name);
    if (!v) return 0;
    int rc = 0;
    if (strcmp(v, "true") == 0 || strcmp(v, "1") == 0) *out = true;
    else if (strcmp(v, "false") == 0 || strcmp(v, "0") == 0) *out = false;
    else rc = fail(c, n, "%s=\"%s\" is not a boolean (true/false)", name, v);
    free(v);
    return rc;
}

static void free_params(fr_ssd_parameter *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(p[i].name);
        free(p[i].value);
        free(p[i].unit);
        free(p[i].where);
    }
    free(p);
}

void fr_ssd_free(fr_ssd *s)
{
    if (!s) return;
    for (size_t i = 0; i < s->n_components; i++) {
        fr_ssd_component *c = &s->components[i];
        free(c->name);
        free(c->source);
        free(c->path);
        for (size_t k = 0; k < c->n_connectors; k++) {
            free(c->connectors[k].name);
            free(c->connectors[k].unit);
        }
        free(c->connectors);
        free_params(c->params, c->n_params);
    }
    free(s->components);
    free(s->connections);
    for (size_t i = 0; i < s->n_units; i++) free(s->units[i].name);
    free(s->units);
    free(s->path);
    free(s->name);
    free(s->step_origin);
    memset(s, 0, sizeof *s);
}

long fr_ssd_find_component(const fr_ssd *s, const char *name)
{
    for (size_t i = 0; i < s->n_components; i++)
        if (strcmp(s->components[i].name, name) == 0) return (long)i;
    return -1;
}

long fr_ssd_find_connector(const fr_ssd_component *c, const char *name)
{
    for (size_t i = 0; i < c->n_connectors; i++)
        if (strcmp(c->connectors[i].name, name) == 0) return (long)i;
    return -1;
}

static const fr_ssd_unit *find_unit(const fr_ssd *s, const char *name)
{
    for (size_t i = 0; i < s->n_units; i++)
        if (strcmp(s->units[i].name, name) == 0) return &s->units[i];
    return NULL;
}

int fr_ssd_unit_conversion(const fr_ssd *s, const char *from, const char *to, double *f, double *o, fr_error *err)
{
    if (strcmp(from, to) == 0) {
        *f = 1.0;
        *o = 0.0;
        return 0;
    }
    const fr_ssd_unit *a = find_unit(s, from), *b = find_unit(s, to);
    if (!a || !b) {
        fr_error_set(err, "units '%s' and '%s' differ and the .ssd's <ssd:Units> does not define '%s', so the value "
                     "cannot be converted (define both units, or set suppressUnitConversion=\"true\")",
                     from, to, !a ? from : to);
        return -1;
    }
    if (memcmp(a->exp, b->exp, sizeof a->exp) != 0) {
        fr_error_set(err, "units '%s' and '%s' are not of the same kind (different base-unit exponents)", from, to);
        return -1;
    }
    /* SI = fa*x + oa = fb*y + ob  =>  y = (fa/fb)*x + (oa - ob)/fb */
    *f = a->factor / b->factor;
    *o = (a->offset - b->offset) / b->factor;
    return 0;
}

/* ---- source resolution ---- */

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* Resolves a source URI reference (an FMU, an .ssv) to a malloc'd path. */
static int resolve(ctx *c, const xmlNode *n, const char *src, char **out)
{
    *out = NULL;
    size_t len = strlen(src);
    char *dec = malloc(len + 1);
    if (!dec) return oom(c);
    size_t k = 0;
    for (size_t i = 0; i < len; i++) {
        if (src[i] == '%') {
            int h = hexval(src[i + 1]), l = h >= 0 ? hexval(src[i + 2]) : -1; /* the NUL stops both */
            if (h < 0 || l < 0 || (h == 0 && l == 0)) {
                free(dec);
                return fail(c, n, "source \"%s\" has a bad percent escape", src);
            }
            dec[k++] = (char)(h * 16 + l);
            i += 2;
        } else {
            dec[k++] = src[i];
        }
    }
    dec[k] = '\0';
    const char *p = dec;
    bool absolute = false;
    /* a URI scheme: letters, digits, + - . before the first ':' and before any '/' */
    size_t sl = 0;
    while (p[sl] && p[sl] != ':' && p[sl] != '/') sl++;
    if (p[sl] == ':' && sl > 1) {
        if (sl == 4 && strncmp(p, "file", 4) == 0 && !c->res->confined) {
            p += 5;
            if (strncmp(p, "//localhost/", 12) == 0) p += 11;
            else if (strncmp(p, "///", 3) == 0) p += 2;
            else if (strncmp(p, "//", 2) == 0) {
                int rc = fail(c, n, "source \"%s\" names a remote host (only local files)", src);
                free(dec);
                return rc;
            }
            if (*p != '/') {
                free(dec);
                return fail(c, n, "source \"%s\" is not an absolute file: URI", src);
            }
            /* file:///C:/x is the Windows path C:/x */
            if (PORT_WINDOWS && p[1] && p[2] == ':') p++;
            absolute = true;
        } else {
            int rc = c->res->confined
                         ? fail(c, n, "source \"%s\" is a URI; inside an .ssp a source must be a relative path "
                                      "within the archive (e.g. resources/X.fmu)", src)
                         : fail(c, n, "source \"%s\": only relative paths and file: URIs are supported", src);
            free(dec);
            return rc;
        }
    } else if (port_is_sep(p[0]) || (PORT_WINDOWS && sl == 1 && p[1] == ':')) { /* "/x"; "\\x", "C:/x" on Windows */
        if (c->res->confined) {
            free(dec);
            return fail(c, n, "source \"%s\" is an absolute path; inside an .ssp a source must be a relative path "
                              "within the archive", src);
        }
        absolute = true;
    }
    if (!*p) {
        free(dec);
        return fail(c, n, "source \"%s\" is empty", src);
    }
    if (c->res->confined) {
        for (const char *q = p; *q;) {
            const char *e = q;
            while (*e && !port_is_sep(*e)) e++; /* on Windows '\\' separates too */
            if (!*e) e = NULL;
            size_t cl = e ? (size_t)(e - q) : strlen(q);
            if (cl == 2 && q[0] == '.' && q[1] == '.') {
                free(dec);
                return fail(c, n, "source \"%s\" leaves the .ssp archive ('..' refused)", src);
            }
            if (!e) break;
            q = e + 1;
        }
    }
    size_t need = strlen(c->res->base_dir) + strlen(p) + 2;
    char *path = malloc(need);
    if (!path) {
        free(dec);
        return oom(c);
    }
    if (absolute) snprintf(path, need, "%s", p);
    else snprintf(path, need, "%s/%s", c->res->base_dir, p);
    free(dec);
    *out = path;
    return 0;
}

/* ---- XML documents ---- */

/* Reads path (bounded) and parses it; on success *doc and *buf are the caller's. */
static int read_doc(fr_error *err, const char *path, const char *display, xmlDocPtr *doc, char **buf, size_t *len)
{
    *doc = NULL;
    *buf = NULL;
    FILE *f = port_fopen(path, "rb");
    if (!f) {
        fr_error_set(err, "cannot open '%s': %s", display, strerror(errno));
        return -1;
    }
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    if (!b) {
        fclose(f);
        fr_error_set(err, "out of memory");
        return -1;
    }
    for (;;) {
        if (n == cap) {
            if (cap >= (size_t)SSD_MAX_BYTES) {
                free(b);
                fclose(f);
                fr_error_set(err, "%s: larger than %ld bytes (refused)", display, SSD_MAX_BYTES);
                return -1;
            }
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                fclose(f);
                fr_error_set(err, "out of memory");
                return -1;
            }
            b = nb;
            cap *= 2;
        }
        size_t k = fread(b + n, 1, cap - n, f);
        n += k;
        if (k == 0) break;
    }
    int rerr = ferror(f);
    fclose(f);
    if (rerr) {
        free(b);
        fr_error_set(err, "cannot read '%s'", display);
        return -1;
    }
    xmlParserCtxtPtr px = xmlNewParserCtxt();
    if (!px) {
        free(b);
        fr_error_set(err, "%s: cannot create an XML parser", display);
        return -1;
    }
    xmlDocPtr d = xmlCtxtReadMemory(px, b, (int)n, display, NULL,
                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_NOCDATA);
    int rc = -1;
    if (!d || !px->wellFormed) {
        const xmlError *e = xmlCtxtGetLastError(px);
        char msg[512] = "not well-formed XML";
        int line = 0;
        if (e && e->message) {
            snprintf(msg, sizeof msg, "%s", e->message);
            size_t m = strlen(msg);
            while (m > 0 && (msg[m - 1] == '\n' || msg[m - 1] == ' ')) msg[--m] = '\0';
            line = e->line;
        }
        fr_error_set(err, "%s:%d: not a valid XML document: %s", display, line, msg);
    } else if (d->intSubset || d->extSubset) {
        fr_error_set(err, "%s: a <!DOCTYPE> is not allowed", display);
    } else {
        rc = 0;
    }
    xmlFreeParserCtxt(px);
    if (rc != 0) {
        if (d) xmlFreeDoc(d);
        free(b);
        return -1;
    }
    *doc = d;
    *buf = b;
    *len = n;
    return 0;
}

/* ---- parameter values (SSV) ---- */

/* Appends the set's parameters to comp; a name bound by an earlier set is overridden. */
static int parse_parameter_set(ctx *c, const xmlNode *set, fr_ssd_component *comp)
{
    const size_t first = comp->n_params;
    for (const xmlNode *ps = set->children; ps; ps = ps->next) {
        if (ps->type != XML_ELEMENT_NODE) continue;
        if (!is_el(ps, "Parameters")) continue; /* Enumerations, Units, MetaData, Annotations */
        for (const xmlNode *p = ps->children; p; p = p->next) {
            if (p->type != XML_ELEMENT_NODE) continue;
            if (!is_el(p, "Parameter")) return fail(c, p, "unexpected <%s> in <ssv:Parameters>", (const char *)p->name);
            fr_ssd_parameter par = {0};
            if (required(c, p, "name", &par.name) != 0) return -1;
            const xmlNode *v = NULL;
            for (const xmlNode *e = p->children; e; e = e->next)
                if (e->type == XML_ELEMENT_NODE && in_ssp_ns(e) && !is_el(e, "Annotations") && !is_el(e, "Description")) {
                    if (v) {
                        int rc = fail(c, e, "parameter '%s' has more than one value element", par.name);
                        free(par.name);
                        return rc;
                    }
                    v = e;
                }
            if (!v) {
                int rc = fail(c, p, "parameter '%s' has no value element (ssv:Real, ssv:Integer, ...)", par.name);
                free(par.name);
                return rc;
            }
            const char *tn = (const char *)v->name;
            if (strcmp(tn, "Real") == 0) par.type = FR_REAL;
            else if (strcmp(tn, "Integer") == 0) par.type = FR_INTEGER;
            else if (strcmp(tn, "Boolean") == 0) par.type = FR_BOOLEAN;
            else if (strcmp(tn, "String") == 0) par.type = FR_STRING;
            else {
                int rc = fail(c, v, "parameter '%s': value type <%s> is not supported (Real, Integer, Boolean, String)",
                              par.name, tn);
                free(par.name);
                return rc;
            }
            par.value = attr(v, "value");
            if (!par.value) {
                int rc = fail(c, v, "parameter '%s' has no value attribute", par.name);
                free(par.name);
                return rc;
            }
            if (par.type == FR_REAL) par.unit = attr(v, "unit");
            char where[600];
            snprintf(where, sizeof where, "%s:%d", c->file, line_of(c, p));
            par.where = strdup(where);
            if (!par.where) {
                free(par.name);
                free(par.value);
                free(par.unit);
                return oom(c);
            }
            long prev = -1;
            for (size_t i = 0; i < comp->n_params; i++)
                if (strcmp(comp->params[i].name, par.name) == 0) prev = (long)i;
            if (prev >= 0 && (size_t)prev >= first) {
                int rc = fail(c, p, "parameter '%s' of component '%s' appears twice in one parameter set (first at %s)",
                              par.name, comp->name, comp->params[prev].where);
                free(par.name);
                free(par.value);
                free(par.unit);
                free(par.where);
                return rc;
            }
            if (prev >= 0) { /* a later binding overrides an earlier one */
                fr_ssd_parameter *old = &comp->params[prev];
                free(old->name);
                free(old->value);
                free(old->unit);
                free(old->where);
                *old = par;
                continue;
            }
            fr_ssd_parameter *np = realloc(comp->params, (comp->n_params + 1) * sizeof *np);
            if (!np) {
                free(par.name);
                free(par.value);
                free(par.unit);
                free(par.where);
                return oom(c);
            }
            comp->params = np;
            comp->params[comp->n_params++] = par;
        }
    }
    return 0;
}

/* An external .ssv file: its own document, messages name it. */
static int load_ssv(ctx *c, const xmlNode *binding, const char *source, fr_ssd_component *comp)
{
    char *path;
    if (resolve(c, binding, source, &path) != 0) return -1;
    xmlDocPtr doc;
    char *buf;
    size_t len;
    char display[600];
    snprintf(display, sizeof display, "%s", source);
    if (read_doc(c->err, path, display, &doc, &buf, &len) != 0) {
        fr_error_prefix(c->err, "%s:%d: parameter binding of component '%s': ", c->file, line_of(c, binding), comp->name);
        free(path);
        return -1;
    }
    free(path);
    ctx sub = *c;
    sub.file = display;
    sub.text = buf;
    sub.len = len;
    const xmlNode *root = xmlDocGetRootElement(doc);
    int rc;
    if (!root || !is_el(root, "ParameterSet") || !root->ns || strcmp((const char *)root->ns->href, NS_SSV) != 0)
        rc = fail(&sub, root, "not an SSP parameter set (the root element must be <ssv:ParameterSet> in namespace %s)",
                  NS_SSV);
    else
        rc = parse_parameter_set(&sub, root, comp);
    xmlFreeDoc(doc);
    free(buf);
    return rc;
}

static int parse_bindings(ctx *c, const xmlNode *pbs, fr_ssd_component *comp)
{
    for (const xmlNode *b = pbs->children; b; b = b->next) {
        if (b->type != XML_ELEMENT_NODE) continue;
        if (!is_el(b, "ParameterBinding"))
            return fail(c, b, "unexpected <%s> in <ssd:ParameterBindings>", (const char *)b->name);
        char *type = attr(b, "type"), *prefix = attr(b, "prefix"), *base = attr(b, "sourceBase");
        int rc = 0;
        if (type && strcmp(type, "application/x-ssp-parameter-set") != 0)
            rc = fail(c, b, "parameter binding type \"%s\" is not supported (only application/x-ssp-parameter-set)", type);
        else if (prefix && *prefix)
            rc = fail(c, b, "parameter binding prefix=\"%s\" is not supported", prefix);
        else if (base && strcmp(base, "SSD") != 0)
            rc = fail(c, b, "parameter binding sourceBase=\"%s\" is not supported (only SSD)", base);
        free(type);
        free(prefix);
        free(base);
        if (rc != 0) return -1;
        char *source = attr(b, "source");
        bool inline_values = false;
        for (const xmlNode *e = b->children; e && rc == 0; e = e->next) {
            if (e->type != XML_ELEMENT_NODE) continue;
            if (is_el(e, "ParameterMapping")) {
                rc = fail(c, e, "<ssd:ParameterMapping> is not supported (name the component's variables directly)");
            } else if (is_el(e, "ParameterValues")) {
                if (source) {
                    rc = fail(c, e, "a parameter binding has both a source attribute and inline <ssd:ParameterValues>");
                    break;
                }
                inline_values = true;
                for (const xmlNode *s = e->children; s && rc == 0; s = s->next) {
                    if (s->type != XML_ELEMENT_NODE) continue;
                    if (!is_el(s, "ParameterSet"))
                        rc = fail(c, s, "unexpected <%s> in <ssd:ParameterValues> (expected <ssv:ParameterSet>)",
                                  (const char *)s->name);
                    else
                        rc = parse_parameter_set(c, s, comp);
                }
            }
        }
        if (rc == 0 && source) rc = load_ssv(c, b, source, comp);
        else if (rc == 0 && !inline_values)
            rc = fail(c, b, "parameter binding of component '%s' has neither a source nor inline values", comp->name);
        free(source);
        if (rc != 0) return -1;
    }
    return 0;
}

/* ---- components ---- */

static int parse_connector(ctx *c, const xmlNode *n, fr_ssd_component *comp)
{
    fr_ssd_connector k = {0};
    k.line = line_of(c, n);
    char *kind = NULL;
    if (required(c, n, "name", &k.name) != 0) return -1;
    if (required(c, n, "kind", &kind) != 0) {
        free(k.name);
        return -1;
    }
    size_t ki = 0;
    while (ki < 5 && strcmp(kind, KIND_NAMES[ki]) != 0) ki++;
    if (ki == 5) {
        int rc = fail(c, n, "connector '%s': kind=\"%s\" is not one of input, output, inout, parameter, "
                            "calculatedParameter", k.name, kind);
        free(kind);
        free(k.name);
        return rc;
    }
    free(kind);
    k.kind = (fr_ssd_kind)ki;
    for (const xmlNode *t = n->children; t; t = t->next) {
        if (t->type != XML_ELEMENT_NODE || !in_ssp_ns(t)) continue;
        const char *tn = (const char *)t->name;
        fr_type ty;
        if (strcmp(tn, "Real") == 0) ty = FR_REAL;
        else if (strcmp(tn, "Integer") == 0) ty = FR_INTEGER;
        else if (strcmp(tn, "Boolean") == 0) ty = FR_BOOLEAN;
        else if (strcmp(tn, "String") == 0) ty = FR_STRING;
        else if (strcmp(tn, "Enumeration") == 0) ty = FR_ENUMERATION;
        else if (strcmp(tn, "Binary") == 0) {
            int rc = fail(c, t, "connector '%s': Binary connectors are not supported", k.name);
            free(k.name);
            return rc;
        } else {
            continue; /* Description, ConnectorGeometry, Annotations */
        }
        if (k.has_type) {
            int rc = fail(c, t, "connector '%s' has more than one type element", k.name);
            free(k.name);
            free(k.unit);
            return rc;
        }
        k.has_type = true;
        k.type = ty;
        if (ty == FR_REAL) k.unit = attr(t, "unit");
    }
    if (fr_ssd_find_connector(comp, k.name) >= 0) {
        int rc = fail(c, n, "component '%s' declares connector '%s' twice", comp->name, k.name);
        free(k.name);
        free(k.unit);
        return rc;
    }
    fr_ssd_connector *nk = realloc(comp->connectors, (comp->n_connectors + 1) * sizeof *nk);
    if (!nk) {
        free(k.name);
        free(k.unit);
        return oom(c);
    }
    comp->connectors = nk;
    comp->connectors[comp->n_connectors++] = k;
    return 0;
}

static int parse_component(ctx *c, const xmlNode *n)
{
    fr_ssd *s = c->s;
    fr_ssd_component *nc = realloc(s->components, (s->n_components + 1) * sizeof *nc);
    if (!nc) return oom(c);
    s->components = nc;
    fr_ssd_component *comp = &s->components[s->n_components++];
    memset(comp, 0, sizeof *comp);
    comp->line = line_of(c, n);
    if (required(c, n, "name", &comp->name) != 0) return -1;
    for (size_t i = 0; i + 1 < s->n_components; i++)
        if (strcmp(s->components[i].name, comp->name) == 0)
            return fail(c, n, "two components are named '%s' (the first at line %d)", comp->name, s->components[i].line);
    char *type = attr(n, "type"), *impl = attr(n, "implementation");
    int rc = 0;
    if (type && strcmp(type, "application/x-fmu-sharedlibrary") != 0)
        rc = fail(c, n, "component '%s' has type \"%s\"; only FMUs (application/x-fmu-sharedlibrary) are supported, "
                        "not nested systems", comp->name, type);
    else if (impl && strcmp(impl, "any") != 0 && strcmp(impl, "CoSimulation") != 0)
        rc = fail(c, n, "component '%s': implementation=\"%s\" is not supported (this host runs CoSimulation)",
                  comp->name, impl);
    free(type);
    free(impl);
    if (rc != 0) return -1;
    if (required(c, n, "source", &comp->source) != 0) return -1;
    if (resolve(c, n, comp->source, &comp->path) != 0) return -1;
    for (const xmlNode *e = n->children; e; e = e->next) {
        if (e->type != XML_ELEMENT_NODE) continue;
        if (is_el(e, "Connectors")) {
            for (const xmlNode *k = e->children; k; k = k->next) {
                if (k->type != XML_ELEMENT_NODE) continue;
                if (!is_el(k, "Connector")) return fail(c, k, "unexpected <%s> in <ssd:Connectors>", (const char *)k->name);
                if (parse_connector(c, k, comp) != 0) return -1;
            }
        } else if (is_el(e, "ParameterBindings")) {
            if (parse_bindings(c, e, comp) != 0) return -1;
        }
    }
    return 0;
}

/* ---- connections ---- */

static int parse_connection(ctx *c, const xmlNode *n)
{
    fr_ssd *s = c->s;
    char *se = attr(n, "startElement"), *sc = attr(n, "startConnector"), *ee = attr(n, "endElement"),
         *ec = attr(n, "endConnector");
    fr_ssd_connection k = {0};
    k.factor = 1.0;
    k.line = line_of(c, n);
    int rc = 0;
    char desc[600];
    snprintf(desc, sizeof desc, "connection %s%s%s -> %s%s%s", se ? se : "", se ? "." : "", sc ? sc : "?", ee ? ee : "",
             ee ? "." : "", ec ? ec : "?");
    if (!sc || !ec || !*sc || !*ec) {
        rc = fail(c, n, "%s: startConnector and endConnector are required", desc);
        goto done;
    }
    if (!se || !ee || !*se || !*ee) {
        rc = fail(c, n, "%s: connections to the system's own connectors (no %s) are not supported; connect two "
                        "components", desc, !se || !*se ? "startElement" : "endElement");
        goto done;
    }
    long from = fr_ssd_find_component(s, se), to = fr_ssd_find_component(s, ee);
    if (from < 0 || to < 0) {
        rc = fail(c, n, "%s: the system has no component '%s'", desc, from < 0 ? se : ee);
        goto done;
    }
    const fr_ssd_component *fc = &s->components[from], *tc = &s->components[to];
    long fk = fr_ssd_find_connector(fc, sc), tk = fr_ssd_find_connector(tc, ec);
    if (fk < 0 || tk < 0) {
        rc = fail(c, n, "%s: component '%s' declares no connector '%s' (in its <ssd:Connectors>)", desc,
                  fk < 0 ? se : ee, fk < 0 ? sc : ec);
        goto done;
    }
    const fr_ssd_connector *a = &fc->connectors[fk], *b = &tc->connectors[tk];
    if (a->kind != FR_KIND_OUTPUT) {
        rc = fail(c, n, "%s: '%s.%s' is declared kind=\"%s\" (line %d); a connection must start at an output", desc, se,
                  sc, fr_ssd_kind_name(a->kind), a->line);
        goto done;
    }
    if (b->kind != FR_KIND_INPUT) {
        rc = fail(c, n, "%s: '%s.%s' is declared kind=\"%s\" (line %d); a connection must end at an input", desc, ee, ec,
                  fr_ssd_kind_name(b->kind), b->line);
        goto done;
    }
    if (a->has_type && b->has_type && fr_base_type(a->type) != fr_base_type(b->type)) {
        rc = fail(c, n, "%s: type mismatch: the output is %s, the input is %s", desc, fr_type_name(a->type),
                  fr_type_name(b->type));
        goto done;
    }
    for (size_t i = 0; i < s->n_connections; i++)
        if (s->connections[i].to == (size_t)to && s->connections[i].to_conn == (size_t)tk) {
            rc = fail(c, n, "%s: input '%s.%s' is already connected (line %d); an input takes one connection", desc, ee,
                      ec, s->connections[i].line);
            goto done;
        }
    k.from = (size_t)from;
    k.from_conn = (size_t)fk;
    k.to = (size_t)to;
    k.to_conn = (size_t)tk;
    if (opt_bool(c, n, "suppressUnitConversion", &k.suppress_unit_conversion) != 0) {
        rc = -1;
        goto done;
    }
    for (const xmlNode *t = n->children; t && rc == 0; t = t->next) {
        if (t->type != XML_ELEMENT_NODE) continue;
        if (is_el(t, "LinearTransformation")) {
            if (opt_double(c, t, "factor", &k.factor) < 0 || opt_double(c, t, "offset", &k.offset) < 0) rc = -1;
            k.has_linear = true;
        } else if (is_el(t, "BooleanMappingTransformation") || is_el(t, "IntegerMappingTransformation") ||
                   is_el(t, "EnumerationMappingTransformation")) {
            rc = fail(c, t, "%s: <%s> is not supported (only ssc:LinearTransformation)", desc, (const char *)t->name);
        }
    }
    if (rc == 0 && k.has_linear && a->has_type && fr_base_type(a->type) != FR_REAL) {
        rc = fail(c, n, "%s: a LinearTransformation needs Real connectors", desc);
    }
    if (rc != 0) goto done;
    fr_ssd_connection *nk = realloc(s->connections, (s->n_connections + 1) * sizeof *nk);
    if (!nk) {
        rc = oom(c);
        goto done;
    }
    s->connections = nk;
    s->connections[s->n_connections++] = k;
done:
    free(se);
    free(sc);
    free(ee);
    free(ec);
    return rc;
}

/* ---- units, experiment, annotations ---- */

static int parse_units(ctx *c, const xmlNode *units)
{
    static const char *const base[8] = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};
    fr_ssd *s = c->s;
    for (const xmlNode *u = units->children; u; u = u->next) {
        if (u->type != XML_ELEMENT_NODE) continue;
        if (!is_el(u, "Unit")) return fail(c, u, "unexpected <%s> in <ssd:Units>", (const char *)u->name);
        fr_ssd_unit un = {0};
        un.factor = 1.0;
        if (required(c, u, "name", &un.name) != 0) return -1;
        if (find_unit(s, un.name)) {
            int rc = fail(c, u, "unit '%s' is defined twice", un.name);
            free(un.name);
            return rc;
        }
        const xmlNode *bu = NULL;
        for (const xmlNode *e = u->children; e; e = e->next)
            if (is_el(e, "BaseUnit")) bu = e;
        for (int i = 0; bu && i < 8; i++) {
            char *v = attr(bu, base[i]);
            if (!v) continue;
            char *end;
            errno = 0;
            long x = strtol(v, &end, 10);
            if (end == v || *end || errno || x < INT_MIN / 2 || x > INT_MAX / 2) {
                int rc = fail(c, bu, "unit '%s': %s=\"%s\" is not an integer exponent", un.name, base[i], v);
                free(v);
                free(un.name);
                return rc;
            }
            free(v);
            un.exp[i] = (int)x;
        }
        if (bu && (opt_double(c, bu, "factor", &un.factor) < 0 || opt_double(c, bu, "offset", &un.offset) < 0)) {
            free(un.name);
            return -1;
        }
        if (un.factor == 0.0) {
            int rc = fail(c, bu, "unit '%s' has factor 0", un.name);
            free(un.name);
            return rc;
        }
        fr_ssd_unit *nu = realloc(s->units, (s->n_units + 1) * sizeof *nu);
        if (!nu) {
            free(un.name);
            return oom(c);
        }
        s->units = nu;
        s->units[s->n_units++] = un;
    }
    return 0;
}

/* Records a base step from an annotation; two annotations must agree. */
static int set_step(ctx *c, const xmlNode *n, const char *attrname, const char *origin)
{
    double h;
    int got = opt_double(c, n, attrname, &h);
    if (got < 0) return -1;
    if (got == 0) return fail(c, n, "<%s> has no %s attribute", (const char *)n->name, attrname);
    if (!(h > 0.0)) return fail(c, n, "%s=\"%.17g\": the base step must be > 0", attrname, h);
    fr_ssd *s = c->s;
    if (s->has_step && s->step != h)
        return fail(c, n, "the base step %s=%.17g disagrees with %.17g given by %s", attrname, h, s->step, s->step_origin);
    if (!s->has_step) {
        s->has_step = true;
        s->step = h;
        s->step_origin = strdup(origin);
        if (!s->step_origin) return oom(c);
    }
    return 0;
}

/* <ssd:Annotations> of the DefaultExperiment (libcosim: com.opensimulationplatform /
 * osp:Algorithm / osp:FixedStepAlgorithm baseStepSize) or of the System (cse-core:
 * org.open-simulation-platform / osp:SimulationInformation / osp:FixedStepMaster stepSize). */
static int parse_osp(ctx *c, const xmlNode *anns, bool experiment)
{
    for (const xmlNode *a = anns->children; a; a = a->next) {
        if (!is_el(a, "Annotation")) continue;
        char *type = attr(a, "type");
        bool osp = type && (strcmp(type, "com.opensimulationplatform") == 0 ||
                            strcmp(type, "org.open-simulation-platform") == 0);
        free(type);
        if (!osp) continue;
        for (const xmlNode *g = a->children; g; g = g->next) {
            if (experiment && is_any(g, "Algorithm")) {
                for (const xmlNode *f = g->children; f; f = f->next) {
                    if (!is_any(f, "FixedStepAlgorithm")) continue;
                    xmlChar *has = xmlGetNoNsProp(f, (const xmlChar *)"baseStepSize");
                    const char *an = has ? "baseStepSize" : "stepSize";
                    xmlFree(has);
                    if (set_step(c, f, an, "the DefaultExperiment's osp:FixedStepAlgorithm") != 0) return -1;
                }
            } else if (!experiment && is_any(g, "SimulationInformation")) {
                for (const xmlNode *f = g->children; f; f = f->next) {
                    if (is_any(f, "FixedStepMaster")) {
                        if (set_step(c, f, "stepSize", "the System's osp:FixedStepMaster") != 0) return -1;
                    } else if (is_any(f, "FixedStepAlgorithm")) {
                        if (set_step(c, f, "baseStepSize", "the System's osp:FixedStepAlgorithm") != 0) return -1;
                    }
                }
            }
        }
    }
    return 0;
}

static int parse_experiment(ctx *c, const xmlNode *de)
{
    fr_ssd *s = c->s;
    int a = opt_double(c, de, "startTime", &s->start), b = a < 0 ? -1 : opt_double(c, de, "stopTime", &s->stop);
    if (a < 0 || b < 0) return -1;
    s->has_start = a == 1;
    s->has_stop = b == 1;
    if (s->has_start && s->has_stop && s->stop < s->start)
        return fail(c, de, "stopTime %.17g is before startTime %.17g", s->stop, s->start);
    for (const xmlNode *e = de->children; e; e = e->next)
        if (is_el(e, "Annotations") && parse_osp(c, e, true) != 0) return -1;
    return 0;
}

static int parse_system(ctx *c, const xmlNode *sys)
{
    if (required(c, sys, "name", &c->s->name) != 0) return -1;
    const xmlNode *elements = NULL, *connections = NULL, *annotations = NULL;
    for (const xmlNode *e = sys->children; e; e = e->next) {
        if (e->type != XML_ELEMENT_NODE || !in_ssp_ns(e)) continue;
        if (is_el(e, "Elements")) elements = e;
        else if (is_el(e, "Connections")) connections = e;
        else if (is_el(e, "Annotations")) annotations = e;
        else if (is_el(e, "ParameterBindings"))
            return fail(c, e, "parameter bindings of the system itself are not supported (bind them on a component)");
        else if (is_el(e, "SignalDictionaries"))
            return fail(c, e, "signal dictionaries are not supported");
    }
    if (!elements) return fail(c, sys, "system '%s' has no <ssd:Elements>", c->s->name);
    for (const xmlNode *e = elements->children; e; e = e->next) {
        if (e->type != XML_ELEMENT_NODE) continue;
        if (is_el(e, "Component")) {
            if (parse_component(c, e) != 0) return -1;
        } else if (is_el(e, "System")) {
            return fail(c, e, "nested systems are not supported (flatten them into one system)");
        } else if (is_el(e, "SignalDictionaryReference")) {
            return fail(c, e, "signal dictionary references are not supported");
        } else {
            return fail(c, e, "unexpected <%s> in <ssd:Elements>", (const char *)e->name);
        }
    }
    if (c->s->n_components == 0) return fail(c, elements, "system '%s' has no components", c->s->name);
    for (const xmlNode *e = connections ? connections->children : NULL; e; e = e->next) {
        if (e->type != XML_ELEMENT_NODE) continue;
        if (!is_el(e, "Connection")) return fail(c, e, "unexpected <%s> in <ssd:Connections>", (const char *)e->name);
        if (parse_connection(c, e) != 0) return -1;
    }
    if (annotations && parse_osp(c, annotations, false) != 0) return -1;
    return 0;
}

static int parse_root(ctx *c, const xmlNode *root)
{
    if (!root || !is_any(root, "SystemStructureDescription") || !root->ns ||
        strcmp((const char *)root->ns->href, NS_SSD) != 0)
        return fail(c, root, "not an SSP system structure (the root element must be <ssd:SystemStructureDescription> in "
                             "namespace %s)", NS_SSD);
    char *version = attr(root, "version");
    if (!version) return fail(c, root, "<ssd:SystemStructureDescription> has no version attribute");
    bool ok = strncmp(version, "1.", 2) == 0 || strcmp(version, "2.0") == 0;
    if (!ok) {
        int rc = fail(c, root, "SSP version \"%s\" is not supported (1.0)", version);
        free(version);
        return rc;
    }
    free(version);
    const xmlNode *sys = NULL, *units = NULL, *de = NULL;
    for (const xmlNode *e = root->children; e; e = e->next) {
        if (e->type != XML_ELEMENT_NODE) continue;
        if (is_el(e, "System")) {
            if (sys) return fail(c, e, "more than one <ssd:System>");
            sys = e;
        } else if (is_el(e, "Units")) {
            units = e;
        } else if (is_el(e, "DefaultExperiment")) {
            de = e;
        }
    }
    if (!sys) return fail(c, root, "no <ssd:System>");
    /* units first: connections are checked against them later, by fr_system */
    if (units && parse_units(c, units) != 0) return -1;
    if (parse_system(c, sys) != 0) return -1;
    if (de && parse_experiment(c, de) != 0) return -1;
    return 0;
}

int fr_ssd_load(const char *path, const char *display, const fr_ssd_resolve *res, fr_ssd *s, fr_error *err)
{
    memset(s, 0, sizeof *s);
    s->path = strdup(display);
    if (!s->path) {
        fr_error_set(err, "out of memory");
        return -1;
    }
    xmlDocPtr doc;
    char *buf;
    size_t len;
    if (read_doc(err, path, display, &doc, &buf, &len) != 0) {
        fr_ssd_free(s);
        return -1;
    }
    ctx c = {s, err, res, s->path, buf, len};
    int rc = parse_root(&c, xmlDocGetRootElement(doc));
    xmlFreeDoc(doc);
    free(buf);
    if (rc != 0) fr_ssd_free(s);
    return rc;
}
