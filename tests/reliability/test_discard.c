/* CVODE failures forced by absurd coefficients, set with fmi2SetReal before initialization:
 *   A  Kpp = +2 kg m^2 (roll "damping" with the wrong sign) and p0 = 1 rad/s: the roll rate
 *      obeys I' dp/dt ~ Kpp p|p| and blows up in finite time, T* ~ I'/(Kpp p0) ~ 0.12 s
 *      (I' = Ixx - Kpdot = 0.247 kg m^2): a 1 s step must fail (CV_CONV_FAILURE), steps of
 *      0.02 s up to 0.1 s must not;
 *   B  Xuu = -1e308: the drag X = Xuu u|u| overflows at the very first right-hand side
 *      (CV_FIRST_RHSFUNC_ERR);
 *   C  zb = -1e6 m (centre of buoyancy a thousand km above): roll restoring moment B zb
 *      sin(phi) gives omega = sqrt(B |zb| / I') ~ 3.5e4 rad/s, ~5600 undamped periods in a
 *      1 s step, more than CVODE's step budget (CV_TOO_MUCH_WORK); 0.01 s steps are fine
 *      (z0 = 1000 km + 10 m, so that the hull, on the CB's axis, is under water).
 * Each must return fmi2Discard with one warning line, report fmi2LastSuccessfulTime = the
 * start of the failed step, keep every output at the last good point (bitwise), and go on
 * after fmi2SetFMUstate of the state at that point (then with smaller steps) or of an earlier
 * state (bit-identical to the first run from it). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;
static fmi2ValueReference *OUT;
static size_t NOUT;

static void outputs(fmi2Component c, double *v)
{
    CHECK(F.GetReal(c, OUT, NOUT, v) == fmi2OK, "GetReal of every output");
}

/* Instance with coefficient `coef` = value and one or two more start values (p2 may be
 * NULL), initialised at t = 0.
 * *before receives the FMU state captured in the instantiated state, before the coefficient
 * was set (when before != NULL). */
static fmi2Component start(fmud_log *log, const fmi2CallbackFunctions *cb, const char *coef,
                           double value, const char *p, double pv, const char *p2, double pv2,
                           fmi2FMUstate *before)
{
    fmi2Component c = fmud_instantiate(&F, "discard", cb, 0);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return NULL;
    CHECK(F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK, "setup");
    if (before)
        CHECK(F.GetFMUstate(c, before) == fmi2OK, "state before the coefficient");
    CHECK(fmud_set(&F, c, coef, value) == fmi2OK, "%s = %g accepted (in range): %s", coef, value,
          log->text);
    CHECK(fmud_set(&F, c, p, pv) == fmi2OK, "%s", p);
    if (p2) CHECK(fmud_set(&F, c, p2, pv2) == fmi2OK, "%s", p2);
    CHECK(F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK,
          "init: %s", log->text);
    return c;
}

/* The failed step: status, one warning, last successful time, outputs kept. */
static void expect_discard(fmi2Component c, fmud_log *log, double t, double h, const char *why)
{
    const size_t n = NOUT;
    double *before = calloc(n, sizeof *before), *after = calloc(n, sizeof *after);
    outputs(c, before);
    fmi2Real tl_before = -1;
    CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &tl_before) == fmi2OK, "last time before");
    fmud_log_clear(log);
    const fmi2Status s = F.DoStep(c, t, h, fmi2True);
    CHECK(s == fmi2Discard, "%s: DoStep(%g, %g) returned %d, expected fmi2Discard", why, t, h, (int)s);
    CHECK(log->count == 1 && log->errors == 0 && rel_count(log, "[logStatusWarning]") == 1,
          "%s: exactly one warning line: %s", why, log->text);
    CHECK(fmud_log_has(log, why), "%s: the warning names CVODE's failure: %s", why, log->text);
    fmi2Real tl = -1;
    CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &tl) == fmi2OK, "GetRealStatus");
    CHECK(tl == tl_before && fabs(tl - t) <= 1e-12, "%s: last successful time %.17g (expected %.17g)",
          why, tl, tl_before);
    fmi2Status ds = fmi2OK;
    CHECK(F.GetStatus(c, fmi2DoStepStatus, &ds) == fmi2OK && ds == fmi2Discard, "%s: do-step status %d",
          why, (int)ds);
    fmi2Boolean term = fmi2True;
    CHECK(F.GetBooleanStatus(c, fmi2Terminated, &term) == fmi2OK && term == fmi2False,
          "%s: the FMU does not ask to terminate", why);
    outputs(c, after);
    CHECK(memcmp(before, after, n * sizeof *before) == 0, "%s: every output kept at t = %g", why, t);
    free(before);
    free(after);
}

