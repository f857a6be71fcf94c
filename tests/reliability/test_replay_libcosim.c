/* Replay of libcosim (open-simulation-platform/libcosim master: src/cosim/fmi/v2/fmu.cpp
 * slave_instance, src/cosim/slave_simulator.cpp, src/cosim/fmi/importer.cpp, time.hpp) over
 * FMI Library (fmi2_import_instantiate, jm_create_URL_from_abs_path), with two slaves of the
 * vehicle FMU stepped concurrently by the fixed-step algorithm's worker threads:
 *
 *  - resource URI: FMI Library's, from fmuResourceLocation = nullptr: "file://" + the
 *    absolute unpack folder + "/resources", every byte outside [A-Za-z0-9/._~-] as %XX, no
 *    trailing slash;
 *  - callbacks {log_message, calloc, free, stepFinished = NULL, componentEnvironment =
 *    NULL}; visible = false; loggingOn = true (the importer's jm log level is "all"); the
 *    logger sizes the text with vsnprintf(NULL, 0), formats it with a second va_start, and
 *    files the message under std::string(instanceName) in a map behind a mutex;
 *  - slave_simulator::setup: the modified non-input start values set in the instantiated
 *    state, fmi2SetupExperiment(no tolerance, start, stopTime only when given), enter
 *    initialization, then EVERY variable read (the observers); start_simulation: the inputs
 *    set, exit initialization, every variable read;
 *  - do_step: the modified inputs set, fmi2DoStep(t, dt, fmi2True) with t and dt derived from
 *    integer nanoseconds (t = k dt_ns / 1e9, dt = t(k+1) - t(k)), every variable read;
 *  - save_state (fmi2GetFMUstate), export_state (fmi2SerializedFMUstateSize,
 *    fmi2SerializeFMUstate), import_state (fmi2DeSerializeFMUstate), restore_state
 *    (fmi2SetFMUstate), release_state (fmi2FreeFMUstate);
 *  - ~slave_instance: fmi2Terminate if the simulation started, fmi2FreeInstance: states the
 *    user never released are NOT freed by libcosim (the FMU's fmi2FreeInstance must).
 *
 * Correctness: each slave (different depth, the same trim speed) is the exact straight level
 * run (independent kinematics) although both step at once in different threads; a restored
 * state, and an exported and imported one, replay the run bit-identically; the coefficient
 * set comes from FMI Library's URI (a marked copy in a folder with a space). */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;

/* g_logRecords + g_logMutex */
static pthread_mutex_t g_logMutex = PTHREAD_MUTEX_INITIALIZER;
static struct {
    int messages, bad, errors;
    char last[2][1024]; /* per instance name */
} g_log;

static void log_message(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                        fmi2String category, fmi2String message, ...)
{
    va_list args;
    va_start(args, message);
    const int msgLength = vsnprintf(NULL, 0, message, args);
    va_end(args);
    char *msgBuffer = malloc(msgLength >= 0 ? (size_t)msgLength + 1 : 1);
    if (!msgBuffer)
        return;
    va_start(args, message);
    vsnprintf(msgBuffer, (size_t)msgLength + 1, message, args);
    va_end(args);
    pthread_mutex_lock(&g_logMutex);
    g_log.messages++;
    int k = -1;
    if (env == NULL && instanceName && category && msgLength >= 0) {
        if (strcmp(instanceName, "remus_a") == 0)
            k = 0;
        else if (strcmp(instanceName, "remus_b") == 0)
            k = 1;
    }
    if (k < 0)
        g_log.bad++;
    else
        snprintf(g_log.last[k], sizeof g_log.last[k], "%s", msgBuffer);
    if (status >= fmi2Error)
        g_log.errors++;
    pthread_mutex_unlock(&g_logMutex);
    free(msgBuffer);
}

typedef struct {
    const char *name;
    double z0;
    int stop_defined;
    fmi2Component c;
    fmi2ValueReference *real, *integer, *boolean, *string;
    size_t nreal, ninteger, nboolean, nstring;
    double *rv;
    fmi2Integer *iv;
    fmi2Boolean *bv;
    fmi2String *sv;
    double in[REL_NINPUT];
    int ok;
} slave;

/* get_variables: everything the observers watch */
static int get_variables(slave *s)
{
    return F.GetReal(s->c, s->real, s->nreal, s->rv) == fmi2OK &&
           F.GetInteger(s->c, s->integer, s->ninteger, s->iv) == fmi2OK &&
           F.GetBoolean(s->c, s->boolean, s->nboolean, s->bv) == fmi2OK &&
           F.GetString(s->c, s->string, s->nstring, s->sv) == fmi2OK;
}

