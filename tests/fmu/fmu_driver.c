/* FMU test driver: see fmu_driver.h. */
#include "fmu_driver.h"

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

static void copy_attr(xmlNode *n, const char *attr, char *dst, size_t len)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)attr);
    snprintf(dst, len, "%s", v ? (const char *)v : "");
    xmlFree(v);
}

static int read_unknowns(xmlNode *parent, fmud_unknown *u, size_t *n)
{
    *n = 0;
    for (xmlNode *k = parent->children; k; k = k->next) {
        if (k->type != XML_ELEMENT_NODE || strcmp((const char *)k->name, "Unknown") != 0)
            continue;
        if (*n >= FMUD_MAX_UNKNOWNS)
            return -1;
        char buf[32];
        copy_attr(k, "index", buf, sizeof buf);
        u[*n].index = atoi(buf);
        xmlChar *d = xmlGetProp(k, (const xmlChar *)"dependencies");
        u[*n].has_dependencies = d != NULL;
        snprintf(u[*n].dependencies, sizeof u[*n].dependencies, "%s", d ? (const char *)d : "");
        xmlFree(d);
        (*n)++;
    }
    return 0;
}

static int parse_md(fmud_fmu *f, char *err, size_t errlen)
{
    char path[2200];
    snprintf(path, sizeof path, "%s/modelDescription.xml", f->dir);
    xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
    if (!doc) {
        snprintf(err, errlen, "%s: not well-formed XML", path);
        return -1;
    }
    xmlNode *root = xmlDocGetRootElement(doc);
    copy_attr(root, "guid", f->guid, sizeof f->guid);
    char nev[32];
    copy_attr(root, "numberOfEventIndicators", nev, sizeof nev);
    f->n_event_indicators = atoi(nev);
    size_t cap = 0;
    for (xmlNode *n = root->children; n; n = n->next) {
        if (n->type != XML_ELEMENT_NODE)
            continue;
        if (strcmp((const char *)n->name, "CoSimulation") == 0)
            copy_attr(n, "modelIdentifier", f->id, sizeof f->id);
        if (strcmp((const char *)n->name, "ModelExchange") == 0)
            copy_attr(n, "modelIdentifier", f->me_id, sizeof f->me_id);
        if (strcmp((const char *)n->name, "ModelVariables") == 0) {
            for (xmlNode *v = n->children; v; v = v->next) {
                if (v->type != XML_ELEMENT_NODE)
                    continue;
                if (f->nvars == cap) {
                    cap = cap ? 2 * cap : 256;
                    f->vars = realloc(f->vars, cap * sizeof *f->vars);
                }
                fmud_var *x = &f->vars[f->nvars];
                memset(x, 0, sizeof *x);
                copy_attr(v, "name", x->name, sizeof x->name);
                char buf[64];
                copy_attr(v, "valueReference", buf, sizeof buf);
                x->vr = (unsigned)strtoul(buf, NULL, 10);
                copy_attr(v, "causality", x->causality, sizeof x->causality);
                copy_attr(v, "variability", x->variability, sizeof x->variability);
                copy_attr(v, "initial", x->initial, sizeof x->initial);
                if (!x->causality[0]) snprintf(x->causality, sizeof x->causality, "local");
                if (!x->variability[0]) snprintf(x->variability, sizeof x->variability, "continuous");
                for (xmlNode *t = v->children; t; t = t->next) {
                    if (t->type != XML_ELEMENT_NODE)
                        continue;
                    snprintf(x->type, sizeof x->type, "%s", (const char *)t->name);
                    char der[32];
                    copy_attr(t, "derivative", der, sizeof der);
                    x->derivative = atoi(der);
                    xmlChar *s = xmlGetProp(t, (const xmlChar *)"start");
                    if (s) {
                        x->has_start = 1;
                        snprintf(x->start_string, sizeof x->start_string, "%s", (const char *)s);
                        x->start = strcmp((const char *)s, "true") == 0 ? 1.0
                                   : strcmp((const char *)s, "false") == 0 ? 0.0
                                   : strtod((const char *)s, NULL);
                        xmlFree(s);
                    }
                }
                x->index = (int)++f->nvars;
            }
        }
        if (strcmp((const char *)n->name, "ModelStructure") == 0) {
            for (xmlNode *s = n->children; s; s = s->next) {
                if (s->type != XML_ELEMENT_NODE)
                    continue;
                if (strcmp((const char *)s->name, "Outputs") == 0 &&
                    read_unknowns(s, f->outputs, &f->noutputs))
                    goto bad;
                if (strcmp((const char *)s->name, "Derivatives") == 0 &&
                    read_unknowns(s, f->derivatives, &f->nderivatives))
                    goto bad;
                if (strcmp((const char *)s->name, "InitialUnknowns") == 0 &&
                    read_unknowns(s, f->initial_unknowns, &f->ninitial))
                    goto bad;
            }
        }
    }
    xmlFreeDoc(doc);
    if (!f->id[0] || !f->guid[0]) {
        snprintf(err, errlen, "%s: no modelIdentifier or guid", path);
        return -1;
    }
    return 0;
bad:
    xmlFreeDoc(doc);
    snprintf(err, errlen, "%s: too many Unknowns", path);
    return -1;
}

