/* fmu.fmi3: the FMI 3.0 FMUs (build/fmu/<ID>-fmi3/) against the FMI 2.0 ones of the same
 * build, through their own copies of the binary: the same inputs and steps give the same
 * outputs, derivatives, directional derivatives and FMU states bit for bit, in
 * co-simulation and Model Exchange, on one thread and on several at once; the adjoint
 * derivative is the transpose of the directional one; the FMI 3.0 state machine and
 * argument checks refuse what they must. */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi/fmi3_api.h"
#include "fmu_driver.h"
#include "testcheck.h"

/* The FMI 3.0 logger: counts messages and errors, keeps the last, and the first that names
 * an FMI 2.0 function (a 3.0 call must name itself). */
typedef struct {
    int count, errors;
    char last[1024];
    char fmi2[1024];
    char all[1 << 15]; /* every message, one per line, as long as there is room */
    size_t alen;
} log3;

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                    fmi3String message)
{
    log3 *l = env;
    l->count++;
    l->errors += status >= fmi3Error;
    snprintf(l->last, sizeof l->last, "[%s] %s", category ? category : "(null)",
             message ? message : "(null)");
    if (message && strstr(message, "fmi2") && !l->fmi2[0])
        snprintf(l->fmi2, sizeof l->fmi2, "%s", message);
    const int n = snprintf(l->all + l->alen, sizeof l->all - l->alen, "%s\n", l->last);
    if (n > 0 && l->alen + (size_t)n < sizeof l->all)
        l->alen += (size_t)n;
}

/* The variables a run reads and writes, from the 2.0 description. */
typedef struct {
    unsigned in[64], out_real[1024], out_int[64], out_bool[64];
    size_t nin, nreal, nint, nbool;
} run_vars;

static void collect(const fmud_fmu *f, run_vars *v)
{
    memset(v, 0, sizeof *v);
    for (size_t i = 0; i < f->nvars; i++) {
        const fmud_var *x = &f->vars[i];
        if (!strcmp(x->causality, "input") && !strcmp(x->type, "Real") && v->nin < 64)
            v->in[v->nin++] = x->vr;
        if (strcmp(x->causality, "output"))
            continue;
        if (!strcmp(x->type, "Real") && v->nreal < 1024)
            v->out_real[v->nreal++] = x->vr;
        else if (!strcmp(x->type, "Integer") && v->nint < 64)
            v->out_int[v->nint++] = x->vr;
        else if (!strcmp(x->type, "Boolean") && v->nbool < 64)
            v->out_bool[v->nbool++] = x->vr;
    }
}

/* The inputs of step k: small, changing, the same for both versions. */
static void inputs_at(const run_vars *v, int k, double u[])
{
    for (size_t i = 0; i < v->nin; i++)
        u[i] = 0.05 * sin(0.07 * k + (double)i) + (i == 3 ? 20.0 : 0.0);
}

#define NSTEP 300
#define H 0.05

/* The outputs after every step of one FMI 3.0 co-simulation run (for the thread test). */
typedef struct {
    const fmud3_fmu *g;
    const run_vars *v;
    double *out; /* NSTEP * nreal */
    int ok;
} cs3_run;

static fmi3Instance cs3_start(const fmud3_fmu *g, log3 *log)
{
    fmi3Instance c = g->InstantiateCoSimulation("a", g->token, g->resources, fmi3False,
                                                fmi3False, fmi3False, fmi3False, NULL, 0, log,
                                                logger3, NULL);
    if (!c)
        return NULL;
    if (g->EnterInitializationMode(c, fmi3True, 1e-6, 0.0, fmi3False, 0.0) != fmi3OK ||
        g->ExitInitializationMode(c) != fmi3OK) {
        g->FreeInstance(c);
        return NULL;
    }
    return c;
}

static void *cs3_thread(void *arg)
{
    cs3_run *r = arg;
    log3 log = {0};
    fmi3Instance c = cs3_start(r->g, &log);
    r->ok = c != NULL;
    double u[64];
    for (int k = 0; k < NSTEP && r->ok; k++) {
        inputs_at(r->v, k, u);
        fmi3Boolean ev, term, early;
        double last;
        r->ok = r->g->SetFloat64(c, r->v->in, r->v->nin, u, r->v->nin) == fmi3OK &&
                r->g->DoStep(c, k * H, H, fmi3False, &ev, &term, &early, &last) == fmi3OK &&
                r->g->GetFloat64(c, r->v->out_real, r->v->nreal, r->out + k * r->v->nreal,
                                 r->v->nreal) == fmi3OK;
    }
    if (c)
        r->g->FreeInstance(c);
    return NULL;
}

