/* fmu.init_deps: the dependencies of every <InitialUnknown> (FMI 3.0) and every
 * <InitialUnknowns><Unknown> (FMI 2.0) of REMUS100, NPSAUV2 and Autopilot against what the
 * binary does. At each test point every known of Initialization Mode (every input and every
 * variable with initial="exact") is perturbed in turn, the instance initialized, and every
 * initial unknown read after fmi2/fmi3ExitInitializationMode (at each point unperturbed also
 * in Initialization Mode, where it must be the same): a change the description does not
 * declare fails, and so does a declared dependency that no perturbation at any point shows,
 * unless excuse() names its reason (the points are chosen so that each structural dependency
 * is active at one of them: see the point tables). Each FMU runs through its own FMI
 * version's entry points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include "fmi/fmi3_api.h"
#include "fmu_driver.h"
#include "testcheck.h"

/* ---- the declared structure, parsed the same way for both versions -------------------- */

typedef struct {
    size_t var;        /* index into fmud_fmu.vars of the unknown */
    size_t *deps;      /* indices into vars of the declared knowns */
    char *kinds;       /* 'd' dependent, 'c' constant, per dependency; NULL without the attribute */
    size_t ndeps;
    int has_deps;
} declared;

/* Index into f->vars of the variable with value reference vr (FMI 3.0: unique) or with
 * 1-based ScalarVariable index idx (FMI 2.0); (size_t)-1 if none. */
static size_t var_of(const fmud_fmu *f, int version, unsigned long key)
{
    if (version == 2)
        return key >= 1 && key <= f->nvars ? key - 1 : (size_t)-1;
    for (size_t i = 0; i < f->nvars; i++)
        if (f->vars[i].vr == key)
            return i;
    return (size_t)-1;
}

static char *prop(xmlNode *n, const char *name)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)name);
    char *s = v ? strdup((const char *)v) : NULL;
    xmlFree(v);
    return s;
}

/* One unknown element: its variable, dependencies and dependenciesKind. */
static int read_declared(const fmud_fmu *f, int version, xmlNode *k, declared *d)
{
    memset(d, 0, sizeof *d);
    char *key = prop(k, version == 2 ? "index" : "valueReference");
    char *deps = prop(k, "dependencies"), *kinds = prop(k, "dependenciesKind");
    d->var = key ? var_of(f, version, strtoul(key, NULL, 10)) : (size_t)-1;
    CHECK(d->var != (size_t)-1, "%s: an initial unknown names no variable (%s)", f->id,
          key ? key : "no key");
    d->has_deps = deps != NULL;
    d->deps = calloc(f->nvars + 1, sizeof *d->deps);
    if (kinds)
        d->kinds = calloc(f->nvars + 1, 1);
    size_t nk = 0;
    for (char *t = deps ? strtok(deps, " ") : NULL; t; t = strtok(NULL, " ")) {
        size_t j = var_of(f, version, strtoul(t, NULL, 10));
        CHECK(j != (size_t)-1, "%s: dependency %s names no variable", f->id, t);
        if (j != (size_t)-1 && d->ndeps < f->nvars)
            d->deps[d->ndeps++] = j;
    }
    for (char *t = kinds ? strtok(kinds, " ") : NULL; t; t = strtok(NULL, " ")) {
        CHECK(strcmp(t, "dependent") == 0 || strcmp(t, "constant") == 0,
              "%s: dependenciesKind %s is not allowed for an initial unknown", f->id, t);
        if (nk < f->nvars)
            d->kinds[nk] = t[0];
        nk++;
    }
    CHECK(!kinds || nk == d->ndeps, "%s: %zu dependenciesKind for %zu dependencies", f->id, nk,
          d->ndeps);
    free(key);
    free(deps);
    free(kinds);
    return d->var == (size_t)-1 ? -1 : 0;
}

