/* Replay of OMSimulator's co-simulation component (OMSimulator master:
 * src/OMSimulatorLib/ComponentFMUCS.cpp instantiate / initialize / stepUntil / reset /
 * saveState / restoreState / terminate, Component.cpp fmi2logger) through fmi4c
 * (src/fmi4c.c fmi4c_loadUnzippedFmu / fmi2_instantiate), with the vehicle as component
 * "vehicle" of a weakly coupled system and its inputs fed by a connected controller:
 *
 *  - resource URI: "file:///" + the absolute unzip folder + "/resources", no encoding: four
 *    slashes, spaces as they are;
 *  - fmi2_instantiate(fmu, fmi2CoSimulation, logger, calloc, free, stepFinished = NULL,
 *    componentEnvironment = NULL, visible = fmi2True, loggingOn = fmi2True); instance name
 *    = the component's name; the logger returns at once for fmi2OK unless debug logging is
 *    on, else vsnprintf into 1000 bytes and strrchr on the instance name;
 *  - start values (Boolean, Integer, Real) in the instantiated state, then
 *    fmi2SetupExperiment(fmi2True, 1e-4, start, fmi2False, 1.0), enter initialization;
 *    the system reads the outputs and sets the connected inputs in initialization mode,
 *    then exit initialization;
 *  - per master step: set the connected inputs, fmi2DoStep(time, hdef, fmi2True) with
 *    hdef = tNext - time and time += hdef (the master's clock is a running sum), outputs;
 *  - oms_reset: fmi2Reset, fmi2SetupExperiment, enter initialization again (start values
 *    are not re-applied);
 *  - saveState / restoreState (rollback): fmi2GetFMUstate, fmi2SetFMUstate, redo the step;
 *  - terminate: freeState (fmi2FreeFMUstate), fmi2Terminate, fmi2FreeInstance.
 *
 * Correctness: with the controller holding the trim, the run is the exact straight level
 * run (independent kinematics); the coefficient set comes from the four-slash, unencoded URI
 * (a marked copy in a folder with a space); the run after oms_reset is the trimmed run of
 * the defaults (start values gone), the default set's and the first run's values differ;
 * a rolled-back step redone is bit-identical. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;
static int oms_debug; /* --logLevel debug */
static struct {
    int calls, formatted, bad, errors;
    char last[1200];
} OMS;

/* Component.cpp oms::fmi2logger */
static void oms_fmi2logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                           fmi2String category, fmi2String message, ...)
{
    OMS.calls++;
    if (env != NULL)
        OMS.bad++;
    if ((status == fmi2OK || status == fmi2Pending) && !oms_debug)
        return;
    char msg[1000];
    va_list argp;
    va_start(argp, message);
    vsnprintf(msg, sizeof msg, message, argp);
    va_end(argp);
    if (!instanceName || !category) { /* std::string(NULL) in the real logger */
        OMS.bad++;
        return;
    }
    const char *lastSlash = strrchr(instanceName, '/'); /* Flags::SuppressPath */
    (void)lastSlash;
    if (strcmp(instanceName, "vehicle") != 0)
        OMS.bad++;
    OMS.formatted++;
    if (status >= fmi2Error)
        OMS.errors++;
    snprintf(OMS.last, sizeof OMS.last, "[%d] %s/%s: %s", (int)status, instanceName, category, msg);
}

/* SystemWC: initialize + stepUntil(stop) with a fixed master step; a and b receive the
 * motion at the start and end. Returns 1 if every call returned fmi2OK. */
static int run_system(fmi2Component c, double stop, double step, rel_snap *a, rel_snap *b,
                      double *clock)
{
    int ok = 1;
    double in[REL_NINPUT];
    /* initialization: outputs read, connections resolved, inputs set, in init mode */
    ok &= isfinite(fmud_get(&F, c, "U")) && isfinite(fmud_get(&F, c, "x"));
    rel_trim_inputs(&F, c, in); /* the connected controller holds the trim */
    ok &= rel_set_inputs(&F, c, in);
    ok &= F.ExitInitializationMode(c) == fmi2OK;
    ok &= rel_snap_get(&F, c, 0.0, a) == 0;
    double time = 0.0;
    while (time < stop) {
        double tNext = time + step;
        if (tNext > stop)
            tNext = stop;
        ok &= rel_set_inputs(&F, c, in);
        const double hdef = (tNext - time) / 1.0;
        ok &= F.DoStep(c, time, hdef, fmi2True) == fmi2OK;
        time += hdef;
        ok &= isfinite(fmud_get(&F, c, "x"));
    }
    *clock = time;
    ok &= rel_snap_get(&F, c, time, b) == 0;
    return ok;
}