/* Co-simulation, both versions side by side; then states, derivatives and the thread run. */
static void cs_compare(const char *id, const fmud_fmu *f, const fmud3_fmu *g, const run_vars *v)
{
    fmud_log l2 = {0};
    log3 l3 = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&l2);
    fmi2Component c2 = fmud_start(f, "a", &cb, 1e-6, NULL, NULL, 0);
    fmi3Instance c3 = cs3_start(g, &l3);
    CHECK(c2 && c3, "%s: instances (2.0 %p, 3.0 %p; %s)", id, c2, c3, l3.last);
    if (!c2 || !c3)
        return;
    double *o2 = calloc((size_t)NSTEP * v->nreal, sizeof *o2);
    double *o3 = calloc((size_t)NSTEP * v->nreal, sizeof *o3);
    double u[64];
    int differ = 0;
    for (int k = 0; k < NSTEP; k++) {
        inputs_at(v, k, u);
        fmi3Boolean ev = 1, term = 1, early = 1;
        double last = -1;
        fmi2Status s2 = f->SetReal(c2, v->in, v->nin, u);
        fmi3Status s3 = g->SetFloat64(c3, v->in, v->nin, u, v->nin);
        CHECK(s2 == fmi2OK && s3 == fmi3OK, "%s: set inputs at step %d", id, k);
        s2 = f->DoStep(c2, k * H, H, fmi2True);
        s3 = g->DoStep(c3, k * H, H, fmi3True, &ev, &term, &early, &last);
        CHECK((int)s2 == (int)s3 && s3 == fmi3OK, "%s: step %d: 2.0 %d, 3.0 %d", id, k, s2, s3);
        double last2 = -2;
        f->GetRealStatus(c2, fmi2LastSuccessfulTime, &last2);
        CHECK(!ev && !term && !early && last == last2,
              "%s: step %d: flags %d %d %d, lastSuccessfulTime %.17g (2.0: %.17g)", id, k, ev,
              term, early, last, last2);
        f->GetReal(c2, v->out_real, v->nreal, o2 + k * v->nreal);
        g->GetFloat64(c3, v->out_real, v->nreal, o3 + k * v->nreal, v->nreal);
        int i2[64], b2[64];
        int32_t i3[64];
        bool b3[64];
        if (v->nint) {
            f->GetInteger(c2, v->out_int, v->nint, i2);
            g->GetInt32(c3, v->out_int, v->nint, i3, v->nint);
            for (size_t i = 0; i < v->nint; i++)
                differ += i2[i] != i3[i];
        }
        if (v->nbool) {
            f->GetBoolean(c2, v->out_bool, v->nbool, b2);
            g->GetBoolean(c3, v->out_bool, v->nbool, b3, v->nbool);
            for (size_t i = 0; i < v->nbool; i++)
                differ += (b2[i] != 0) != b3[i];
        }
    }
    differ += memcmp(o2, o3, (size_t)NSTEP * v->nreal * sizeof *o2) != 0;
    CHECK(differ == 0, "%s: FMI 3.0 outputs differ from FMI 2.0 (%d)", id, differ);
    printf("%s: %d steps of %g s, %zu Real, %zu Integer, %zu Boolean outputs: %s\n", id, NSTEP,
           H, v->nreal, v->nint, v->nbool, differ ? "DIFFER" : "bit-identical");

    /* directional derivatives: the same as FMI 2.0's; the adjoint is their transpose */
    if (g->directional) {
        size_t nu = v->nreal < 64 ? v->nreal : 64, nk = v->nin;
        static double J2[64][64], J3[64][64], A[64][64];
        for (size_t j = 0; j < nk; j++) {
            double seed[64] = {0}, c2v[64], c3v[64];
            seed[0] = 1.0;
            f->GetDirectionalDerivative(c2, v->out_real, nu, &v->in[j], 1, seed, c2v);
            CHECK(g->GetDirectionalDerivative(c3, v->out_real, nu, &v->in[j], 1, seed, 1, c3v,
                                              nu) == fmi3OK, "%s: directional", id);
            for (size_t i = 0; i < nu; i++)
                J2[i][j] = c2v[i], J3[i][j] = c3v[i];
        }
        for (size_t i = 0; i < nu; i++) {
            double seed[64] = {0};
            seed[i] = 1.0;
            CHECK(g->GetAdjointDerivative(c3, v->out_real, nu, v->in, nk, seed, nu, A[i], nk) ==
                  fmi3OK, "%s: adjoint: %s", id, l3.last);
        }
        int dj = 0, da = 0;
        for (size_t i = 0; i < nu; i++)
            for (size_t j = 0; j < nk; j++) {
                dj += memcmp(&J2[i][j], &J3[i][j], sizeof(double)) != 0;
                da += A[i][j] != J3[i][j];
            }
        CHECK(dj == 0 && da == 0, "%s: %d directional and %d adjoint entries differ", id, dj,
              da);
        printf("%s: %zux%zu Jacobian: directional as FMI 2.0, adjoint its transpose\n", id, nu,
               nk);
    }
    /* FMU states: the same image from either version, and a restore replays exactly */
    fmi2FMUstate s2 = NULL;
    fmi3FMUState s3 = NULL;
    size_t n2 = 0, n3 = 0;
    CHECK(f->GetFMUstate(c2, &s2) == fmi2OK && g->GetFMUState(c3, &s3) == fmi3OK,
          "%s: get FMU state", id);
    f->SerializedFMUstateSize(c2, s2, &n2);
    g->SerializedFMUStateSize(c3, s3, &n3);
    CHECK(n2 == n3 && n2 > 0, "%s: state sizes %zu and %zu", id, n2, n3);
    unsigned char *b2 = malloc(n2 + 1), *b3 = malloc(n3 + 1);
    CHECK(f->SerializeFMUstate(c2, s2, (fmi2Byte *)b2, n2) == fmi2OK &&
          g->SerializeFMUState(c3, s3, b3, n3) == fmi3OK, "%s: serialize", id);
    CHECK(n2 == n3 && memcmp(b2, b3, n2) == 0, "%s: serialized states differ", id);
    double after[2][1024];
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            /* the FMI 2.0 instance's bytes, deserialized and set by FMI 3.0 */
            fmi3FMUState d = NULL;
            CHECK(g->DeserializeFMUState(c3, b2, n2, &d) == fmi3OK &&
                  g->SetFMUState(c3, d) == fmi3OK, "%s: restore: %s", id, l3.last);
            g->FreeFMUState(c3, &d);
            CHECK(d == NULL, "%s: FreeFMUState leaves the pointer", id);
        }
        for (int k = NSTEP; k < NSTEP + 20; k++) {
            fmi3Boolean ev, term, early;
            double last;
            inputs_at(v, k, u);
            g->SetFloat64(c3, v->in, v->nin, u, v->nin);
            CHECK(g->DoStep(c3, k * H, H, fmi3False, &ev, &term, &early, &last) == fmi3OK,
                  "%s: step %d after the state (pass %d)", id, k, pass);
        }
        g->GetFloat64(c3, v->out_real, v->nreal, after[pass], v->nreal);
    }
    CHECK(memcmp(after[0], after[1], v->nreal * sizeof after[0][0]) == 0,
          "%s: the restored run differs", id);
    f->FreeFMUstate(c2, &s2);
    g->FreeFMUState(c3, &s3);
    free(b2);
    free(b3);

    /* seed and sensitivity lengths are checked (an error: the instance is done after it) */
    double A0[64];
    CHECK(g->GetAdjointDerivative(c3, v->out_real, 2, v->in, 1, u, 1, A0, 1) == fmi3Error &&
          strstr(l3.last, g->directional ? "1 seeds" : "not provided"),
          "%s: short adjoint seed accepted (%s)", id, l3.last);
    f->FreeInstance(c2);
    g->FreeInstance(c3);

    /* two threads, each its own instance: the same outputs as the serial run */
    cs3_run r[2];
    pthread_t th[2];
    for (int t = 0; t < 2; t++) {
        r[t] = (cs3_run){g, v, calloc((size_t)NSTEP * v->nreal, sizeof(double)), 0};
        CHECK(pthread_create(&th[t], NULL, cs3_thread, &r[t]) == 0, "%s: thread", id);
    }
    for (int t = 0; t < 2; t++) {
        pthread_join(th[t], NULL);
        CHECK(r[t].ok && memcmp(r[t].out, o3, (size_t)NSTEP * v->nreal * sizeof *o3) == 0,
              "%s: thread %d differs from the serial run", id, t);
        free(r[t].out);
    }
    free(o2);
    free(o3);
}

