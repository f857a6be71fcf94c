/* bench_fmu: the built REMUS100 FMU against its speed and memory targets, loaded with dlopen as a host
 * loads it. Measures, in one run: x real time of a 600 s manoeuvre at 0.05 s communication
 * step and rtol 1e-6; CVODE steps and RHS evaluations per communication step (from the
 * FMU's logSolver statistics line at fmi2Terminate); one idle fmi2DoStep; instantiate +
 * initialise; memory per instance and 1000 instances in one process; and a plain
 * fixed-step RK4 over the same RHS (linked from the model library) at equal end-point
 * accuracy against a tight reference.
 *
 * Usage: bench_fmu [--fmu DIR] [--quick] [--instances N] [--profile manoeuvre|closed-loop|rollback|set-state|idle]
 *   DIR       unpacked FMU (default: this build's fmu/REMUS100)
 *   --quick   a tiny run that proves everything works (numbers are not meaningful)
 *   --profile only the named part, once, for valgrind --tool=callgrind or perf
 * Exit status: 0, or 1 when an FMI call fails, the reference runs disagree (the FMU and
 * its model twin would not be solving the same problem), or instances that got identical
 * inputs end in different states. Missing a target is reported, not an error. */
#define _GNU_SOURCE /* sched_getcpu: the CPU a run was measured on */
#include <malloc.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_common.h"
#include "fmu_host.h"
#include "manoeuvre.h"

/* the targets */
#define TARGET_XRT 50000.0      /* x real time, the open-loop manoeuvre */
#define TARGET_CL_XRT 25000.0   /* x real time, inputs changed at every step (closed loop) */
#define TARGET_IDLE_US 2.0      /* per idle fmi2DoStep */
#define TARGET_INIT_MS 5.0      /* instantiate + initialise */
#define TARGET_MEM_MIB 1.0      /* per instance */
/* issue 15's target: a rollback host (an FMU state taken before every step) at this
 * fraction of the plain host's speed or more */
#define TARGET_ROLLBACK 0.9

#define RTOL 1e-6
#define REF_RTOL 1e-12          /* FMU reference run */
#define REF_ATOL 1e-14
#define REF_H 0.0025            /* RK4 reference step, s */
#define MAX_REPS 31

typedef struct {
    fmud_fmu f;
    int quick;
    double t_end;               /* manoeuvre length */
    fmi2ValueReference vr_out[MAN_NOUT];
    fmi2ValueReference vr_trim_speed, vr_z0, vr_atol, vr_dr, vr_ds, vr_trim_dr, vr_trim_ds;
    fmi2ValueReference vr_W, vr_B;  /* weight and buoyancy coefficients */
    man_model model;            /* the RK4 twin */
    double ref[MAN_NOUT];       /* the twin's RK4 reference end point */
    int have_ref;
    int rollback;               /* fly takes an FMU state (reused) before every DoStep */
    int failed;
} bench;

/* Result of one manoeuvre through the FMU. */
typedef struct {
    double secs;                /* CPU s, the DoStep loop including the host's Get/SetReal */
    double out[MAN_NOUT];       /* outputs at t_end */
    bh_solver_stats st;
    long dosteps;
} fmu_run;

static int lookup(bench *b, const char *name, fmi2ValueReference *vr)
{
    const fmud_var *v = fmud_var_by_name(&b->f, name);
    if (v) {
        *vr = v->vr;
        return 0;
    }
    fprintf(stderr, "bench_fmu: the FMU has no variable %s\n", name);
    return -1;
}

/* Instantiates and initialises one instance at depth MAN_Z0, at trim, or (at_rest) at rest
 * in an exact equilibrium: buoyancy set to the weight (the set's CB is above its CG on one
 * vertical), propeller and fins at zero, so every derivative is 0. atol <= 0 keeps the FMU
 * default, stop <= 0 leaves the stop time undefined. NULL (and b->failed) on failure. */
static fmi2Component start(bench *b, const fmi2CallbackFunctions *cb, const char *name,
                           double rtol, double atol, double stop, int at_rest)
{
    fmud_fmu *f = &b->f;
    fmi2Component c = f->Instantiate(name, fmi2CoSimulation, f->guid, f->resource_uri, cb,
                                     fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "bench_fmu: fmi2Instantiate failed\n");
        b->failed = 1;
        return NULL;
    }
    const fmi2ValueReference vr[3] = {b->vr_trim_speed, b->vr_z0, b->vr_atol};
    const double val[3] = {at_rest ? 0.0 : MAN_SPEED, MAN_Z0, atol};
    fmi2Real w = 0.0;
    if (f->SetupExperiment(c, fmi2True, rtol, 0.0, stop > 0.0, stop) != fmi2OK ||
        f->SetReal(c, vr, atol > 0.0 ? 3 : 2, val) != fmi2OK ||
        f->EnterInitializationMode(c) != fmi2OK ||
        (at_rest && (f->GetReal(c, &b->vr_W, 1, &w) != fmi2OK ||
                     f->SetReal(c, &b->vr_B, 1, &w) != fmi2OK)) ||
        f->ExitInitializationMode(c) != fmi2OK) {
        fprintf(stderr, "bench_fmu: initialisation of %s failed\n", name);
        f->FreeInstance(c);
        b->failed = 1;
        return NULL;
    }
    return c;
}

