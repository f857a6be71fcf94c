/* FMU states: get/set and serialize/deserialize round trips are bit-exact; a replay from a
 * restored state (same instance, or another instance after deserialization) gives
 * bit-identical outputs; repeating a step after SetFMUstate gives the same bits; reset then
 * rerun is identical; corrupted, truncated or foreign buffers are rejected, never a crash. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

static fmud_fmu F;
static fmi2ValueReference OUT[1024];
static size_t NOUT;

/* 1: a controller in the loop also moves the stern plane by up to 2e-5 rad at every point
 * (small enough that CVODE continues through the changes without restarting, see
 * src/sim/vehicle_sim.c) */
static int closed_loop;

/* A manoeuvre: rudder and stern-plane changes at fixed times, a current from t = 6 s. */
static void inputs_at(const fmud_fmu *f, fmi2Component c, double t)
{
    fmud_set(f, c, "delta_r", t >= 2.0 ? 0.15 : 0.0);
    fmud_set(f, c, "delta_s",
             (t >= 4.0 ? -0.05 : 0.0) + (closed_loop ? 2e-5 * sin(3.0 * t) : 0.0));
    fmud_set(f, c, "current_east", t >= 6.0 ? 0.3 : 0.0);
}

/* Steps from t0 to t1 with h, recording every output after each step into rec. */
static int run(fmi2Component c, double t0, double t1, double h, double *rec)
{
    int ok = 1, k = 0;
    for (double t = t0; t < t1 - 1e-9; t += h, k++) {
        inputs_at(&F, c, t);
        ok &= F.DoStep(c, t, h, fmi2True) == fmi2OK;
        ok &= F.GetReal(c, OUT, NOUT, rec + (size_t)k * NOUT) == fmi2OK;
    }
    return ok;
}

static fmi2Component start(fmud_log *log, fmi2CallbackFunctions *cb)
{
    const char *n[] = {"u0", "z0", "n"};
    const double v[] = {1.0, 5.0, 22.0};
    (void)log;
    return fmud_start(&F, "state", cb, 1e-6, n, v, 3);
}