/* Model Exchange: the same derivatives for the same states, inputs and times. */
static void me_compare(const char *id, const fmud_fmu *f, const fmud3_fmu *g, const run_vars *v)
{
    fmud_log l2 = {0};
    log3 l3 = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&l2);
    fmi2Component c2 = f->Instantiate("m", fmi2ModelExchange, f->guid, f->resource_uri, &cb,
                                      fmi2False, fmi2False);
    fmi3Instance c3 = g->InstantiateModelExchange("m", g->token, g->resources, fmi3False,
                                                  fmi3False, &l3, logger3);
    CHECK(c2 && c3, "%s: ME instances", id);
    if (!c2 || !c3)
        return;
    size_t nx = 0, nz = 1;
    CHECK(f->SetupExperiment(c2, fmi2True, 1e-6, 0, fmi2False, 0) == fmi2OK &&
          f->EnterInitializationMode(c2) == fmi2OK && f->ExitInitializationMode(c2) == fmi2OK,
          "%s: 2.0 ME init", id);
    CHECK(g->EnterInitializationMode(c3, fmi3True, 1e-6, 0, fmi3False, 0) == fmi3OK &&
          g->ExitInitializationMode(c3) == fmi3OK, "%s: 3.0 ME init: %s", id, l3.last);
    CHECK(g->GetNumberOfContinuousStates(c3, &nx) == fmi3OK && nx == f->nderivatives,
          "%s: %zu states, the description has %zu", id, nx, f->nderivatives);
    CHECK(g->GetNumberOfEventIndicators(c3, &nz) == fmi3OK && nz == 0, "%s: indicators", id);
    fmi2EventInfo info;
    fmi3Boolean need = 1, term = 1, nomc = 1, valc = 1, ted = 1;
    double tnext = -1;
    f->NewDiscreteStates(c2, &info);
    CHECK(g->UpdateDiscreteStates(c3, &need, &term, &nomc, &valc, &ted, &tnext) == fmi3OK &&
          (int)need == info.newDiscreteStatesNeeded && (int)ted == info.nextEventTimeDefined,
          "%s: event iteration", id);
    f->EnterContinuousTimeMode(c2);
    CHECK(g->EnterContinuousTimeMode(c3) == fmi3OK, "%s: continuous-time mode", id);
    double x2[64], x3[64], d2[64], d3[64], u[64];
    CHECK(nx <= 64, "%s: %zu states", id, nx);
    if (nx > 64)
        nx = 64;
    f->GetContinuousStates(c2, x2, nx);
    g->GetContinuousStates(c3, x3, nx);
    int differ = memcmp(x2, x3, nx * sizeof x2[0]) != 0;
    for (int k = 0; k < 200; k++) {
        const double t = k * 0.01;
        inputs_at(v, k, u);
        f->SetTime(c2, t);
        g->SetTime(c3, t);
        f->SetReal(c2, v->in, v->nin, u);
        g->SetFloat64(c3, v->in, v->nin, u, v->nin);
        f->SetContinuousStates(c2, x2, nx);
        CHECK(g->SetContinuousStates(c3, x2, nx) == fmi3OK, "%s: set states", id);
        f->GetDerivatives(c2, d2, nx);
        CHECK(g->GetContinuousStateDerivatives(c3, d3, nx) == fmi3OK, "%s: derivatives", id);
        differ += memcmp(d2, d3, nx * sizeof d2[0]) != 0;
        for (size_t i = 0; i < nx; i++)
            x2[i] += 0.01 * d2[i];
        fmi2Boolean e2, t2;
        fmi3Boolean e3, t3;
        f->CompletedIntegratorStep(c2, fmi2True, &e2, &t2);
        CHECK(g->CompletedIntegratorStep(c3, fmi3True, &e3, &t3) == fmi3OK &&
              (int)e3 == e2 && !t3, "%s: completed step", id);
    }
    CHECK(differ == 0, "%s: Model Exchange derivatives differ (%d)", id, differ);
    printf("%s: Model Exchange, %zu states, 200 points: %s\n", id, nx,
           differ ? "DIFFER" : "bit-identical");
    /* state-machine checks of Model Exchange */
    fmi3Boolean early = 0;
    CHECK(g->DoStep(c3, 0, 1, fmi3False, &need, &term, &early, &tnext) == fmi3Error,
          "%s: fmi3DoStep on a Model Exchange instance accepted", id);
    f->FreeInstance(c2);
    g->FreeInstance(c3);
}

