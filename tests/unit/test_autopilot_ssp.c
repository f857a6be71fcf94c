/* fmu/ssp/SystemStructure.ssd against the structure SSP 1.0 prescribes (element order,
 * required attributes, enumerations, annotation form), the rules the hosts we target add
 * (libcosim: connections between two components only, the OSP base-step annotation; FMPy:
 * every input connector connected), and the two FMUs' modelDescriptions (each connector is
 * a variable of that name, type, causality and unit). The checker is shown to fail on
 * mutated copies. Then the packed .ssp: its entries, the .ssd inside, the FMUs inside. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <unzip.h>

#include "testutil.h"

#define NS_SSD "http://ssp-standard.org/SSP1/SystemStructureDescription"
#define NS_SSC "http://ssp-standard.org/SSP1/SystemStructureCommon"
#define NS_SSV "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
#define NS_OSP "http://opensimulationplatform.com/SSP/OSPAnnotations"
#define SSD_PATH AUV_SOURCE_DIR "/fmu/ssp/SystemStructure.ssd"
#define SSP_PATH AUV_BINARY_DIR "/fmu/REMUS100_autopilot.ssp"

/* ---- a small error collector ------------------------------------------------------- */
typedef struct { int n; char first[512]; } errs;

static void err(errs *e, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void err(errs *e, const char *fmt, ...)
{
    if (e->n++ == 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->first, sizeof e->first, fmt, ap);
        va_end(ap);
    }
}

static int is(const xmlNode *n, const char *ns, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && n->ns && !xmlStrcmp(n->ns->href, (const xmlChar *)ns) &&
           !xmlStrcmp(n->name, (const xmlChar *)name);
}

static xmlNode *next_el(xmlNode *n)
{
    while (n && n->type != XML_ELEMENT_NODE) n = n->next;
    return n;
}

static xmlNode *first_el(xmlNode *n) { return next_el(n ? n->children : NULL); }

/* attribute value copied into buf, or NULL */
static const char *attr(const xmlNode *n, const char *a, char *buf, size_t len)
{
    xmlChar *v = xmlGetProp((xmlNode *)n, (const xmlChar *)a);
    if (!v) return NULL;
    snprintf(buf, len, "%s", (const char *)v);
    xmlFree(v);
    return buf;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    if (!s || !*s) return -1;
    *v = strtod(s, &end);
    return *end == '\0' && isfinite(*v) ? 0 : -1;
}

/* Children of n in SSP namespace ns must appear in the order given (each optional, at most
 * once unless repeatable); anything else is an error. */
static void check_sequence(errs *e, xmlNode *n, const char *ns, const char *const *names,
                           const char *where)
{
    int pos = 0;
    for (xmlNode *c = first_el(n); c; c = next_el(c->next)) {
        int k = pos;
        while (names[k] && !is(c, ns, names[k])) k++;
        if (!names[k]) {
            err(e, "%s: unexpected or misplaced element <%s>", where, (const char *)c->name);
            return;
        }
        pos = k + 1;
    }
}

/* Annotations: one or more ssc:Annotation with a type and at most one child element. */
static void check_annotations(errs *e, xmlNode *a, const char *where)
{
    int count = 0;
    for (xmlNode *c = first_el(a); c; c = next_el(c->next)) {
        char t[128];
        count++;
        if (!is(c, NS_SSC, "Annotation")) { err(e, "%s: <%s> in Annotations", where, (const char *)c->name); continue; }
        if (!attr(c, "type", t, sizeof t) || !t[0]) err(e, "%s: Annotation without type", where);
        xmlNode *k = first_el(c);
        if (k && next_el(k->next)) err(e, "%s: Annotation %s has more than one child element", where, t);
    }
    if (count == 0) err(e, "%s: empty Annotations", where);
}

/* ---- the model of the file, for the cross checks ------------------------------------- */
#define MAXC 32
typedef struct { char name[64], kind[32], type[16], unit[32]; int connected; } connector;
typedef struct { char name[64], source[256]; connector c[MAXC]; int nc; } component;
typedef struct {
    component comp[4];
    int ncomp;
    char units[16][32];
    int nunits;
    double base_step, old_step, start, stop;
} ssd_model;

static connector *find_conn(component *k, const char *name)
{
    for (int i = 0; i < k->nc; i++)
        if (!strcmp(k->c[i].name, name)) return &k->c[i];
    return NULL;
}

