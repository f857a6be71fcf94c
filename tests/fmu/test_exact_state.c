/* FMU states that change nothing: a run that takes states at random points (and a rollback
 * host that restores the state it just took before every step) is bit-identical to a run
 * that takes none; a replay from any of those states is bit-identical to the original
 * continuation in the same instance, in a second instance, after serialization into a
 * fresh one, and in another process (this program run again with --replay); a state taken
 * again into the same state object is the one a new object gets. Twice: the Adams path with
 * a controller's small commands at every point, and
 * a stiff fin actuator that sends the integrator to BDF with Newton iteration (Jacobian,
 * Newton matrix and their ages in the state). The reference is the run without states:
 * every output compared byte for byte. Needs exact snapshots (a build with SUNDIALS' source
 * tree); otherwise it is skipped with the reason. */
#include <math.h>
#include <stdint.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"
#include "integrator.h"
#include "testutil.h"

#define NSTEP 800   /* 40 s at 0.05 s */
#define H 0.05
#define NKEEP 4     /* states kept for the replays */

static fmud_fmu F;
static fmi2ValueReference OUT[1024];
static size_t NOUT;

/* The manoeuvre: a rudder step, a stern-plane step, a current, and a controller's small
 * stern-plane commands at every point (CVODE continues through them, cosim.c). */
static void inputs_at(fmi2Component c, double t)
{
    fmud_set(&F, c, "delta_r", t >= 2.0 ? 0.07 : 0.0);
    fmud_set(&F, c, "delta_s", (t >= 9.0 ? -0.05 : 0.0) + 2e-5 * sin(3.0 * t));
    fmud_set(&F, c, "current_east", t >= 20.0 ? 0.3 : 0.0);
}

static fmi2Component start(fmi2CallbackFunctions *cb, int stiff)
{
    const char *n[] = {"u0", "z0", "n", "fin_time_constant"};
    const double v[] = {1.54, 5.0, 22.0, 1e-4};
    return fmud_start(&F, "exact", cb, 1e-6, n, v, stiff ? 4 : 3);
}

/* A small deterministic generator (the points where states are taken). */
static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* One step k (from t = k H) with the manoeuvre's inputs, its outputs into rec[k]. */
static int step(fmi2Component c, int k, double *rec)
{
    inputs_at(c, k * H);
    return F.DoStep(c, k * H, H, fmi2True) == fmi2OK &&
           F.GetReal(c, OUT, NOUT, rec + (size_t)k * NOUT) == fmi2OK;
}

/* Steps k0..NSTEP-1 into rec; 1 if all succeeded. */
static int run(fmi2Component c, int k0, double *rec)
{
    int ok = 1;
    for (int k = k0; k < NSTEP && ok; k++)
        ok = step(c, k, rec);
    return ok;
}

/* Steps k0.. compared with ref from k0 on. */
static int same_from(const double *ref, const double *rec, int k0)
{
    const size_t off = (size_t)k0 * NOUT;
    return memcmp(ref + off, rec + off, ((size_t)NSTEP * NOUT - off) * sizeof *ref) == 0;
}

/* Child process: deserializes the state in file into a fresh instance, runs from step k
 * and writes the outputs of all steps (zeros before k) to out. */
static int replay_child(const char *file, int k, const char *out)
{
    FILE *f = fopen(file, "rb");
    if (!f)
        return 1;
    static fmi2Byte buf[1 << 20];
    const size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    const size_t bytes = (size_t)NSTEP * NOUT * sizeof(double);
    double *rec = calloc(1, bytes);
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(&F, "child", &cb, 0);
    fmi2FMUstate d = NULL;
    int ok = rec && c && F.DeSerializeFMUstate(c, buf, n, &d) == fmi2OK &&
             F.SetFMUstate(c, d) == fmi2OK && run(c, k, rec);
    FILE *o = ok ? fopen(out, "wb") : NULL;
    ok = o && fwrite(rec, 1, bytes, o) == bytes;
    if (o)
        ok &= fclose(o) == 0;
    if (!ok)
        fprintf(stderr, "replay child: %s\n", log.text);
    F.FreeFMUstate(c, &d);
    F.FreeInstance(c);
    free(rec);
    return ok ? 0 : 1;
}

/* Replays the serialized state buf (taken before step k) in another process; 1 if its
 * outputs are ref's. */
static int replay_elsewhere(const fmi2Byte *buf, size_t sz, int k, const double *ref)
{
    char self[1024], in[64], out[64], cmd[1400];
    const ssize_t m = readlink("/proc/self/exe", self, sizeof self - 1);
    if (m <= 0)
        return 0;
    self[m] = '\0';
    snprintf(in, sizeof in, "exact_state_%ld_in.bin", (long)getpid());
    snprintf(out, sizeof out, "exact_state_%ld_out.bin", (long)getpid());
    FILE *f = fopen(in, "wb");
    int ok = f && fwrite(buf, 1, sz, f) == sz;
    if (f)
        ok &= fclose(f) == 0;
    snprintf(cmd, sizeof cmd, "'%s' --replay %s %d %s", self, in, k, out);
    ok = ok && system(cmd) == 0;
    const size_t bytes = (size_t)NSTEP * NOUT * sizeof(double);
    double *rec = malloc(bytes);
    f = ok && rec ? fopen(out, "rb") : NULL;
    ok = f && fread(rec, 1, bytes, f) == bytes && same_from(ref, rec, k);
    if (f)
        fclose(f);
    free(rec);
    remove(in);
    remove(out);
    return ok;
}

