/* NaN, +Inf and -Inf on every Real input and every Real parameter (the coefficient
 * parameters included), in every state where the variable may be set: fmi2SetReal returns
 * fmi2Error with one log line naming the variable, and nothing changes - every Real reads back
 * bit-identical, and a run continued from the state captured before the bad call (SetFMUstate)
 * is bit-identical to a run that never saw it. Also non-finite times and tolerances in
 * fmi2SetupExperiment and fmi2DoStep, and finite but absurd parameter values (+-1e300, 0):
 * initialization and a step may fail, but only with fmi2Error/fmi2Discard, never a crash or
 * a non-finite output after an OK. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;
static fmud_log LOG;
static fmi2CallbackFunctions CB = FMUD_CALLBACKS(&LOG);
static fmi2ValueReference *ALL;
static size_t NALL;

static const double BAD[3] = {NAN, INFINITY, -INFINITY};
static const char *const BAD_NAME[3] = {"NaN", "+Inf", "-Inf"};

static void snapshot(fmi2Component c, double *v)
{
    CHECK(F.GetReal(c, ALL, NALL, v) == fmi2OK, "GetReal of every Real: %s", LOG.text);
}

/* Drives c to instantiated (0), initializationMode (1) or stepComplete (2, after one step). */
static void drive(fmi2Component c, int mode)
{
    CHECK(F.Reset(c) == fmi2OK, "reset");
    if (mode == 0)
        return;
    CHECK(F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK, "setup");
    CHECK(fmud_set(&F, c, "u0", 1.2) == fmi2OK, "u0");
    CHECK(F.EnterInitializationMode(c) == fmi2OK, "enter");
    if (mode == 1)
        return;
    CHECK(F.ExitInitializationMode(c) == fmi2OK && F.DoStep(c, 0, 0.2, fmi2True) == fmi2OK,
          "exit + step: %s", LOG.text);
}

/* The bad call itself: error, one line naming the variable. */
static void expect_rejected(fmi2Component c, const fmud_var *v, int b, const char *where)
{
    fmud_log_clear(&LOG);
    const fmi2Status s = F.SetReal(c, &v->vr, 1, &BAD[b]);
    CHECK(s == fmi2Error, "%s = %s in %s: status %d", v->name, BAD_NAME[b], where, (int)s);
    CHECK(LOG.count == 1 && LOG.errors == 1 && fmud_log_has(&LOG, v->name),
          "%s = %s in %s: one error line naming it: %s", v->name, BAD_NAME[b], where, LOG.text);
}

/* Every settable Real in instantiated and initialization mode; inputs in step mode too. */
static void every_variable(fmi2Component c)
{
    double *before = calloc(NALL, sizeof *before), *after = calloc(NALL, sizeof *after);
    int nparam = 0, ncoef = 0, ninput = 0;
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        const int is_input = strcmp(v->causality, "input") == 0;
        if (strcmp(v->type, "Real") != 0 ||
            !(is_input || strcmp(v->causality, "parameter") == 0))
            continue;
        is_input ? ninput++ : nparam++;
        ncoef += v->vr >= 100000;
        for (int b = 0; b < 3; b++) {
            /* instantiated: Get is not allowed before, so compare with the start values */
            drive(c, 0);
            expect_rejected(c, v, b, "instantiated");
            snapshot(c, after);
            for (size_t k = 0; k < NALL; k++) {
                const fmud_var *w = rel_real_var(&F, ALL[k]);
                if (w && w->has_start && strcmp(w->causality, "output") != 0 &&
                    strcmp(w->causality, "calculatedParameter") != 0 && after[k] != w->start)
                    CHECK(0, "%s = %s in instantiated changed %s: %.17g, start %.17g", v->name,
                          BAD_NAME[b], w->name, after[k], w->start);
            }
            /* initialization mode (and step mode for inputs): bitwise snapshot */
            for (int mode = 1; mode <= (is_input ? 2 : 1); mode++) {
                drive(c, mode);
                snapshot(c, before);
                expect_rejected(c, v, b, mode == 1 ? "initializationMode" : "stepComplete");
                snapshot(c, after);
                CHECK(memcmp(before, after, NALL * sizeof *before) == 0,
                      "%s = %s: every Real unchanged", v->name, BAD_NAME[b]);
            }
        }
    }
    printf("rejected NaN/+Inf/-Inf on %d parameters (%d coefficients) and %d inputs\n", nparam,
           ncoef, ninput);
    CHECK(ncoef >= 30 && ninput >= 4 && nparam >= ncoef + 15, "all variable kinds covered");
    free(before);
    free(after);
}

