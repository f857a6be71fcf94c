/* Out-of-range fin and propeller commands. For every limited channel (delta_r, delta_s,
 * delta_b against fin_max; n against the set's n_max where the set has one) and commands
 * 1.5x the limit, 1e6 and +-DBL_MAX of either sign: the run is bit-identical to a twin run
 * commanded exactly at the limit, and the logger sees exactly one "clamped" line per
 * excursion (none while the command is back in range, one more for the next excursion, none
 * when loggingOn is false). Channels without a limit (REMUS 100's propeller: its set has no
 * n_max) must still never crash: the step returns fmi2OK or fmi2Discard. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

typedef struct {
    const char *name;
    double limit; /* 0: none */
} channel;

static fmud_log LOG;
static fmi2CallbackFunctions CB = FMUD_CALLBACKS(&LOG);

/* A fresh instance in step mode with only logEvents enabled (or no logging). */
static fmi2Component start(const fmud_fmu *f, int logging)
{
    fmi2Component c = fmud_instantiate(f, "clamp", &CB, logging);
    if (!c)
        return NULL;
    int ok = f->SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK;
    if (logging) {
        const fmi2String ev[] = {"logEvents"};
        ok &= f->SetDebugLogging(c, fmi2False, 0, NULL) == fmi2OK &&
              f->SetDebugLogging(c, fmi2True, 1, ev) == fmi2OK;
    }
    ok &= fmud_set(f, c, "u0", 1.5) == fmi2OK;
    ok &= f->EnterInitializationMode(c) == fmi2OK && f->ExitInitializationMode(c) == fmi2OK;
    if (!ok) {
        f->FreeInstance(c);
        return NULL;
    }
    return c;
}

/* Runs nsteps of 0.1 s commanding `value` on channel ch before every step; out = motion. */
static int run(const fmud_fmu *f, fmi2Component c, const char *ch, double value, int nsteps,
               double *t, double out[REL_NMOTION])
{
    int ok = 1;
    for (int k = 0; k < nsteps; k++) {
        ok &= fmud_set(f, c, ch, value) == fmi2OK;
        ok &= f->DoStep(c, *t, 0.1, fmi2True) == fmi2OK;
        *t += 0.1;
    }
    fmi2ValueReference vr[REL_NMOTION];
    rel_motion_vrs(f, vr);
    ok &= f->GetReal(c, vr, REL_NMOTION, out) == fmi2OK;
    return ok;
}