/* Terminates with logSolver on (so the statistics line is logged) and frees. */
static void finish(bench *b, fmi2Component c, bh_log *log, bh_solver_stats *st)
{
    static const fmi2String cats[] = {"logSolver"};
    log->solver_line[0] = '\0';
    if (b->f.SetDebugLogging(c, fmi2True, 1, cats) != fmi2OK || b->f.Terminate(c) != fmi2OK)
        b->failed = 1;
    if (st)
        bh_parse_solver_line(log->solver_line, st);
    b->f.FreeInstance(c);
}

/* Flies the manoeuvre to b->t_end on an initialised instance: inputs stepped at the
 * schedule's times, all outputs read after every step as a host would. every_step: the
 * host sets both fin commands before every step, alternating by 1e-6 rad around the
 * schedule, as a controller in the loop does (the FMU then stops CVODE at every point
 * and restarts it only on large jumps). 0 or -1. */
static int fly(bench *b, fmi2Component c, fmu_run *r, int every_step)
{
    fmud_fmu *f = &b->f;
    const man_event *ev;
    const size_t nev = man_schedule(&ev);
    const fmi2ValueReference trim_vr[2] = {b->vr_trim_dr, b->vr_trim_ds};
    const fmi2ValueReference in_vr[2] = {b->vr_dr, b->vr_ds};
    double trim[2], out[MAN_NOUT], cmd[2];
    if (f->GetReal(c, trim_vr, 2, trim) != fmi2OK)
        return -1;
    cmd[0] = trim[0];
    cmd[1] = trim[1];
    const long n = lround(b->t_end / MAN_DT);
    size_t k = 0;
    fmi2FMUstate st = NULL;
    const double t0 = bench_now();
    for (long i = 0; i < n; i++) {
        const double t = (double)i * MAN_DT;
        if (b->rollback && f->GetFMUstate(c, &st) != fmi2OK)
            return -1;
        if (k < nev && fabs(ev[k].t - t) < 0.5 * MAN_DT) {
            cmd[0] = trim[0] + ev[k].dr;
            cmd[1] = trim[1] + ev[k].ds;
            if (!every_step && f->SetReal(c, in_vr, 2, cmd) != fmi2OK)
                return -1;
            k++;
        }
        if (every_step) {
            const double wiggle = i % 2 ? 1e-6 : -1e-6;
            const double u[2] = {cmd[0] + wiggle, cmd[1] + wiggle};
            if (f->SetReal(c, in_vr, 2, u) != fmi2OK)
                return -1;
        }
        if (f->DoStep(c, t, MAN_DT, fmi2True) != fmi2OK ||
            f->GetReal(c, b->vr_out, MAN_NOUT, out) != fmi2OK) {
            fprintf(stderr, "bench_fmu: step at t = %g failed\n", t);
            return -1;
        }
    }
    r->secs = bench_now() - t0;
    r->dosteps = n;
    memcpy(r->out, out, sizeof out);
    if (st)
        f->FreeFMUstate(c, &st);
    return 0;
}

/* One manoeuvre on a fresh instance at tolerance rtol (atol <= 0: FMU default). */
static int fly_fresh(bench *b, double rtol, double atol, fmu_run *r, int every_step)
{
    bh_log log = {0};
    const fmi2CallbackFunctions cb = {bh_logger, calloc, free, NULL, &log};
    fmi2Component c = start(b, &cb, "manoeuvre", rtol, atol, b->t_end, 0);
    if (!c)
        return -1;
    const int rc = fly(b, c, r, every_step);
    finish(b, c, &log, &r->st);
    if (rc != 0 || log.errors)
        b->failed = 1;
    return rc != 0 || log.errors ? -1 : 0;
}

/* reps manoeuvres on fresh instances; r holds the last run with secs = the median time. */
static int fly_median(bench *b, int reps, int every_step, fmu_run *r)
{
    double secs[MAX_REPS];
    for (int k = 0; k < reps; k++) {
        if (fly_fresh(b, RTOL, 0.0, r, every_step) != 0)
            return -1;
        secs[k] = r->secs;
    }
    r->secs = bench_median(secs, (size_t)reps);
    return 0;
}

/* At t = 10 s of the manoeuvre: the mean time of fmi2GetFMUstate into the same state
 * (t_get) and of fmi2SetFMUstate followed by the same 0.05 s step (t_rep), nrep of each. */
static int set_state_repeat(bench *b, int nrep, double *t_get, double *t_rep)
{
    bh_log log = {0};
    const fmi2CallbackFunctions cb = {bh_logger, calloc, free, NULL, &log};
    fmi2Component c = start(b, &cb, "repeat", RTOL, 0.0, b->t_end, 0);
    fmi2FMUstate st = NULL;
    int ok = c && b->f.DoStep(c, 0.0, 10.0, fmi2True) == fmi2OK && b->f.GetFMUstate(c, &st) == fmi2OK;
    double t0 = bench_now();
    for (int k = 0; k < nrep && ok; k++)
        ok = b->f.GetFMUstate(c, &st) == fmi2OK;
    *t_get = ok ? (bench_now() - t0) / nrep : NAN;
    t0 = bench_now();
    for (int k = 0; k < nrep && ok; k++)
        ok = b->f.SetFMUstate(c, st) == fmi2OK && b->f.DoStep(c, 10.0, MAN_DT, fmi2True) == fmi2OK;
    *t_rep = ok ? (bench_now() - t0) / nrep : NAN;
    if (st)
        b->f.FreeFMUstate(c, &st);
    if (c)
        b->f.FreeInstance(c);
    return ok ? 0 : -1;
}

