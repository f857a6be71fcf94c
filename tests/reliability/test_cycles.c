/* Lifecycle endurance: the shared object is loaded once, then N cycles of instantiate /
 * setupExperiment / enter-exit initialization / 10 steps / terminate / free (default 1000),
 * then a full manoeuvre (default 600 s: trimmed run, 10/10 zigzag with
 * the stern plane held at trim, straight run).
 * Every cycle must give bit-identical outputs (no state leaks between instances, no
 * uninitialised memory), and the resident set must not grow with the number of cycles.
 * Usage: reltest_cycles [cycles [manoeuvre_seconds]]; under valgrind the ctest
 * reliability.valgrind_cycles runs it in full (1000 cycles, 600 s). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rel_util.h"
#include "testutil.h"

/* Resident set size in bytes (0 when /proc is unavailable). */
static long rss_bytes(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, res = 0;
    if (!f)
        return 0;
    if (fscanf(f, "%ld %ld", &pages, &res) != 2)
        res = 0;
    fclose(f);
    return res * sysconf(_SC_PAGESIZE);
}

/* One cycle; out receives the motion outputs after the 10 steps. Returns 1 if every call
 * returned fmi2OK. */
static int cycle(const fmud_fmu *f, int k, double out[REL_NMOTION])
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const int logging = k % 10 == 0; /* every tenth cycle with loggingOn and all categories */
    fmi2Component c = fmud_instantiate(f, "cycle", &cb, logging);
    if (!c)
        return 0;
    int ok = f->SetupExperiment(c, fmi2True, 1e-6, 0.0, fmi2True, 1.0) == fmi2OK;
    ok &= fmud_set(f, c, "u0", 1.5) == fmi2OK && fmud_set(f, c, "z0", 5.0) == fmi2OK;
    ok &= f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK;
    const fmi2ValueReference vdr = fmud_vr(f, "delta_r"), vn = fmud_vr(f, "n");
    for (int s = 0; s < 10 && ok; s++) {
        const double dr = s >= 3 ? 0.15 : 0.0, n = 25.0;
        ok &= f->SetReal(c, &vdr, 1, &dr) == fmi2OK && f->SetReal(c, &vn, 1, &n) == fmi2OK;
        ok &= f->DoStep(c, 0.1 * s, 0.1, fmi2True) == fmi2OK;
    }
    fmi2ValueReference vr[REL_NMOTION];
    rel_motion_vrs(f, vr);
    ok &= f->GetReal(c, vr, REL_NMOTION, out) == fmi2OK;
    ok &= f->Terminate(c) == fmi2OK;
    f->FreeInstance(c);
    ok &= log.errors == 0 && log.bad_args == 0;
    ok &= logging ? log.count > 0 : log.count == 0;
    return ok;
}

/* Every 50th cycle also exercises the FMU-state functions and Reset on a live instance. */
static int state_cycle(const fmud_fmu *f)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(f, "state", &cb, 0);
    if (!c)
        return 0;
    int ok = f->SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK &&
             f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK &&
             f->DoStep(c, 0, 0.5, fmi2True) == fmi2OK;
    fmi2FMUstate s = NULL, d = NULL;
    size_t size = 0;
    ok &= f->GetFMUstate(c, &s) == fmi2OK && f->SerializedFMUstateSize(c, s, &size) == fmi2OK;
    char *buf = malloc(size ? size : 1);
    ok &= buf && f->SerializeFMUstate(c, s, buf, size) == fmi2OK &&
          f->DeSerializeFMUstate(c, buf, size, &d) == fmi2OK && f->SetFMUstate(c, d) == fmi2OK;
    ok &= f->DoStep(c, 0.5, 0.5, fmi2True) == fmi2OK && f->FreeFMUstate(c, &s) == fmi2OK &&
          f->FreeFMUstate(c, &d) == fmi2OK;
    free(buf);
    ok &= f->Reset(c) == fmi2OK && f->SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK &&
          f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK &&
          f->DoStep(c, 0, 0.5, fmi2True) == fmi2OK;
    /* freed without Terminate: a host that aborts a run */
    f->FreeInstance(c);
    return ok && log.errors == 0;
}

