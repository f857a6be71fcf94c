/* Replay of fmusim, the command-line simulator of the Modelica Reference-FMUs (v0.0.39, the
 * last release with fmusim/: FMI2CSSimulation.c, FMISimulation.c, src/FMI2.c, src/FMI.c),
 * running REMUS 100 as `fmusim --start-value trim_speed 1.54 ... REMUS100.fmu` does:
 *
 *  - resource URI: FMIPathToURI("<unzipdir>/resources/"): "file://" + the path with every
 *    byte outside RFC 3986's unreserved and reserved sets as %XX (a space is %20), with the
 *    trailing slash;
 *  - callbacks {logger, calloc, free, stepFinished = NULL, componentEnvironment = the
 *    FMIInstance}: the logger formats with vsnprintf into a fixed buffer, and does nothing
 *    when the environment is NULL; instance name "instance1"; visible = false; loggingOn
 *    as --log-fmi-calls/--log (default off);
 *  - start values set in the instantiated state, BEFORE fmi2SetupExperiment;
 *  - fmi2SetupExperiment(tolerance > 0, tolerance, start, setStopTime, stopTime): without
 *    --tolerance and --stop-time both are undefined, stopTime still passed (the default
 *    experiment's 100 s);
 *  - enter/exit initialization; then the initial recorder reads EVERY variable (Real,
 *    Integer, Boolean, String), the recorder every output;
 *  - steps: nextRegularPoint = start + (n + 1) * outputInterval, stepSize = next - time,
 *    fmi2DoStep(time, stepSize, fmi2True), the outputs read after each;
 *  - on fmi2Discard: fmi2GetRealStatus(fmi2LastSuccessfulTime) and
 *    fmi2GetBooleanStatus(fmi2Terminated), record, and (not terminated) go round the loop
 *    again, whose fmi2DoStep then fails; an error skips fmi2Terminate and frees the instance.
 *
 * Correctness: the trimmed run must be the exact straight level run (independent kinematics,
 * rel_check_steady) over the whole 100 s default experiment; the coefficient set must come
 * from the resource URI (a marked copy); every value of the initial recording must be the
 * model description's start value for fixed parameters; the discarded run must keep the
 * last good state and end through the host's error path without a crash. */
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;

/* fmusim's FMIInstance, as far as the logger sees it. */
typedef struct {
    const char *name;
    int messages, bad, errors;
    char last[4096];
} fmusim_instance;

/* src/FMI2.c cb_logMessage2: ignores a NULL environment, formats with vsnprintf. */
static void cb_logMessage2(fmi2ComponentEnvironment env, fmi2String instanceName,
                           fmi2Status status, fmi2String category, fmi2String message, ...)
{
    if (!env)
        return;
    fmusim_instance *S = env;
    char buf[4096];
    va_list args;
    va_start(args, message);
    vsnprintf(buf, sizeof buf, message, args);
    va_end(args);
    S->messages++;
    if (!instanceName || strcmp(instanceName, S->name) != 0 || !category || !category[0] ||
        !buf[0])
        S->bad++;
    if (status >= fmi2Error)
        S->errors++;
    snprintf(S->last, sizeof S->last, "%s", buf);
}

/* src/FMI.c FMIPathToURI on Linux (legal set of 84 characters, "%%%2X" of a signed char:
 * the test paths are ASCII). */
static void fmusim_path_to_uri(const char *path, char *uri, size_t n)
{
    const char *legal = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                        "-._~:/?#[]@!$&'()*+,;=";
    size_t p = (size_t)snprintf(uri, n, "file://");
    for (const char *c = path; *c && p + 4 < n; c++) {
        if (strchr(legal, *c))
            uri[p++] = *c;
        else
            p += (size_t)snprintf(uri + p, n - p, "%%%2X", (unsigned)(unsigned char)*c);
    }
    uri[p] = '\0';
}

static bool is_close(double a, double b) { return fabs(a - b) <= 1e-9 * fmax(1.0, fabs(b)); }