/* ---- 1d. a rollback host: an FMU state before every step --------------------------------- */
/* Speed of the rollback host over the plain one (median of runs, interleaved so that both
 * see the same CPU); same_end: 1 when both end bit-identically; set_ratio: fmi2SetFMUstate
 * + the same step of 0.05 s (at t = 10 s, repeated) over the plain host's mean step. */
static int bench_rollback(bench *b, double *ratio, int *same_end, double *set_ratio)
{
    const int reps = b->quick ? 1 : 5;
    double plain[MAX_REPS], roll[MAX_REPS];
    fmu_run rp, rr;
    for (int k = 0; k < reps; k++) {
        b->rollback = 0;
        if (fly_fresh(b, RTOL, 0.0, &rp, 0) != 0)
            return -1;
        b->rollback = 1;
        const int rc = fly_fresh(b, RTOL, 0.0, &rr, 0);
        b->rollback = 0;
        if (rc != 0)
            return -1;
        plain[k] = rp.secs;
        roll[k] = rr.secs;
    }
    const double tp = bench_median(plain, (size_t)reps), tr = bench_median(roll, (size_t)reps);
    *ratio = tp / tr;
    /* fmi2SetFMUstate followed by the same step, against the plain host's mean step */
    double t_get = NAN, t_rep = NAN;
    set_state_repeat(b, b->quick ? 200 : 5000, &t_get, &t_rep);
    *set_ratio = t_rep / (tp / (double)rp.dosteps);
    *same_end = memcmp(rp.out, rr.out, sizeof rp.out) == 0;
    printf("\n[1d] rollback host: fmi2GetFMUstate (into the same state) before every DoStep, "
           "median of %d\n", reps);
    printf("    plain %.4f s, rollback %.4f s: speed ratio %.3f; end point %s\n", tp, tr, *ratio,
           *same_end ? "bit-identical" : "DIFFERENT");
    printf("    fmi2GetFMUstate into the same state alone: %.3f us; fmi2SetFMUstate + the same "
           "step: %.3f us, %.2f x the plain host's mean step (%.3f us)\n", 1e6 * t_get,
           1e6 * t_rep, *set_ratio, 1e6 * tp / (double)rp.dosteps);
    if (!*same_end)
        b->failed = 1;
    return 0;
}

/* ---- 1. x real time, solver counters -------------------------------------------------- */
static int bench_speed(bench *b, fmu_run *med)
{
    const int reps = b->quick ? 1 : 5;
    if (fly_median(b, reps, 0, med) != 0)
        return -1;
    const bh_solver_stats *s = &med->st;
    const double nc = (double)med->dosteps;
    printf("\n[1] manoeuvre %.0f s, communication step %.3g s (%ld DoSteps), rtol %g, "
           "median of %d runs\n", b->t_end, MAN_DT, med->dosteps, RTOL, reps);
    printf("    CPU %.4f s -> %.0f x real time (%.3f us per DoStep incl. Get/SetReal)\n",
           med->secs, b->t_end / med->secs, 1e6 * med->secs / nc);
    if (s->steps < 0) {
        printf("    solver counters: not available (no parsable logSolver 'terminated' line)\n");
        return 0;
    }
    const long rhs_all = s->rhs + (long)VEH_NSTATE * s->jac;
    printf("    CVODE: %ld steps, %ld RHS evaluations + %ld Jacobians (x%d RHS each, "
           "difference quotients) = %ld RHS, %ld error-test fails, %ld convergence fails, "
           "%ld restarts\n", s->steps, s->rhs, s->jac, VEH_NSTATE, rhs_all, s->errfails,
           s->convfails, s->restarts);
    printf("    per communication step: %.3f CVODE steps, %.3f RHS (solver), %.3f RHS "
           "(solver + Jacobian), +1 force evaluation for the outputs once a host reads them (this one reads only the motion)\n", (double)s->steps / nc,
           (double)s->rhs / nc, (double)rhs_all / nc);
    printf("    mean internal step %.4g s; RHS per internal step %.2f (with Jacobian %.2f)\n",
           b->t_end / (double)s->steps, (double)s->rhs / (double)s->steps,
           (double)rhs_all / (double)s->steps);
    return 0;
}

/* ---- 1c. the manoeuvre pinned to each CPU ------------------------------------------------ */
#define MAX_PINNED 8
typedef struct {
    int n, cpu[MAX_PINNED];
    double xrt[MAX_PINNED];
} pinned_result;

/* x real time of the manoeuvre on each CPU this process may use (at most MAX_PINNED): the
 * CPUs of a virtual machine need not be equally fast, and an unpinned run lands on any. */
static void bench_pinned(bench *b, pinned_result *pr)
{
    pr->n = 0;
    cpu_set_t all;
    if (sched_getaffinity(0, sizeof all, &all) != 0 || CPU_COUNT(&all) < 2)
        return;
    const int reps = b->quick ? 1 : 3;
    printf("\n[1c] the manoeuvre pinned to each CPU (sched_setaffinity), median of %d\n", reps);
    for (int cpu = 0; cpu < CPU_SETSIZE && pr->n < MAX_PINNED; cpu++) {
        if (!CPU_ISSET(cpu, &all))
            continue;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        if (sched_setaffinity(0, sizeof one, &one) != 0)
            continue;
        fmu_run r;
        if (fly_median(b, reps, 0, &r) == 0) {
            pr->cpu[pr->n] = cpu;
            pr->xrt[pr->n] = b->t_end / r.secs;
            printf("    CPU %d: %.0f x real time\n", cpu, pr->xrt[pr->n]);
            pr->n++;
        }
    }
    (void)sched_setaffinity(0, sizeof all, &all);
}

