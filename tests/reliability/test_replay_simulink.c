/* Replays of Simulink FMU blocks running the vehicle as a co-simulation FMU.
 *
 * 1. FMI Kit for Simulink (CATIA-Systems/FMIKit-Simulink, the open-source FMU S-function:
 *    src/sfun_fmurun.c instantiate / initialize / mdlOutputs / mdlUpdate / mdlEnable /
 *    mdlTerminate, src/FMI2.c):
 *    - resource URI "file://" + the unzip folder + "/resources": no percent-encoding (a
 *      space stays a space), no trailing slash; instance name = the block path
 *      (ssGetPath, e.g. "auv_sim/REMUS100 FMU"); visible = false; loggingOn = the block's
 *      debug-logging option; callbacks {logger (vsnprintf), calloc, free, NULL, the
 *      FMIInstance};
 *    - all block parameters set, fmi2SetupExperiment(relTol > 0, relTol, ssGetT,
 *      stopTime > time, ssGetTFinal): with the stop time "inf", stopTimeDefined = true
 *      and stopTime = +Inf; enter initialization;
 *    - mdlOutputs at the start time reads the outputs IN initialization mode (h = 0), and
 *      possibly several times per major step; mdlUpdate sets the inputs that changed (still
 *      in initialization mode at the first step); the first mdlOutputs with h > 0 calls
 *      fmi2ExitInitializationMode, then fmi2DoStep(time, h, fmi2True);
 *    - mdlEnable of a re-enabled subsystem: fmi2Reset, then the parameters, setup with the
 *      CURRENT simulation time as start time, enter initialization again;
 *    - mdlTerminate: fmi2Terminate, fmi2FreeInstance.
 * 2. MathWorks' built-in FMU block (closed source). Its documented co-simulation call
 *    order: fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate, the start values,
 *    fmi2SetupExperiment, enter initialization, outputs read before initialization ends,
 *    exit initialization at the first step, then per step the inputs, fmi2DoStep and the
 *    outputs; terminate and free at the end. Modelled here with stopTimeDefined = false,
 *    toleranceDefined = false, visible = false, loggingOn = false, and the URI in the
 *    single-slash form "file:/abs/path/resources/" (java.io.File.toURI(), which MATLAB's
 *    Java layer produces; the block's own spelling is not documented).
 *
 * Correctness: the trimmed run is the exact straight level run (independent kinematics);
 * the outputs read in initialization mode are the initial state the run starts from; the
 * coefficients come from the URI (a marked copy); after mdlEnable's reset at t = 5 s the
 * FMU runs on the host's clock (start time 5) and is again the steady run. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;
static const char *BLOCK = "auv_sim/REMUS100 FMU";

typedef struct {
    int messages, bad, errors;
    char last[1200];
} sl_log;

/* FMI2.c cb_logMessage2 -> sfun_fmurun.c cb_logMessage ("[%s] " block path + message) */
static void cb_logMessage2(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                           fmi2String category, fmi2String message, ...)
{
    if (!env)
        return;
    sl_log *L = env;
    char buf[1024];
    va_list args;
    va_start(args, message);
    vsnprintf(buf, sizeof buf, message, args);
    va_end(args);
    L->messages++;
    if (!instanceName || strcmp(instanceName, BLOCK) != 0 || !category)
        L->bad++;
    if (status >= fmi2Error)
        L->errors++;
    snprintf(L->last, sizeof L->last, "[%s] %s", BLOCK, buf);
}

/* The block's S-function state. */
typedef struct {
    fmi2Component c;
    double time;    /* instance->time of FMI2.c */
    int initialized;
    double u[REL_NINPUT], preU[REL_NINPUT];
    int have_preU;
    rel_snap y;     /* the output port, as last written */
} block;

static int getOutput(block *b)
{
    return rel_snap_get(&F, b->c, b->time, &b->y) == 0;
}