/* Scenario A: finite-time blow-up. */
static void blow_up(void)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = start(&log, &cb, "Kpp", 2.0, "p0", 1.0, NULL, 0.0, NULL);
    if (!c)
        return;
    double *at0 = calloc(NOUT, sizeof *at0), *first = calloc(NOUT, sizeof *first),
           *again = calloc(NOUT, sizeof *again);
    outputs(c, at0);
    fmi2FMUstate s0 = NULL, s1 = NULL;
    CHECK(F.GetFMUstate(c, &s0) == fmi2OK, "state at t = 0");
    expect_discard(c, &log, 0.0, 1.0, "CV_CONV_FAILURE");
    /* the standard's way on: restore the state at the start of the failed step, retry with
       a shorter communication step */
    CHECK(F.SetFMUstate(c, s0) == fmi2OK, "restore t = 0 from stepFailed: %s", log.text);
    double t = 0;
    for (int k = 0; k < 5; k++) {
        CHECK(F.DoStep(c, t, 0.02, fmi2True) == fmi2OK, "short step %d after the discard: %s", k,
              log.text);
        t += 0.02;
        if (k == 0)
            outputs(c, first);
    }
    const double p = fmud_get(&F, c, "p");
    CHECK(isfinite(p) && p > 1.0, "the anti-damping grows the roll rate: p = %g rad/s", p);
    CHECK(F.GetFMUstate(c, &s1) == fmi2OK, "state at t = 0.1");
    /* a second failure from t = 0.1: the last successful time is 0.1 now */
    expect_discard(c, &log, t, 1.0, "CV_CONV_FAILURE");
    /* back to an earlier state: the replay is bit-identical to the first run from it */
    CHECK(F.SetFMUstate(c, s0) == fmi2OK, "restore the earlier state");
    double *restored = calloc(NOUT, sizeof *restored);
    outputs(c, restored);
    CHECK(memcmp(restored, at0, NOUT * sizeof *at0) == 0, "restored outputs are those at t = 0");
    CHECK(F.DoStep(c, 0.0, 0.02, fmi2True) == fmi2OK, "steps after restoring t = 0");
    outputs(c, again);
    CHECK(memcmp(again, first, NOUT * sizeof *first) == 0, "replay from t = 0 bit-identical");
    /* and from the later state */
    CHECK(F.SetFMUstate(c, s1) == fmi2OK && F.DoStep(c, t, 0.005, fmi2True) == fmi2OK,
          "restore t = 0.1 and step 5 ms: %s", log.text);
    F.FreeFMUstate(c, &s0);
    F.FreeFMUstate(c, &s1);
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    F.FreeInstance(c);
    CHECK(log.bad_args == 0, "logger arguments");
    free(at0);
    free(first);
    free(again);
    free(restored);
}

/* Scenario B: overflow at the first right-hand side; recovery by restoring the state captured
   before the coefficient was set (an FMU state carries the coefficient overrides too). */