/* The call sequences of two FMI 3.0 hosts, replayed on both versions of one FMU; FMI 2.0
 * gets the same calls in its own form, so the outputs must agree bit for bit.
 *  fmusim (Reference-FMUs, fmusim/FMI3CSSimulation.c): InstantiateCoSimulation (resource
 *    path "<unzipdir>/resources/", eventModeUsed and earlyReturnAllowed false, no
 *    intermediate variables or callback); with --initial-fmu-state-file, Deserialize and
 *    SetFMUState right after instantiation and no initialization; start values;
 *    EnterInitializationMode(tolerance > 0, tolerance, start, setStopTime, stop); inputs;
 *    ExitInitializationMode; outputs sampled; per step: inputs, DoStep(t, h, true, ...),
 *    outputs; with --final-fmu-state-file GetFMUState and SerializeFMUState; Terminate;
 *    FreeInstance.
 *  FMPy (fmpy/simulation.py, simulateCS for FMI 3.0): start values settable when
 *    instantiated; EnterInitializationMode(tolerance, start, stop); start values settable in
 *    initialization mode; inputs; ExitInitializationMode; per step: inputs, DoStep, outputs;
 *    Terminate; FreeInstance. */
typedef struct {
    const fmud_fmu *f;
    const fmud3_fmu *g;
    const run_vars *v;
    int v3;             /* 1: the FMI 3.0 calls, 0: the FMI 2.0 ones */
    void *c;
    fmud_log l2;
    log3 l3;
} host;