static void limited(const fmud_fmu *f, const channel *ch)
{
    const double L = ch->limit;
    const double cmds[] = {1.5 * L, -1.5 * L, 1e6, -1e6, DBL_MAX, -DBL_MAX};
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
        const double cmd = cmds[k], at_limit = copysign(L, cmd);
        double t = 0, tt = 0, a[REL_NMOTION], b[REL_NMOTION];
        fmi2Component c = start(f, 1);
        fmud_log twin_log = {0};
        fmi2CallbackFunctions twin_cb = FMUD_CALLBACKS(&twin_log);
        fmi2Component twin = fmud_instantiate(f, "twin", &twin_cb, 0);
        CHECK(c && twin, "%s: instances", f->id);
        if (!c || !twin)
            return;
        CHECK(twin && f->SetupExperiment(twin, 0, 0, 0, 0, 0) == fmi2OK &&
              fmud_set(f, twin, "u0", 1.5) == fmi2OK && f->EnterInitializationMode(twin) == fmi2OK &&
              f->ExitInitializationMode(twin) == fmi2OK, "twin init");
        fmud_log_clear(&LOG);
        CHECK(run(f, c, ch->name, cmd, 5, &t, a), "%s %s = %g: steps OK: %s", f->id, ch->name, cmd,
              LOG.text);
        CHECK(run(f, twin, ch->name, at_limit, 5, &tt, b), "twin steps");
        CHECK(memcmp(a, b, sizeof a) == 0, "%s %s = %g: identical to the run at the limit %g", f->id,
              ch->name, cmd, at_limit);
        CHECK(rel_count(&LOG, "clamped") == 1 && LOG.count == 1 && fmud_log_has(&LOG, ch->name),
              "%s %s = %g: exactly one log line, got %d: %s", f->id, ch->name, cmd, LOG.count,
              LOG.text);
        /* the command itself reads back as the host set it */
        CHECK(fmud_get(f, c, ch->name) == cmd, "%s reads back as set", ch->name);
        if (strncmp(ch->name, "delta_", 6) == 0) {
            char act[64];
            snprintf(act, sizeof act, "%s_actual", ch->name);
            const double actual = fmud_get(f, c, act);
            const fmud_var *tc = fmud_var_by_name(f, "fin_time_constant"),
                           *rl = fmud_var_by_name(f, "fin_rate_limit");
            if (tc && rl && tc->start == 0 && rl->start == 0)
                CHECK(actual == at_limit, "%s = %g (ideal actuator: at the limit)", act, actual);
            else
                CHECK(fabs(actual) <= L && actual * at_limit > 0, "%s = %g: within the limit %g",
                      act, actual, L);
        }
        /* back in range: no line; out again: one more line */
        fmud_log_clear(&LOG);
        CHECK(run(f, c, ch->name, 0.5 * at_limit, 2, &t, a) && LOG.count == 0,
              "in range again: no line: %s", LOG.text);
        /* an FMU state captured during an excursion restores it: still one line */
        CHECK(run(f, c, ch->name, cmd, 1, &t, a), "second excursion");
        fmi2FMUstate s = NULL;
        CHECK(f->GetFMUstate(c, &s) == fmi2OK, "state during the excursion");
        CHECK(run(f, c, ch->name, cmd, 2, &t, a), "continue");
        CHECK(f->SetFMUstate(c, s) == fmi2OK, "restore");
        t -= 0.2;
        CHECK(run(f, c, ch->name, cmd, 2, &t, a), "replay the excursion");
        CHECK(rel_count(&LOG, "clamped") == 1, "one line for the second excursion (restore included): %s",
              LOG.text);
        f->FreeFMUstate(c, &s);
        f->FreeInstance(c);
        f->FreeInstance(twin);
    }
    /* loggingOn = false: still clamped, never a logger call */
    fmi2Component c = start(f, 0);
    fmud_log_clear(&LOG);
    double t = 0, a[REL_NMOTION];
    CHECK(c && run(f, c, ch->name, 10 * L, 3, &t, a) && LOG.count == 0,
          "loggingOn=false: no log line: %s", LOG.text);
    if (c)
        f->FreeInstance(c);
    /* set in initialization mode: clamped from the start, one line */
    c = fmud_instantiate(f, "clamp_init", &CB, 1);
    fmud_log_clear(&LOG);
    CHECK(c && f->SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2OK && f->EnterInitializationMode(c) == fmi2OK &&
          fmud_set(f, c, ch->name, -3 * L) == fmi2OK, "command in init mode");
    double u_init = fmud_get(f, c, "u"); /* initial unknowns computed with the clamped command */
    CHECK(isfinite(u_init) && f->ExitInitializationMode(c) == fmi2OK, "exit");
    t = 0;
    CHECK(run(f, c, ch->name, -3 * L, 3, &t, a), "steps");
    CHECK(rel_count(&LOG, "clamped") == 1, "%s set in init mode: one clamp line: %s", ch->name,
          LOG.text);
    f->FreeInstance(c);
}

/* A channel without a limit: anything finite may be commanded; no crash, no error. */
static void unlimited(const fmud_fmu *f, const char *name)
{
    const double cmds[] = {1e4, -1e4, 1e150, DBL_MAX, -DBL_MAX};
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
        fmi2Component c = start(f, 1);
        CHECK(c != NULL, "instance");
        if (!c)
            return;
        CHECK(fmud_set(f, c, name, cmds[k]) == fmi2OK, "%s = %g accepted", name, cmds[k]);
        const fmi2Status s = f->DoStep(c, 0, 0.1, fmi2True);
        CHECK(s == fmi2OK || s == fmi2Discard, "%s %s = %g: step %d (OK or Discard)", f->id, name,
              cmds[k], (int)s);
        if (s == fmi2OK)
            for (int i = 0; i < REL_NMOTION; i++)
                CHECK(isfinite(fmud_get(f, c, rel_motion_names[i])), "%s finite after OK",
                      rel_motion_names[i]);
        printf("%s: %s = %g without a limit: step status %d\n", f->id, name, cmds[k], (int)s);
        f->FreeInstance(c);
    }
}

int main(void)
{
    const char *ids[] = {"REMUS100", "NPSAUV2"};
    for (int m = 0; m < 2; m++) {
        fmud_fmu f;
        if (rel_open(&f, ids[m]) != 0)
            continue;
        const fmud_var *fin = fmud_var_by_name(&f, "fin_max");
        const fmud_var *nmax = fmud_var_by_name(&f, "n_max");
        CHECK(fin && fin->start > 0, "%s: fin_max", f.id);
        const channel fins[] = {{"delta_r", fin ? fin->start : 0}, {"delta_s", fin ? fin->start : 0},
                                {"delta_b", fin ? fin->start : 0}};
        for (int i = 0; i < 3; i++)
            limited(&f, &fins[i]);
        if (nmax && nmax->start > 0) {
            const channel prop = {"n", nmax->start};
            limited(&f, &prop);
        } else {
            printf("%s: the coefficient set has no n_max: the propeller command is not limited\n",
                   f.id);
            unlimited(&f, "n");
        }
        CHECK(LOG.bad_args == 0, "logger arguments");
        fmud_close(&f);
    }
    return tu_finish("reliability.clamp");
}
