/* Minimal FMI 2.0 host for the benchmark (see fmu_host.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include "fmu_host.h"

#include <dlfcn.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Copies attribute `name` of n into dst ("" when absent). */
static void attr(xmlNode *n, const char *name, char *dst, size_t len)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)name);
    snprintf(dst, len, "%s", v ? (const char *)v : "");
    xmlFree(v);
}

static int read_model_description(bh_fmu *f, const char *dir, char *err, size_t errlen)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_NOWARNING | XML_PARSE_NOERROR);
    if (!doc) {
        snprintf(err, errlen, "%s: cannot be parsed", path);
        return -1;
    }
    xmlNode *root = xmlDocGetRootElement(doc);
    int rc = -1;
    if (!root || strcmp((const char *)root->name, "fmiModelDescription") != 0) {
        snprintf(err, errlen, "%s: root element is not fmiModelDescription", path);
        goto done;
    }
    attr(root, "guid", f->guid, sizeof f->guid);
    for (xmlNode *n = root->children; n; n = n->next) {
        if (n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, "CoSimulation") == 0)
            attr(n, "modelIdentifier", f->id, sizeof f->id);
        if (n->type != XML_ELEMENT_NODE || strcmp((const char *)n->name, "ModelVariables") != 0)
            continue;
        for (xmlNode *v = n->children; v; v = v->next) {
            if (v->type != XML_ELEMENT_NODE || f->nvars >= BH_MAX_VARS)
                continue;
            char vr[32];
            bh_var *d = &f->vars[f->nvars];
            attr(v, "name", d->name, sizeof d->name);
            attr(v, "valueReference", vr, sizeof vr);
            d->vr = (fmi2ValueReference)strtoul(vr, NULL, 10);
            f->nvars++;
        }
    }
    if (!f->guid[0] || !f->id[0]) {
        snprintf(err, errlen, "%s: no guid or CoSimulation modelIdentifier", path);
        goto done;
    }
    rc = 0;
done:
    xmlFreeDoc(doc);
    return rc;
}

int bh_open(bh_fmu *f, const char *dir, char *err, size_t errlen)
{
    memset(f, 0, sizeof *f);
    f->vars = calloc(BH_MAX_VARS, sizeof *f->vars);
    if (!f->vars) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (read_model_description(f, dir, err, errlen) != 0) {
        bh_close(f);
        return -1;
    }
    char abs[PATH_MAX], so[PATH_MAX + 256];
    if (!realpath(dir, abs)) {
        snprintf(err, errlen, "%s: no such directory", dir);
        bh_close(f);
        return -1;
    }
    snprintf(f->resource_uri, sizeof f->resource_uri, "file://%s/resources", abs);
    snprintf(so, sizeof so, "%s/binaries/linux64/%s.so", abs, f->id);
    f->so = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!f->so) {
        snprintf(err, errlen, "dlopen %s: %s", so, dlerror());
        bh_close(f);
        return -1;
    }
    struct { const char *name; void **slot; } fns[] = {
        {"fmi2Instantiate", (void **)&f->Instantiate},
        {"fmi2FreeInstance", (void **)&f->FreeInstance},
        {"fmi2SetDebugLogging", (void **)&f->SetDebugLogging},
        {"fmi2SetupExperiment", (void **)&f->SetupExperiment},
        {"fmi2EnterInitializationMode", (void **)&f->EnterInitializationMode},
        {"fmi2ExitInitializationMode", (void **)&f->ExitInitializationMode},
        {"fmi2Terminate", (void **)&f->Terminate},
        {"fmi2GetReal", (void **)&f->GetReal},
        {"fmi2SetReal", (void **)&f->SetReal},
        {"fmi2DoStep", (void **)&f->DoStep},
        {"fmi2GetFMUstate", (void **)&f->GetFMUstate},
        {"fmi2SetFMUstate", (void **)&f->SetFMUstate},
        {"fmi2FreeFMUstate", (void **)&f->FreeFMUstate},
    };
    for (size_t i = 0; i < sizeof fns / sizeof fns[0]; i++) {
        *fns[i].slot = dlsym(f->so, fns[i].name);
        if (!*fns[i].slot) {
            snprintf(err, errlen, "%s: symbol %s missing", so, fns[i].name);
            bh_close(f);
            return -1;
        }
    }
    return 0;
}

void bh_close(bh_fmu *f)
{
    if (f->so)
        dlclose(f->so);
    free(f->vars);
    memset(f, 0, sizeof *f);
}

int bh_vr(const bh_fmu *f, const char *name, fmi2ValueReference *vr)
{
    for (size_t i = 0; i < f->nvars; i++)
        if (strcmp(f->vars[i].name, name) == 0) {
            *vr = f->vars[i].vr;
            return 0;
        }
    return -1;
}

void bh_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
               fmi2String category, fmi2String message, ...)
{
    bh_log *log = env;
    char buf[1024];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message ? message : "", ap);
    va_end(ap);
    if (!log)
        return;
    log->count++;
    if (status >= fmi2Error)
        log->errors++;
    if (status >= fmi2Warning || log->echo)
        fprintf(stderr, "[%s %s %d] %s\n", instanceName ? instanceName : "?",
                category ? category : "?", (int)status, buf);
    if (category && strcmp(category, "logSolver") == 0 && strncmp(buf, "terminated", 10) == 0)
        snprintf(log->solver_line, sizeof log->solver_line, "%s", buf);
}

void bh_parse_solver_line(const char *line, bh_solver_stats *s)
{
    s->steps = s->rhs = s->jac = s->errfails = s->convfails = s->restarts = -1;
    const char *p = line ? strchr(line, ':') : NULL;
    if (!p)
        return;
    long v[6];
    if (sscanf(p + 1, " %ld steps, %ld RHS evaluations, %ld Jacobians, %ld error test failures, "
               "%ld convergence failures, %ld restarts", &v[0], &v[1], &v[2], &v[3], &v[4],
               &v[5]) == 6) {
        s->steps = v[0]; s->rhs = v[1]; s->jac = v[2];
        s->errfails = v[3]; s->convfails = v[4]; s->restarts = v[5];
    }
}