int fmud_open(fmud_fmu *f, const char *dir, char *err, size_t errlen)
{
    memset(f, 0, sizeof *f);
    snprintf(f->dir, sizeof f->dir, "%s", dir);
    snprintf(f->resource_uri, sizeof f->resource_uri, "file://%s/resources/", dir);
    f->outputs = calloc(FMUD_MAX_UNKNOWNS, sizeof *f->outputs);
    f->initial_unknowns = calloc(FMUD_MAX_UNKNOWNS, sizeof *f->initial_unknowns);
    f->derivatives = calloc(FMUD_MAX_UNKNOWNS, sizeof *f->derivatives);
    if (!f->outputs || !f->initial_unknowns || !f->derivatives) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (parse_md(f, err, errlen) != 0)
        return -1;
    char so[2400];
    snprintf(so, sizeof so, "%s/binaries/linux64/%s.so", dir, f->id);
    f->so = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!f->so) {
        snprintf(err, errlen, "dlopen %s: %s", so, dlerror());
        return -1;
    }
#define FMUD_FN(name)                                                                   \
    *(void **)(&f->name) = dlsym(f->so, "fmi2" #name);                                 \
    if (!f->name) {                                                                     \
        snprintf(err, errlen, "missing symbol fmi2" #name);                             \
        return -1;                                                                      \
    }
    FMUD_FN(GetTypesPlatform) FMUD_FN(GetVersion) FMUD_FN(SetDebugLogging)
    FMUD_FN(Instantiate) FMUD_FN(FreeInstance) FMUD_FN(SetupExperiment)
    FMUD_FN(EnterInitializationMode) FMUD_FN(ExitInitializationMode) FMUD_FN(Terminate)
    FMUD_FN(Reset) FMUD_FN(GetReal) FMUD_FN(GetInteger) FMUD_FN(GetBoolean) FMUD_FN(GetString)
    FMUD_FN(SetReal) FMUD_FN(SetInteger) FMUD_FN(SetBoolean) FMUD_FN(SetString)
    FMUD_FN(GetFMUstate) FMUD_FN(SetFMUstate) FMUD_FN(FreeFMUstate)
    FMUD_FN(SerializedFMUstateSize) FMUD_FN(SerializeFMUstate) FMUD_FN(DeSerializeFMUstate)
    FMUD_FN(GetDirectionalDerivative) FMUD_FN(SetRealInputDerivatives)
    FMUD_FN(GetRealOutputDerivatives) FMUD_FN(DoStep) FMUD_FN(CancelStep) FMUD_FN(GetStatus)
    FMUD_FN(GetRealStatus) FMUD_FN(GetIntegerStatus) FMUD_FN(GetBooleanStatus)
    FMUD_FN(GetStringStatus)
    FMUD_FN(EnterEventMode) FMUD_FN(NewDiscreteStates) FMUD_FN(EnterContinuousTimeMode)
    FMUD_FN(CompletedIntegratorStep) FMUD_FN(SetTime) FMUD_FN(SetContinuousStates)
    FMUD_FN(GetDerivatives) FMUD_FN(GetEventIndicators) FMUD_FN(GetContinuousStates)
    FMUD_FN(GetNominalsOfContinuousStates)
#undef FMUD_FN
    return 0;
}

void fmud_close(fmud_fmu *f)
{
    if (f->so)
        dlclose(f->so);
    free(f->vars);
    free(f->outputs);
    free(f->initial_unknowns);
    free(f->derivatives);
    memset(f, 0, sizeof *f);
}

int fmud3_open(fmud3_fmu *g, const char *dir, const char *id, char *err, size_t errlen)
{
    memset(g, 0, sizeof *g);
    char path[2400];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "cannot open %s", path);
        return -1;
    }
    static char md[1 << 20]; /* the tests load FMUs from one thread */
    size_t n = fread(md, 1, sizeof md - 1, f);
    fclose(f);
    md[n] = '\0';
    const char *t = strstr(md, "instantiationToken=\"");
    if (!strstr(md, "fmiVersion=\"3.0\"")) {
        snprintf(err, errlen, "%s: not an FMI 3.0 description", path);
        return -1;
    }
    if (!t || sscanf(t, "instantiationToken=\"%63[^\"]\"", g->token) != 1) {
        snprintf(err, errlen, "%s: no instantiationToken", path);
        return -1;
    }
    snprintf(g->resources, sizeof g->resources, "%s/resources/", dir);
    g->directional = strstr(md, "providesDirectionalDerivatives=\"true\"") != NULL;
    snprintf(path, sizeof path, "%s/binaries/x86_64-linux/%s.so", dir, id);
    g->so = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!g->so) {
        snprintf(err, errlen, "%s", dlerror());
        return -1;
    }