static int h_instantiate(host *h)
{
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&h->l2);
    h->c = h->v3 ? h->g->InstantiateCoSimulation("replay", h->g->token, h->g->resources, 0, 0,
                                                  0, 0, NULL, 0, &h->l3, logger3, NULL)
                 : fmud_instantiate(h->f, "replay", &cb, 0);
    return h->c ? 0 : -1;
}

static int h_init(host *h, int set_stop, double stop, int inputs_in_init)
{
    /* a start value set when instantiated: the vehicle's x0 (the Autopilot takes none) */
    const unsigned vr_x0 = h->f->me_id[0] ? fmud_vr(h->f, "x0") : 0;
    double start_value = 3.5;
    double u[64];
    inputs_at(h->v, 0, u);
    int ok;
    if (h->v3) {
        const fmud3_fmu *g = h->g;
        ok = (h->f->me_id[0] ? g->SetFloat64(h->c, &vr_x0, 1, &start_value, 1) == fmi3OK : 1) &&
             g->EnterInitializationMode(h->c, 1, 1e-6, 0.0, set_stop, stop) == fmi3OK &&
             (!inputs_in_init || g->SetFloat64(h->c, h->v->in, h->v->nin, u, h->v->nin) == fmi3OK) &&
             g->ExitInitializationMode(h->c) == fmi3OK;
    } else {
        const fmud_fmu *f = h->f;
        ok = f->SetupExperiment(h->c, 1, 1e-6, 0.0, set_stop, stop) == fmi2OK &&
             (f->me_id[0] ? f->SetReal(h->c, &vr_x0, 1, &start_value) == fmi2OK : 1) &&
             f->EnterInitializationMode(h->c) == fmi2OK &&
             (!inputs_in_init || f->SetReal(h->c, h->v->in, h->v->nin, u) == fmi2OK) &&
             f->ExitInitializationMode(h->c) == fmi2OK;
    }
    return ok ? 0 : -1;
}

/* Steps k0 .. k1-1 (inputs, step, outputs into out[(k - k0) * nreal ...]). */
static int h_steps(host *h, int k0, int k1, double *out)
{
    double u[64];
    for (int k = k0; k < k1; k++) {
        inputs_at(h->v, k, u);
        double *o = out + (size_t)(k - k0) * h->v->nreal;
        if (h->v3) {
            fmi3Boolean ev, term, early;
            double last;
            if (h->g->SetFloat64(h->c, h->v->in, h->v->nin, u, h->v->nin) != fmi3OK ||
                h->g->DoStep(h->c, k * H, H, fmi3True, &ev, &term, &early, &last) != fmi3OK ||
                h->g->GetFloat64(h->c, h->v->out_real, h->v->nreal, o, h->v->nreal) != fmi3OK)
                return -1;
        } else if (h->f->SetReal(h->c, h->v->in, h->v->nin, u) != fmi2OK ||
                   h->f->DoStep(h->c, k * H, H, fmi2True) != fmi2OK ||
                   h->f->GetReal(h->c, h->v->out_real, h->v->nreal, o) != fmi2OK)
            return -1;
    }
    return 0;
}

/* The serialized state now (malloc'ed, *n bytes), or NULL. */
static unsigned char *h_save(host *h, size_t *n)
{
    unsigned char *buf = NULL;
    if (h->v3) {
        fmi3FMUState st = NULL;
        if (h->g->GetFMUState(h->c, &st) == fmi3OK &&
            h->g->SerializedFMUStateSize(h->c, st, n) == fmi3OK && (buf = malloc(*n)) &&
            h->g->SerializeFMUState(h->c, st, buf, *n) != fmi3OK) {
            free(buf);
            buf = NULL;
        }
        h->g->FreeFMUState(h->c, &st);
    } else {
        fmi2FMUstate st = NULL;
        if (h->f->GetFMUstate(h->c, &st) == fmi2OK &&
            h->f->SerializedFMUstateSize(h->c, st, n) == fmi2OK && (buf = malloc(*n)) &&
            h->f->SerializeFMUstate(h->c, st, (fmi2Byte *)buf, *n) != fmi2OK) {
            free(buf);
            buf = NULL;
        }
        h->f->FreeFMUstate(h->c, &st);
    }
    return buf;
}