/* Step mode: a rejected input leaves a run that is bit-identical to an undisturbed twin. */
static void continuation(void)
{
    fmi2ValueReference vr[REL_NMOTION];
    rel_motion_vrs(&F, vr);
    const char *names[] = {"u0"};
    const double vals[] = {1.4};
    fmi2Component twin = fmud_start(&F, "twin", &CB, 0, names, vals, 1);
    fmi2Component c = fmud_start(&F, "disturbed", &CB, 0, names, vals, 1);
    CHECK(twin && c, "two instances");
    if (!twin || !c)
        return;
    double a[REL_NMOTION], b[REL_NMOTION], t = 0;
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        if (strcmp(v->type, "Real") != 0 || strcmp(v->causality, "input") != 0)
            continue;
        for (int k = 0; k < 3; k++) {
            fmi2FMUstate s = NULL;
            CHECK(F.GetFMUstate(c, &s) == fmi2OK && F.GetFMUstate(twin, &s) == fmi2OK,
                  "capture (and re-capture into the same handle)");
            CHECK(F.SetFMUstate(c, s) == fmi2OK, "same point in both");
            CHECK(F.SetReal(c, &v->vr, 1, &BAD[k]) == fmi2Error, "%s rejected", v->name);
            CHECK(F.SetFMUstate(c, s) == fmi2OK, "restore after the error: %s", LOG.text);
            F.FreeFMUstate(c, &s);
            const double dr = 0.05 * (k + 1);
            CHECK(fmud_set(&F, c, "delta_r", dr) == fmi2OK &&
                  fmud_set(&F, twin, "delta_r", dr) == fmi2OK, "rudder");
            CHECK(F.DoStep(c, t, 0.25, fmi2True) == fmi2OK && F.DoStep(twin, t, 0.25, fmi2True) == fmi2OK,
                  "step");
            t += 0.25;
            F.GetReal(c, vr, REL_NMOTION, a);
            F.GetReal(twin, vr, REL_NMOTION, b);
            CHECK(memcmp(a, b, sizeof a) == 0, "after %s = %s: identical to the undisturbed run",
                  v->name, BAD_NAME[k]);
        }
    }
    F.FreeInstance(c);
    F.FreeInstance(twin);
}

/* Non-finite arguments of fmi2SetupExperiment and fmi2DoStep. */
static void times(fmi2Component c)
{
    for (int b = 0; b < 3; b++) {
        const double x = BAD[b];
        struct { int tol_def; double tol, start; int stop_def; double stop; } cases[] = {
            {1, x, 0, 0, 0}, {0, 0, x, 0, 0}, {0, 0, 0, 1, x}, {1, x, x, 1, x}};
        for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
            drive(c, 0);
            fmud_log_clear(&LOG);
            const fmi2Status s = F.SetupExperiment(c, cases[k].tol_def, cases[k].tol, cases[k].start,
                                                   cases[k].stop_def, cases[k].stop);
            /* stopTime = +Inf with stopTimeDefined is "no end" (Simulink's stop time "inf"
               does that): accepted, as if undefined */
            if (k == 2 && x == INFINITY)
                CHECK(s == fmi2OK && LOG.errors == 0, "stopTime +Inf is no stop time: %d: %s",
                      (int)s, LOG.text);
            else
                CHECK(s == fmi2Error && LOG.errors == 1, "SetupExperiment case %zu with %s: %d: %s",
                      k, BAD_NAME[b], (int)s, LOG.text);
        }
        /* tolerance not defined: its value is to be ignored, whatever it is */
        drive(c, 0);
        CHECK(F.SetupExperiment(c, fmi2False, x, 0, fmi2False, x) == fmi2OK,
              "undefined tolerance/stop time with %s are ignored", BAD_NAME[b]);
        double before[REL_NMOTION], after[REL_NMOTION];
        fmi2ValueReference vr[REL_NMOTION];
        rel_motion_vrs(&F, vr);
        for (int which = 0; which < 2; which++) {
            drive(c, 2);
            F.GetReal(c, vr, REL_NMOTION, before);
            fmud_log_clear(&LOG);
            const fmi2Status s = which ? F.DoStep(c, 0.2, x, fmi2True) : F.DoStep(c, x, 0.1, fmi2True);
            CHECK(s == fmi2Error && LOG.errors == 1, "DoStep with %s %s: %d", which ? "step" : "time",
                  BAD_NAME[b], (int)s);
            F.GetReal(c, vr, REL_NMOTION, after);
            CHECK(memcmp(before, after, sizeof before) == 0, "state unchanged after a rejected DoStep");
        }
    }
}