static void collect(slave *s)
{
    s->real = s->integer = s->boolean = s->string = NULL;
    s->real = calloc(F.nvars, sizeof *s->real);
    s->integer = calloc(F.nvars, sizeof *s->integer);
    s->boolean = calloc(F.nvars, sizeof *s->boolean);
    s->string = calloc(F.nvars, sizeof *s->string);
    s->nreal = s->ninteger = s->nboolean = s->nstring = 0;
    for (size_t i = 0; i < F.nvars; i++) {
        const char *t = F.vars[i].type;
        if (strcmp(t, "Real") == 0) s->real[s->nreal++] = F.vars[i].vr;
        else if (strcmp(t, "Integer") == 0) s->integer[s->ninteger++] = F.vars[i].vr;
        else if (strcmp(t, "Boolean") == 0) s->boolean[s->nboolean++] = F.vars[i].vr;
        else s->string[s->nstring++] = F.vars[i].vr;
    }
    s->rv = calloc(s->nreal + 1, sizeof *s->rv);
    s->iv = calloc(s->ninteger + 1, sizeof *s->iv);
    s->bv = calloc(s->nboolean + 1, sizeof *s->bv);
    s->sv = calloc(s->nstring + 1, sizeof *s->sv);
}

static void release(slave *s)
{
    free(s->real); free(s->integer); free(s->boolean); free(s->string);
    free(s->rv); free(s->iv); free(s->bv); free(s->sv);
}

/* slave_instance constructor + slave_simulator::setup + start_simulation */
static int start(slave *s, const char *uri)
{
    fmi2CallbackFunctions cb = {log_message, calloc, free, NULL, NULL};
    s->c = F.Instantiate(s->name, fmi2CoSimulation, F.guid, uri, &cb, fmi2False, fmi2True);
    if (!s->c)
        return 0;
    int ok = fmud_set(&F, s->c, "trim_speed", 1.54) == fmi2OK &&
             fmud_set(&F, s->c, "z0", s->z0) == fmi2OK;
    ok &= F.SetupExperiment(s->c, fmi2False, 0.0, 0.0, s->stop_defined ? fmi2True : fmi2False,
                            s->stop_defined ? 20.0 : 0.0) == fmi2OK;
    ok &= F.EnterInitializationMode(s->c) == fmi2OK;
    ok &= get_variables(s);
    /* the connected controller holds the trim (read from the slave in initialization) */
    rel_trim_inputs(&F, s->c, s->in);
    ok &= rel_set_inputs(&F, s->c, s->in);
    ok &= F.ExitInitializationMode(s->c) == fmi2OK;
    ok &= get_variables(s);
    return ok;
}

static double to_double_time_point(int64_t ns) { return (double)ns / 1e9; }

/* slave_simulator::do_step */
static int do_step(slave *s, int64_t t_ns, int64_t dt_ns)
{
    const double t = to_double_time_point(t_ns);
    const double dt = to_double_time_point(t_ns + dt_ns) - t; /* to_double_duration */
    return rel_set_inputs(&F, s->c, s->in) && F.DoStep(s->c, t, dt, fmi2True) == fmi2OK &&
           get_variables(s);
}

/* The worker threads of the fixed-step algorithm: each step, every slave steps on its own
 * thread, and the master waits for all (a barrier). */
typedef struct {
    slave *s;
    int64_t from, to, dt;
    pthread_barrier_t *bar;
} job;

static void *worker(void *arg)
{
    job *j = arg;
    int ok = 1;
    for (int64_t t = j->from; t < j->to; t += j->dt) {
        ok &= do_step(j->s, t, j->dt);
        pthread_barrier_wait(j->bar); /* the next step starts when every slave finished */
    }
    j->s->ok = ok;
    return NULL;
}

static void run_parallel(slave *s, int n, int64_t from, int64_t to, int64_t dt)
{
    pthread_barrier_t bar;
    pthread_barrier_init(&bar, NULL, (unsigned)n);
    pthread_t th[2];
    job jobs[2];
    for (int i = 0; i < n; i++) {
        jobs[i] = (job){&s[i], from, to, dt, &bar};
        pthread_create(&th[i], NULL, worker, &jobs[i]);
    }
    for (int i = 0; i < n; i++)
        pthread_join(th[i], NULL);
    pthread_barrier_destroy(&bar);
}

static double real_of(const slave *s, const char *name)
{
    const unsigned vr = fmud_vr(&F, name);
    for (size_t i = 0; i < s->nreal; i++)
        if (s->real[i] == vr)
            return s->rv[i];
    return NAN;
}