static int h_restore(host *h, const unsigned char *buf, size_t n)
{
    if (h->v3) {
        fmi3FMUState st = NULL;
        int ok = h->g->DeserializeFMUState(h->c, buf, n, &st) == fmi3OK &&
                 h->g->SetFMUState(h->c, st) == fmi3OK;
        h->g->FreeFMUState(h->c, &st);
        return ok ? 0 : -1;
    }
    fmi2FMUstate st = NULL;
    int ok = h->f->DeSerializeFMUstate(h->c, (const fmi2Byte *)buf, n, &st) == fmi2OK &&
             h->f->SetFMUstate(h->c, st) == fmi2OK;
    h->f->FreeFMUstate(h->c, &st);
    return ok ? 0 : -1;
}

static void h_end(host *h)
{
    if (h->v3) {
        CHECK(h->g->Terminate(h->c) == fmi3OK, "fmi3Terminate: %s", h->l3.last);
        h->g->FreeInstance(h->c);
    } else {
        CHECK(h->f->Terminate(h->c) == fmi2OK, "fmi2Terminate");
        h->f->FreeInstance(h->c);
    }
}

#define NREPLAY 60

/* One host's sequence on one version; out: 2 * NREPLAY steps of outputs. 0 or -1. */
static int replay(host *h, int fmusim, double *out)
{
    if (h_instantiate(h) != 0)
        return -1;
    int rc = h_init(h, 1, 2 * NREPLAY * H, 1);
    if (!fmusim) {
        rc = rc ? rc : h_steps(h, 0, 2 * NREPLAY, out);
        h_end(h);
        return rc;
    }
    /* fmusim --final-fmu-state-file, then a second run from it (--initial-fmu-state-file) */
    rc = rc ? rc : h_steps(h, 0, NREPLAY, out);
    size_t n = 0;
    unsigned char *st = rc ? NULL : h_save(h, &n);
    h_end(h);
    if (!st)
        return -1;
    rc = h_instantiate(h);
    if (rc == 0) {
        rc = h_restore(h, st, n) == 0 &&
                     h_steps(h, NREPLAY, 2 * NREPLAY, out + (size_t)NREPLAY * h->v->nreal) == 0
                 ? 0
                 : -1;
        h_end(h);
    }
    free(st);
    return rc;
}

static void replays(const char *id, const fmud_fmu *f, const fmud3_fmu *g, const run_vars *v)
{
    const char *names[] = {"FMPy", "fmusim"};
    for (int fmusim = 0; fmusim < 2; fmusim++) {
        double *o[2];
        int rc[2];
        for (int v3 = 0; v3 < 2; v3++) {
            host h;
            memset(&h, 0, sizeof h);
            h.f = f, h.g = g, h.v = v, h.v3 = v3;
            o[v3] = calloc((size_t)2 * NREPLAY * v->nreal, sizeof(double));
            rc[v3] = replay(&h, fmusim, o[v3]);
            CHECK(rc[v3] == 0, "%s: %s replay on FMI %d.0 failed (%s)", id, names[fmusim],
                  v3 ? 3 : 2, v3 ? h.l3.last : h.l2.text);
        }
        const int same = memcmp(o[0], o[1], (size_t)2 * NREPLAY * v->nreal * sizeof(double)) == 0;
        CHECK(same, "%s: %s replay: FMI 3.0 outputs differ from FMI 2.0", id, names[fmusim]);
        printf("%s: %s's FMI 3.0 call sequence: %s\n", id, names[fmusim],
               rc[0] == 0 && rc[1] == 0 && same ? "the same outputs as FMI 2.0" : "FAILED");
        free(o[0]);
        free(o[1]);
    }
}

/* The calls FMI 3.0 forbids, or that the description declares absent, and bad arguments:
 * each an error (or NULL), never a crash. */
