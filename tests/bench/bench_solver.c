/* bench_solver: where the FMU's solver time goes and what solver tuning would buy, on the
 * benchmark manoeuvre integrated directly with CVODE over vehicle_derivatives (no FMI
 * layer), the way the FMU's integrator does it: CV_NORMAL to every communication point,
 * step past and interpolate, re-initialise at every input change, stop time at the end.
 *
 * Configurations: Adams + fixed-point iteration (no Jacobian, no linear algebra: what the
 * FMU uses, and the same at lower highest orders), BDF + Newton + dense difference-quotient
 * Jacobian (what the FMU switches to when the problem is stiff, and the same with CVODE's
 * default Newton matrix / Jacobian reuse), Adams + Newton; each with Debian's SUNDIALS
 * kernels and with our own compiled kernels (fastops.c, which stand in for an optimised
 * SUNDIALS build: Debian 12's is compiled without optimisation). Each is run at a few
 * tolerances and reports end-point error against the RK4 reference, internal steps, RHS
 * evaluations (including those of the Jacobian) and x real time. A second table compares
 * ways of handling communication points: stepping past points with a restart at input
 * changes, a restart at every point (what the FMU did before it learnt to stop at points
 * when a host changes an input at every step) and stopping at every point without
 * restarting (close to what the FMU does now in that case).
 *
 * Usage: bench_solver [--quick] [--set FILE]   (default FILE: resources/remus100.xml) */
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "bench_common.h"
#include "fastops.h"
#include "manoeuvre.h"
#include "solver/integrator.h"

#define REF_H 0.0025
#define ATOL 1e-8
#define MAX_REPS 9

/* The FMU's Newton matrix and Jacobian reuse and highest Adams order are the integrator's
 * own INTEG_* (solver/integrator.h); CFG_BDF_DEFAULTS keeps CVODE's defaults (20 and 51
 * steps) for comparison. */
#define NCFG 6
enum { CFG_ADAMS_FIXEDPOINT, CFG_ADAMS_FP_Q8, CFG_ADAMS_FP_Q5, CFG_BDF_NEWTON, CFG_BDF_DEFAULTS,
       CFG_ADAMS_NEWTON };
static const char *const cfg_name[] = {"Adams + fixed-point (the FMU's)",
                                       "  same, highest order 8",
                                       "  same, highest order 5",
                                       "BDF + Newton + DQ Jac (FMU if stiff)",
                                       "  same, CVODE's setup/Jac frequency",
                                       "Adams + Newton + dense DQ Jacobian"};
static const int cfg_maxord[] = {INTEG_ADAMS_MAXORD, 8, 5, 5, 5, INTEG_ADAMS_MAXORD};
/* 1 for the configurations that iterate without a Jacobian */
static int cfg_fixedpoint(int cfg) { return cfg <= CFG_ADAMS_FP_Q5; }

/* How communication points and input changes are handled. */
enum { MODE_STEP_PAST, MODE_RESTART_EACH, MODE_STOP_EACH };
static const char *const mode_name[] = {
    "step past, restart at input changes (the FMU with rare input changes)",
    "restart at every communication point (the FMU before it stopped at points)",
    "stop at every communication point, never restart (inputs change inside CVODE's history)"};

typedef struct {
    const man_model *m;
    vehicle_inputs in;
    long nrhs;       /* every call, including the Jacobian's */
} rhs_user;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    rhs_user *u = user;
    u->in.t = t;
    vehicle_derivatives(u->m->p, N_VGetArrayPointer(y), &u->in, N_VGetArrayPointer(ydot));
    u->nrhs++;
    return 0;
}

typedef struct {
    double secs, err;
    long steps, nrhs, njac;
    int ok;
} solver_run;