/* The initial unknowns of the description in dir (either version). */
static declared *read_structure(const fmud_fmu *f, int version, const char *dir, size_t *n)
{
    char path[2300];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
    *n = 0;
    if (!doc) {
        CHECK(0, "%s: not well-formed", path);
        return NULL;
    }
    declared *u = calloc(f->nvars, sizeof *u);
    for (xmlNode *m = xmlDocGetRootElement(doc)->children; m; m = m->next) {
        if (m->type != XML_ELEMENT_NODE || strcmp((const char *)m->name, "ModelStructure"))
            continue;
        for (xmlNode *s = m->children; s; s = s->next) {
            if (s->type != XML_ELEMENT_NODE)
                continue;
            xmlNode *list = NULL;
            if (version == 3 && strcmp((const char *)s->name, "InitialUnknown") == 0) {
                if (*n < f->nvars && read_declared(f, version, s, &u[*n]) == 0)
                    (*n)++;
            } else if (version == 2 && strcmp((const char *)s->name, "InitialUnknowns") == 0) {
                list = s;
            }
            for (xmlNode *k = list ? list->children : NULL; k; k = k->next)
                if (k->type == XML_ELEMENT_NODE && *n < f->nvars &&
                    read_declared(f, version, k, &u[*n]) == 0)
                    (*n)++;
        }
    }
    xmlFreeDoc(doc);
    return u;
}

/* ---- one FMU through one version's entry points ----------------------------------------- */

typedef struct {
    int version;
    const fmud_fmu *f;     /* the 2.0 tree: variables, and the fmi2 functions */
    fmud3_fmu g;           /* the 3.0 tree (version 3) */
    void *c;               /* the instance, reused through Reset */
    fmud_log log;
} runner;

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                    fmi3String message)
{
    (void)env; (void)status; (void)category; (void)message;
}

/* A value a known is set to: a number (Real, Integer, Boolean) or a string. */
typedef struct {
    const fmud_var *v;
    double value;
    const char *text;
} setting;

static int set_one(runner *r, const setting *s)
{
    const unsigned vr = s->v->vr;
    const char *t = s->v->type;
    if (r->version == 2) {
        const fmud_fmu *f = r->f;
        if (!strcmp(t, "Real"))
            return f->SetReal(r->c, &vr, 1, &s->value) == fmi2OK ? 0 : -1;
        if (!strcmp(t, "Integer")) {
            const fmi2Integer i = (fmi2Integer)s->value;
            return f->SetInteger(r->c, &vr, 1, &i) == fmi2OK ? 0 : -1;
        }
        if (!strcmp(t, "Boolean")) {
            const fmi2Boolean b = s->value != 0.0;
            return f->SetBoolean(r->c, &vr, 1, &b) == fmi2OK ? 0 : -1;
        }
        return f->SetString(r->c, &vr, 1, &s->text) == fmi2OK ? 0 : -1;
    }
    const fmud3_fmu *g = &r->g;
    if (!strcmp(t, "Real"))
        return g->SetFloat64(r->c, &vr, 1, &s->value, 1) == fmi3OK ? 0 : -1;
    if (!strcmp(t, "Integer")) {
        const fmi3Int32 i = (fmi3Int32)s->value;
        return g->SetInt32(r->c, &vr, 1, &i, 1) == fmi3OK ? 0 : -1;
    }
    if (!strcmp(t, "Boolean")) {
        const fmi3Boolean b = s->value != 0.0;
        return g->SetBoolean(r->c, &vr, 1, &b, 1) == fmi3OK ? 0 : -1;
    }
    return g->SetString(r->c, &vr, 1, &s->text, 1) == fmi3OK ? 0 : -1;
}

static int get_one(runner *r, const fmud_var *v, double *out)
{
    const unsigned vr = v->vr;
    const char *t = v->type;
    if (r->version == 2) {
        const fmud_fmu *f = r->f;
        if (!strcmp(t, "Real"))
            return f->GetReal(r->c, &vr, 1, out) == fmi2OK ? 0 : -1;
        if (!strcmp(t, "Integer")) {
            fmi2Integer i;
            if (f->GetInteger(r->c, &vr, 1, &i) != fmi2OK)
                return -1;
            *out = i;
            return 0;
        }
        fmi2Boolean b;
        if (f->GetBoolean(r->c, &vr, 1, &b) != fmi2OK)
            return -1;
        *out = b != fmi2False;
        return 0;
    }
    const fmud3_fmu *g = &r->g;
    if (!strcmp(t, "Real"))
        return g->GetFloat64(r->c, &vr, 1, out, 1) == fmi3OK ? 0 : -1;
    if (!strcmp(t, "Integer")) {
        fmi3Int32 i;
        if (g->GetInt32(r->c, &vr, 1, &i, 1) != fmi3OK)
            return -1;
        *out = i;
        return 0;
    }
    fmi3Boolean b;
    if (g->GetBoolean(r->c, &vr, 1, &b, 1) != fmi3OK)
        return -1;
    *out = b;
    return 0;
}