static void refusals(const char *id, const fmud_fmu *f, const fmud3_fmu *g, const run_vars *v)
{
    log3 l = {0};
    CHECK(g->InstantiateCoSimulation("x", "{00000000-0000-0000-0000-000000000000}",
                                     g->resources, 0, 0, 0, 0, NULL, 0, &l, logger3,
                                     NULL) == NULL && strstr(l.last, "fmi3InstantiateCoSimulation"),
          "%s: wrong token accepted (%s)", id, l.last);
    CHECK(g->InstantiateCoSimulation("x", g->token, g->resources, 0, 0, fmi3True, 0, NULL, 0,
                                     &l, logger3, NULL) == NULL && strstr(l.last, "hasEventMode"),
          "%s: eventModeUsed accepted (%s)", id, l.last);
    CHECK(g->InstantiateScheduledExecution("x", g->token, g->resources, 0, 0, &l, logger3, NULL,
                                           NULL, NULL) == NULL,
          "%s: scheduled execution instantiated", id);
    if (!f->me_id[0])
        CHECK(g->InstantiateModelExchange("x", g->token, g->resources, 0, 0, &l, logger3) ==
              NULL, "%s: Model Exchange instantiated from a co-simulation-only FMU", id);
    /* no logger at all is allowed */
    fmi3Instance q = g->InstantiateCoSimulation("q", g->token, g->resources, 0, 0, 0, 0, NULL,
                                                0, NULL, NULL, NULL);
    CHECK(q != NULL, "%s: instantiation without a logger", id);
    g->FreeInstance(q);

    fmi3Instance c = g->InstantiateCoSimulation("x", g->token, g->resources, 0, 1, 0, 0, NULL,
                                                0, &l, logger3, NULL);
    CHECK(c != NULL, "%s: instantiate: %s", id, l.last);
    if (!c)
        return;
    double y[4] = {0};
    fmi3Boolean ev, term, early;
    const int e0 = l.errors;
    CHECK(g->DoStep(c, 0, H, 0, &ev, &term, &early, y) == fmi3Error &&
          strstr(l.last, "fmi3DoStep: illegal call in state instantiated"),
          "%s: fmi3DoStep before initialization: %s", id, l.last);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    CHECK(c != NULL, "%s: start", id);
    if (!c)
        return;
    CHECK(g->GetFloat64(c, v->out_real, 2, y, 3) == fmi3Error && strstr(l.last, "3 values"),
          "%s: nValues != nvr accepted (%s)", id, l.last);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    if (!c)
        return;
    float fl[1];
    CHECK(g->GetFloat32(c, v->out_real, 1, fl, 1) == fmi3Error, "%s: GetFloat32 accepted", id);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    if (!c)
        return;
    CHECK(g->EnterStepMode(c) == fmi3Error && strstr(l.last, "hasEventMode"),
          "%s: fmi3EnterStepMode: %s", id, l.last);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    if (!c)
        return;
    CHECK(g->EnterContinuousTimeMode(c) == fmi3Error, "%s: CT mode in co-simulation", id);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    if (!c)
        return;
    CHECK(g->EnterConfigurationMode(c) == fmi3Error, "%s: configuration mode", id);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    if (!c)
        return;
    CHECK(g->DoStep(c, 0, -1.0, 0, &ev, &term, &early, y) == fmi3Error,
          "%s: negative step accepted", id);
    g->FreeInstance(c);
    c = cs3_start(g, &l);
    if (!c)
        return;
    CHECK(g->DoStep(c, 0, H, 0, NULL, &term, &early, y) == fmi3Error,
          "%s: NULL eventHandlingNeeded accepted", id);
    CHECK(g->Terminate(c) == fmi3Error, "%s: terminate in the error state", id);
    CHECK(g->Reset(c) == fmi3OK, "%s: reset after an error: %s", id, l.last);
    CHECK(g->EnterInitializationMode(c, 1, 1e-6, 0, 1, -1.0) == fmi3Error,
          "%s: stop before start accepted", id);
    g->FreeInstance(c);
    CHECK(l.errors > e0 + 8, "%s: errors logged: %d", id, l.errors - e0);
    g->FreeInstance(NULL);
    CHECK(g->Terminate(NULL) == fmi3Error && g->GetFloat64(NULL, NULL, 0, NULL, 0) == fmi3Error,
          "%s: NULL instance", id);
    CHECK(strcmp(g->GetVersion(), "3.0") == 0, "%s: fmi3GetVersion %s", id, g->GetVersion());
}

/* Errors and events of calls through fmi3 entry points name those entry points, never an
 * fmi2 one: debug logging, initialization, Set/Get, a step off the FMU's clock. */