/* FMISample of the initial recorder: every variable of every type. */
static int sample_all(fmi2Component c)
{
    int ok = 1;
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        fmi2ValueReference vr = v->vr;
        if (strcmp(v->type, "Real") == 0) {
            double x = NAN;
            ok &= F.GetReal(c, &vr, 1, &x) == fmi2OK;
            /* fixed parameters with a start value must read back as that start value (but
               those the tree's set changes: rel_replay_open) */
            if (strcmp(v->causality, "parameter") == 0 && v->has_start &&
                strcmp(v->name, "trim_speed") != 0 && strcmp(v->name, "z0") != 0 &&
                strcmp(v->name, "Xuu") != 0 && strcmp(v->name, "B") != 0 &&
                strcmp(v->name, "zg") != 0 && strcmp(v->name, "Kprop") != 0 && !(x == v->start))
                CHECK(0, "initial recording: parameter %s = %.17g, start %.17g", v->name, x,
                      v->start);
        } else if (strcmp(v->type, "Integer") == 0) {
            fmi2Integer x = 0;
            ok &= F.GetInteger(c, &vr, 1, &x) == fmi2OK;
            if (v->has_start && strcmp(v->causality, "parameter") == 0)
                CHECK(x == (fmi2Integer)v->start, "initial recording: %s = %d", v->name, (int)x);
        } else if (strcmp(v->type, "Boolean") == 0) {
            fmi2Boolean x = 0;
            ok &= F.GetBoolean(c, &vr, 1, &x) == fmi2OK;
        } else if (strcmp(v->type, "String") == 0) {
            fmi2String x = NULL;
            ok &= F.GetString(c, &vr, 1, &x) == fmi2OK && x != NULL;
        }
    }
    return ok;
}

/* One fmusim run; returns the FMI status of the simulation as fmusim would. */
static void run_trimmed(const char *unzipdir, bool loggingOn)
{
    char path[4200], uri[13000];
    snprintf(path, sizeof path, "%s/resources/", unzipdir);
    fmusim_path_to_uri(path, uri, sizeof uri);
    CHECK(strstr(uri, "%20") != NULL && uri[strlen(uri) - 1] == '/',
          "the URI is percent-encoded with a trailing slash: %s", uri);
    fmusim_instance S = {.name = "instance1"};
    fmi2CallbackFunctions cb = {cb_logMessage2, calloc, free, NULL, &S};
    fmi2Component c = F.Instantiate("instance1", fmi2CoSimulation, F.guid, uri, &cb, fmi2False,
                                    loggingOn ? fmi2True : fmi2False);
    CHECK(c != NULL, "fmi2Instantiate with %s: %s", uri, S.last);
    if (!c)
        return;
    /* FMIApplyStartValues: --start-value trim_speed 1.54 --start-value z0 5 */
    const fmi2ValueReference vts = fmud_vr(&F, "trim_speed"), vz0 = fmud_vr(&F, "z0");
    const double ts = 1.54, z0 = 5.0;
    CHECK(F.SetReal(c, &vts, 1, &ts) == fmi2OK && F.SetReal(c, &vz0, 1, &z0) == fmi2OK,
          "start values in the instantiated state, before fmi2SetupExperiment");
    const double startTime = 0.0, stopTime = 100.0, outputInterval = 0.05; /* defaultExperiment */
    CHECK(F.SetupExperiment(c, fmi2False, 0.0, startTime, fmi2False, stopTime) == fmi2OK,
          "setupExperiment: tolerance and stop time undefined");
    CHECK(F.EnterInitializationMode(c) == fmi2OK, "enter init");
    CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit init: %s", S.last);
    CHECK(sample_all(c), "initial recorder: every variable of every type readable");
    CHECK_NEAR(fmud_get(&F, c, "Xuu"), REL_REPLAY_XUU, 0,
               "the coefficient set came through the URI");
    CHECK_NEAR(fmud_get(&F, c, "z"), z0, 0, "start value z0");
    /* the default of rtol must hold when the host defines no tolerance */
    CHECK(fmud_get(&F, c, "rtol") > 0 && fmud_get(&F, c, "rtol") <= 1e-4, "rtol default");
    rel_snap a, b;
    CHECK(rel_snap_get(&F, c, startTime, &a) == 0, "outputs at the start");

    double time = startTime;
    size_t nSteps = 0;
    int ok = 1, finite = 1, steps = 0;
    fmi2ValueReference out[1024];
    size_t nout = 0;
    for (size_t i = 0; i < F.nvars && nout < 1024; i++)
        if (strcmp(F.vars[i].causality, "output") == 0 && strcmp(F.vars[i].type, "Real") == 0)
            out[nout++] = F.vars[i].vr;
    double *val = calloc(nout, sizeof *val);
    for (;;) {
        if (time > stopTime || is_close(time, stopTime))
            break;
        const double nextRegularPoint = startTime + (double)(nSteps + 1) * outputInterval;
        double nextCommunicationPoint = nextRegularPoint;
        if (nextCommunicationPoint > stopTime && !is_close(nextCommunicationPoint, stopTime))
            nextCommunicationPoint = stopTime; /* canHandleVariableCommunicationStepSize */
        const double stepSize = nextCommunicationPoint - time;
        const fmi2Status s = F.DoStep(c, time, stepSize, fmi2True);
        ok &= s == fmi2OK;
        if (s != fmi2OK)
            break;
        time = nextCommunicationPoint;
        steps++;
        if (is_close(time, nextRegularPoint))
            nSteps++;
        ok &= F.GetReal(c, out, nout, val) == fmi2OK;
        for (size_t i = 0; i < nout; i++)
            finite &= isfinite(val[i]) != 0;
    }
    free(val);
    CHECK(ok && steps == 2000, "2000 steps of 0.05 s, all fmi2OK (%d): %s", steps, S.last);
    CHECK(finite, "every output finite at every step");
    fmi2Real tl = -1;
    CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &tl) == fmi2OK, "last successful time");
    CHECK_NEAR(tl, stopTime, 1e-9, "the FMU's clock followed fmusim's");
    CHECK(rel_snap_get(&F, c, time, &b) == 0, "outputs at the end");
    rel_check_steady(&a, &b, ts, "fmusim trimmed 100 s");
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    F.FreeInstance(c);
    CHECK(S.bad == 0 && S.errors == 0, "logger: valid arguments, no error (%d bad, %d errors): %s",
          S.bad, S.errors, S.last);
    if (loggingOn)
        CHECK(S.messages > 0, "loggingOn gives messages");
    else
        CHECK(S.messages == 0, "loggingOff: no message at all in a clean run (%d): %s",
              S.messages, S.last);
}