/* ---- 1b. the same with a controller in the loop ------------------------------------------ */
static int bench_closed_loop(bench *b, double *xrt, double *steps_per_cs)
{
    const int reps = b->quick ? 1 : 3;
    fmu_run r;
    if (fly_median(b, reps, 1, &r) != 0)
        return -1;
    const double t = r.secs;
    *xrt = b->t_end / t;
    *steps_per_cs = r.st.steps >= 0 ? (double)r.st.steps / (double)r.dosteps : NAN;
    printf("\n[1b] the same manoeuvre with the fin commands set before every DoStep (a controller "
           "in the loop: CVODE stops at each point, restarts only on large jumps), median of %d\n", reps);
    printf("    CPU %.4f s -> %.0f x real time (%.3f us per DoStep)", t, *xrt,
           1e6 * t / (double)r.dosteps);
    if (r.st.steps >= 0)
        printf("; %.3f CVODE steps, %.3f RHS + Jacobian RHS per DoStep, %ld restarts",
               *steps_per_cs, (double)(r.st.rhs + (long)VEH_NSTATE * r.st.jac) / (double)r.dosteps,
               r.st.restarts);
    printf("\n");
    if (b->have_ref)
        printf("    end point |dpos| %.3e m vs the reference without the 1e-6 rad alternation "
               "(which moves it by far less)\n", man_position_error(r.out, b->ref, NULL, NULL));
    return 0;
}

/* ---- 3. idle DoStep ---------------------------------------------------------------------- */
/* At rest in an exact equilibrium (start's at_rest), CVODE has nothing to integrate: what a
 * DoStep costs is then the FMU's own work. A trimmed straight run is no such case: the
 * REMUS 100 set is unstable there (eigenvalue +0.95 1/s) and leaves it within a minute. */
static int bench_idle(bench *b, double *us_per_step)
{
    bh_log log = {0};
    const fmi2CallbackFunctions cb = {bh_logger, calloc, free, NULL, &log};
    fmi2Component c = start(b, &cb, "idle", RTOL, 0.0, 0.0, 1);
    if (!c)
        return -1;
    const long warm = b->quick ? 20 : 200, block = b->quick ? 100 : 4000;
    const int reps = b->quick ? 2 : 9;
    double out[MAN_NOUT], per[MAX_REPS];
    long i = 0;
    for (; i < warm; i++)
        if (b->f.DoStep(c, (double)i * MAN_DT, MAN_DT, fmi2True) != fmi2OK)
            goto fail;
    for (int r = 0; r < reps; r++) {
        const double t0 = bench_now();
        for (long j = 0; j < block; j++, i++)
            if (b->f.DoStep(c, (double)i * MAN_DT, MAN_DT, fmi2True) != fmi2OK)
                goto fail;
        per[r] = (bench_now() - t0) / (double)block;
    }
    if (b->f.GetReal(c, b->vr_out, MAN_NOUT, out) != fmi2OK)
        goto fail;
    bh_solver_stats st;
    finish(b, c, &log, &st);
    *us_per_step = 1e6 * bench_median(per, (size_t)reps);
    printf("\n[3] idle fmi2DoStep (at rest in exact equilibrium: B = W, propeller and fins at 0, "
           "inputs never set), %ld steps of %.3g s after "
           "%ld warm-up steps, median of %d blocks\n", (long)reps * block, MAN_DT, warm, reps);
    printf("    %.3f us per DoStep (outputs only, no GetReal); u = %.3g m/s, z = %.6g m at t = %.0f s\n",
           *us_per_step, out[6], out[2], (double)i * MAN_DT);
    if (!(out[6] == 0.0 && fabs(out[2] - MAN_Z0) <= 1e-9))
        printf("    WARNING: the vehicle moved, so this was not an idle run\n");
    if (st.steps >= 0)
        printf("    CVODE over the whole idle run: %ld steps, %ld RHS, %ld Jacobians for %ld "
               "DoSteps (%.4f steps per DoStep)\n", st.steps, st.rhs, st.jac, i,
               (double)st.steps / (double)i);
    return 0;
fail:
    fprintf(stderr, "bench_fmu: idle DoStep failed\n");
    b->f.FreeInstance(c);
    b->failed = 1;
    return -1;
}