#define FMUD3_FN(name)                                                                      \
    *(void **)(&g->name) = dlsym(g->so, "fmi3" #name);                                     \
    if (!g->name) {                                                                         \
        snprintf(err, errlen, "%s does not export fmi3" #name, path);                      \
        fmud3_close(g);                                                                     \
        return -1;                                                                          \
    }
    FMI3_FUNCTIONS(FMUD3_FN)
#undef FMUD3_FN
    return 0;
}

void fmud3_close(fmud3_fmu *g)
{
    if (g->so)
        dlclose(g->so);
    memset(g, 0, sizeof *g);
}

const fmud_var *fmud_var_by_name(const fmud_fmu *f, const char *name)
{
    for (size_t i = 0; i < f->nvars; i++)
        if (strcmp(f->vars[i].name, name) == 0)
            return &f->vars[i];
    return NULL;
}

unsigned fmud_vr(const fmud_fmu *f, const char *name)
{
    const fmud_var *v = fmud_var_by_name(f, name);
    if (!v) {
        fprintf(stderr, "fmu_driver: no variable %s in %s\n", name, f->id);
        abort();
    }
    return v->vr;
}

void fmud_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                 fmi2String category, fmi2String message, ...)
{
    fmud_log *log = env;
    if (!log)
        return;
    if (!instanceName || !category || !message) {
        log->bad_args++;
        return;
    }
    char buf[4096];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    log->count++;
    if (status >= fmi2Error)
        log->errors++;
    if (log->echo)
        fprintf(stderr, "[%s %s %d] %s\n", instanceName, category, (int)status, buf);
    int n = snprintf(log->text + log->len, sizeof log->text - log->len, "[%s] %s\n", category, buf);
    if (n > 0 && log->len + (size_t)n < sizeof log->text)
        log->len += (size_t)n;
}

int fmud_log_has(const fmud_log *log, const char *needle)
{
    return strstr(log->text, needle) != NULL;
}

void fmud_log_clear(fmud_log *log)
{
    log->text[0] = '\0';
    log->len = 0;
    log->count = log->errors = log->bad_args = 0;
}

fmi2Component fmud_instantiate(const fmud_fmu *f, const char *name,
                               const fmi2CallbackFunctions *cb, int logging_on)
{
    return f->Instantiate(name, fmi2CoSimulation, f->guid, f->resource_uri, cb, fmi2False,
                          logging_on ? fmi2True : fmi2False);
}

double fmud_get(const fmud_fmu *f, fmi2Component c, const char *name)
{
    fmi2ValueReference vr = fmud_vr(f, name);
    double v = NAN;
    if (f->GetReal(c, &vr, 1, &v) != fmi2OK)
        return NAN;
    return v;
}

fmi2Status fmud_set(const fmud_fmu *f, fmi2Component c, const char *name, double value)
{
    fmi2ValueReference vr = fmud_vr(f, name);
    return f->SetReal(c, &vr, 1, &value);
}

fmi2Component fmud_start(const fmud_fmu *f, const char *name, const fmi2CallbackFunctions *cb,
                         double tol, const char *const *names, const double *values, size_t n)
{
    fmi2Component c = fmud_instantiate(f, name, cb, 0);
    if (!c)
        return NULL;
    int ok = f->SetupExperiment(c, tol > 0, tol, 0.0, fmi2False, 0.0) == fmi2OK;
    for (size_t i = 0; i < n && ok; i++)
        ok = fmud_set(f, c, names[i], values[i]) == fmi2OK;
    ok = ok && f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK;
    if (!ok) {
        f->FreeInstance(c);
        return NULL;
    }
    return c;
}