#define CHECK_FLAG(call)                                                                    \
    do {                                                                                    \
        int flag_ = (call);                                                                 \
        if (flag_ < 0) {                                                                    \
            fprintf(stderr, "bench_solver: %s failed (%d)\n", #call, flag_);               \
            goto done;                                                                      \
        }                                                                                   \
    } while (0)

/* One manoeuvre; r->ok = 0 on any CVODE failure. */
static void run(const man_model *m, double t_end, int cfg, int fast, double rtol, int mode,
                const double ref[MAN_NOUT], solver_run *r)
{
    memset(r, 0, sizeof *r);
    SUNContext ctx = NULL;
    N_Vector y = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    SUNNonlinearSolver NLS = NULL;
    void *cv = NULL;
    rhs_user u = {m, m->in0, 0};
    if (SUNContext_Create(NULL, &ctx) != 0)
        return;
    y = N_VNew_Serial(VEH_NSTATE, ctx);
    if (!y)
        goto done;
    if (fast)
        fastops_vector(y);
    memcpy(N_VGetArrayPointer(y), m->x0, sizeof m->x0);
    cv = CVodeCreate(cfg == CFG_BDF_NEWTON || cfg == CFG_BDF_DEFAULTS ? CV_BDF : CV_ADAMS, ctx);
    if (!cv)
        goto done;
    const double t0 = bench_now();
    CHECK_FLAG(CVodeInit(cv, rhs, 0.0, y));
    CHECK_FLAG(CVodeSetUserData(cv, &u));
    if (cfg_fixedpoint(cfg)) {
        NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
        if (!NLS)
            goto done;
        CHECK_FLAG(CVodeSetNonlinearSolver(cv, NLS));
    } else {
        A = SUNDenseMatrix(VEH_NSTATE, VEH_NSTATE, ctx);
        LS = A ? SUNLinSol_Dense(y, A, ctx) : NULL;
        if (!LS)
            goto done;
        if (fast) {
            fastops_matrix(A);
            fastops_dense_solver(LS);
        }
        CHECK_FLAG(CVodeSetLinearSolver(cv, LS, A));
        if (cfg != CFG_BDF_DEFAULTS) {
            CHECK_FLAG(CVodeSetLSetupFrequency(cv, INTEG_LSETUP_FREQ));
            CHECK_FLAG(CVodeSetJacEvalFrequency(cv, INTEG_JAC_FREQ));
        }
    }
    CHECK_FLAG(CVodeSetMaxOrd(cv, cfg_maxord[cfg]));
    CHECK_FLAG(CVodeSetMaxNumSteps(cv, 100000));
    CHECK_FLAG(CVodeSStolerances(cv, rtol, ATOL));
    CHECK_FLAG(CVodeSetStopTime(cv, t_end));
    const man_event *ev;
    const size_t nev = man_schedule(&ev);
    size_t k = 0;
    const long n = lround(t_end / MAN_DT);
    double x[VEH_NSTATE];
    memcpy(x, m->x0, sizeof x);
    long steps = 0, njac = 0, v;
    for (long i = 0; i < n; i++) {
        const double t = (double)i * MAN_DT;
        const int event = k < nev && fabs(ev[k].t - t) < 0.5 * MAN_DT;
        if (event) {
            man_inputs(m, ev[k].dr, ev[k].ds, &u.in);
            k++;
        }
        if (mode == MODE_STOP_EACH)
            CHECK_FLAG(CVodeSetStopTime(cv, t + MAN_DT));
        if (i > 0 && ((event && mode == MODE_STEP_PAST) || mode == MODE_RESTART_EACH)) {
            /* restart from the last communication point, as the FMU does */
            CHECK_FLAG(CVodeGetNumSteps(cv, &v));
            steps += v;
            if (!cfg_fixedpoint(cfg)) {
                CHECK_FLAG(CVodeGetNumJacEvals(cv, &v));
                njac += v;
            }
            memcpy(N_VGetArrayPointer(y), x, sizeof x);
            CHECK_FLAG(CVodeReInit(cv, t, y));
            CHECK_FLAG(CVodeSStolerances(cv, rtol, ATOL));
            CHECK_FLAG(CVodeSetStopTime(cv, mode == MODE_STOP_EACH ? t + MAN_DT : t_end));
        }
        double tret;
        CHECK_FLAG(CVode(cv, t + MAN_DT, y, &tret, CV_NORMAL));
        memcpy(x, N_VGetArrayPointer(y), sizeof x);
    }
    r->secs = bench_now() - t0;
    CHECK_FLAG(CVodeGetNumSteps(cv, &v));
    r->steps = steps + v;
    if (!cfg_fixedpoint(cfg)) {
        CHECK_FLAG(CVodeGetNumJacEvals(cv, &v));
        r->njac = njac + v;
    }
    r->nrhs = u.nrhs;
    double out[MAN_NOUT];
    man_outputs(x, out);
    r->err = man_position_error(out, ref, NULL, NULL);
    r->ok = 1;
done:
    if (cv)
        CVodeFree(&cv);
    if (NLS)
        SUNNonlinSolFree(NLS);
    if (LS)
        SUNLinSolFree(LS);
    if (A)
        SUNMatDestroy(A);
    if (y)
        N_VDestroy(y);
    SUNContext_Free(&ctx);
}

int main(int argc, char **argv)
{
    int quick = 0;
    const char *set = AUV_RESOURCES_DIR "/remus100.xml";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc)
            set = argv[++i];
        else {
            fprintf(stderr, "usage: %s [--quick] [--set FILE]\n", argv[0]);
            return 2;
        }
    }
    man_model m;
    char err[1024];
    if (man_model_init(&m, set, err, sizeof err) != 0) {
        fprintf(stderr, "bench_solver: %s\n", err);
        return 1;
    }
    const double t_end = quick ? MAN_T_QUICK : MAN_T_END;
    double xr[VEH_NSTATE], ref[MAN_NOUT];
    long nref;
    man_rk4(&m, t_end, REF_H, xr, &nref);
    man_outputs(xr, ref);
    printf("bench_solver: CVODE on the model directly (no FMI layer), %.0f s manoeuvre, "
           "communication step %.3g s, atol %g%s\n", t_end, MAN_DT, ATOL,
           quick ? " [quick mode: numbers are not meaningful]" : "");
    printf("  %-36s %-6s %7s %10s %7s %8s %6s %8s %8s %9s\n", "configuration", "kernels", "rtol",
           "|dpos| m", "steps", "RHS", "Jac", "RHS/cs", "us/step", "x real");
    static const double rtols[] = {1e-5, 1e-6, 1e-7};
    const int reps = quick ? 1 : 5;
    int rc = 0;
    for (int cfg = 0; cfg < NCFG; cfg++)
        for (int fast = 0; fast < 2; fast++)
            for (size_t t = 0; t < sizeof rtols / sizeof rtols[0]; t++) {
                if (quick && t != 1)
                    continue;
                solver_run r, best;
                double secs_rep[MAX_REPS];
                for (int k = 0; k < reps; k++) {
                    run(&m, t_end, cfg, fast, rtols[t], MODE_STEP_PAST, ref, &r);
                    if (!r.ok)
                        break;
                    secs_rep[k] = r.secs;
                    best = r;
                }
                if (!r.ok) {
                    printf("  %-36s %-6s %7.0e  failed\n", cfg_name[cfg], fast ? "own" : "Debian",
                           rtols[t]);
                    rc = 1;
                    continue;
                }
                best.secs = bench_median(secs_rep, (size_t)reps);
                printf("  %-36s %-6s %7.0e %10.3e %7ld %8ld %6ld %8.3f %8.3f %9.0f\n",
                       cfg_name[cfg], fast ? "own" : "Debian", rtols[t], best.err, best.steps,
                       best.nrhs, best.njac, (double)best.nrhs / (t_end / MAN_DT),
                       1e6 * best.secs / (double)best.steps, t_end / best.secs);
            }
    printf("  RHS counts include the Jacobian's difference quotients; RHS/cs = per "
           "communication step; us/step = CPU time per internal step (median of the repetitions)\n");
    printf("\n  communication points and input changes (Debian's kernels, rtol 1e-6):\n");
    printf("  %-96s %10s %7s %8s %8s %9s\n", "strategy", "|dpos| m", "steps", "RHS", "RHS/cs",
           "x real");
    static const int strategy_cfg[] = {CFG_ADAMS_FIXEDPOINT, CFG_BDF_NEWTON};
    for (int sc = 0; sc < 2; sc++)
    for (int mode = 0; mode < 3; mode++) {
        const int cfg = strategy_cfg[sc];
        solver_run r, best;
        double secs_rep[MAX_REPS];
        char label[160];
        snprintf(label, sizeof label, "%s: %s", cfg == CFG_BDF_NEWTON ? "BDF" : "Adams",
                 mode_name[mode]);
        for (int k = 0; k < reps; k++) {
            run(&m, t_end, cfg, 0, 1e-6, mode, ref, &r);
            if (!r.ok)
                break;
            secs_rep[k] = r.secs;
            best = r;
        }
        if (!r.ok) {
            printf("  %-96s failed\n", label);
            rc = 1;
            continue;
        }
        best.secs = bench_median(secs_rep, (size_t)reps);
        printf("  %-96s %10.3e %7ld %8ld %8.3f %9.0f\n", label, best.err, best.steps,
               best.nrhs, (double)best.nrhs / (t_end / MAN_DT), t_end / best.secs);
    }
    man_model_free(&m);
    return rc;
}