/* ---- 4. instantiate + initialise --------------------------------------------------------- */
static int bench_instantiate(bench *b, double *ms_total)
{
    bh_log log = {0};
    const fmi2CallbackFunctions cb = {bh_logger, calloc, free, NULL, &log};
    const int reps = b->quick ? 3 : 31;
    double ti[MAX_REPS], tn[MAX_REPS], tt[MAX_REPS], tf[MAX_REPS];
    fmud_fmu *f = &b->f;
    const fmi2ValueReference vr[2] = {b->vr_trim_speed, b->vr_z0};
    const double val[2] = {MAN_SPEED, MAN_Z0};
    for (int r = 0; r < reps; r++) {
        const double t0 = bench_now();
        fmi2Component c = f->Instantiate("init", fmi2CoSimulation, f->guid, f->resource_uri,
                                         &cb, fmi2False, fmi2False);
        const double t1 = bench_now();
        if (!c || f->SetupExperiment(c, fmi2True, RTOL, 0.0, fmi2False, 0.0) != fmi2OK ||
            f->SetReal(c, vr, 2, val) != fmi2OK || f->EnterInitializationMode(c) != fmi2OK ||
            f->ExitInitializationMode(c) != fmi2OK) {
            fprintf(stderr, "bench_fmu: instantiate/initialise failed\n");
            b->failed = 1;
            if (c)
                f->FreeInstance(c);
            return -1;
        }
        const double t2 = bench_now();
        if (f->DoStep(c, 0.0, MAN_DT, fmi2True) != fmi2OK) {
            b->failed = 1;
            f->FreeInstance(c);
            return -1;
        }
        const double t3 = bench_now();
        f->FreeInstance(c);
        const double t4 = bench_now();
        ti[r] = 1e3 * (t1 - t0);
        tn[r] = 1e3 * (t2 - t1);
        tt[r] = 1e3 * (t2 - t0);
        tf[r] = 1e3 * (t3 - t2);
        (void)t4;
    }
    const double first = tt[0];
    *ms_total = bench_median(tt, (size_t)reps);
    printf("\n[4] instantiate + initialise (trim at %.2f m/s), median of %d\n", MAN_SPEED, reps);
    printf("    fmi2Instantiate %.3f ms, SetupExperiment..ExitInitializationMode (incl. trim) "
           "%.3f ms, total %.3f ms (first one in the process %.3f ms); first DoStep (CVODE "
           "init) %.3f ms\n", bench_median(ti, (size_t)reps), bench_median(tn, (size_t)reps),
           *ms_total, first, bench_median(tf, (size_t)reps));
    return 0;
}

/* ---- 5. memory per instance, N instances in one process ------------------------------------ */
static double heap_bytes(void)
{
    struct mallinfo2 mi = mallinfo2();
    return (double)mi.uordblks + (double)mi.hblkhd;
}

static double rss_bytes(void)
{
    FILE *fp = fopen("/proc/self/statm", "r");
    long size = 0, res = 0;
    if (fp) {
        if (fscanf(fp, "%ld %ld", &size, &res) != 2)
            res = 0;
        fclose(fp);
    }
    return (double)res * (double)sysconf(_SC_PAGESIZE);
}

typedef struct {
    double mib_per_instance, create_ms, lockstep_xrt, lockstep_us;
    long differ;
} inst_result;

static int bench_instances(bench *b, long n, inst_result *ir)
{
    fmi2Component *c = calloc((size_t)n, sizeof *c);
    bh_log *logs = calloc((size_t)n, sizeof *logs);
    fmi2CallbackFunctions *cbs = malloc((size_t)n * sizeof *cbs);
    double (*out)[MAN_NOUT] = malloc((size_t)n * sizeof *out);
    int rc = -1;
    if (!c || !logs || !cbs || !out) {
        fprintf(stderr, "bench_fmu: out of memory for %ld instances\n", n);
        goto done;
    }
    for (long i = 0; i < n; i++) {
        const fmi2CallbackFunctions cb = {bh_logger, calloc, free, NULL, &logs[i]};
        memcpy(&cbs[i], &cb, sizeof cb);
    }
    const double heap0 = heap_bytes(), rss0 = rss_bytes();
    const double t0 = bench_now();
    char name[32];
    for (long i = 0; i < n; i++) {
        snprintf(name, sizeof name, "auv%ld", i);
        c[i] = start(b, &cbs[i], name, RTOL, 0.0, 0.0, 0);
        if (!c[i])
            goto done;
        if (b->f.DoStep(c[i], 0.0, MAN_DT, fmi2True) != fmi2OK) /* CVODE allocates here */
            goto done;
    }
    const double t1 = bench_now();
    const double heap1 = heap_bytes(), rss1 = rss_bytes();
    /* lockstep: every instance gets the same rudder step at 5 s, 10 s simulated each */
    const long steps = b->quick ? 40 : 200, kick = steps / 2;
    const fmi2ValueReference vr_dr = b->vr_dr;
    const double dr = 0.1;
    for (long k = 1; k < steps; k++) {
        for (long i = 0; i < n; i++) {
            if (k == kick && b->f.SetReal(c[i], &vr_dr, 1, &dr) != fmi2OK)
                goto done;
            if (b->f.DoStep(c[i], (double)k * MAN_DT, MAN_DT, fmi2True) != fmi2OK)
                goto done;
        }
    }
    const double t2 = bench_now();
    long differ = 0;
    for (long i = 0; i < n; i++) {
        if (b->f.GetReal(c[i], b->vr_out, MAN_NOUT, out[i]) != fmi2OK)
            goto done;
        if (memcmp(out[i], out[0], sizeof out[0]) != 0)
            differ++;
    }
    for (long i = 0; i < n; i++) {
        b->f.FreeInstance(c[i]);
        c[i] = NULL;
    }
    malloc_trim(0);
    const double heap2 = heap_bytes(), rss2 = rss_bytes();
    const double sim = (double)steps * MAN_DT;
    ir->mib_per_instance = (heap1 - heap0) / (double)n / 1048576.0;
    ir->create_ms = 1e3 * (t1 - t0) / (double)n;
    ir->lockstep_xrt = (double)n * sim / (t2 - t1);
    ir->lockstep_us = 1e6 * (t2 - t1) / ((double)n * (double)(steps - 1));
    ir->differ = differ;
    printf("\n[5] %ld instances in one process (instantiated, initialised, one step each)\n", n);
    printf("    heap (mallinfo2) %.1f KiB per instance, RSS %.1f KiB per instance; total heap "
           "%.1f MiB, RSS %.1f MiB\n", (heap1 - heap0) / (double)n / 1024.0,
           (rss1 - rss0) / (double)n / 1024.0, (heap1 - heap0) / 1048576.0,
           (rss1 - rss0) / 1048576.0);
    printf("    creating them: %.3f s (%.3f ms each)\n", t1 - t0, 1e3 * (t1 - t0) / (double)n);
    printf("    lockstep %.3g s simulated each with a rudder step at %.3g s: %.3f s CPU, %.0f x "
           "real time aggregate, %.3f us per DoStep\n", sim, (double)kick * MAN_DT, t2 - t1,
           (double)n * sim / (t2 - t1), 1e6 * (t2 - t1) / ((double)n * (double)(steps - 1)));
    printf("    after freeing all: heap %+.1f KiB vs before (RSS %+.1f MiB); instances with "
           "different end states: %ld of %ld\n", (heap2 - heap0) / 1024.0,
           (rss2 - rss0) / 1048576.0, differ, n);
    if (differ) {
        fprintf(stderr, "bench_fmu: identical instances ended in different states\n");
        goto done;
    }
    rc = 0;
done:
    if (c)
        for (long i = 0; i < n; i++)
            if (c[i])
                b->f.FreeInstance(c[i]);
    if (rc != 0)
        b->failed = 1;
    free(c);
    free(logs);
    free(cbs);
    free(out);
    return rc;
}