static component *find_comp(ssd_model *m, const char *name)
{
    for (int i = 0; i < m->ncomp; i++)
        if (!strcmp(m->comp[i].name, name)) return &m->comp[i];
    return NULL;
}

static void check_connectors(errs *e, xmlNode *cs, component *k, ssd_model *m)
{
    static const char *const kinds[] = {"input", "output", "parameter", "calculatedParameter", "inout", NULL};
    static const char *const types[] = {"Real", "Integer", "Boolean", "String", "Enumeration", "Binary", NULL};
    for (xmlNode *c = first_el(cs); c; c = next_el(c->next)) {
        if (!is(c, NS_SSD, "Connector")) { err(e, "%s: <%s> in Connectors", k->name, (const char *)c->name); continue; }
        if (k->nc >= MAXC) { err(e, "%s: too many connectors", k->name); return; }
        connector *cn = &k->c[k->nc];
        memset(cn, 0, sizeof *cn);
        if (!attr(c, "name", cn->name, sizeof cn->name) || !cn->name[0]) err(e, "%s: connector without name", k->name);
        if (find_conn(k, cn->name)) err(e, "%s: duplicate connector %s", k->name, cn->name);
        int ok = 0;
        if (attr(c, "kind", cn->kind, sizeof cn->kind))
            for (int i = 0; kinds[i]; i++) ok |= !strcmp(cn->kind, kinds[i]);
        if (!ok) err(e, "%s.%s: kind \"%s\" is not an SSP 1.0 connector kind", k->name, cn->name, cn->kind);
        xmlNode *t = first_el(c);
        if (t && t->ns && !xmlStrcmp(t->ns->href, (const xmlChar *)NS_SSC)) {
            for (int i = 0; types[i]; i++)
                if (is(t, NS_SSC, types[i])) snprintf(cn->type, sizeof cn->type, "%s", types[i]);
            if (!cn->type[0]) err(e, "%s.%s: unknown type <%s>", k->name, cn->name, (const char *)t->name);
            attr(t, "unit", cn->unit, sizeof cn->unit);
            xmlNode *t2 = next_el(t->next);
            if (t2 && t2->ns && !xmlStrcmp(t2->ns->href, (const xmlChar *)NS_SSC))
                err(e, "%s.%s: more than one type", k->name, cn->name);
        } else {
            err(e, "%s.%s: no type (ssc:Real ...); the hosts we target need it", k->name, cn->name);
        }
        if (cn->unit[0]) {
            int known = 0;
            for (int i = 0; i < m->nunits; i++) known |= !strcmp(m->units[i], cn->unit);
            if (!known) err(e, "%s.%s: unit %s not defined in ssd:Units", k->name, cn->name, cn->unit);
        }
        k->nc++;
    }
}

/* ParameterBinding: inline ssv:ParameterSet whose parameters are parameter connectors. */
static void check_bindings(errs *e, xmlNode *pb, component *k)
{
    for (xmlNode *b = first_el(pb); b; b = next_el(b->next)) {
        if (!is(b, NS_SSD, "ParameterBinding")) { err(e, "%s: <%s> in ParameterBindings", k->name, (const char *)b->name); continue; }
        xmlNode *pv = first_el(b);
        if (!is(pv, NS_SSD, "ParameterValues")) { err(e, "%s: ParameterBinding without inline values", k->name); continue; }
        xmlNode *ps = first_el(pv);
        char v[64];
        if (!is(ps, NS_SSV, "ParameterSet") || !attr(ps, "version", v, sizeof v) || strncmp(v, "1.", 2) ||
            !attr(ps, "name", v, sizeof v)) {
            err(e, "%s: ParameterValues must hold an ssv:ParameterSet with version 1.x and a name", k->name);
            continue;
        }
        xmlNode *pars = first_el(ps);
        if (!is(pars, NS_SSV, "Parameters")) { err(e, "%s: ParameterSet without Parameters", k->name); continue; }
        for (xmlNode *p = first_el(pars); p; p = next_el(p->next)) {
            char name[64], val[64];
            if (!is(p, NS_SSV, "Parameter") || !attr(p, "name", name, sizeof name)) {
                err(e, "%s: malformed ssv:Parameter", k->name);
                continue;
            }
            xmlNode *t = first_el(p);
            connector *cn = find_conn(k, name);
            if (!cn || strcmp(cn->kind, "parameter")) err(e, "%s: parameter %s has no parameter connector", k->name, name);
            if (!t || !attr(t, "value", val, sizeof val)) { err(e, "%s.%s: no value", k->name, name); continue; }
            if (cn && strcmp((const char *)t->name, cn->type))
                err(e, "%s.%s: value type %s, connector type %s", k->name, name, (const char *)t->name, cn->type);
            double d;
            if ((is(t, NS_SSV, "Real") || is(t, NS_SSV, "Integer")) && parse_double(val, &d))
                err(e, "%s.%s: value \"%s\" is not a number", k->name, name, val);
        }
    }
}