/* The manoeuvre; returns the number of failed calls. */
static void manoeuvre(const fmud_fmu *f, double T)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(f, "manoeuvre", &cb, 0);
    CHECK(c != NULL, "instantiate for the manoeuvre");
    if (!c)
        return;
    CHECK(f->SetupExperiment(c, fmi2True, 1e-6, 0.0, fmi2True, T) == fmi2OK, "setup");
    CHECK(fmud_set(f, c, "trim_speed", 1.5) == fmi2OK && fmud_set(f, c, "z0", 10.0) == fmi2OK,
          "start values");
    CHECK(f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK,
          "init: %s", log.text);
    const double dr_trim = fmud_get(f, c, "trim_delta_r"), n_trim = fmud_get(f, c, "trim_n");
    const double U_trim = fmud_get(f, c, "U");
    CHECK_NEAR(U_trim, 1.5, 1e-9, "trimmed start");
    const fmi2ValueReference vdr = fmud_vr(f, "delta_r");
    fmi2ValueReference vr[REL_NMOTION];
    rel_motion_vrs(f, vr);
    const double h = 0.05, zigzag_end = T - fmin(100.0, 0.5 * T);
    const long nsteps = lround(T / h);
    double out[REL_NMOTION], rudder = dr_trim;
    int bad_calls = 0, insane = 0, sign_changes = 0, last_sign = 0;
    double max_roll = 0, max_pitch = 0, max_U = 0, min_U = 1e9, U_10 = 0;
    for (long k = 0; k < nsteps; k++) {
        const double t = (double)k * h;
        if (t < zigzag_end && t >= 10.0) {
            /* 10/10 zigzag: rudder +-10 deg, switched every 20 s */
            const double want = (((long)((t - 10.0) / 20.0)) % 2 == 0 ? 1 : -1) * 10.0 * REL_PI / 180.0;
            rudder = want;
        } else {
            rudder = dr_trim;
        }
        bad_calls += f->SetReal(c, &vdr, 1, &rudder) != fmi2OK;
        bad_calls += f->DoStep(c, t, h, fmi2True) != fmi2OK;
        bad_calls += f->GetReal(c, vr, REL_NMOTION, out) != fmi2OK;
        for (int i = 0; i < REL_NMOTION; i++)
            insane += !isfinite(out[i]);
        const double U = fmud_get(f, c, "U");
        max_U = fmax(max_U, U);
        min_U = fmin(min_U, U);
        if (k == lround(10.0 / h) - 1)
            U_10 = U;
        max_roll = fmax(max_roll, fabs(out[3]));
        max_pitch = fmax(max_pitch, fabs(out[4]));
        const int sgn = out[11] > 1e-3 ? 1 : out[11] < -1e-3 ? -1 : 0;
        if (sgn && last_sign && sgn != last_sign)
            sign_changes++;
        if (sgn)
            last_sign = sgn;
    }
    CHECK(bad_calls == 0, "%d failed calls in the manoeuvre: %s", bad_calls, log.text);
    CHECK(insane == 0, "%d non-finite outputs", insane);
    fmi2Real tl = -1;
    CHECK(f->GetRealStatus(c, fmi2LastSuccessfulTime, &tl) == fmi2OK && fabs(tl - T) < 1e-9 * T,
          "last successful time %.17g, expected %g", tl, T);
    /* a 10 deg rudder on a 1.5 m/s torpedo: moderate roll and pitch, never a capsize */
    CHECK(max_roll < 0.5 && max_pitch < 0.5, "bounded attitude: roll %g, pitch %g rad", max_roll,
          max_pitch);
    /* each rudder switch reverses the yaw rate */
    const int switches = (int)((zigzag_end - 10.0) / 20.0);
    CHECK(sign_changes >= switches - 1, "yaw rate reversed %d times for %d rudder switches",
          sign_changes, switches);
    /* with the propeller held at its trim speed the vehicle cannot go faster than the
       straight level run at that speed (turning and pitching only add drag); it must not
       stall either */
    CHECK(max_U <= U_trim * 1.01 && min_U > 0.3, "speed within (0.3, %g] m/s: %g..%g", U_trim * 1.01,
          min_U, max_U);
    CHECK_NEAR(U_10, U_trim, 1e-3, "the trimmed equilibrium holds for the first 10 s");
    CHECK_NEAR(fmud_get(f, c, "n"), n_trim, 0, "the propeller input kept its trim value");
    CHECK(f->Terminate(c) == fmi2OK, "terminate");
    f->FreeInstance(c);
    CHECK(log.bad_args == 0, "logger arguments");
}

int main(int argc, char **argv)
{
    const int ncycles = argc > 1 ? atoi(argv[1]) : 1000;
    const double T = argc > 2 ? atof(argv[2]) : 600.0;
    fmud_fmu f;
    if (rel_open(&f, "REMUS100") != 0)
        return tu_finish("reliability.cycles");
    double t0 = rel_now(), ref[REL_NMOTION], out[REL_NMOTION];
    long rss_early = 0;
    int failed = 0, differ = 0;
    for (int k = 0; k < ncycles; k++) {
        if (!cycle(&f, k, k == 0 ? ref : out)) {
            if (failed++ < 5)
                CHECK(0, "cycle %d failed", k);
            continue;
        }
        if (k > 0 && memcmp(out, ref, sizeof out) != 0 && differ++ < 5)
            CHECK(0, "cycle %d differs from cycle 0 (x %.17g vs %.17g)", k, out[0], ref[0]);
        if (k % 50 == 25 && !state_cycle(&f))
            CHECK(0, "state cycle at %d failed", k);
        if (k == ncycles / 10)
            rss_early = rss_bytes();
    }
    const long rss_late = rss_bytes();
    const double t1 = rel_now();
    CHECK(failed == 0 && differ == 0, "%d failed, %d differing cycles of %d", failed, differ,
          ncycles);
    CHECK(ref[0] > 1.0 && ref[0] < 2.0 && ref[5] < 0.0,
          "1 s at about 1.5 m/s with a port rudder: x %g m, psi %g rad", ref[0], ref[5]);
    /* a leak of even one coefficient set per instance would add megabytes over 900 cycles;
     * under AddressSanitizer the freed-memory quarantine grows the resident set by design,
     * and its leak checker at exit takes this check's place */
#if defined(__SANITIZE_ADDRESS__)
    const int rss_meaningful = 0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    const int rss_meaningful = 0;
#else
    const int rss_meaningful = 1;
#endif
#else
    const int rss_meaningful = 1;
#endif
    if (rss_meaningful && ncycles >= 200 && rss_early > 0)
        CHECK(rss_late - rss_early < 4L * 1024 * 1024,
              "resident set grew by %ld kB between cycle %d and %d", (rss_late - rss_early) / 1024,
              ncycles / 10, ncycles);
    printf("cycles: %d in %.2f s (%.2f ms each), RSS %ld -> %ld kB\n", ncycles, t1 - t0,
           1e3 * (t1 - t0) / (ncycles ? ncycles : 1), rss_early / 1024, rss_late / 1024);
    manoeuvre(&f, T);
    printf("manoeuvre: %g s simulated in %.2f s\n", T, rel_now() - t1);
    fmud_close(&f);
    return tu_finish("reliability.cycles");
}