int main(void)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.state");
    }
    for (size_t i = 0; i < F.nvars; i++)
        if (strcmp(F.vars[i].causality, "output") == 0)
            OUT[NOUT++] = F.vars[i].vr;
    const double h = 0.1;
    const int nsteps = 50; /* 5 s after the snapshot */
    size_t bytes = (size_t)nsteps * NOUT * sizeof(double);
    double *a = malloc(bytes), *b = malloc(bytes), *d = malloc(bytes);

    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = start(&log, &cb);
    CHECK(c != NULL, "start: %s", log.text);
    if (!c)
        return tu_finish("fmu.state");
    CHECK(run(c, 0.0, 3.0, h, a), "first 3 s");

    /* snapshot at t = 3, continue to 8 (original), restore and replay */
    fmi2FMUstate s = NULL;
    CHECK(F.GetFMUstate(c, &s) == fmi2OK && s, "get state");
    CHECK(run(c, 3.0, 8.0, h, a), "original 3..8");
    CHECK(F.SetFMUstate(c, s) == fmi2OK, "set state");
    fmi2Real tl = -1;
    CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &tl) == fmi2OK && fabs(tl - 3.0) < 1e-12,
          "time restored: %g", tl);
    CHECK(run(c, 3.0, 8.0, h, b), "replay 3..8");
    CHECK(memcmp(a, b, bytes) == 0, "replay bit-identical to the original");

    /* the same with inputs changing at every point: the snapshot is taken while CVODE stops
       at every point and continues through the changes without restarting */
    {
        closed_loop = 1;
        double *ca = malloc(bytes), *cb2 = malloc(bytes);
        fmi2Component cl = start(&log, &cb);
        fmi2FMUstate q = NULL;
        CHECK(cl && ca && cb2 && run(cl, 0.0, 3.0, h, ca), "closed loop: first 3 s");
        CHECK(F.GetFMUstate(cl, &q) == fmi2OK && q, "closed loop: get state");
        CHECK(run(cl, 3.0, 8.0, h, ca), "closed loop: original 3..8");
        CHECK(F.SetFMUstate(cl, q) == fmi2OK, "closed loop: set state");
        CHECK(run(cl, 3.0, 8.0, h, cb2), "closed loop: replay 3..8");
        CHECK(memcmp(ca, cb2, bytes) == 0, "closed loop: replay bit-identical to the original");
        CHECK(memcmp(ca, a, bytes) != 0, "closed loop: the inputs did change the run");
        F.FreeFMUstate(cl, &q);
        F.FreeInstance(cl);
        free(ca);
        free(cb2);
        closed_loop = 0;
    }

    /* serialize: size, bytes stable, deserialize into a fresh instance, replay there */
    size_t sz = 0;
    CHECK(F.SerializedFMUstateSize(c, s, &sz) == fmi2OK && sz > 64, "size %zu", sz);
    fmi2Byte *buf = malloc(sz), *buf2 = malloc(sz);
    CHECK(F.SerializeFMUstate(c, s, buf, sz) == fmi2OK, "serialize");
    CHECK(F.SerializeFMUstate(c, s, buf2, sz) == fmi2OK && memcmp(buf, buf2, sz) == 0,
          "serialization is deterministic");
    CHECK(F.SerializeFMUstate(c, s, buf2, sz - 1) == fmi2Error, "too small buffer rejected");
    F.Reset(c);
    fmud_log log2 = {0};
    fmi2CallbackFunctions cb2 = FMUD_CALLBACKS(&log2);
    fmi2Component c2 = fmud_instantiate(&F, "fresh", &cb2, 0);
    fmi2FMUstate s2 = NULL;
    CHECK(F.DeSerializeFMUstate(c2, buf, sz, &s2) == fmi2OK && s2, "deserialize: %s", log2.text);
    size_t sz2 = 0;
    CHECK(F.SerializedFMUstateSize(c2, s2, &sz2) == fmi2OK && sz2 == sz, "same size");
    CHECK(F.SerializeFMUstate(c2, s2, buf2, sz2) == fmi2OK && memcmp(buf, buf2, sz) == 0,
          "serialize(deserialize(x)) == x");
    /* the fresh instance was never initialized: the state brings it into step mode at t = 3 */
    CHECK(F.SetFMUstate(c2, s2) == fmi2OK, "set deserialized state: %s", log2.text);
    CHECK(run(c2, 3.0, 8.0, h, d), "replay in another instance");
    CHECK(memcmp(a, d, bytes) == 0, "replay in another instance bit-identical");

    /* repeat a step: get, step, set, step -> same bits */
    {
        fmi2FMUstate r = NULL;
        double o1[1024], o2[1024];
        CHECK(F.GetFMUstate(c2, &r) == fmi2OK, "get");
        inputs_at(&F, c2, 8.0);
        CHECK(F.DoStep(c2, 8.0, 0.37, fmi2False) == fmi2OK, "step");
        F.GetReal(c2, OUT, NOUT, o1);
        CHECK(F.SetFMUstate(c2, r) == fmi2OK, "set");
        CHECK(F.DoStep(c2, 8.0, 0.37, fmi2False) == fmi2OK, "repeat step");
        F.GetReal(c2, OUT, NOUT, o2);
        CHECK(memcmp(o1, o2, NOUT * sizeof *o1) == 0, "repeated step bit-identical");
        /* GetFMUstate into an existing state object overwrites it */
        CHECK(F.GetFMUstate(c2, &r) == fmi2OK, "overwrite state");
        CHECK(F.FreeFMUstate(c2, &r) == fmi2OK && r == NULL, "free");
        /* fmusim 0.0.39 passes the state itself instead of its address: no crash, freed */
        CHECK(F.GetFMUstate(c2, &r) == fmi2OK, "get");
        CHECK(F.FreeFMUstate(c2, (fmi2FMUstate *)r) == fmi2OK, "free by value tolerated");
    }

    /* corrupted buffers: every single-byte flip, truncation, garbage -> fmi2Error */
    {
        int rejected = 0, crashes_none = 1;
        for (size_t i = 0; i < sz; i++) {
            memcpy(buf2, buf, sz);
            buf2[i] ^= 0x5a;
            fmi2FMUstate x = NULL;
            fmi2Status st = F.DeSerializeFMUstate(c2, buf2, sz, &x);
            rejected += st == fmi2Error;
            if (st != fmi2Error)
                F.FreeFMUstate(c2, &x);
            F.Reset(c2);
        }
        CHECK(rejected == (int)sz, "all %zu byte flips rejected (%d)", sz, rejected);
        fmi2FMUstate x = NULL;
        CHECK(F.DeSerializeFMUstate(c2, buf, sz / 2, &x) == fmi2Error, "truncated rejected");
        F.Reset(c2);
        CHECK(F.DeSerializeFMUstate(c2, buf, 3, &x) == fmi2Error, "tiny buffer rejected");
        F.Reset(c2);
        CHECK(F.DeSerializeFMUstate(c2, NULL, 100, &x) == fmi2Error, "NULL buffer rejected");
        F.Reset(c2);
        srand(7);
        for (int k = 0; k < 200; k++) {
            for (size_t i = 0; i < sz; i++)
                buf2[i] = (fmi2Byte)(rand() & 0xff);
            memcpy(buf2, buf, 24); /* even with a valid header */
            crashes_none &= F.DeSerializeFMUstate(c2, buf2, sz, &x) == fmi2Error;
            F.Reset(c2);
        }
        CHECK(crashes_none, "random payloads rejected");
        CHECK(x == NULL, "no state object from rejected buffers");
    }

    /* a state taken again into the same object (the reuse form) after a coefficient
       override changed holds the new override, not the one of its previous take */
    {
        fmud_log log4 = {0};
        fmi2CallbackFunctions cb4 = FMUD_CALLBACKS(&log4);
        fmi2Component c4 = F.Instantiate("reuse", fmi2CoSimulation, F.guid, F.resource_uri, &cb4,
                                         fmi2False, fmi2False);
        CHECK(c4 != NULL && F.SetupExperiment(c4, fmi2True, 1e-6, 0, fmi2False, 0) == fmi2OK &&
                  F.EnterInitializationMode(c4) == fmi2OK,
              "instantiate, enter initialization mode");
        fmi2FMUstate r = NULL;
        CHECK(fmud_set(&F, c4, "W", 300.0) == fmi2OK && F.GetFMUstate(c4, &r) == fmi2OK,
              "override W, take a state");
        CHECK(fmud_set(&F, c4, "W", 301.0) == fmi2OK && F.GetFMUstate(c4, &r) == fmi2OK,
              "override W again, take it into the same state");
        CHECK(fmud_set(&F, c4, "W", 302.0) == fmi2OK && F.SetFMUstate(c4, r) == fmi2OK,
              "override W a third time, restore");
        const double w_restored = fmud_get(&F, c4, "W");
        CHECK(w_restored == 301.0, "the reused state holds W = 301 (has %.17g): %s", w_restored, log4.text);
        CHECK(F.ExitInitializationMode(c4) == fmi2OK, "initialise: %s", log4.text);
        CHECK(F.GetFMUstate(c4, &r) == fmi2OK && F.SetFMUstate(c4, r) == fmi2OK &&
                  fmud_get(&F, c4, "W") == 301.0,
              "after initialization, a state taken into the same object still holds W = 301");
        F.FreeFMUstate(c4, &r);
        F.FreeInstance(c4);
    }

    /* reset then rerun the same sequence: identical results */
    {
        F.FreeFMUstate(c, &s);
        CHECK(F.Reset(c) == fmi2OK, "reset");
        const char *n[] = {"u0", "z0", "n"};
        const double v[] = {1.0, 5.0, 22.0};
        CHECK(F.SetupExperiment(c, fmi2True, 1e-6, 0, fmi2False, 0) == fmi2OK, "setup");
        for (int i = 0; i < 3; i++)
            fmud_set(&F, c, n[i], v[i]);
        CHECK(F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK, "init");
        fmi2Component c3 = start(&log, &cb);
        size_t nb = (size_t)80 * NOUT * sizeof(double);
        double *e1 = malloc(nb), *e2 = malloc(nb);
        CHECK(run(c, 0.0, 8.0, h, e1), "rerun after reset");
        CHECK(run(c3, 0.0, 8.0, h, e2), "run in a new instance");
        CHECK(memcmp(e1, e2, nb) == 0, "reset + rerun identical to a fresh instance");
        F.FreeInstance(c3);
        free(e1);
        free(e2);
    }
    F.FreeFMUstate(c2, &s2);
    F.FreeInstance(c);
    F.FreeInstance(c2);
    free(a); free(b); free(d); free(buf); free(buf2);
    fmud_close(&F);
    return tu_finish("fmu.state");
}