/* setInput: only the inputs that changed since the last call */
static int setInput(block *b)
{
    int ok = 1;
    for (int i = 0; i < REL_NINPUT; i++)
        if (!b->have_preU || memcmp(&b->u[i], &b->preU[i], sizeof(double)) != 0) {
            ok &= fmud_set(&F, b->c, rel_input_names[i], b->u[i]) == fmi2OK;
            b->preU[i] = b->u[i];
        }
    b->have_preU = 1;
    return ok;
}

/* initialize(S): parameters, setupExperiment, enterInitializationMode */
static int initialize(block *b, double t, double tfinal, double reltol)
{
    int ok = fmud_set(&F, b->c, "trim_speed", 1.54) == fmi2OK && fmud_set(&F, b->c, "z0", 3.0) == fmi2OK;
    ok &= F.SetupExperiment(b->c, reltol > 0, reltol, t, tfinal > t, tfinal) == fmi2OK;
    ok &= F.EnterInitializationMode(b->c) == fmi2OK;
    b->time = t;
    b->initialized = 0;
    return ok;
}

/* mdlOutputs at time t */
static int mdlOutputs(block *b, double t)
{
    int ok = 1;
    const double h = t - b->time;
    if (h > 0) {
        if (!b->initialized) {
            ok &= F.ExitInitializationMode(b->c) == fmi2OK;
            b->initialized = 1;
        }
        ok &= F.DoStep(b->c, b->time, h, fmi2True) == fmi2OK;
        b->time = b->time + h;
    }
    return ok && getOutput(b);
}

/* Simulates from t0 to t1 with the fixed step dt: per major step mdlOutputs (twice, as
 * Simulink may) and mdlUpdate; the connected inputs hold the trim. */
static int simulate(block *b, double t0, double t1, double dt, rel_snap *first)
{
    int ok = 1;
    for (long k = 0;; k++) {
        const double t = t0 + (double)k * dt;
        if (t > t1 + 1e-9)
            break;
        ok &= mdlOutputs(b, t) && mdlOutputs(b, t);
        if (k == 0) {
            *first = b->y;
            /* the controller's outputs from the trim the block's outputs show */
            rel_trim_inputs(&F, b->c, b->u);
        }
        ok &= setInput(b); /* mdlUpdate */
    }
    return ok;
}

/* simulate() from t0 to t1, and the steady straight run over it by independent kinematics:
 * the outputs of the first major step (returned in first) against the last ones. */
static int steady_run(block *b, double t0, double t1, double dt, const char *who, rel_snap *first)
{
    const int ok = simulate(b, t0, t1, dt, first);
    rel_snap end = b->y;
    end.t = t1;
    first->t = t0;
    char what[128];
    snprintf(what, sizeof what, "%s %g-%g s", who, t0, t1);
    rel_check_steady(first, &end, 1.54, what);
    return ok;
}