static void version_named(const char *id, const fmud_fmu *f, const fmud3_fmu *g)
{
    log3 l = {0};
    fmi3Instance c = g->InstantiateCoSimulation("x", g->token, g->resources, 0, 1, 0, 0, NULL,
                                                0, &l, logger3, NULL);
    CHECK(c != NULL, "%s: instantiate: %s", id, l.last);
    if (!c)
        return;
    const fmi3String bad[] = {"noSuchCategory"};
    CHECK(g->SetDebugLogging(c, fmi3True, 1, bad) == fmi3Error &&
          strstr(l.last, "fmi3SetDebugLogging: unknown log category"),
          "%s: fmi3SetDebugLogging's error: %s", id, l.last);
    CHECK(g->Reset(c) == fmi3OK && g->SetDebugLogging(c, fmi3True, 0, NULL) == fmi3OK,
          "%s: reset, all categories on: %s", id, l.last);
    /* the first Real parameter refuses NaN */
    const fmud_var *p = NULL;
    for (size_t i = 0; i < f->nvars && !p; i++)
        if (!strcmp(f->vars[i].causality, "parameter") && !strcmp(f->vars[i].type, "Real"))
            p = &f->vars[i];
    const double nan = NAN;
    CHECK(p && g->SetFloat64(c, &p->vr, 1, &nan, 1) == fmi3Error &&
          strstr(l.last, "fmi3SetFloat64: "), "%s: fmi3SetFloat64's error: %s", id, l.last);
    CHECK(g->Reset(c) == fmi3OK && g->SetDebugLogging(c, fmi3True, 0, NULL) == fmi3OK, "%s: reset",
          id);
    const fmud_var *cf = fmud_var_by_name(f, "coefficient_file");
    const fmi3String missing = "no_such_set.xml";
    if (cf) {
        CHECK(g->SetString(c, &cf->vr, 1, &missing, 1) == fmi3Error &&
              strstr(l.last, "fmi3SetString: "), "%s: fmi3SetString's error: %s", id, l.last);
        CHECK(g->Reset(c) == fmi3OK && g->SetDebugLogging(c, fmi3True, 0, NULL) == fmi3OK,
              "%s: reset", id);
    }
    CHECK(g->EnterInitializationMode(c, fmi3True, 1e-6, 0.0, fmi3False, 0.0) == fmi3OK &&
              g->ExitInitializationMode(c) == fmi3OK,
          "%s: initialization: %s", id, l.last);
    const fmi3ValueReference nosuch = 987654321u;
    double y;
    CHECK(g->GetFloat64(c, &nosuch, 1, &y, 1) == fmi3Error &&
          strstr(l.last, "fmi3GetFloat64: unknown value reference"),
          "%s: fmi3GetFloat64's error: %s", id, l.last);
    g->FreeInstance(c);
    c = g->InstantiateCoSimulation("x", g->token, g->resources, 0, 1, 0, 0, NULL, 0, &l,
                                   logger3, NULL);
    if (!c)
        return;
    fmi3Boolean ev, term, early;
    CHECK(g->SetDebugLogging(c, fmi3True, 0, NULL) == fmi3OK &&
              g->EnterInitializationMode(c, fmi3True, 1e-6, 0.0, fmi3False, 0.0) == fmi3OK &&
              g->ExitInitializationMode(c) == fmi3OK &&
              g->DoStep(c, 5.0, 0.01, 0, &ev, &term, &early, &y) == fmi3OK &&
              strstr(l.all, "fmi3DoStep: currentCommunicationPoint"),
          "%s: fmi3DoStep's clock message: %s", id, l.last);
    g->FreeInstance(c);
    CHECK(!l.fmi2[0], "%s: a call through fmi3 logged \"%s\"", id, l.fmi2);
}

int main(void)
{
    const char *ids[] = {"REMUS100", "NPSAUV2", "Autopilot"};
    for (size_t k = 0; k < sizeof ids / sizeof ids[0]; k++) {
        char d2[2048], d3[2048], err[512];
        snprintf(d2, sizeof d2, "%s/%s", AUV_FMU_ROOT, ids[k]);
        snprintf(d3, sizeof d3, "%s/%s-fmi3", AUV_FMU_ROOT, ids[k]);
        fmud_fmu f;
        fmud3_fmu g;
        if (fmud_open(&f, d2, err, sizeof err) != 0) {
            CHECK(0, "%s: %s", d2, err);
            continue;
        }
        if (fmud3_open(&g, d3, ids[k], err, sizeof err) != 0) {
            CHECK(0, "%s: cannot load the FMI 3.0 FMU: %s", d3, err);
            fmud_close(&f);
            continue;
        }
        CHECK(strcmp(f.guid, g.token) == 0, "%s: token %s, GUID %s", ids[k], g.token, f.guid);
        run_vars v;
        collect(&f, &v);
        cs_compare(ids[k], &f, &g, &v);
        if (f.me_id[0])
            me_compare(ids[k], &f, &g, &v);
        replays(ids[k], &f, &g, &v);
        refusals(ids[k], &f, &g, &v);
        version_named(ids[k], &f, &g);
        fmud3_close(&g);
        fmud_close(&f);
    }
    return tu_finish("fmu.fmi3");
}