static void overflow(void)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2FMUstate clean = NULL;
    fmi2Component c = start(&log, &cb, "Xuu", -1e308, "u0", 2.0, NULL, 0.0, &clean);
    if (!c)
        return;
    expect_discard(c, &log, 0.0, 0.1, "CV_FIRST_RHSFUNC_ERR");
    CHECK(fmud_get(&F, c, "u") == 2.0 && fmud_get(&F, c, "x") == 0.0, "state kept at t = 0");
    CHECK(F.SetFMUstate(c, clean) == fmi2OK, "restore the state from before Xuu was set");
    fmi2ValueReference vxuu = fmud_vr(&F, "Xuu");
    double xuu = 0;
    fmud_log_clear(&log);
    CHECK(F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK &&
          fmud_set(&F, c, "u0", 2.0) == fmi2OK && F.EnterInitializationMode(c) == fmi2OK &&
          F.GetReal(c, &vxuu, 1, &xuu) == fmi2OK,
          "the restored instance is in the instantiated state again: %s", log.text);
    const fmud_var *d = fmud_var_by_name(&F, "Xuu");
    CHECK(d && xuu == d->start, "Xuu back to its start value %g (is %g)", d ? d->start : NAN, xuu);
    CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit");
    for (int k = 0; k < 10; k++)
        CHECK(F.DoStep(c, 0.1 * k, 0.1, fmi2True) == fmi2OK, "steps after the restore: %s", log.text);
    const double u = fmud_get(&F, c, "u");
    CHECK(u > 0.5 && u < 2.0, "coasting without thrust slows the vehicle: u %g m/s", u);
    F.FreeFMUstate(c, &clean);
    F.FreeInstance(c);
}

/* Scenario C: a stiff fast oscillation; the big step runs out of solver steps, small ones
   do not. */
static void too_much_work(void)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    /* the hull is on the CB's axis, 1000 km above the origin: the origin 1000 km + 10 m
       deep keeps it under water (rolling only takes it deeper) */
    fmi2Component c = start(&log, &cb, "zb", -1e6, "phi0", 0.1, "z0", 1e6 + 10.0, NULL);
    if (!c)
        return;
    fmi2FMUstate s0 = NULL;
    CHECK(F.GetFMUstate(c, &s0) == fmi2OK, "state at 0");
    const double t0 = rel_now();
    expect_discard(c, &log, 0.0, 1.0, "CV_TOO_MUCH_WORK");
    const double t1 = rel_now();
    CHECK(F.SetFMUstate(c, s0) == fmi2OK, "restore");
    double t = 0;
    for (int k = 0; k < 3; k++) {
        CHECK(F.DoStep(c, t, 0.01, fmi2True) == fmi2OK, "0.01 s step %d: %s", k, log.text);
        t += 0.01;
    }
    const double phi = fmud_get(&F, c, "phi");
    CHECK(fabs(phi) <= 0.1 * (1 + 1e-3), "undamped roll oscillation keeps |phi| <= phi0: %g", phi);
    printf("too much work: failed 1 s step in %.2f s, three 10 ms steps in %.2f s\n", t1 - t0,
           rel_now() - t1);
    F.FreeFMUstate(c, &s0);
    F.FreeInstance(c);
}

int main(void)
{
    if (rel_open(&F, "REMUS100") != 0)
        return tu_finish("reliability.discard");
    OUT = rel_real_vrs_of(&F, "output", &NOUT);
    CHECK(NOUT >= REL_NMOTION, "outputs found: %zu", NOUT);
    blow_up();
    overflow();
    too_much_work();
    /* a healthy instance afterwards: nothing leaked between instances */
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const char *n[] = {"u0"};
    const double v[] = {1.5};
    fmi2Component c = fmud_start(&F, "healthy", &cb, 0, n, v, 1);
    CHECK(c && F.DoStep(c, 0, 1.0, fmi2True) == fmi2OK, "a new instance steps normally");
    if (c)
        F.FreeInstance(c);
    free(OUT);
    fmud_close(&F);
    return tu_finish("reliability.discard");
}