/* ---- 2. RK4 at equal end-point accuracy ---------------------------------------------------- */
typedef struct {
    double rhs_ratio;             /* FMU solver + Jacobian RHS / RK4 RHS at equal accuracy */
    double rhs_ratio_outputs;     /* the same with the FMU's per-DoStep output evaluation */
    double time_ratio;            /* FMU time / RK4 time at equal accuracy */
    int valid;
} rk4_result;

static int bench_rk4(bench *b, const fmu_run *fmu, rk4_result *res)
{
    res->valid = 0;
    double x[VEH_NSTATE], ref[MAN_NOUT], o[MAN_NOUT], att, vel;
    long nrhs;
    man_rk4(&b->model, b->t_end, REF_H, x, &nrhs);
    man_outputs(x, ref);
    memcpy(b->ref, ref, sizeof ref);
    b->have_ref = 1;
    /* the FMU's own tight run must land on the RK4 reference: same physics, same start */
    fmu_run tight;
    if (fly_fresh(b, REF_RTOL, REF_ATOL, &tight, 0) != 0)
        return -1;
    double rk4_half[MAN_NOUT];
    man_rk4(&b->model, b->t_end, 2.0 * REF_H, x, &nrhs);
    man_outputs(x, rk4_half);
    const double e_ref_rk4 = man_position_error(rk4_half, ref, NULL, NULL) / 15.0;
    const double e_ref_fmu = man_position_error(tight.out, ref, &att, &vel);
    const double e_fmu = man_position_error(fmu->out, ref, &att, &vel);
    const double att_fmu = att, vel_fmu = vel;
    printf("\n[2] end-point accuracy at t = %.0f s vs a reference (RK4, h = %g s; its own "
           "error estimate (h vs 2h)/15 = %.2e m)\n", b->t_end, REF_H, e_ref_rk4);
    printf("    reference end point: x %.6f y %.6f z %.6f m, psi %.6f rad, u %.6f m/s\n",
           ref[0], ref[1], ref[2], ref[5], ref[6]);
    printf("    FMU at rtol %g, atol %g: |dpos| %.3e m vs reference (check: same physics)\n",
           REF_RTOL, REF_ATOL, e_ref_fmu);
    printf("    FMU at rtol %g (default atol): |dpos| %.3e m, attitude %.2e rad, velocity "
           "%.2e m/s\n", RTOL, e_fmu, att_fmu, vel_fmu);
    if (!(e_ref_fmu <= fmax(0.05 * e_fmu, 1e-7))) {
        fprintf(stderr, "bench_fmu: the FMU's tight run and the RK4 reference differ by %.3e m "
                "(> 5%% of the error being measured): the twin does not solve the FMU's "
                "problem\n", e_ref_fmu);
        b->failed = 1;
        return -1;
    }
    static const double hs[] = {2.0, 1.0, 0.5, 0.25, 0.2, 0.125, 0.1, 0.0625, 0.05, 0.04,
                                0.025, 0.02, 0.0125, 0.01, 0.005};
    const size_t nh = sizeof hs / sizeof hs[0];
    double err[sizeof hs / sizeof hs[0]];
    printf("    RK4 step h:   ");
    for (size_t i = 0; i < nh; i++)
        printf(" %9g", hs[i]);
    printf("\n    |dpos| (m):   ");
    size_t pick = nh;
    for (size_t i = 0; i < nh; i++) {
        man_rk4(&b->model, b->t_end, hs[i], x, &nrhs);
        man_outputs(x, o);
        err[i] = man_position_error(o, ref, NULL, NULL);
        if (!isfinite(err[i]))
            err[i] = INFINITY;
        printf(" %9.2e", err[i]);
        if (pick == nh && err[i] <= e_fmu)
            pick = i;
    }
    printf("\n");
    if (pick == nh) {
        printf("    no RK4 step down to %g s reaches the FMU's error\n", hs[nh - 1]);
        return 0;
    }
    /* equal accuracy step: log-log interpolation between the bracketing grid steps */
    double h_eq = hs[pick];
    if (pick > 0 && isfinite(err[pick - 1]) && err[pick] > 0.0 && err[pick - 1] > err[pick]) {
        const double slope = log(err[pick - 1] / err[pick]) / log(hs[pick - 1] / hs[pick]);
        h_eq = hs[pick] * pow(e_fmu / err[pick], 1.0 / slope);
        printf("    local order %.2f between h = %g and %g s\n", slope, hs[pick - 1], hs[pick]);
    }
    const int reps = b->quick ? 1 : 5;
    double tw[MAX_REPS];
    for (int r = 0; r < reps; r++) {
        const double t0 = bench_now();
        man_rk4(&b->model, b->t_end, hs[pick], x, &nrhs);
        tw[r] = bench_now() - t0;
    }
    const double t_grid = bench_median(tw, (size_t)reps);
    const double rhs_eq = 4.0 * b->t_end / h_eq, t_eq = t_grid * hs[pick] / h_eq;
    printf("    RK4 h = %g s (largest grid step with error <= FMU's): %ld RHS, %.4f s CPU "
           "(%.0f x real time)\n", hs[pick], nrhs, t_grid, b->t_end / t_grid);
    printf("    RK4 at equal error (h = %.4g s, interpolated): %.0f RHS, %.4f s CPU\n", h_eq,
           rhs_eq, t_eq);
    if (fmu->st.steps >= 0) {
        const double fmu_rhs = (double)(fmu->st.rhs + (long)VEH_NSTATE * fmu->st.jac);
        res->rhs_ratio = fmu_rhs / rhs_eq;
        res->rhs_ratio_outputs = (fmu_rhs + (double)fmu->dosteps) / rhs_eq;
        printf("    FMU: %.0f RHS (solver + Jacobian; +1 per DoStep for the outputs), %.4f s "
               "-> RHS ratio FMU/RK4 %.3f, time ratio %.3f\n", fmu_rhs, fmu->secs,
               res->rhs_ratio, fmu->secs / t_eq);
    }
    res->time_ratio = fmu->secs / t_eq;
    res->valid = fmu->st.steps >= 0;
    if (h_eq > MAN_DT)
        printf("    note: h > %.3g s, so RK4 would also need dense output (no extra RHS) to "
               "report every communication point\n", MAN_DT);
    return 0;
}