static void scenario(int stiff)
{
    const char *what = stiff ? "stiff (BDF)" : "Adams";
    const size_t bytes = (size_t)NSTEP * NOUT * sizeof(double);
    double *ref = malloc(bytes), *rec = malloc(bytes);
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);

    /* 1. the reference: no state ever taken */
    fmi2Component a = start(&cb, stiff);
    CHECK(a && ref && rec && run(a, 0, ref), "%s: reference run: %s", what, log.text);
    F.FreeInstance(a);

    /* 2. states at random points (about one step in three, into one reused state, and
       NKEEP kept), and at every 50th step a rollback: restore the state just taken */
    fmi2Component c = start(&cb, stiff);
    fmi2FMUstate reuse = NULL, keep[NKEEP] = {NULL};
    int keep_k[NKEEP], nkeep = 0, ok = c != NULL;
    uint32_t seed = stiff ? 7u : 3u;
    for (int k = 0; k < NSTEP && ok; k++) {
        if (lcg(&seed) % 3 == 0)
            ok &= F.GetFMUstate(c, &reuse) == fmi2OK;
        if (k % 50 == 25) {
            ok &= F.GetFMUstate(c, &reuse) == fmi2OK && F.SetFMUstate(c, reuse) == fmi2OK;
        }
        if (nkeep < NKEEP && k >= 10 && lcg(&seed) % 97 == 0) {
            keep_k[nkeep] = k;
            ok &= F.GetFMUstate(c, &keep[nkeep++]) == fmi2OK;
        }
        ok &= step(c, k, rec);
    }
    CHECK(ok && nkeep == NKEEP, "%s: run taking states (%d kept): %s", what, nkeep, log.text);
    CHECK(ok && memcmp(ref, rec, bytes) == 0,
          "%s: a run that takes states is bit-identical to one that takes none", what);

    fmi2Component c2 = start(&cb, stiff), c3 = fmud_instantiate(&F, "fresh", &cb, 0);
    CHECK(c2 && c3, "%s: more instances", what);
    for (int i = 0; i < nkeep && c2 && c3; i++) {
        const int k = keep_k[i];
        /* 3. replay in the same instance */
        memset(rec, 0, bytes);
        CHECK(F.SetFMUstate(c, keep[i]) == fmi2OK && run(c, k, rec) && same_from(ref, rec, k),
              "%s: replay from step %d in the same instance is bit-identical", what, k);
        /* 4. in a second instance (which has run a manoeuvre of its own) */
        memset(rec, 0, bytes);
        CHECK(F.SetFMUstate(c2, keep[i]) == fmi2OK && run(c2, k, rec) && same_from(ref, rec, k),
              "%s: replay from step %d in a second instance is bit-identical: %s", what, k,
              log.text);
        /* 5. serialized, deserialized in a fresh instance */
        size_t sz = 0;
        fmi2Byte *buf = NULL;
        fmi2FMUstate d = NULL;
        CHECK(F.SerializedFMUstateSize(c, keep[i], &sz) == fmi2OK && (buf = malloc(sz)) &&
              F.SerializeFMUstate(c, keep[i], buf, sz) == fmi2OK &&
              F.DeSerializeFMUstate(c3, buf, sz, &d) == fmi2OK, "%s: serialize: %s", what,
              log.text);
        memset(rec, 0, bytes);
        CHECK(d && F.SetFMUstate(c3, d) == fmi2OK && run(c3, k, rec) && same_from(ref, rec, k),
              "%s: replay from step %d after serialization is bit-identical: %s", what, k,
              log.text);
        if (i == 0) {
            CHECK(buf && replay_elsewhere(buf, sz, k, ref),
                  "%s: replay from step %d in another process is bit-identical", what, k);
            /* a state of the previous format (version 3, which restarted CVODE) is refused
               with a message naming both versions */
            fmi2FMUstate old = NULL;
            uint32_t v3 = 3;
            fmud_log_clear(&log);
            if (buf && sz > 12) {
                memcpy(buf + 8, &v3, sizeof v3);
                CHECK(F.DeSerializeFMUstate(c3, buf, sz, &old) == fmi2Error && !old &&
                          strstr(log.text, "version 3, this FMU reads version 4"),
                      "%s: a version-3 state is refused by version: %s", what, log.text);
            }
        }
        F.FreeFMUstate(c3, &d);
        free(buf);
    }
    for (int i = 0; i < nkeep; i++)
        F.FreeFMUstate(c, &keep[i]);
    F.FreeFMUstate(c, &reuse);
    F.FreeInstance(c);
    F.FreeInstance(c2);
    F.FreeInstance(c3);
    free(ref);
    free(rec);
}

