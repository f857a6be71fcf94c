/* Full call sequences as real importers make them (fmusim of the Reference-FMUs, FMPy's
 * simulate_fmu, OMSimulator), on both FMUs. Each must run without an error, with valid
 * logger arguments, and hold the trimmed steady run (the FMU starts in the equilibrium the
 * model's trim found, so speed and depth must stay put). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

static double get(const fmud_fmu *f, fmi2Component c, const char *n) { return fmud_get(f, c, n); }

/* Reference-FMUs fmusim (v0.0.39 fmusim_fmi2_cs): instantiate, setupExperiment with its
 * tolerance, start values in instantiated, enter/exit init, then doStep(t, h, true) and
 * getReal of every output after each step, terminate. */
static void fmusim_like(const fmud_fmu *f)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(f, "fmusim", &cb, 0);
    CHECK(c != NULL, "%s: instantiate", f->id);
    if (!c) return;
    CHECK(f->SetupExperiment(c, fmi2True, 1e-7, 0.0, fmi2True, 10.0) == fmi2OK, "setup");
    CHECK(fmud_set(f, c, "trim_speed", 1.5) == fmi2OK, "start value trim_speed");
    CHECK(f->EnterInitializationMode(c) == fmi2OK, "enter init");
    CHECK(f->ExitInitializationMode(c) == fmi2OK, "exit init: %s", log.text);
    CHECK(get(f, c, "rtol") == 1e-7, "setupExperiment's tolerance became rtol: %g", get(f, c, "rtol"));
    const double u0 = get(f, c, "u"), z0 = get(f, c, "z"), n_trim = get(f, c, "trim_n");
    CHECK_NEAR(get(f, c, "U"), 1.5, 1e-9, "trimmed speed through the water");
    CHECK(n_trim > 0, "trim propeller speed %g", n_trim);
    CHECK_NEAR(get(f, c, "n"), n_trim, 0, "n takes the trim value");
    fmi2ValueReference out[1024];
    size_t nout = 0;
    for (size_t i = 0; i < f->nvars && nout < 1024; i++)
        if (strcmp(f->vars[i].causality, "output") == 0)
            out[nout++] = f->vars[i].vr;
    double *val = calloc(nout, sizeof *val);
    double t = 0, h = 0.05;
    int ok = 1, finite = 1;
    for (int k = 0; k < 200; k++) {
        ok &= f->DoStep(c, t, h, fmi2True) == fmi2OK;
        t = (k + 1) * h;
        ok &= f->GetReal(c, out, nout, val) == fmi2OK;
        for (size_t i = 0; i < nout; i++)
            finite &= isfinite(val[i]) != 0;
    }
    CHECK(ok, "%s: all steps OK: %s", f->id, log.text);
    CHECK(finite, "all outputs finite");
    CHECK_NEAR(get(f, c, "u"), u0, 2e-3 * u0, "steady speed after 10 s");
    CHECK_NEAR(get(f, c, "z"), z0, 0.05, "steady depth after 10 s");
    fmi2Real tl;
    CHECK(f->GetRealStatus(c, fmi2LastSuccessfulTime, &tl) == fmi2OK && fabs(tl - 10.0) < 1e-9,
          "last successful time %g", tl);
    CHECK(f->Terminate(c) == fmi2OK, "terminate");
    f->FreeInstance(c);
    CHECK(log.bad_args == 0 && log.errors == 0, "%s: logger use: %s", f->id, log.text);
    free(val);
}

/* FMPy simulate_fmu (fmi2, co-simulation): instantiate with loggingOn and debug logging for
 * all categories, setupExperiment(tolerance undefined, start), start values in instantiated
 * and again in initialization mode, inputs applied before each doStep(t, h), the
 * communication point computed as n * h. */
static void fmpy_like(const fmud_fmu *f)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(f, "fmpy", &cb, 1);
    CHECK(c != NULL, "%s: instantiate", f->id);
    if (!c) return;
    CHECK(f->SetDebugLogging(c, fmi2True, 0, NULL) == fmi2OK, "debug logging");
    CHECK(f->SetupExperiment(c, fmi2True, 1e-4, 0.0, fmi2False, 0.0) == fmi2OK, "setup");
    CHECK(fmud_set(f, c, "rtol", 1e-8) == fmi2OK, "explicit rtol");
    CHECK(fmud_set(f, c, "z0", 10.0) == fmi2OK, "z0");
    CHECK(fmud_set(f, c, "u0", 1.0) == fmi2OK, "u0");
    CHECK(f->EnterInitializationMode(c) == fmi2OK, "enter init");
    CHECK(fmud_set(f, c, "n", 20.0) == fmi2OK, "n in init");
    CHECK(f->ExitInitializationMode(c) == fmi2OK, "exit init: %s", log.text);
    CHECK_NEAR(get(f, c, "z"), 10.0, 0, "z0 applied");
    CHECK(get(f, c, "rtol") == 1e-8, "an explicitly set rtol wins over the experiment tolerance");
    const double h = 0.1;
    int ok = 1;
    for (int k = 0; k < 50; k++) {
        double t = k * h;
        ok &= fmud_set(f, c, "delta_r", t >= 2.0 ? 0.1 : 0.0) == fmi2OK;
        ok &= f->DoStep(c, t, h, fmi2True) == fmi2OK;
    }
    CHECK(ok, "%s: steps: %s", f->id, log.text);
    CHECK(isfinite(get(f, c, "psi")), "heading finite");
    CHECK(f->Terminate(c) == fmi2OK, "terminate");
    f->FreeInstance(c);
    CHECK(log.bad_args == 0 && log.errors == 0, "%s: logger use", f->id);
    CHECK(log.count > 0, "loggingOn gives messages");
}