static void snap_of(const slave *s, double t, rel_snap *r)
{
    r->t = t;
    for (int i = 0; i < REL_NMOTION; i++)
        r->m[i] = real_of(s, rel_motion_names[i]);
    r->U = real_of(s, "U");
}

int main(void)
{
    char tree[4096], res[4200], uri[13000];
    if (rel_replay_open(&F, "cosim cache fmu_1", tree, sizeof tree) != 0)
        return tu_finish("reliability.replay_libcosim");
    snprintf(res, sizeof res, "%s/resources", tree);
    rel_encode_uri("file://", res, "", uri, sizeof uri); /* jm_create_URL_from_abs_path */

    slave s[2] = {{.name = "remus_a", .z0 = 5.0, .stop_defined = 0},
                  {.name = "remus_b", .z0 = 10.0, .stop_defined = 1}};
    for (int i = 0; i < 2; i++) {
        collect(&s[i]);
        CHECK(start(&s[i], uri), "%s: setup and start_simulation: %s", s[i].name, g_log.last[i]);
        CHECK(real_of(&s[i], "Xuu") == REL_REPLAY_XUU,
              "%s: the coefficient set came through the URI", s[i].name);
    }
    if (!s[0].c || !s[1].c)
        return tu_finish("reliability.replay_libcosim");
    const int64_t dt = 50000000; /* 0.05 s base step */
    rel_snap a[2], b[2];
    for (int i = 0; i < 2; i++)
        snap_of(&s[i], 0.0, &a[i]);
    run_parallel(s, 2, 0, 10000000000LL, dt); /* 0 .. 10 s */
    CHECK(s[0].ok && s[1].ok, "parallel steps to 10 s: %s | %s", g_log.last[0], g_log.last[1]);

    /* save_state + export_state of slave a at 10 s */
    fmi2FMUstate saved = NULL, imported = NULL, never_released = NULL;
    CHECK(F.GetFMUstate(s[0].c, &saved) == fmi2OK, "save_state");
    size_t size = 0;
    CHECK(F.SerializedFMUstateSize(s[0].c, saved, &size) == fmi2OK && size > 0, "state size");
    fmi2Byte *bytes = malloc(size ? size : 1);
    CHECK(F.SerializeFMUstate(s[0].c, saved, bytes, size) == fmi2OK, "export_state");
    CHECK(F.GetFMUstate(s[1].c, &never_released) == fmi2OK, "a state the user never releases");

    run_parallel(s, 2, 10000000000LL, 20000000000LL, dt); /* 10 .. 20 s */
    CHECK(s[0].ok && s[1].ok, "parallel steps to 20 s");
    rel_snap end1;
    for (int i = 0; i < 2; i++) {
        snap_of(&s[i], 20.0, &b[i]);
        rel_check_steady(&a[i], &b[i], 1.54, s[i].name);
        CHECK_NEAR(a[i].m[2], s[i].z0, 0, "z0");
    }
    end1 = b[0];

    /* restore_state: the same ten seconds again, bit-identical */
    CHECK(F.SetFMUstate(s[0].c, saved) == fmi2OK, "restore_state");
    run_parallel(s, 1, 10000000000LL, 20000000000LL, dt);
    rel_snap end2;
    snap_of(&s[0], 20.0, &end2);
    CHECK(s[0].ok && memcmp(end1.m, end2.m, sizeof end1.m) == 0, "restored run bit-identical");

    /* import_state of the exported bytes, restore, and again */
    CHECK(F.DeSerializeFMUstate(s[0].c, bytes, size, &imported) == fmi2OK, "import_state");
    CHECK(F.SetFMUstate(s[0].c, imported) == fmi2OK, "restore the imported state");
    run_parallel(s, 1, 10000000000LL, 20000000000LL, dt);
    snap_of(&s[0], 20.0, &end2);
    CHECK(s[0].ok && memcmp(end1.m, end2.m, sizeof end1.m) == 0, "imported run bit-identical");
    CHECK(F.FreeFMUstate(s[0].c, &saved) == fmi2OK, "release_state");
    free(bytes);

    /* ~slave_instance: terminate, free; `imported` and `never_released` are left to the FMU */
    for (int i = 0; i < 2; i++) {
        CHECK(F.Terminate(s[i].c) == fmi2OK, "%s: terminate", s[i].name);
        F.FreeInstance(s[i].c);
        release(&s[i]);
    }
    CHECK(g_log.bad == 0 && g_log.errors == 0, "logger: %d bad, %d errors", g_log.bad, g_log.errors);
    CHECK(g_log.messages > 0, "loggingOn: messages (%d)", g_log.messages);
    rel_replay_close(&F, tree);
    return tu_finish("reliability.replay_libcosim");
}
