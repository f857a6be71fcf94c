/* Odd callback structs and instance names:
 *   - functions->logger == NULL (with loggingOn true): a full run and every kind of failure
 *     (illegal call, rejected value, failed step) without a crash, statuses unchanged;
 *   - componentEnvironment == NULL: passed back to the logger as NULL, never dereferenced;
 *   - instanceName NULL or "": the logger still gets a non-empty name, never NULL;
 *   - an instance name with '/', '%', spaces and a newline (a Simulink block path): handed
 *     back unchanged, and it never reaches the message text (a printf format for hosts);
 *   - stepFinished set: never called (fmi2DoStep is synchronous);
 *   - functions == NULL: fmi2Instantiate returns NULL. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;

/* A logger for a NULL environment: records into this file-scope sink. */
static struct {
    int calls, env_not_null, bad_args;
    char last_name[256];
    char text[1 << 15];
    size_t len;
} SINK;

static void sink_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                        fmi2String category, fmi2String message, ...)
{
    (void)status;
    SINK.calls++;
    if (env)
        SINK.env_not_null++;
    if (!name || !category || !message) {
        SINK.bad_args++;
        return;
    }
    snprintf(SINK.last_name, sizeof SINK.last_name, "%s", name);
    char buf[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    int n = snprintf(SINK.text + SINK.len, sizeof SINK.text - SINK.len, "[%s|%s] %s\n", name,
                     category, buf);
    if (n > 0 && SINK.len + (size_t)n < sizeof SINK.text)
        SINK.len += (size_t)n;
}

static void sink_clear(void) { memset(&SINK, 0, sizeof SINK); }

static int step_finished_calls;
static void step_finished(fmi2ComponentEnvironment env, fmi2Status status)
{
    (void)env;
    (void)status;
    step_finished_calls++;
}

/* Every failure kind on c; returns 1 if each gave its documented status. */
static int failures(fmi2Component c)
{
    int ok = F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK;
    ok &= F.DoStep(c, 0, 0.1, fmi2True) == fmi2Error;                  /* illegal call */
    ok &= F.Reset(c) == fmi2OK && F.SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2OK;
    ok &= fmud_set(&F, c, "delta_r", NAN) == fmi2Error;                 /* rejected value */
    ok &= F.Reset(c) == fmi2OK && F.SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2OK;
    ok &= fmud_set(&F, c, "Xuu", -1e308) == fmi2OK && fmud_set(&F, c, "u0", 2.0) == fmi2OK;
    ok &= F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK;
    ok &= F.DoStep(c, 0, 0.1, fmi2True) == fmi2Discard;                 /* failed step */
    ok &= F.Reset(c) == fmi2OK;
    return ok;
}

static int full_run(fmi2Component c)
{
    int ok = F.SetupExperiment(c, fmi2True, 1e-6, 0, fmi2False, 0) == fmi2OK &&
             fmud_set(&F, c, "trim_speed", 1.5) == fmi2OK &&
             F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK;
    for (int k = 0; k < 20 && ok; k++)
        ok = F.DoStep(c, 0.1 * k, 0.1, fmi2True) == fmi2OK;
    return ok && F.Terminate(c) == fmi2OK;
}

int main(void)
{
    if (rel_open(&F, "REMUS100") != 0)
        return tu_finish("reliability.callbacks");

    /* no logger at all, logging requested */
    {
        fmi2CallbackFunctions cb = {NULL, calloc, free, NULL, NULL};
        fmi2Component c = F.Instantiate("nolog", fmi2CoSimulation, F.guid, F.resource_uri, &cb,
                                        fmi2False, fmi2True);
        CHECK(c != NULL, "instantiate without a logger");
        if (c) {
            const fmi2String all[] = {"logAll"};
            CHECK(F.SetDebugLogging(c, fmi2True, 1, all) == fmi2OK, "debug logging without a logger");
            CHECK(failures(c), "every failure without a logger gives its status");
            CHECK(full_run(c), "a full run without a logger");
            F.FreeInstance(c);
        }
        /* and instantiation failures with no logger to report to */
        CHECK(F.Instantiate("nolog", fmi2CoSimulation, "{bad}", F.resource_uri, &cb, 0, 1) == NULL,
              "wrong GUID without a logger: NULL");
        CHECK(F.Instantiate("nolog", (fmi2Type)7, F.guid, F.resource_uri, &cb, 0, 1) == NULL,
              "unknown fmuType without a logger: NULL");
    }

    /* NULL environment */
    {
        sink_clear();
        fmi2CallbackFunctions cb = {sink_logger, calloc, free, step_finished, NULL};
        fmi2Component c = F.Instantiate("noenv", fmi2CoSimulation, F.guid, F.resource_uri, &cb,
                                        fmi2False, fmi2True);
        CHECK(c != NULL, "instantiate with a NULL environment");
        if (c) {
            CHECK(failures(c), "failures with a NULL environment");
            CHECK(full_run(c), "a full run with a NULL environment");
            F.FreeInstance(c);
        }
        CHECK(SINK.calls > 5 && SINK.env_not_null == 0 && SINK.bad_args == 0,
              "logger called %d times, always with the NULL environment (%d not), valid arguments",
              SINK.calls, SINK.env_not_null);
        CHECK(step_finished_calls == 0, "stepFinished never called (%d)", step_finished_calls);
    }

    /* NULL and empty instance names */
    {
        const char *names[2] = {NULL, ""};
        for (int i = 0; i < 2; i++) {
            sink_clear();
            fmi2CallbackFunctions cb = {sink_logger, calloc, free, NULL, NULL};
            fmi2Component c = F.Instantiate(names[i], fmi2CoSimulation, F.guid, F.resource_uri, &cb,
                                            fmi2False, fmi2True);
            CHECK(c != NULL, "instantiate with instanceName %s", i ? "\"\"" : "NULL");
            if (!c)
                continue;
            CHECK(failures(c), "failures");
            CHECK(SINK.calls > 0 && SINK.bad_args == 0 && SINK.last_name[0] != '\0',
                  "instanceName %s: the logger gets the non-empty name \"%s\"", i ? "\"\"" : "NULL",
                  SINK.last_name);
            F.FreeInstance(c);
        }
        /* two unnamed instances at once are independent */
        fmi2CallbackFunctions cb = {sink_logger, calloc, free, NULL, NULL};
        fmi2Component a = F.Instantiate(NULL, fmi2CoSimulation, F.guid, F.resource_uri, &cb, 0, 0);
        fmi2Component b = F.Instantiate("", fmi2CoSimulation, F.guid, F.resource_uri, &cb, 0, 0);
        CHECK(a && b && a != b && full_run(a) && full_run(b), "two unnamed instances");
        F.FreeInstance(a);
        F.FreeInstance(b);
    }

    /* a Simulink-style block path as instance name: '/', spaces, '%' and a newline */
    {
        const char *name = "remus_model/Vehicle FMU\n100%s %n%d/REMUS100";
        sink_clear();
        fmi2CallbackFunctions cb = {sink_logger, calloc, free, NULL, NULL};
        fmi2Component c = F.Instantiate(name, fmi2CoSimulation, F.guid, F.resource_uri, &cb,
                                        fmi2False, fmi2True);
        CHECK(c != NULL, "instantiate with a block path as name");
        if (c) {
            CHECK(failures(c), "failures");
            CHECK(strcmp(SINK.last_name, name) == 0, "the name comes back unchanged: \"%s\"",
                  SINK.last_name);
            F.FreeInstance(c);
        }
    }

    /* no callbacks at all */
    CHECK(F.Instantiate("x", fmi2CoSimulation, F.guid, F.resource_uri, NULL, 0, 1) == NULL,
          "functions == NULL: NULL");
    fmud_close(&F);
    return tu_finish("reliability.callbacks");
}