/* Reset, the point's settings, the perturbation (NULL: none), initialization, then every
 * unknown into out. 0, or -1 when a call refuses (the perturbation is out of range). */
static int run(runner *r, const setting *pt, size_t npt, const setting *pert,
               const declared *u, size_t nu, double *out)
{
    const fmud_fmu *f = r->f;
    int ok;
    if (r->version == 2) {
        ok = f->Reset(r->c) == fmi2OK &&
             f->SetupExperiment(r->c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK;
    } else {
        ok = r->g.Reset(r->c) == fmi3OK;
    }
    for (size_t i = 0; i < npt && ok; i++)
        ok = set_one(r, &pt[i]) == 0;
    CHECK(ok, "%s FMI %d: the test point is refused", f->id, r->version);
    if (ok && pert)
        ok = set_one(r, pert) == 0;
    if (ok)
        ok = r->version == 2 ? f->EnterInitializationMode(r->c) == fmi2OK
                             : r->g.EnterInitializationMode(r->c, fmi3False, 0.0, 0.0, fmi3False,
                                                            0.0) == fmi3OK;
    /* without a perturbation, the values in Initialization Mode too: the same as after it */
    double *in_init = !pert && ok ? calloc(nu, sizeof *in_init) : NULL;
    for (size_t k = 0; k < nu && ok && in_init; k++)
        ok = get_one(r, &f->vars[u[k].var], &in_init[k]) == 0;
    if (ok)
        ok = r->version == 2 ? f->ExitInitializationMode(r->c) == fmi2OK
                             : r->g.ExitInitializationMode(r->c) == fmi3OK;
    for (size_t k = 0; k < nu && ok; k++)
        ok = get_one(r, &f->vars[u[k].var], &out[k]) == 0;
    for (size_t k = 0; k < nu && ok && in_init; k++)
        CHECK(memcmp(&in_init[k], &out[k], sizeof out[k]) == 0,
              "%s FMI %d: %s is %.17g in Initialization Mode, %.17g after it", f->id,
              r->version, f->vars[u[k].var].name, in_init[k], out[k]);
    free(in_init);
    if (!ok && r->version == 2) {
        f->FreeInstance(r->c);
        fmi2CallbackFunctions cb = FMUD_CALLBACKS(&r->log);
        r->c = fmud_instantiate(f, "deps", &cb, 0);
    } else if (!ok) {
        r->g.FreeInstance(r->c);
        r->c = r->g.InstantiateCoSimulation("deps", r->g.token, r->g.resources, fmi3False,
                                            fmi3False, fmi3False, fmi3False, NULL, 0, NULL,
                                            logger3, NULL);
    }
    return ok ? 0 : -1;
}

/* ---- the test points ---------------------------------------------------------------------
 * Names and values set before each perturbation (rel: the value is start * (1 + value), for
 * coefficients whose start differs between sets). A name the FMU does not have (a
 * coefficient of another set) is skipped. */
typedef struct {
    const char *name;
    double value;
    int rel;
    const char *text; /* a String's value */
} named;

typedef struct {
    const char *what;
    named set[40];
} point;
/* Entries of a point: a value, a value relative to the start, a String's value, the end. */
#define N(name, value) {name, value, 0, NULL}
#define R(name, value) {name, value, 1, NULL}
#define T(name, text) {name, 0, 0, text}
#define END {NULL, 0, 0, NULL}

/* The vehicle, so that each structural dependency is active at one point at least:
 * - at rest (the defaults);
 * - moving deep with every family on, in waves, actuators with dynamics and a rudder
 *   command near its limit (each force sees every coefficient of its family; fin_max clamps
 *   under a perturbation);
 * - nose up beyond 90 deg (phi and psi come back turned by 180 deg, not so after a
 *   perturbation of theta0 below 90 deg or a trim; phi0 and psi0 off 0, so that the angles
 *   returned are not at the +-180 deg cut, where round-off picks the sign);
 * - at the surface, in waves (the hull against the surface: submerged_fraction, draft);
 * - trimmed near the surface with ideal actuators and fins the host set away from the trim
 *   (the actuator state is the trim's, the output the command: fin_time_constant and
 *   fin_rate_limit decide which one delta_*_actual shows; p0, q0, r0 set but replaced by the
 *   trim's zeros);
 * - trimmed heavy, with the CG and CB off the centreline, near the surface in waves, nose
 *   up beyond 90 deg (without the trim), every family on, fin commands beyond fin_max (the
 *   trim then has sideslip, roll, pitch and heave velocity: every steady term is at work;
 *   the actuators move from the trim towards the clamped commands);
 * - another coefficient set, moving (its fins and terms bring in what the packaged set has
 *   not: each FMU's alternative set, in fmu_case).
 * NPSAUV2's block hull (every station the same) hides its station positions: every other
 * station is made narrower at the moving and the heavy trimmed points (HULL_TAPER). */
#define HULL_TAPER                                                                          \
    R("station_02_h", -0.1), R("station_04_h", -0.1), R("station_04_b", -0.2),               \
        R("station_06_h", -0.05), R("station_08_h", -0.1), R("station_10_h", -0.2)
static const point vehicle_points[] = {
    {"defaults", {END}},
    {"moving deep, every family on",
     {N("u0", 1.5), N("v0", 0.1), N("w0", 0.05), N("p0", 0.02), N("q0", 0.03), N("r0", 0.04),
      N("phi0", 0.1), N("theta0", 0.2), N("psi0", 0.3), N("delta_r", 0.39), N("delta_s", -0.3),
      N("delta_b", 0.3), N("n", 20), N("current_north", 0.2), N("current_east", 0.1),
      N("current_down", 0.05), N("fin_time_constant", 0.1), N("fin_rate_limit", 0.5),
      N("enable_crossflow", 1), N("enable_waves", 1), N("wave_Tp", 12), N("z0", 6.0),
      N("wave_spreading", 2), N("xb", 0.002), N("xB", 0.002), N("zb", 0.002), N("zB", 0.002),
      N("water_depth", 60), HULL_TAPER, END}},
    {"nose up",
     {N("theta0", 1.6), N("phi0", 0.3), N("psi0", 0.4), N("z0", 10.0), N("u0", 0.5), END}},
    {"at the surface, in low waves",
     {N("z0", 0.0), N("enable_waves", 1), N("wave_Hs", 0.05), N("wave_Tp", 3.0),
      N("wave_direction", 0.5), N("u0", 1.0), N("phi0", 0.3), N("theta0", 0.05), N("psi0", 0.4),
      N("enable_crossflow", 1), N("wave_mode", 1), END}},
    {"trimmed, ideal actuators, fins set",
     {N("trim_speed", 1.5), N("fin_time_constant", 0), N("fin_rate_limit", 0), N("z0", 0.05),
      N("u0", 1.0), N("w0", 0.05), N("theta0", 0.1), N("phi0", 0.05), N("delta_r", 0.05),
      N("delta_s", -0.05), N("delta_b", 0.05), N("r0", 0.05), N("p0", 0.02), N("q0", 0.03), END}},
    {"trimmed heavy, CG and CB off the centreline, in waves, fins set",
     {N("trim_speed", 1.5), N("fin_time_constant", 0.1), N("enable_crossflow", 1),
      N("enable_waves", 1), N("psi0", 0.5), N("theta0", 1.6), N("phi0", 0.3), N("z0", 0.2),
      N("wave_Tp", 12), R("W", 0.01), N("yg", 0.002), N("yG", 0.002), N("xb", 0.002),
      N("xB", 0.002), N("zb", 0.002), N("zB", 0.002), N("current_north", 0.2),
      N("current_east", 0.1),
      N("delta_r", 0.39), N("delta_s", -0.3), N("delta_b", 0.3), HULL_TAPER, END}},
    {"another set, moving",
     {T("coefficient_file", "@alt"), N("u0", 1.2), N("v0", 0.1), N("w0", 0.05), N("p0", 0.05),
      N("q0", 0.03), N("r0", 0.04), N("delta_r", 0.1), N("delta_s", 0.05), N("delta_b", 0.05),
      N("n", 15), N("z0", 6.0), N("enable_crossflow", 1), END}},
};

/* The autopilot: the defaults; waypoint mode with a heading beyond pi (wrapped only outside
 * waypoint mode), a depth setpoint other than the first waypoint's and trim values beyond
 * the limits (the limits clamp); a speed command below n_min's share; waypoint mode with
 * the packaged waypoint file (its first depth, already in Initialization Mode). */
static const point autopilot_points[] = {
    {"defaults", {END}},
    {"waypoints, clamped trims",
     {N("mode", 1), N("depth_cmd", 5.0), N("heading_cmd", 4.0), N("delta_r_trim", 0.5),
      N("delta_s_trim", 0.5), N("theta_trim", 0.5), N("speed_cmd", 2.0), END}},
    {"slow",
     {N("speed_cmd", 0.1), N("n_min", 5), N("heading_cmd", -4.0), END}},
    {"waypoints from the file",
     {N("mode", 1), N("depth_cmd", 5.0), T("waypoint_file", "@alt"), END}},
};

/* ---- the check ---------------------------------------------------------------------------- */

/* 1 when the known's perturbation moved the unknown beyond round-off and the trim's
 * convergence tolerance. */
static int moved(double base, double value)
{
    if (isnan(base) || isnan(value))
        return isnan(base) != isnan(value);
    return fabs(value - base) > 1e-9 * fmax(1.0, fabs(base));
}

/* The perturbed values tried for known v at the value it has at the point. */
static size_t perturbations(const fmud_var *v, double at, const char *alt_text, setting *out)
{
    size_t n = 0;
    if (!strcmp(v->type, "String")) {
        if (alt_text)
            out[n++] = (setting){v, 0.0, alt_text};
        return n;
    }
    if (!strcmp(v->type, "Boolean")) {
        out[n++] = (setting){v, at != 0.0 ? 0.0 : 1.0, NULL};
        return n;
    }
    if (!strcmp(v->type, "Integer")) {
        out[n++] = (setting){v, at + 1, NULL};
        out[n++] = (setting){v, at - 1, NULL};
        if (at + 2 <= 4)
            out[n++] = (setting){v, at + 2, NULL};
        return n;
    }
    /* small, moderate (piecewise constant dependencies: a station across a Gauss point),
       large both ways (limits that clamp), to zero (trim_speed: no trim); a coefficient of
       the set only the first three (the range checks refuse most of the others) */
    const double s = fabs(at) > 0.05 ? fabs(at) : 0.05;
    static const double rel[] = {1e-4, 0.05, -0.3, 0.3, -1.0};
    const size_t nrel = v->vr >= 100000u ? 3 : sizeof rel / sizeof rel[0];
    for (size_t k = 0; k < nrel; k++)
        out[n++] = (setting){v, at + rel[k] * s, NULL};
    return n;
}

static int is_known(const fmud_var *v)
{
    return !strcmp(v->causality, "input") || !strcmp(v->initial, "exact");
}

/* The value the known has at the point (set there, else its start). */
static double value_at(const fmud_var *v, const point *p)
{
    for (size_t i = 0; p->set[i].name; i++)
        if (!strcmp(p->set[i].name, v->name))
            return p->set[i].rel ? v->start * (1.0 + p->set[i].value) : p->set[i].value;
    return v->has_start ? v->start : 0.0;
}

/* Why a declared dependency of unknown u on known k may stay unobserved at every point, or
 * NULL (then it fails). trim_refused: a perturbation of k was refused at a trimmed point. */
static const char *excuse(const char *u, const fmud_var *k, int trim_refused)
{
    /* the rules group the coefficients by what they feed (the trim, a family's forces, the
       mass matrix: coeffset_entry_usage), not by degree of freedom or by the values of the
       others: a coefficient may have no effect on an unknown of its group at every point of
       a shipped set (the stern-plane trim does not see the yaw damping of a vehicle
       symmetric to its vertical plane) */
    if (k->vr >= 100000u)
        return "a coefficient of a group of the unknown, without effect at these points";
    /* another set (its channels, terms, hull, masses) changes what the other set has */
    if (!strcmp(k->name, "coefficient_file"))
        return "another set, where it differs from the shipped alternative";
    if (!strcmp(u, "trim_residual"))
        return "the trim's leftover acceleration, below the observation threshold";
    /* the wet fraction of a hull of revolution (REMUS 100's Myring hull, NPS AUV II's
       stations of equal height and breadth) does not change with roll */
    if (!strcmp(u, "submerged_fraction") && !strcmp(k->name, "phi0"))
        return "roll, for a hull of revolution";
    /* switched off, a family a shipped set needs for a steady run leaves none at a trimmed
       point (where it would act: the others trim the same without it) */
    if (!strcmp(k->type, "Boolean") && trim_refused)
        return "a switch of a family the trim needs: no steady run without it";
    /* the force families of the term table share the Output dependencies' rule
       (family_deps in fmu_vars.c): a set loaded through coefficient_file may bring terms in
       any factor, fin angle or propeller speed */
    const size_t n = strlen(u);
    if (u[0] == 'F' && n > 3 && u[2] == '_' &&
        (!strcmp(u + 3, "damping") || !strcmp(u + 3, "propulsion") || !strcmp(u + 3, "fins")))
        return "a factor another set's terms may have";
    /* a fin channel the trim leaves at 0: only another set trims it */
    if (!strcmp(k->name, "trim_speed") && !strncmp(u, "trim_delta_", 11))
        return "a channel the shipped set's trim does not set";
    return NULL;
}

/* 1 when unknowns a and b share one dependency list: the same force family's components
 * F<dof>_<family>, or two of the accelerations der(u) ... der(r). */
static int same_group(const char *a, const char *b)
{
    static const char *const acc[] = {"der(u)", "der(v)", "der(w)", "der(p)", "der(q)", "der(r)"};
    int ia = 0, ib = 0;
    for (int k = 0; k < 6; k++) {
        ia |= !strcmp(a, acc[k]);
        ib |= !strcmp(b, acc[k]);
    }
    if (ia || ib)
        return ia && ib;
    if (a[0] == 'F' && b[0] == 'F' && a[1] && a[2] == '_' && b[1] && b[2] == '_')
        return strcmp(a + 3, b + 3) == 0;
    return strcmp(a, b) == 0;
}

typedef struct {
    const char *id;
    const point *points;
    size_t npoints;
    const char *alt_text[2];  /* the other value of each String parameter, by name */
    const char *alt_name[2];
} fmu_case;

static void check_fmu(const fmu_case *fc, int version)
{
    char dir2[2048], dir3[2048], err[512];
    snprintf(dir2, sizeof dir2, "%s/%s", AUV_FMU_ROOT, fc->id);
    snprintf(dir3, sizeof dir3, "%s/%s-fmi3", AUV_FMU_ROOT, fc->id);
    fmud_fmu f;
    if (fmud_open(&f, dir2, err, sizeof err) != 0) {
        CHECK(0, "%s: %s", fc->id, err);
        return;
    }
    runner r;
    memset(&r, 0, sizeof r);
    r.version = version;
    r.f = &f;
    if (version == 3 && fmud3_open(&r.g, dir3, f.id, err, sizeof err) != 0) {
        CHECK(0, "%s: cannot load the FMI 3.0 binary: %s", fc->id, err);
        fmud_close(&f);
        return;
    }
    size_t nu = 0;
    declared *u = read_structure(&f, version, version == 2 ? dir2 : dir3, &nu);
    CHECK(nu > 0, "%s FMI %d: no initial unknowns", fc->id, version);
    if (version == 2) {
        fmi2CallbackFunctions cb = FMUD_CALLBACKS(&r.log);
        r.c = fmud_instantiate(&f, "deps", &cb, 0);
    } else {
        r.c = r.g.InstantiateCoSimulation("deps", r.g.token, r.g.resources, fmi3False, fmi3False,
                                          fmi3False, fmi3False, NULL, 0, NULL, logger3, NULL);
    }
    CHECK(r.c != NULL, "%s FMI %d: instantiation failed", fc->id, version);
    /* observed[k * nvars + j]: a perturbation of known j moved unknown k */
    char *observed = calloc(nu * f.nvars, 1), *accepted = calloc(f.nvars, 1);
    /* trim_refused[j]: a perturbation of known j was refused at a trimmed point */
    char *trim_refused = calloc(f.nvars, 1);
    double *base = calloc(nu, sizeof *base), *val = calloc(nu, sizeof *val);
    setting pt[40], pert[8];
    size_t runs = 0;
    /* AUV_TRACE_KNOWN=<name>: what each perturbation of that known does, at every point */
    const char *trace_name = getenv("AUV_TRACE_KNOWN");
    for (size_t p = 0; p < fc->npoints && r.c; p++) {
        size_t npt = 0;
        for (size_t i = 0; fc->points[p].set[i].name; i++) {
            const named *nm = &fc->points[p].set[i];
            const fmud_var *v = fmud_var_by_name(&f, nm->name);
            const char *text = nm->text && !strcmp(nm->text, "@alt") ? fc->alt_text[0] : nm->text;
            if (v)
                pt[npt++] = (setting){v, nm->rel ? v->start * (1.0 + nm->value) : nm->value,
                                      text};
        }
        const fmud_var *ts = fmud_var_by_name(&f, "trim_speed");
        const int trimmed = ts && value_at(ts, &fc->points[p]) > 0.0;
        if (run(&r, pt, npt, NULL, u, nu, base) != 0) {
            CHECK(0, "%s FMI %d: point \"%s\" does not initialize", fc->id, version,
                  fc->points[p].what);
            continue;
        }
        for (size_t j = 0; j < f.nvars && r.c; j++) {
            const fmud_var *v = &f.vars[j];
            if (!is_known(v))
                continue;
            const char *alt = NULL;
            for (int a = 0; a < 2; a++)
                if (fc->alt_name[a] && !strcmp(fc->alt_name[a], v->name))
                    alt = fc->alt_text[a];
            for (size_t i = 0; i < npt && alt; i++)
                if (pt[i].v == v && pt[i].text) /* the point set the other value: back */
                    alt = "";
            size_t np = perturbations(v, value_at(v, &fc->points[p]), alt, pert);
            const int trace = trace_name && !strcmp(trace_name, v->name);
            for (size_t q = 0; q < np && r.c; q++) {
                runs++;
                if (run(&r, pt, npt, &pert[q], u, nu, val) != 0) {
                    trim_refused[j] |= trimmed;
                    if (trace)
                        printf("  trace %s %s at \"%s\": %g refused\n", fc->id, v->name,
                               fc->points[p].what, pert[q].value);
                    continue; /* out of the known's range here */
                }
                accepted[j] = 1;
                if (trace)
                    printf("  trace %s %s at \"%s\": %g moves", fc->id, v->name, fc->points[p].what,
                           pert[q].value);
                for (size_t k = 0; k < nu; k++)
                    if (moved(base[k], val[k])) {
                        observed[k * f.nvars + j] = 1;
                        if (trace)
                            printf(" %s", f.vars[u[k].var].name);
                    }
                if (trace)
                    printf("\n");
            }
        }
    }
    /* compare with the declaration: every observed dependency declared; every declared one
       observed for the unknown, or for another of its group (the six components of a
       force family and the six accelerations share one list) */
    size_t undeclared = 0, unobserved = 0, npairs = 0, unsettable = 0, excused = 0;
    /* AUV_INIT_DEPS_LIST=1: every declared dependency not observed, with its reason */
    const int list = getenv("AUV_INIT_DEPS_LIST") != NULL;
    for (size_t j = 0; j < f.nvars; j++)
        if (is_known(&f.vars[j]) && !accepted[j]) {
            unsettable++;
            printf("  %s FMI %d: %s: every perturbation refused, its dependencies not "
                   "checked\n", fc->id, version, f.vars[j].name);
        }
    for (size_t k = 0; k < nu; k++) {
        const declared *d = &u[k];
        const char *uname = f.vars[d->var].name;
        char *decl = calloc(f.nvars, 1), *seen = calloc(f.nvars, 1);
        for (size_t m = 0; m < d->ndeps; m++) {
            decl[d->deps[m]] = 1;
            CHECK(is_known(&f.vars[d->deps[m]]), "%s FMI %d: %s depends on %s, not a known of "
                  "Initialization Mode", fc->id, version, uname, f.vars[d->deps[m]].name);
        }
        CHECK(d->has_deps, "%s FMI %d: %s carries no dependencies", fc->id, version, uname);
        for (size_t m = 0; m < nu; m++)
            if (same_group(uname, f.vars[u[m].var].name))
                for (size_t j = 0; j < f.nvars; j++)
                    seen[j] |= observed[m * f.nvars + j];
        for (size_t j = 0; j < f.nvars; j++) {
            npairs += decl[j];
            if (observed[k * f.nvars + j] && !decl[j] && d->has_deps) {
                undeclared++;
                CHECK(0, "%s FMI %d: %s changes with %s, which it does not declare", fc->id,
                      version, uname, f.vars[j].name);
            }
            if (decl[j] && !seen[j] && accepted[j]) {
                const char *why = excuse(uname, &f.vars[j], trim_refused[j]);
                if (why) {
                    excused++;
                    if (list)
                        printf("  %s FMI %d: %s declares %s, not observed: %s\n", fc->id,
                               version, uname, f.vars[j].name, why);
                    continue;
                }
                unobserved++;
                CHECK(0, "%s FMI %d: %s declares %s, which no perturbation shows", fc->id,
                      version, uname, f.vars[j].name);
            }
        }
        free(decl);
        free(seen);
    }
    printf("%s FMI %d: %zu initial unknowns, %zu declared dependencies, %zu runs; %zu "
           "undeclared, %zu never observed, %zu not observed for a reason (AUV_INIT_DEPS_LIST=1 "
           "lists them), %zu knowns not settable alone\n", fc->id, version, nu, npairs, runs,
           undeclared, unobserved, excused, unsettable);
    free(observed);
    free(accepted);
    free(trim_refused);
    free(base);
    free(val);
    for (size_t k = 0; k < nu; k++) {
        free(u[k].deps);
        free(u[k].kinds);
    }
    free(u);
    if (r.c) {
        if (version == 2)
            f.FreeInstance(r.c);
        else
            r.g.FreeInstance(r.c);
    }
    fmud3_close(&r.g);
    fmud_close(&f);
}

/* With no arguments every FMU in both versions; "<ID> <2|3>" one of them (ctest runs
 * them as separate tests). */
int main(int argc, char **argv)
{
    const fmu_case cases[] = {
        {"REMUS100", vehicle_points, sizeof vehicle_points / sizeof vehicle_points[0],
         {AUV_RESOURCES_DIR "/npsauv2.xml", NULL}, {"coefficient_file", NULL}},
        {"NPSAUV2", vehicle_points, sizeof vehicle_points / sizeof vehicle_points[0],
         {AUV_RESOURCES_DIR "/remus100.xml", NULL}, {"coefficient_file", NULL}},
        {"Autopilot", autopilot_points, sizeof autopilot_points / sizeof autopilot_points[0],
         {"survey_lawnmower.csv", NULL}, {"waypoint_file", NULL}},
    };
    int ran = 0;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int version = 2; version <= 3; version++) {
            if (argc >= 3 && (strcmp(argv[1], cases[c].id) || atoi(argv[2]) != version))
                continue;
            const clock_t t0 = clock();
            check_fmu(&cases[c], version);
            printf("  %.2f s\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
            ran++;
        }
    CHECK(ran > 0, "no FMU called %s", argc >= 2 ? argv[1] : "");
    return tu_finish("fmu.init_deps");
}