static void check_osp(errs *e, xmlNode *annotations, const char *type, const char *outer,
                      const char *inner, const char *attrname, double *step)
{
    for (xmlNode *a = first_el(annotations); a; a = next_el(a->next)) {
        char t[128], v[64];
        if (!attr(a, "type", t, sizeof t) || strcmp(t, type)) continue;
        xmlNode *o = first_el(a);
        if (!is(o, NS_OSP, outer)) { err(e, "%s annotation: expected osp:%s", type, outer); return; }
        xmlNode *i = first_el(o);
        if (!is(i, NS_OSP, inner)) { err(e, "%s annotation: expected osp:%s", type, inner); return; }
        if (parse_double(attr(i, attrname, v, sizeof v), step) || !(*step > 0))
            err(e, "osp:%s: %s must be a positive number", inner, attrname);
        return;
    }
    err(e, "no %s annotation with osp:%s", type, outer);
}

/* The whole structural check of an SSD document; fills m. */
static void check_ssd(errs *e, xmlDoc *doc, ssd_model *m)
{
    memset(m, 0, sizeof *m);
    m->base_step = m->old_step = NAN;
    xmlNode *root = xmlDocGetRootElement(doc);
    char v[256];
    if (!is(root, NS_SSD, "SystemStructureDescription")) { err(e, "root is not ssd:SystemStructureDescription"); return; }
    if (!attr(root, "version", v, sizeof v) || strncmp(v, "1.", 2) || !v[2] || v[2] < '0' || v[2] > '9')
        err(e, "version must match 1[.][0-9]+ (is %s)", attr(root, "version", v, sizeof v) ? v : "missing");
    if (!attr(root, "name", v, sizeof v)) err(e, "root without name");
    static const char *const top[] = {"System", "Enumerations", "Units", "DefaultExperiment", "Annotations", NULL};
    check_sequence(e, root, NS_SSD, top, "SystemStructureDescription");
    xmlNode *sys = NULL, *units = NULL, *dx = NULL;
    for (xmlNode *c = first_el(root); c; c = next_el(c->next)) {
        if (is(c, NS_SSD, "System")) sys = c;
        if (is(c, NS_SSD, "Units")) units = c;
        if (is(c, NS_SSD, "DefaultExperiment")) dx = c;
    }
    if (!sys) { err(e, "no System"); return; }
    for (xmlNode *u = first_el(units); u; u = next_el(u->next)) {
        xmlNode *b = first_el(u);
        if (!is(u, NS_SSC, "Unit") || !attr(u, "name", v, sizeof v) || !is(b, NS_SSC, "BaseUnit")) {
            err(e, "Units: each entry must be ssc:Unit with a name and an ssc:BaseUnit");
            continue;
        }
        if (m->nunits < 16 && strlen(v) < sizeof m->units[0])
            memcpy(m->units[m->nunits++], v, strlen(v) + 1);
        else
            err(e, "Units: too many or too long unit names");
    }
    /* system */
    if (!attr(sys, "name", v, sizeof v) || !v[0]) err(e, "System without name");
    static const char *const sseq[] = {"Connectors", "ElementGeometry", "ParameterBindings", "Elements",
                                       "Connections", "SignalDictionaries", "SystemGeometry",
                                       "GraphicalElements", "Annotations", NULL};
    check_sequence(e, sys, NS_SSD, sseq, "System");
    xmlNode *elements = NULL, *connections = NULL, *sys_ann = NULL;
    for (xmlNode *c = first_el(sys); c; c = next_el(c->next)) {
        if (is(c, NS_SSD, "Elements")) elements = c;
        if (is(c, NS_SSD, "Connections")) connections = c;
        if (is(c, NS_SSD, "Annotations")) sys_ann = c;
        if (is(c, NS_SSD, "Connectors")) err(e, "System connectors: connections must be between two components");
    }
    if (sys_ann) {
        check_annotations(e, sys_ann, "System");
        check_osp(e, sys_ann, "org.open-simulation-platform", "SimulationInformation", "FixedStepMaster",
                  "stepSize", &m->old_step);
    }
    for (xmlNode *c = first_el(elements); c; c = next_el(c->next)) {
        if (!is(c, NS_SSD, "Component")) { err(e, "Elements: <%s> (only components expected)", (const char *)c->name); continue; }
        if (m->ncomp >= 4) { err(e, "too many components"); break; }
        component *k = &m->comp[m->ncomp];
        memset(k, 0, sizeof *k);
        if (!attr(c, "name", k->name, sizeof k->name) || !k->name[0]) err(e, "component without name");
        if (find_comp(m, k->name)) err(e, "duplicate component %s", k->name);
        if (!attr(c, "source", k->source, sizeof k->source) || !k->source[0]) err(e, "%s: no source", k->name);
        if (attr(c, "type", v, sizeof v) && strcmp(v, "application/x-fmu-sharedlibrary"))
            err(e, "%s: type %s is not an FMU", k->name, v);
        if (attr(c, "implementation", v, sizeof v) && strcmp(v, "any") && strcmp(v, "CoSimulation") &&
            strcmp(v, "ModelExchange"))
            err(e, "%s: implementation %s", k->name, v);
        static const char *const cseq[] = {"Connectors", "ElementGeometry", "ParameterBindings", "Annotations", NULL};
        check_sequence(e, c, NS_SSD, cseq, k->name);
        m->ncomp++;
        for (xmlNode *x = first_el(c); x; x = next_el(x->next)) {
            if (is(x, NS_SSD, "Connectors")) check_connectors(e, x, k, m);
            if (is(x, NS_SSD, "ParameterBindings")) check_bindings(e, x, k);
            if (is(x, NS_SSD, "Annotations")) check_annotations(e, x, k->name);
        }
    }
    if (m->ncomp != 2) err(e, "expected 2 components, found %d", m->ncomp);
    int nconn = 0;
    for (xmlNode *c = first_el(connections); c; c = next_el(c->next)) {
        char se[64], sc[64], ee[64], ec[64];
        if (!is(c, NS_SSD, "Connection")) { err(e, "Connections: <%s>", (const char *)c->name); continue; }
        nconn++;
        if (!attr(c, "startElement", se, sizeof se) || !attr(c, "endElement", ee, sizeof ee)) {
            err(e, "connection %d: both startElement and endElement are needed (libcosim)", nconn);
            continue;
        }
        if (!attr(c, "startConnector", sc, sizeof sc) || !attr(c, "endConnector", ec, sizeof ec)) {
            err(e, "connection %d: startConnector and endConnector are required", nconn);
            continue;
        }
        component *a = find_comp(m, se), *b = find_comp(m, ee);
        if (!a || !b) { err(e, "connection %s.%s -> %s.%s: no such component", se, sc, ee, ec); continue; }
        if (a == b) err(e, "connection %s.%s -> %s.%s: within one component", se, sc, ee, ec);
        connector *x = find_conn(a, sc), *y = find_conn(b, ec);
        if (!x || !y) { err(e, "connection %s.%s -> %s.%s: no such connector", se, sc, ee, ec); continue; }
        if (strcmp(x->kind, "output") && strcmp(x->kind, "calculatedParameter"))
            err(e, "connection %s.%s -> %s.%s: starts at a %s", se, sc, ee, ec, x->kind);
        if (strcmp(y->kind, "input"))
            err(e, "connection %s.%s -> %s.%s: ends at a %s", se, sc, ee, ec, y->kind);
        if (strcmp(x->type, y->type) || strcmp(x->unit, y->unit))
            err(e, "connection %s.%s -> %s.%s: types %s[%s] and %s[%s] differ", se, sc, ee, ec,
                x->type, x->unit, y->type, y->unit);
        if (y->connected) err(e, "input %s.%s connected twice", ee, ec);
        x->connected = y->connected = 1;
    }
    for (int i = 0; i < m->ncomp; i++)
        for (int j = 0; j < m->comp[i].nc; j++) {
            const connector *cn = &m->comp[i].c[j];
            if ((!strcmp(cn->kind, "input") || !strcmp(cn->kind, "output")) && !cn->connected)
                err(e, "connector %s.%s is not connected (FMPy needs every input connected)",
                    m->comp[i].name, cn->name);
        }
    if (!dx) { err(e, "no DefaultExperiment"); return; }
    if (parse_double(attr(dx, "startTime", v, sizeof v), &m->start) ||
        parse_double(attr(dx, "stopTime", v, sizeof v), &m->stop) || !(m->stop > m->start))
        err(e, "DefaultExperiment needs startTime < stopTime");
    static const char *const dseq[] = {"Annotations", NULL};
    check_sequence(e, dx, NS_SSD, dseq, "DefaultExperiment");
    xmlNode *da = first_el(dx);
    if (!is(da, NS_SSD, "Annotations")) { err(e, "DefaultExperiment has no OSP annotation"); return; }
    check_annotations(e, da, "DefaultExperiment");
    check_osp(e, da, "com.opensimulationplatform", "Algorithm", "FixedStepAlgorithm", "baseStepSize",
              &m->base_step);
}

