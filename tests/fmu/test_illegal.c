/* Every illegal call order of the FMI 2.0 co-simulation state machine returns fmi2Error
 * with a log line; bad arguments likewise; NaN/Inf inputs are rejected with the state
 * unchanged; commands beyond the limits are clamped with one log line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

static fmud_fmu F;
static fmud_log LOG;
static fmi2CallbackFunctions CB = FMUD_CALLBACKS(&LOG);

/* Expects status fmi2Error and a new error line mentioning `needle`; then resets. */
static void expect_error(fmi2Component c, fmi2Status st, const char *what, const char *needle)
{
    CHECK(st == fmi2Error, "%s: status %d, expected fmi2Error", what, (int)st);
    CHECK(LOG.errors > 0, "%s: no error logged", what);
    CHECK(fmud_log_has(&LOG, needle), "%s: log lacks \"%s\": %s", what, needle, LOG.text);
    fmud_log_clear(&LOG);
    CHECK(F.Reset(c) == fmi2OK, "%s: reset from the error state", what);
}

static void to_init(fmi2Component c)
{
    CHECK(F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK, "setup");
    CHECK(F.EnterInitializationMode(c) == fmi2OK, "enter");
}

static void to_step(fmi2Component c)
{
    to_init(c);
    CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit: %s", LOG.text);
}