/* Finite but absurd values: any outcome but a crash or a silent non-finite result. */
static void absurd(fmi2Component c)
{
    const double vals[] = {1e300, -1e300, 0.0, -0.0, 5e-324};
    fmi2ValueReference vr[REL_NMOTION];
    rel_motion_vrs(&F, vr);
    int ok_runs = 0, refused = 0, discarded = 0;
    const double t0 = rel_now();
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        if (strcmp(v->type, "Real") != 0 || strcmp(v->causality, "parameter") != 0)
            continue;
        for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++) {
            drive(c, 0);
            CHECK(F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK, "setup");
            CHECK(fmud_set(&F, c, "u0", 1.0) == fmi2OK, "u0");
            fmud_log_clear(&LOG);
            fmi2Status s = F.SetReal(c, &v->vr, 1, &vals[k]);
            CHECK(s == fmi2OK || s == fmi2Error, "%s = %g: status %d", v->name, vals[k], (int)s);
            if (s != fmi2OK) {
                CHECK(LOG.errors == 1 && fmud_log_has(&LOG, v->name), "%s = %g refused with a reason: %s",
                      v->name, vals[k], LOG.text);
                refused++;
                continue;
            }
            s = F.EnterInitializationMode(c);
            if (s == fmi2OK)
                s = F.ExitInitializationMode(c);
            CHECK(s == fmi2OK || s == fmi2Error, "%s = %g: init status %d", v->name, vals[k], (int)s);
            if (s != fmi2OK) {
                CHECK(LOG.errors >= 1, "%s = %g: init refused with a message", v->name, vals[k]);
                refused++;
                continue;
            }
            s = F.DoStep(c, 0, 0.01, fmi2True);
            CHECK(s == fmi2OK || s == fmi2Discard || s == fmi2Error, "%s = %g: step status %d",
                  v->name, vals[k], (int)s);
            if (s == fmi2OK) {
                double out[REL_NMOTION];
                CHECK(F.GetReal(c, vr, REL_NMOTION, out) == fmi2OK, "get");
                int finite = 1;
                for (int j = 0; j < REL_NMOTION; j++)
                    finite &= isfinite(out[j]) != 0;
                CHECK(finite, "%s = %g: an OK step must leave finite outputs", v->name, vals[k]);
                ok_runs++;
            } else {
                discarded++;
            }
        }
    }
    printf("absurd finite parameters: %d runs OK, %d refused, %d failed steps, %.2f s\n", ok_runs,
           refused, discarded, rel_now() - t0);
}

int main(void)
{
    if (rel_open(&F, "REMUS100") != 0)
        return tu_finish("reliability.nonfinite");
    ALL = rel_real_vrs(&F, &NALL);
    fmi2Component c = fmud_instantiate(&F, "nonfinite", &CB, 0);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return tu_finish("reliability.nonfinite");
    every_variable(c);
    continuation();
    times(c);
    absurd(c);
    CHECK(LOG.bad_args == 0, "logger arguments");
    F.FreeInstance(c);
    free(ALL);
    fmud_close(&F);
    return tu_finish("reliability.nonfinite");
}