/* ---- main ---------------------------------------------------------------------------- */
/* Opens the FMU and finds its variables; with_twin also builds the RK4 twin (left out when
 * profiling, so the profile holds only the FMU's own copy of the model). */
static int setup(bench *b, const char *dir, int with_twin)
{
    char err[1024];
    if (fmud_open(&b->f, dir, err, sizeof err) != 0) {
        fprintf(stderr, "bench_fmu: %s\n", err);
        fmud_close(&b->f);
        return -1;
    }
    for (int i = 0; i < MAN_NOUT; i++)
        if (lookup(b, man_output_names[i], &b->vr_out[i]) != 0)
            return -1;
    if (lookup(b, "trim_speed", &b->vr_trim_speed) || lookup(b, "z0", &b->vr_z0) ||
        lookup(b, "atol", &b->vr_atol) || lookup(b, "delta_r", &b->vr_dr) ||
        lookup(b, "delta_s", &b->vr_ds) || lookup(b, "trim_delta_r", &b->vr_trim_dr) ||
        lookup(b, "trim_delta_s", &b->vr_trim_ds) || lookup(b, "W", &b->vr_W) ||
        lookup(b, "B", &b->vr_B))
        return -1;
    if (!with_twin)
        return 0;
    /* the twin uses the set the FMU packages */
    char set[4400];
    snprintf(set, sizeof set, "%s/resources/remus100.xml", dir);
    if (man_model_init(&b->model, set, err, sizeof err) != 0) {
        fprintf(stderr, "bench_fmu: model twin: %s\n", err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    bench b;
    memset(&b, 0, sizeof b);
    const char *dir = AUV_FMU_ROOT "/REMUS100", *profile = NULL;
    long ninst = -1;
    const int cpu_start = sched_getcpu();
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            b.quick = 1;
        else if (strcmp(argv[i], "--fmu") == 0 && i + 1 < argc)
            dir = argv[++i];
        else if (strcmp(argv[i], "--instances") == 0 && i + 1 < argc)
            ninst = atol(argv[++i]);
        else if (strcmp(argv[i], "--profile") == 0 && i + 1 < argc)
            profile = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--fmu DIR] [--quick] [--instances N] "
                    "[--profile manoeuvre|closed-loop|rollback|set-state|idle]\n", argv[0]);
            return 2;
        }
    }
    if (ninst <= 0)
        ninst = b.quick ? 10 : 1000;
    b.t_end = b.quick ? MAN_T_QUICK : MAN_T_END;
    if (setup(&b, dir, profile == NULL) != 0) {
        fmud_close(&b.f);
        man_model_free(&b.model);
        return 1;
    }
    if (profile) {
        fmu_run r;
        double us;
        b.rollback = strcmp(profile, "rollback") == 0;
        double t_get, t_rep;
        const int set_state = strcmp(profile, "set-state") == 0;
        int rc = strcmp(profile, "idle") == 0 ? bench_idle(&b, &us)
                 : set_state ? set_state_repeat(&b, 12000, &t_get, &t_rep)
                 : fly_fresh(&b, RTOL, 0.0, &r, strcmp(profile, "closed-loop") == 0);
        if (rc == 0 && set_state)
            printf("profile: 12000 x fmi2GetFMUstate (%.3f us each), then 12000 x (fmi2SetFMUstate + "
                   "the same step) (%.3f us each)\n", 1e6 * t_get, 1e6 * t_rep);
        else if (rc == 0 && strcmp(profile, "idle") != 0)
            printf("profile: manoeuvre %.0f s in %.4f s\n", b.t_end, r.secs);
        man_model_free(&b.model);
        fmud_close(&b.f);
        return rc == 0 ? 0 : 1;
    }
    printf("bench_fmu: %s (%s)%s\n", b.f.id, dir, b.quick ? " [quick mode: numbers are not "
           "meaningful]" : "");
    if (!bench_optimised_build())
        printf("  WARNING: the benchmark is not an optimised build (use CMAKE_BUILD_TYPE=Release; "
               "the FMU is built with the same flags)\n");
    fmu_run run;
    rk4_result rk = {0};
    inst_result inst = {NAN, NAN, NAN, NAN, -1};
    double idle_us = NAN, init_ms = NAN, cl_xrt = NAN, cl_steps = NAN;
    const int ok = bench_speed(&b, &run) == 0;
    if (ok)
        bench_rk4(&b, &run, &rk);
    pinned_result pinned = {0};
    if (ok)
        bench_pinned(&b, &pinned);
    bench_closed_loop(&b, &cl_xrt, &cl_steps);
    double rb_ratio = NAN, rb_set = NAN;
    int rb_same = 0;
    bench_rollback(&b, &rb_ratio, &rb_same, &rb_set);
    bench_idle(&b, &idle_us);
    bench_instantiate(&b, &init_ms);
    bench_instances(&b, ninst, &inst);

    const double ncs = ok ? (double)run.dosteps : NAN;
    char label[96];
    /* The vCPUs of a virtual machine need not be equally fast (on the development VM one ran
       25 % slower than the other for a while): [1c] measures each, this says where the rest ran. */
    printf("\nran on CPU %d at the start and CPU %d at the end (the unpinned rows; [1c] pins the "
           "manoeuvre to each CPU)\n", cpu_start, sched_getcpu());
    printf("\nsummary (targets)                                     measured unit          "
           "target     ratio\n");
    if (ok) {
        snprintf(label, sizeof label, "x real time, %.0f s manoeuvre, rtol %g", b.t_end, RTOL);
        bench_row(label, b.t_end / run.secs, "x", TARGET_XRT, 0);
        for (int k = 0; k < pinned.n; k++) {
            snprintf(label, sizeof label, "  same, pinned to CPU %d", pinned.cpu[k]);
            bench_row(label, pinned.xrt[k], "x", TARGET_XRT, 0);
        }
        if (run.st.steps >= 0) {
            bench_row_info("  CVODE steps per communication step", (double)run.st.steps / ncs, "",
                           "no target");
            bench_row_info("  RHS per communication step (solver+Jac)",
                           (double)(run.st.rhs + (long)VEH_NSTATE * run.st.jac) / ncs, "",
                           "+1 force evaluation if the force outputs are read");
        }
    }
    bench_row("x real time, inputs set every step", cl_xrt, "x", TARGET_CL_XRT, 0);
    bench_row("rollback host / plain host speed", rb_ratio, "", TARGET_ROLLBACK, 0);
    bench_row_info("  rollback host ends bit-identically", rb_same, "", "must be 1");
    bench_row_info("  SetFMUstate + step / plain step", rb_set, "", "issue 15: <= 1");
    bench_row("idle fmi2DoStep", idle_us, "us", TARGET_IDLE_US, 1);
    if (rk.valid) {
        bench_row("RHS calls FMU / RK4 at equal accuracy", rk.rhs_ratio, "", 1.0, 1);
        bench_row("  same, for a host that reads the force outputs", rk.rhs_ratio_outputs, "", 1.0, 1);
        bench_row_info("CPU time FMU / RK4 at equal accuracy", rk.time_ratio, "", "no target");
    }
    bench_row("instantiate + initialise", init_ms, "ms", TARGET_INIT_MS, 1);
    bench_row("heap per instance", inst.mib_per_instance, "MiB", TARGET_MEM_MIB, 1);
    snprintf(label, sizeof label, "%ld instances: creating, per instance", ninst);
    bench_row_info(label, inst.create_ms, "ms", "no target");
    snprintf(label, sizeof label, "%ld instances: lockstep, aggregate", ninst);
    bench_row_info(label, inst.lockstep_xrt, "x", "x real time summed");
    snprintf(label, sizeof label, "%ld instances: different end states", ninst);
    bench_row_info(label, (double)inst.differ, "", "must be 0 (same inputs)");
    printf("  (ratio < 1 meets the target; for x real time the ratio is target/measured)\n");
    man_model_free(&b.model);
    fmud_close(&b.f);
    return b.failed ? 1 : 0;
}