int main(void)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.illegal");
    }
    fmi2Component c = fmud_instantiate(&F, "illegal", &CB, 0);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return tu_finish("fmu.illegal");
    fmi2ValueReference vr_u = fmud_vr(&F, "u"), vr_x0 = fmud_vr(&F, "x0"),
                       vr_dr = fmud_vr(&F, "delta_r"), vr_n = fmud_vr(&F, "n");
    double v = 0, h = 0;
    fmi2Real r;
    fmi2Status s;
    fmi2FMUstate st = NULL;

    /* instantiated */
    expect_error(c, F.DoStep(c, 0, 0.1, fmi2True), "DoStep in instantiated", "illegal call");
    expect_error(c, F.ExitInitializationMode(c), "ExitInit in instantiated", "illegal call");
    expect_error(c, F.GetReal(c, &vr_u, 1, &v), "GetReal in instantiated", "illegal call");
    expect_error(c, F.Terminate(c), "Terminate in instantiated", "illegal call");
    expect_error(c, F.GetRealStatus(c, fmi2LastSuccessfulTime, &r), "GetRealStatus in instantiated",
                 "illegal call");
    expect_error(c, F.GetRealOutputDerivatives(c, &vr_u, 1, (const fmi2Integer[]){1}, &v),
                 "GetRealOutputDerivatives in instantiated", "illegal call");
    expect_error(c, F.SetupExperiment(c, fmi2True, -1, 0, fmi2False, 0), "negative tolerance",
                 "tolerance");
    expect_error(c, F.SetupExperiment(c, fmi2False, 0, 5, fmi2True, 1), "stop before start",
                 "stopTime");
    expect_error(c, F.SetReal(c, &vr_u, 1, &v), "SetReal of an output", "cannot be set");
    fmi2ValueReference bad = 987654;
    expect_error(c, F.SetReal(c, &bad, 1, &v), "SetReal unknown vr", "unknown value reference");
    expect_error(c, F.GetInteger(c, &bad, 1, (fmi2Integer[]){0}), "GetInteger in instantiated",
                 "illegal call");
    expect_error(c, F.SetInteger(c, &bad, 1, (const fmi2Integer[]){1}), "SetInteger unknown vr",
                 "unknown value reference");
    expect_error(c, F.SetReal(c, NULL, 1, &v), "SetReal NULL vr", "NULL");
    expect_error(c, F.SetDebugLogging(c, fmi2True, 1, (const fmi2String[]){"logNoSuchThing"}),
                 "unknown log category", "unknown log category");
    expect_error(c, F.CancelStep(c), "CancelStep", "illegal call");

    /* initialization mode */
    to_init(c);
    expect_error(c, F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), "SetupExperiment in init",
                 "illegal call");
    to_init(c);
    expect_error(c, F.EnterInitializationMode(c), "EnterInit twice", "illegal call");
    to_init(c);
    expect_error(c, F.DoStep(c, 0, 0.1, fmi2True), "DoStep in init", "illegal call");

    /* step mode */
    to_step(c);
    expect_error(c, F.SetReal(c, &vr_x0, 1, &v), "fixed parameter in step mode", "cannot be set");
    to_step(c);
    expect_error(c, F.EnterInitializationMode(c), "EnterInit in step mode", "illegal call");
    to_step(c);
    expect_error(c, F.ExitInitializationMode(c), "ExitInit in step mode", "illegal call");
    to_step(c);
    expect_error(c, F.DoStep(c, 0, -0.1, fmi2True), "negative step", "negative");
    to_step(c);
    expect_error(c, F.DoStep(c, 0, NAN, fmi2True), "NaN step", "non-finite");
    to_step(c);
    expect_error(c, F.GetDirectionalDerivative(c, &vr_n, 1, &vr_u, 1, &h, &v),
                 "directional derivative of an input", "neither a Real output");
    to_step(c);
    expect_error(c, F.SetRealInputDerivatives(c, &vr_n, 1, (const fmi2Integer[]){1}, &h),
                 "input derivatives", "not supported");
    to_step(c);
    expect_error(c, F.GetRealOutputDerivatives(c, &vr_u, 1, (const fmi2Integer[]){2}, &v),
                 "output derivative order 2", "order 2");
    to_step(c);
    expect_error(c, F.GetRealOutputDerivatives(c, &vr_n, 1, (const fmi2Integer[]){1}, &v),
                 "output derivative of an input", "not a Real output");
    to_step(c);
    expect_error(c, F.SetFMUstate(c, (fmi2FMUstate)&LOG), "SetFMUstate with a foreign pointer",
                 "not an FMU state");

    /* terminated */
    to_step(c);
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    expect_error(c, F.DoStep(c, 0, 0.1, fmi2True), "DoStep after Terminate", "illegal call");
    to_step(c);
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    expect_error(c, F.SetReal(c, &vr_dr, 1, &v), "SetReal after Terminate", "illegal call");
    to_step(c);
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    expect_error(c, F.Terminate(c), "Terminate twice", "illegal call");

    /* the error state: only Get*, Reset, FMU-state functions and FreeInstance are legal */
    to_step(c);
    F.DoStep(c, 0, -1, fmi2True);
    fmud_log_clear(&LOG);
    s = F.DoStep(c, 0, 0.1, fmi2True);
    CHECK(s == fmi2Error && fmud_log_has(&LOG, "state error"), "DoStep in the error state");
    CHECK(F.GetReal(c, &vr_u, 1, &v) == fmi2OK, "GetReal in the error state");
    CHECK(F.GetFMUstate(c, &st) == fmi2OK, "GetFMUstate in the error state");
    CHECK(F.FreeFMUstate(c, &st) == fmi2OK && st == NULL, "FreeFMUstate");
    CHECK(F.Reset(c) == fmi2OK, "Reset from the error state");
    fmud_log_clear(&LOG);

    /* legal corner cases: zero step, nvr = 0 calls */
    to_step(c);
    CHECK(F.DoStep(c, 0, 0, fmi2True) == fmi2OK, "zero step is a no-op");
    CHECK(F.GetInteger(c, NULL, 0, NULL) == fmi2OK, "GetInteger with nvr = 0");
    CHECK(F.SetReal(c, NULL, 0, NULL) == fmi2OK, "SetReal with nvr = 0");
    fmi2Boolean term = 1;
    CHECK(F.GetBooleanStatus(c, fmi2Terminated, &term) == fmi2OK && !term, "terminated status");

    /* NaN / Inf inputs: rejected, nothing changes (also not the finite value set with it) */
    {
        CHECK(F.DoStep(c, 0, 0.5, fmi2True) == fmi2OK, "step");
        fmi2ValueReference outs[12];
        const char *names[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
        for (int i = 0; i < 12; i++)
            outs[i] = fmud_vr(&F, names[i]);
        double before[12], after[12], n_before, n_after, dr_after;
        F.GetReal(c, outs, 12, before);
        F.GetReal(c, &vr_n, 1, &n_before);
        fmi2ValueReference two[2] = {vr_dr, vr_n};
        const double bad_vals[][2] = {{0.1, NAN}, {0.1, INFINITY}, {-INFINITY, 3.0}};
        for (int k = 0; k < 3; k++) {
            fmud_log_clear(&LOG);
            s = F.SetReal(c, two, 2, bad_vals[k]);
            CHECK(s == fmi2Error, "non-finite input %d rejected", k);
            CHECK(fmud_log_has(&LOG, "not finite"), "log names the problem: %s", LOG.text);
            F.GetReal(c, outs, 12, after);
            F.GetReal(c, &vr_n, 1, &n_after);
            F.GetReal(c, &vr_dr, 1, &dr_after);
            CHECK(memcmp(before, after, sizeof before) == 0, "outputs unchanged");
            CHECK(n_after == n_before && dr_after == 0.0, "no input changed (atomic call)");
            /* the state is intact: restoring it from the error state continues the run */
            CHECK(F.Reset(c) == fmi2OK, "reset");
            to_step(c);
            CHECK(F.DoStep(c, 0, 0.5, fmi2True) == fmi2OK, "step");
            F.GetReal(c, outs, 12, before);
        }
    }

    /* clamping: a rudder command beyond fin_max is clamped, logged once */
    {
        CHECK(F.Reset(c) == fmi2OK, "reset");
        CHECK(F.SetDebugLogging(c, fmi2True, 1, (const fmi2String[]){"logEvents"}) == fmi2OK, "events");
        to_step(c);
        fmud_log_clear(&LOG);
        const double fin_max = fmud_get(&F, c, "fin_max");
        CHECK(fin_max > 0, "fin_max %g", fin_max);
        double t = 0;
        for (int k = 0; k < 5; k++) {
            CHECK(fmud_set(&F, c, "delta_r", 2.0 + k) == fmi2OK, "big rudder command");
            CHECK(F.DoStep(c, t, 0.1, fmi2True) == fmi2OK, "step");
            t += 0.1;
        }
        int lines = 0;
        for (const char *p = LOG.text; (p = strstr(p, "clamped")); p++)
            lines++;
        CHECK(lines == 1, "one clamp log line, got %d: %s", lines, LOG.text);
        CHECK(fabs(fmud_get(&F, c, "delta_r_actual")) <= fin_max * (1 + 1e-12),
              "actual rudder within fin_max: %g", fmud_get(&F, c, "delta_r_actual"));
        CHECK(fmud_get(&F, c, "delta_r") == 6.0, "the command itself reads back as set");
    }

    /* a failed step: fmi2Discard, the state and time of the last good point are kept, the
       instance may be restored (SetFMUstate) and goes on */
    {
        CHECK(F.Reset(c) == fmi2OK, "reset");
        to_init(c);
        CHECK(fmud_set(&F, c, "u0", 1.0) == fmi2OK, "u0");
        CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit");
        CHECK(F.DoStep(c, 0, 0.5, fmi2True) == fmi2OK, "good step");
        fmi2FMUstate good = NULL;
        CHECK(F.GetFMUstate(c, &good) == fmi2OK, "state at 0.5");
        const double x_good = fmud_get(&F, c, "x");
        /* restore the state into a copy whose tolerance CVODE cannot meet */
        fmi2Component d = fmud_instantiate(&F, "discard", &CB, 0);
        to_init(d);
        CHECK(fmud_set(&F, d, "u0", 1.0) == fmi2OK && fmud_set(&F, d, "rtol", 1e-300) == fmi2OK &&
              fmud_set(&F, d, "atol", 1e-300) == fmi2OK, "impossible tolerances");
        CHECK(F.ExitInitializationMode(d) == fmi2OK, "exit");
        fmud_log_clear(&LOG);
        s = F.DoStep(d, 0, 0.5, fmi2True);
        CHECK(s == fmi2Discard, "failed step returns fmi2Discard (%d)", (int)s);
        CHECK(fmud_log_has(&LOG, "failed"), "warning logged: %s", LOG.text);
        fmi2Real last = -1;
        CHECK(F.GetRealStatus(d, fmi2LastSuccessfulTime, &last) == fmi2OK && last == 0.0,
              "last successful time %g", last);
        fmi2Status ds = fmi2OK;
        CHECK(F.GetStatus(d, fmi2DoStepStatus, &ds) == fmi2OK && ds == fmi2Discard, "do-step status");
        CHECK(fmud_get(&F, d, "x") == 0.0, "state kept at the last good point");
        CHECK(F.DoStep(d, 0, 0.5, fmi2True) == fmi2Error, "DoStep in stepFailed is illegal");
        F.FreeInstance(d);
        CHECK(F.SetFMUstate(c, good) == fmi2OK && fmud_get(&F, c, "x") == x_good, "restore");
        CHECK(F.DoStep(c, 0.5, 0.5, fmi2True) == fmi2OK, "goes on after restore");
        F.FreeFMUstate(c, &good);
        fmud_log_clear(&LOG);
    }

    /* instantiation failures: wrong GUID, model exchange, NULL callbacks */
    {
        fmud_log_clear(&LOG);
        fmi2Component d = F.Instantiate("g", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}",
                                        F.resource_uri, &CB, fmi2False, fmi2False);
        CHECK(d == NULL, "wrong GUID rejected");
        CHECK(fmud_log_has(&LOG, "GUID mismatch"), "GUID message: %s", LOG.text);
        fmud_log_clear(&LOG);
        d = F.Instantiate("bad", (fmi2Type)7, F.guid, F.resource_uri, &CB, fmi2False, fmi2False);
        CHECK(d == NULL && fmud_log_has(&LOG, "unknown fmuType"), "unknown fmuType rejected");
        CHECK(F.Instantiate("n", fmi2CoSimulation, F.guid, F.resource_uri, NULL, 0, 0) == NULL,
              "NULL callbacks rejected");
        CHECK(F.DoStep(NULL, 0, 1, fmi2True) == fmi2Error, "NULL instance");
        CHECK(F.GetReal(&LOG, &vr_u, 1, &v) == fmi2Error, "foreign pointer as instance");
        F.FreeInstance(NULL);
    }
    CHECK(LOG.bad_args == 0, "never NULL logger arguments");
    F.FreeInstance(c);
    fmud_close(&F);
    return tu_finish("fmu.illegal");
}