/* `fmusim --start-value Xuu -1e308`: the first step is discarded (the drag overflows). */
static void run_discarded(const char *unzipdir)
{
    char path[4200], uri[13000];
    snprintf(path, sizeof path, "%s/resources/", unzipdir);
    fmusim_path_to_uri(path, uri, sizeof uri);
    fmusim_instance S = {.name = "instance1"};
    fmi2CallbackFunctions cb = {cb_logMessage2, calloc, free, NULL, &S};
    fmi2Component c = F.Instantiate("instance1", fmi2CoSimulation, F.guid, uri, &cb, fmi2False,
                                    fmi2False);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return;
    const fmi2ValueReference vx = fmud_vr(&F, "Xuu"), vu = fmud_vr(&F, "u0");
    const double xuu = -1e308, u0 = 2.0;
    CHECK(F.SetReal(c, &vx, 1, &xuu) == fmi2OK && F.SetReal(c, &vu, 1, &u0) == fmi2OK, "start values");
    CHECK(F.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 100.0) == fmi2OK, "setup");
    CHECK(F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK, "init");
    rel_snap a, b;
    CHECK(rel_snap_get(&F, c, 0, &a) == 0, "initial outputs");
    double time = 0.0;
    fmi2Status status = fmi2OK;
    fmi2Boolean terminateSimulation = fmi2False;
    int loops = 0;
    for (; loops < 10; loops++) { /* fmusim has no bound; the test stops a runaway loop */
        const double stepSize = 0.05 * (double)(loops + 1) - time;
        const fmi2Status ds = F.DoStep(c, time, stepSize, fmi2True);
        if (ds == fmi2Discard) {
            CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &time) == fmi2OK, "last successful time");
            CHECK(F.GetBooleanStatus(c, fmi2Terminated, &terminateSimulation) == fmi2OK,
                  "terminated status");
        } else if (ds != fmi2OK) {
            status = ds;
            break; /* CALL(doStepStatus) -> TERMINATE */
        } else {
            time = 0.05 * (double)(loops + 1);
        }
        CHECK(rel_snap_get(&F, c, time, &b) == 0, "FMISample after the step");
        if (terminateSimulation)
            break;
    }
    CHECK(loops < 10, "fmusim's loop ends");
    CHECK(time == 0.0, "no step succeeded: last successful time %g", time);
    CHECK(memcmp(a.m, b.m, sizeof a.m) == 0, "the outputs stay at the last good point");
    if (terminateSimulation) {
        CHECK(F.Terminate(c) == fmi2OK, "terminated: fmusim calls fmi2Terminate");
    } else {
        /* the retry in the failed-step state is illegal: an error, no fmi2Terminate */
        CHECK(status == fmi2Error, "the repeated fmi2DoStep returns fmi2Error (%d)", (int)status);
        CHECK(S.errors >= 1 && strstr(S.last, "fmi2DoStep"), "the error is logged: %s", S.last);
    }
    fprintf(stderr, "fmusim discard: %s\n", terminateSimulation ? "terminated" : "error path");
    F.FreeInstance(c); /* status != fmi2Fatal */
    CHECK(S.bad == 0, "logger arguments valid");
}

int main(void)
{
    char tree[4096];
    /* fmusim unpacks into a mkdtemp folder; this one has a space to exercise the encoding */
    if (rel_replay_open(&F, "fmusim tmp.a1b2", tree, sizeof tree) != 0)
        return tu_finish("reliability.replay_fmusim");
    run_trimmed(tree, false);
    run_trimmed(tree, true);
    run_discarded(tree);
    rel_replay_close(&F, tree);
    return tu_finish("reliability.replay_fmusim");
}