/* The image of state st (malloc'd, *sz bytes), or NULL. */
static fmi2Byte *image_of(fmi2Component c, fmi2FMUstate st, size_t *sz)
{
    fmi2Byte *buf = NULL;
    if (F.SerializedFMUstateSize(c, st, sz) != fmi2OK || !(buf = malloc(*sz)) ||
        F.SerializeFMUstate(c, st, buf, *sz) != fmi2OK) {
        free(buf);
        return NULL;
    }
    return buf;
}

/* A state taken again into the same state object, which copies only what changed since
 * its last take (the values while no input was set, the fixed fields of CVODE's memory),
 * holds the bytes of a state taken into a new object, at every step of a run that sets
 * the inputs only now and then, restarts CVODE on their jumps and rolls back. */
static void reuse_is_fresh(int stiff)
{
    const char *what = stiff ? "stiff (BDF)" : "Adams";
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = start(&cb, stiff);
    fmi2FMUstate reuse = NULL;
    int ok = c != NULL, differ = 0, taken = 0;
    for (int k = 0; k < NSTEP && ok; k++) {
        fmi2FMUstate fresh = NULL;
        size_t na = 0, nb = 0;
        ok = F.GetFMUstate(c, &reuse) == fmi2OK && F.GetFMUstate(c, &fresh) == fmi2OK;
        fmi2Byte *a = ok ? image_of(c, reuse, &na) : NULL, *b = ok ? image_of(c, fresh, &nb) : NULL;
        ok = ok && a && b;
        differ += ok && (na != nb || memcmp(a, b, na) != 0);
        taken += ok;
        free(a);
        free(b);
        F.FreeFMUstate(c, &fresh);
        if (ok && k % 50 == 25)
            ok = F.SetFMUstate(c, reuse) == fmi2OK;
        if (ok && k % 7 == 0)
            inputs_at(c, k * H);
        ok = ok && F.DoStep(c, k * H, H, fmi2True) == fmi2OK;
    }
    CHECK(ok && taken == NSTEP, "%s: the run taking states twice at every step: %s", what,
          log.text);
    CHECK(differ == 0, "%s: a state taken again into the same object is the state a new object "
          "gets (%d of %d steps differ)", what, differ, taken);
    F.FreeFMUstate(c, &reuse);
    F.FreeInstance(c);
}

/* A replay in a second instance from the state taken before each of the first NEARLY steps
 * (the switch to BDF, its first steps before and after a restart, the Jacobian's copy CVODE
 * allocates at the first one) is bit-identical to the run without states for REPLAY steps. */
#define NEARLY 120
#define REPLAY 6
static void replay_every_step(int stiff)
{
    const char *what = stiff ? "stiff (BDF)" : "Adams";
    const size_t bytes = (size_t)(NEARLY + REPLAY) * NOUT * sizeof(double);
    double *ref = malloc(bytes), *rec = malloc(bytes), *own = malloc(bytes);
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component a = start(&cb, stiff);
    int ok = a && ref && rec && own, bad = -1;
    for (int k = 0; k < NEARLY + REPLAY && ok; k++)
        ok = step(a, k, ref);
    if (a)
        F.FreeInstance(a);
    fmi2Component c = start(&cb, stiff), c2 = start(&cb, stiff);
    ok = ok && c && c2;
    for (int k = 0; k < NEARLY && ok; k++) {
        fmi2FMUstate st = NULL;
        ok = F.GetFMUstate(c, &st) == fmi2OK && F.SetFMUstate(c2, st) == fmi2OK;
        for (int j = k; j < k + REPLAY && ok; j++)
            ok = step(c2, j, rec);
        if (ok && bad < 0 &&
            memcmp(rec + (size_t)k * NOUT, ref + (size_t)k * NOUT,
                   (size_t)REPLAY * NOUT * sizeof(double)) != 0)
            bad = k;
        F.FreeFMUstate(c, &st);
        ok = ok && step(c, k, own);
    }
    CHECK(ok, "%s: replays from every step: %s", what, log.text);
    CHECK(ok && bad < 0, "%s: a replay in a second instance from the state before each of the "
          "first %d steps is bit-identical (first difference from step %d)", what, NEARLY, bad);
    if (c)
        F.FreeInstance(c);
    if (c2)
        F.FreeInstance(c2);
    free(ref);
    free(rec);
    free(own);
}

int main(int argc, char **argv)
{
    const char *why = "";
    if (!integ_snapshot_exact(&why)) {
        printf("fmu.exact_state: SKIPPED: %s\n", why);
        return 77;
    }
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.exact_state");
    }
    for (size_t i = 0; i < F.nvars; i++)
        if (strcmp(F.vars[i].causality, "output") == 0)
            OUT[NOUT++] = F.vars[i].vr;
    if (argc == 5 && strcmp(argv[1], "--replay") == 0)
        return replay_child(argv[2], atoi(argv[3]), argv[4]);
    scenario(0);
    scenario(1);
    reuse_is_fresh(0);
    reuse_is_fresh(1);
    replay_every_step(0);
    replay_every_step(1);
    fmud_close(&F);
    return tu_finish("fmu.exact_state");
}