static void fmikit(const char *tree)
{
    char uri[4300];
    snprintf(uri, sizeof uri, "file://%s/resources", tree);
    sl_log L = {0};
    fmi2CallbackFunctions cb = {cb_logMessage2, calloc, free, NULL, &L};
    block b = {0};
    b.c = F.Instantiate(BLOCK, fmi2CoSimulation, F.guid, uri, &cb, fmi2False, fmi2True);
    CHECK(b.c != NULL, "FMIKit: instantiate with %s: %s", uri, L.last);
    if (!b.c)
        return;
    CHECK(initialize(&b, 0.0, INFINITY, 0.0), "FMIKit: initialize with stop time inf: %s", L.last);
    /* outputs in initialization mode, at the start */
    CHECK(mdlOutputs(&b, 0.0), "mdlOutputs at t = 0 in initialization mode");
    CHECK_NEAR(b.y.m[2], 3.0, 0, "the initialization-mode output z is z0");
    CHECK_NEAR(b.y.U, 1.54, 1e-12, "the initialization-mode output U is the trim speed");
    CHECK(fmud_get(&F, b.c, "Xuu") == REL_REPLAY_XUU,
          "FMIKit: the coefficient set came through the URI");
    rel_snap first;
    CHECK(steady_run(&b, 0.0, 5.0, 0.01, "FMIKit", &first), "FMIKit: steps to 5 s: %s", L.last);
    /* mdlEnable at t = 5: reset, re-initialize at the current time */
    CHECK(F.Reset(b.c) == fmi2OK, "mdlEnable: fmi2Reset");
    b.have_preU = 0;
    CHECK(initialize(&b, 5.0, INFINITY, 0.0), "mdlEnable: initialize at t = 5: %s", L.last);
    CHECK(steady_run(&b, 5.0, 10.0, 0.01, "FMIKit after reset", &first),
          "FMIKit: steps 5-10 s after the reset: %s", L.last);
    fmi2Real tl = -1;
    CHECK(F.GetRealStatus(b.c, fmi2LastSuccessfulTime, &tl) == fmi2OK && fabs(tl - 10.0) < 1e-9,
          "the FMU's clock restarted at the host's 5 s (last successful time %.17g)", tl);
    CHECK_NEAR(first.m[0], 0.0, 0, "after the reset the vehicle starts again at x0");
    CHECK(F.Terminate(b.c) == fmi2OK, "mdlTerminate: terminate");
    F.FreeInstance(b.c);
    CHECK(L.bad == 0 && L.errors == 0, "FMIKit logger: %d bad, %d errors: %s", L.bad, L.errors, L.last);
    CHECK(L.messages > 0, "debug logging on: messages");
}

static void mathworks(const char *tree)
{
    char uri[4300];
    snprintf(uri, sizeof uri, "file:%s/resources/", tree); /* "file:/abs/..." */
    CHECK(strncmp(uri, "file:/", 6) == 0 && uri[6] != '/', "single-slash form %s", uri);
    CHECK(strcmp(F.GetTypesPlatform(), "default") == 0 && strcmp(F.GetVersion(), "2.0") == 0,
          "types platform and version");
    sl_log L = {0};
    fmi2CallbackFunctions cb = {cb_logMessage2, calloc, free, NULL, &L};
    block b = {0};
    b.c = F.Instantiate(BLOCK, fmi2CoSimulation, F.guid, uri, &cb, fmi2False, fmi2False);
    CHECK(b.c != NULL, "MathWorks: instantiate with %s: %s", uri, L.last);
    if (!b.c)
        return;
    /* start values, then setupExperiment with neither tolerance nor stop time */
    CHECK(fmud_set(&F, b.c, "trim_speed", 1.54) == fmi2OK && fmud_set(&F, b.c, "z0", 3.0) == fmi2OK,
          "start values after instantiation");
    CHECK(F.SetupExperiment(b.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setupExperiment");
    CHECK(F.EnterInitializationMode(b.c) == fmi2OK, "enter init");
    b.time = 0.0;
    CHECK(getOutput(&b), "outputs before initialization ends");
    CHECK_NEAR(b.y.U, 1.54, 1e-12, "the trimmed speed is visible in initialization mode");
    CHECK(fmud_get(&F, b.c, "Xuu") == REL_REPLAY_XUU,
          "MathWorks: the coefficient set came through the URI");
    rel_snap first;
    CHECK(steady_run(&b, 0.0, 20.0, 0.05, "MathWorks block", &first),
          "MathWorks: steps to 20 s: %s", L.last);
    CHECK(F.Terminate(b.c) == fmi2OK, "terminate");
    F.FreeInstance(b.c);
    CHECK(L.bad == 0 && L.errors == 0 && L.messages == 0, "logging off: no message, none bad: %s",
          L.last);
}

int main(void)
{
    char tree[4096];
    if (rel_replay_open(&F, "slprj fmu REMUS100", tree, sizeof tree) != 0)
        return tu_finish("reliability.replay_simulink");
    fmikit(tree);
    mathworks(tree);
    rel_replay_close(&F, tree);
    return tu_finish("reliability.replay_simulink");
}