/* OMSimulator: four-slash resource URI, setupExperiment without tolerance and stop time,
 * every input set in initialization mode, initial unknowns read before leaving it, then
 * per step: set all inputs, doStep, get all outputs. */
static void omsimulator_like(const fmud_fmu *f)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    char uri[2300];
    snprintf(uri, sizeof uri, "file:///%s/resources", f->dir);
    fmi2Component c = f->Instantiate("oms", fmi2CoSimulation, f->guid, uri, &cb, fmi2False, fmi2False);
    CHECK(c != NULL, "%s: instantiate with %s", f->id, uri);
    if (!c) return;
    CHECK(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setup");
    CHECK(fmud_set(f, c, "trim_speed", 1.5) == fmi2OK, "trim_speed");
    CHECK(f->EnterInitializationMode(c) == fmi2OK, "enter init");
    /* initial unknowns during initialization */
    double U = get(f, c, "U"), tn = get(f, c, "trim_n");
    CHECK_NEAR(U, 1.5, 1e-9, "initial unknown U in init mode");
    CHECK(tn > 0, "calculated parameter trim_n in init mode: %g", tn);
    CHECK(fmud_set(f, c, "n", tn) == fmi2OK, "inputs set in init mode (connected values)");
    CHECK(fmud_set(f, c, "current_east", 0.0) == fmi2OK, "current");
    CHECK(f->ExitInitializationMode(c) == fmi2OK, "exit init: %s", log.text);
    /* a connected controller holding the trim: the trim fin angles, zero current */
    const char *ins[] = {"delta_r", "delta_s", "delta_b", "current_north", "current_east", "current_down"};
    const double val[] = {get(f, c, "trim_delta_r"), get(f, c, "trim_delta_s"),
                          get(f, c, "trim_delta_b"), 0, 0, 0};
    int ok = 1;
    double t = 0;
    for (int k = 0; k < 100; k++) {
        for (int i = 0; i < 6; i++)
            ok &= fmud_set(f, c, ins[i], val[i]) == fmi2OK;
        ok &= fmud_set(f, c, "n", tn) == fmi2OK;
        ok &= f->DoStep(c, t, 0.05, fmi2True) == fmi2OK;
        t += 0.05;
        ok &= isfinite(get(f, c, "x")) && isfinite(get(f, c, "U"));
    }
    CHECK(ok, "%s: steps: %s", f->id, log.text);
    CHECK_NEAR(get(f, c, "U"), 1.5, 3e-3, "steady after 5 s with the same inputs");
    CHECK(f->Terminate(c) == fmi2OK, "terminate");
    f->FreeInstance(c);
    CHECK(log.bad_args == 0 && log.errors == 0, "%s: logger use", f->id);
}

/* A host written with FMI 3 habits: no allocator, no free, no environment, no logger. */
static void bare_host(const fmud_fmu *f)
{
    fmi2CallbackFunctions none = {NULL, NULL, NULL, NULL, NULL};
    fmi2Component c = fmud_instantiate(f, NULL, &none, 1);
    CHECK(c != NULL, "%s: instantiate without callbacks or instance name", f->id);
    if (!c) return;
    CHECK(f->SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK, "setup");
    CHECK(f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK, "init");
    CHECK(f->DoStep(c, 0, 1.0, fmi2True) == fmi2OK, "step");
    CHECK(f->DoStep(c, 0, -1.0, fmi2True) == fmi2Error, "an error without a logger is no crash");
    f->FreeInstance(c);
}

int main(void)
{
    const char *ids[] = {"REMUS100", "NPSAUV2"};
    for (int i = 0; i < 2; i++) {
        char dir[1024], err[512];
        snprintf(dir, sizeof dir, "%s/%s", AUV_FMU_ROOT, ids[i]);
        fmud_fmu f;
        if (fmud_open(&f, dir, err, sizeof err) != 0) {
            CHECK(0, "%s", err);
            continue;
        }
        CHECK(strcmp(f.GetVersion(), "2.0") == 0, "version");
        CHECK(strcmp(f.GetTypesPlatform(), "default") == 0, "types platform");
        fmusim_like(&f);
        fmpy_like(&f);
        omsimulator_like(&f);
        bare_host(&f);
        fmud_close(&f);
    }
    return tu_finish("fmu.sequences");
}