int main(void)
{
    char tree[4096], uri[4300];
    /* in practice a subfolder of OMSimulator's temp folder; one level with a space here */
    if (rel_replay_open(&F, "oms temp vehicle", tree, sizeof tree) != 0)
        return tu_finish("reliability.replay_omsimulator");
    snprintf(uri, sizeof uri, "file:///%s/resources", tree); /* fmi4c: "file:///" + abs path */
    CHECK(strncmp(uri, "file:////", 9) == 0 && strchr(uri, ' '), "fmi4c's spelling: %s", uri);

    for (oms_debug = 0; oms_debug < 2; oms_debug++) {
        memset(&OMS, 0, sizeof OMS);
        fmi2CallbackFunctions cb = {oms_fmi2logger, calloc, free, NULL, NULL};
        fmi2Component c = F.Instantiate("vehicle", fmi2CoSimulation, F.guid, uri, &cb, fmi2True, fmi2True);
        CHECK(c != NULL, "fmi2_instantiate with %s: %s", uri, OMS.last);
        if (!c)
            continue;
        /* start values from the SSV: Integer, then Real */
        const fmi2ValueReference vwc = fmud_vr(&F, "wave_components");
        const fmi2Integer nwc = 16;
        CHECK(F.SetInteger(c, &vwc, 1, &nwc) == fmi2OK, "Integer start value");
        CHECK(fmud_set(&F, c, "trim_speed", 1.54) == fmi2OK && fmud_set(&F, c, "z0", 5.0) == fmi2OK,
              "Real start values");
        CHECK(F.SetupExperiment(c, fmi2True, 1e-4, 0.0, fmi2False, 1.0) == fmi2OK, "setupExperiment");
        CHECK(F.EnterInitializationMode(c) == fmi2OK, "enterInitializationMode");
        CHECK_NEAR(fmud_get(&F, c, "Xuu"), REL_REPLAY_XUU, 0,
                   "the coefficient set came through the URI");
        rel_snap a, b, a2, b2;
        double clock = 0;
        CHECK(run_system(c, 60.0, 0.1, &a, &b, &clock), "system run: %s", OMS.last);
        fmi2Real tl = -1;
        CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &tl) == fmi2OK && tl == clock,
              "the FMU's clock equals the master's running sum (%.17g vs %.17g)", tl, clock);
        CHECK_NEAR(a.m[2], 5.0, 0, "z0 applied");
        CHECK(fmud_get(&F, c, "rtol") == 1e-4, "OMSimulator's tolerance became rtol");
        rel_check_steady(&a, &b, 1.54, "OMSimulator system run");

        /* rollback: saveState, step, restoreState, redo the step */
        fmi2FMUstate st = NULL;
        double in[REL_NINPUT];
        rel_trim_inputs(&F, c, in); /* the connected controller holds the trim */
        rel_snap s1, s2;
        CHECK(F.GetFMUstate(c, &st) == fmi2OK && st, "saveState");
        CHECK(rel_set_inputs(&F, c, in) && F.DoStep(c, clock, 0.1, fmi2True) == fmi2OK, "step");
        CHECK(rel_snap_get(&F, c, clock + 0.1, &s1) == 0, "outputs");
        CHECK(F.SetFMUstate(c, st) == fmi2OK, "restoreState");
        CHECK(rel_set_inputs(&F, c, in) && F.DoStep(c, clock, 0.1, fmi2True) == fmi2OK, "redo");
        CHECK(rel_snap_get(&F, c, clock + 0.1, &s2) == 0, "outputs");
        CHECK(memcmp(s1.m, s2.m, sizeof s1.m) == 0, "the redone step is bit-identical");

        /* oms_reset, and the system again: start values are not re-applied */
        CHECK(F.Reset(c) == fmi2OK, "fmi2Reset");
        CHECK(F.SetupExperiment(c, fmi2True, 1e-4, 0.0, fmi2False, 1.0) == fmi2OK, "setup again");
        CHECK(F.EnterInitializationMode(c) == fmi2OK, "enter init again");
        CHECK(fmud_get(&F, c, "trim_speed") == 0.0, "reset restored the start values");
        CHECK(run_system(c, 10.0, 0.1, &a2, &b2, &clock), "system run after reset: %s", OMS.last);
        /* the reference: a fresh instance of the same set with the same calls */
        {
            fmi2Component f = F.Instantiate("vehicle", fmi2CoSimulation, F.guid, uri, &cb, fmi2True,
                                            fmi2True);
            rel_snap fa, fb;
            double fclock = 0;
            CHECK(f && F.SetupExperiment(f, fmi2True, 1e-4, 0.0, fmi2False, 1.0) == fmi2OK &&
                  F.EnterInitializationMode(f) == fmi2OK &&
                  run_system(f, 10.0, 0.1, &fa, &fb, &fclock), "fresh instance");
            CHECK(memcmp(&fa, &a2, sizeof fa) == 0 && memcmp(&fb, &b2, sizeof fb) == 0,
                  "the run after oms_reset is bit-identical to a fresh instance's");
            CHECK(a2.m[6] == 0.0 && b2.m[6] == 0.0 && b2.m[2] == a2.m[2],
                  "the untrimmed vehicle (neutral in the replays' set) stays at rest, as it "
                  "would not had the reset kept trim_speed: u %g -> %g, z %g -> %g", a2.m[6],
                  b2.m[6], a2.m[2], b2.m[2]);
            if (f)
                F.FreeInstance(f);
        }
        CHECK(F.GetFMUstate(c, &st) == fmi2OK, "saveState into the same slot");

        /* terminate */
        CHECK(F.FreeFMUstate(c, &st) == fmi2OK && st == NULL, "freeState");
        CHECK(F.Terminate(c) == fmi2OK, "fmi2_terminate");
        F.FreeInstance(c);
        CHECK(OMS.bad == 0 && OMS.errors == 0, "logger: %d bad, %d errors: %s", OMS.bad, OMS.errors,
              OMS.last);
        CHECK(OMS.calls > 0, "loggingOn: the FMU logs (%d calls)", OMS.calls);
        if (oms_debug)
            CHECK(OMS.formatted == OMS.calls, "debug: every message formatted");
    }
    rel_replay_close(&F, tree);
    return tu_finish("reliability.replay_omsimulator");
}