/* ---- cross check with a modelDescription ---------------------------------------------- */
static void check_against_md(errs *e, const component *k, const char *md_path)
{
    xmlDoc *doc = xmlReadFile(md_path, NULL, XML_PARSE_NONET);
    if (!doc) { err(e, "%s: cannot read %s", k->name, md_path); return; }
    xmlNode *root = xmlDocGetRootElement(doc), *mv = NULL;
    for (xmlNode *c = root ? root->children : NULL; c; c = c->next)
        if (c->type == XML_ELEMENT_NODE && !xmlStrcmp(c->name, (const xmlChar *)"ModelVariables")) mv = c;
    for (int i = 0; i < k->nc; i++) {
        const connector *cn = &k->c[i];
        int found = 0;
        for (xmlNode *sv = mv ? mv->children : NULL; sv; sv = sv->next) {
            char name[128], caus[32] = "local", unit[64] = "";
            if (sv->type != XML_ELEMENT_NODE || !attr(sv, "name", name, sizeof name) || strcmp(name, cn->name))
                continue;
            found = 1;
            attr(sv, "causality", caus, sizeof caus);
            xmlNode *t = first_el(sv);
            if (strcmp(caus, cn->kind)) err(e, "%s.%s: connector kind %s, FMU causality %s", k->name, cn->name, cn->kind, caus);
            if (!t || strcmp((const char *)t->name, cn->type))
                err(e, "%s.%s: connector type %s, FMU type %s", k->name, cn->name, cn->type, t ? (const char *)t->name : "?");
            else if (attr(t, "unit", unit, sizeof unit), strcmp(unit, cn->unit))
                err(e, "%s.%s: connector unit \"%s\", FMU unit \"%s\"", k->name, cn->name, cn->unit, unit);
        }
        if (!found) err(e, "%s.%s: no such variable in %s", k->name, cn->name, md_path);
    }
    xmlFreeDoc(doc);
}

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) != 0) { fclose(f); return NULL; }
    long n = ftell(f);
    rewind(f);
    char *b = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) { free(b); b = NULL; }
    fclose(f);
    if (b) { b[n] = '\0'; *len = (size_t)n; }
    return b;
}

/* text with the first (all = 0) or every (all = 1) occurrence of from replaced by to */
static char *replace(const char *text, const char *from, const char *to, int all, int *count)
{
    size_t lf = strlen(from), lt = strlen(to), cap = strlen(text) + 1;
    *count = 0;
    for (const char *p = strstr(text, from); p; p = all ? strstr(p + lf, from) : NULL)
        cap += lt, ++*count;
    char *t = malloc(cap), *w = t;
    const char *r = text;
    for (int k = 0; k < *count; k++) {
        const char *p = strstr(r, from);
        memcpy(w, r, (size_t)(p - r));
        w += p - r;
        memcpy(w, to, lt);
        w += lt;
        r = p + lf;
    }
    strcpy(w, r);
    return t;
}

/* Checks a modified copy of the text: the checker must report an error. */
static void must_fail_n(const char *text, const char *from, const char *to, int all, const char *what)
{
    int count;
    char *t = replace(text, from, to, all, &count);
    CHECK(count > 0, "mutation '%s': pattern not found", what);
    xmlDoc *doc = xmlReadMemory(t, (int)strlen(t), "mutant.ssd", NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    errs e = {0, ""};
    ssd_model m;
    if (doc) {
        check_ssd(&e, doc, &m);
        for (int i = 0; i < m.ncomp && e.n == 0; i++)
            check_against_md(&e, &m.comp[i], !strcmp(m.comp[i].name, "autopilot")
                             ? AUV_BINARY_DIR "/fmu/Autopilot/modelDescription.xml"
                             : AUV_BINARY_DIR "/fmu/REMUS100/modelDescription.xml");
        xmlFreeDoc(doc);
    } else {
        e.n = 1;
        snprintf(e.first, sizeof e.first, "not well-formed");
    }
    CHECK(e.n > 0, "mutation '%s' not detected", what);
    printf("  mutation %-38s -> %s\n", what, e.n ? e.first : "(accepted!)");
    free(t);
}

static void must_fail(const char *text, const char *from, const char *to, const char *what)
{
    must_fail_n(text, from, to, 0, what);
}

static void test_ssd(void)
{
    size_t len = 0;
    char *text = read_all(SSD_PATH, &len);
    CHECK(text != NULL, "read %s", SSD_PATH);
    if (!text) return;
    xmlDoc *doc = xmlReadMemory(text, (int)len, SSD_PATH, NULL, XML_PARSE_NONET);
    CHECK(doc != NULL, "SystemStructure.ssd is well-formed XML");
    if (!doc) { free(text); return; }
    errs e = {0, ""};
    ssd_model m;
    check_ssd(&e, doc, &m);
    CHECK(e.n == 0, "SSD structure: %d error(s), first: %s", e.n, e.first);
    component *veh = find_comp(&m, "vehicle"), *ap = find_comp(&m, "autopilot");
    CHECK(veh && !strcmp(veh->source, "resources/REMUS100.fmu"), "vehicle source");
    CHECK(ap && !strcmp(ap->source, "resources/Autopilot.fmu"), "autopilot source");
    CHECK_NEAR(m.base_step, 0.05, 0, "libcosim base step");
    CHECK_NEAR(m.old_step, 0.05, 0, "cse-core step");
    int nconn = 0;
    for (int i = 0; veh && i < veh->nc; i++) nconn += veh->c[i].connected;
    CHECK(nconn == 11, "11 connected vehicle signals (%d)", nconn);
    if (veh) {
        errs e2 = {0, ""};
        check_against_md(&e2, veh, AUV_BINARY_DIR "/fmu/REMUS100/modelDescription.xml");
        CHECK(e2.n == 0, "vehicle connectors vs REMUS100 modelDescription: %s", e2.first);
    }
    if (ap) {
        errs e3 = {0, ""};
        check_against_md(&e3, ap, AUV_BINARY_DIR "/fmu/Autopilot/modelDescription.xml");
        CHECK(e3.n == 0, "autopilot connectors vs Autopilot modelDescription: %s", e3.first);
    }
    printf("SSD: %d components, %d + %d connectors, base step %g s, experiment %g..%g s\n", m.ncomp,
           veh ? veh->nc : 0, ap ? ap->nc : 0, m.base_step, m.start, m.stop);
    xmlFreeDoc(doc);

    /* the checker can fail */
    must_fail(text, "endConnector=\"theta\"", "endConnector=\"phi\"", "unknown end connector");
    must_fail(text, "startElement=\"vehicle\" startConnector=\"q\" endElement=\"autopilot\" endConnector=\"q\"",
              "startElement=\"autopilot\" startConnector=\"q\" endElement=\"vehicle\" endConnector=\"q\"",
              "connection from an input");
    must_fail(text, "<ssd:Connection startElement=\"autopilot\" startConnector=\"n\" endElement=\"vehicle\" endConnector=\"n\"/>",
              "", "vehicle input n left unconnected");
    must_fail(text, "endElement=\"autopilot\" endConnector=\"x\"", "endConnector=\"x\"", "connection to the system");
    must_fail(text, "name=\"autopilot\" source", "name=\"vehicle\" source", "duplicate component");
    must_fail(text, "baseStepSize=\"0.05\"", "baseStepSize=\"-1\"", "negative base step");
    must_fail(text, "<osp:FixedStepAlgorithm", "<osp:FixedStepAlgorithmX", "unknown OSP algorithm");
    must_fail(text, "<osp:Algorithm>", "<osp:Other/><osp:Algorithm>", "annotation with two children");
    must_fail(text, "kind=\"output\"><ssc:Real unit=\"m\"/>", "kind=\"out\"><ssc:Real unit=\"m\"/>", "bad connector kind");
    must_fail(text, "<ssd:Connector name=\"U\" kind=\"input\"><ssc:Real unit=\"m/s\"/>",
              "<ssd:Connector name=\"U\" kind=\"input\"><ssc:Integer/>", "type mismatch");
    must_fail(text, "<ssd:Connector name=\"q\" kind=\"output\"><ssc:Real unit=\"rad/s\"/>",
              "<ssd:Connector name=\"q\" kind=\"output\"><ssc:Real unit=\"deg/s\"/>", "undefined unit");
    must_fail(text, "name=\"trim_speed\"><ssv:Real", "name=\"trim_sped\"><ssv:Real", "parameter without connector");
    must_fail(text, "version=\"1.0\" name=\"REMUS100_autopilot\"", "version=\"2\" name=\"REMUS100_autopilot\"",
              "SSD version");
    must_fail(text, "source=\"resources/REMUS100.fmu\"", "", "component without source");
    must_fail_n(text, "<ssd:Connector name=\"speed_cmd\" kind=\"parameter\"><ssc:Real unit=\"m/s\"/>",
                "<ssd:Connector name=\"speed_cmd\" kind=\"parameter\"><ssc:Integer/>", 0,
                "type differs from the FMU (and value)");
    must_fail_n(text, "ssc:Real unit=\"m/s\"/></ssd:Connector>\n          <ssd:Connector name=\"q\"",
                "ssc:Integer/></ssd:Connector>\n          <ssd:Connector name=\"q\"", 1,
                "both ends Integer, FMU Real");
    must_fail_n(text, "\"r\"", "\"rr\"", 1, "connector not in the FMUs");
    must_fail_n(text, "\"x\" kind=\"output\"", "\"x\" kind=\"calculatedParameter\"", 0,
                "kind differs from the FMU");
    must_fail(text, "</ssd:DefaultExperiment>", "</ssd:DefaultExperiment><ssd:Units/>", "element order");
    must_fail(text, "stopTime=\"120\"", "stopTime=\"-1\"", "stop before start");
    must_fail(text, "</ssd:System>", "</ssd:Systen>", "not well-formed");
    free(text);
}

/* ---- the packed .ssp -------------------------------------------------------------------- */
static char *unzip_entry(unzFile z, const char *name, size_t *len)
{
    if (unzLocateFile(z, name, 1) != UNZ_OK) return NULL;
    unz_file_info info;
    if (unzGetCurrentFileInfo(z, &info, NULL, 0, NULL, 0, NULL, 0) != UNZ_OK) return NULL;
    if (unzOpenCurrentFile(z) != UNZ_OK) return NULL;
    char *b = malloc(info.uncompressed_size + 1);
    int n = b ? unzReadCurrentFile(z, b, (unsigned)info.uncompressed_size) : -1;
    int rc = unzCloseCurrentFile(z);
    if (n < 0 || (uLong)n != info.uncompressed_size || rc != UNZ_OK) { free(b); return NULL; }
    b[n] = '\0';
    *len = (size_t)n;
    return b;
}

static void test_ssp_archive(void)
{
    unzFile z = unzOpen(SSP_PATH);
    CHECK(z != NULL, "open %s", SSP_PATH);
    if (!z) return;
    unz_global_info gi;
    CHECK(unzGetGlobalInfo(z, &gi) == UNZ_OK && gi.number_entry == 3, "3 entries (%lu)", gi.number_entry);
    const char *names[3] = {"SystemStructure.ssd", "resources/REMUS100.fmu", "resources/Autopilot.fmu"};
    const char *files[3] = {SSD_PATH, AUV_BINARY_DIR "/fmu/REMUS100.fmu", AUV_BINARY_DIR "/fmu/Autopilot.fmu"};
    for (int i = 0; i < 3; i++) {
        size_t n = 0, m = 0;
        char *in = unzip_entry(z, names[i], &n), *ref = read_all(files[i], &m);
        CHECK(in != NULL, "%s in the .ssp", names[i]);
        CHECK(ref != NULL, "read %s", files[i]);
        CHECK(in && ref && n == m && memcmp(in, ref, n) == 0, "%s identical to %s", names[i], files[i]);
        free(in);
        free(ref);
    }
    CHECK(unzClose(z) == UNZ_OK, "close");
}

int main(void)
{
    LIBXML_TEST_VERSION
    test_ssd();
    test_ssp_archive();
    xmlCleanupParser();
    return tu_finish("test_autopilot_ssp");
}
