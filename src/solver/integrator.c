/* CVODE wrapper: see integrator.h for the stepping strategy. */
#include "integrator.h"
#include "integ_impl.h"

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

/* "No horizon": a stop time CVODE never reaches (SUNDIALS 6.4 cannot clear a stop time). */
#define INTEG_NO_HORIZON 1e300
/* Internal steps allowed in one advance before CVODE gives up: INTEG_MIN_BUDGET plus one per
 * INTEG_MEAN_STEP_MIN of the interval (or per maximum step, when that is smaller), at most
 * INTEG_MAX_BUDGET. The vehicle's fastest mode, its roll, has a period of about 1 s, and
 * BDF takes a stiff fin actuator in long steps, so a real run uses a few per interval; the
 * budget still lets short steps through a deliberately absurd roll mode of 0.16 ms period
 * (tests/reliability: reliability.discard). With a fixed 100 000 a hopeless state (a fuzzed
 * FMU state) spent 2 s in a 1 ms fmi2DoStep before reporting fmi2Discard; now 1 500 steps. */
#define INTEG_MIN_BUDGET 500.0
#define INTEG_MEAN_STEP_MIN 1e-6
#define INTEG_MAX_BUDGET 100000.0
/* Stiffness test on the Adams runs: fixed-point iteration converges only while h times the
 * Jacobian's largest eigenvalue stays below about 1, so on a stiff problem CVODE keeps
 * cutting the step after convergence failures. At least STIFF_MIN_FAILS such failures in
 * one run, and more than one per STIFF_STEPS_PER_FAIL steps, switch to BDF. A non-stiff
 * run fails to converge only at sharp input steps (REMUS 100 manoeuvre: 0 in 10 700 steps). */
#define INTEG_STIFF_MIN_FAILS 10L
#define INTEG_STIFF_STEPS_PER_FAIL 20L
/* Stiffness can be an episode: a vehicle resting in an equilibrium limits Adams' step by
 * stability alone, until a manoeuvre makes accuracy the limit again. So, as LSODA switches
 * back, BDF runs for ADAMS_RETRY internal steps and Adams is then tried again; each trial
 * that finds the problem still stiff doubles the wait (a stiff problem pays a few per cent
 * for the trials), up to ADAMS_RETRY_MAX. */
#define INTEG_ADAMS_RETRY 2000L
#define INTEG_ADAMS_RETRY_MAX (1L << 22)

static void set_err(integrator *it, const char *what, int flag)
{
    char *name = CVodeGetReturnFlagName(flag);
    snprintf(it->err, sizeof it->err, "%s failed: %s (%d)", what, name ? name : "?", flag);
    free(name);
}

/* CVODE's callback: forward to the owner's message sink. */
static void err_handler(int error_code, const char *module, const char *function, char *msg,
                        void *user)
{
    integrator *it = user;
    if (it->msg)
        it->msg(it->msg_user, error_code, module ? module : "", function ? function : "",
                msg ? msg : "");
}

static int rhs_adapter(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    integrator *it = user;
    return it->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), it->rhs_user);
}

/* CVODE's scalar-tolerance weights 1 / (rtol |y_i| + atol), in the same operations and
 * order as its own, so results are bit-identical; given as a weight function because
 * Debian's CVODE builds them from five unoptimised vector operations (3 % of a run). */
static int ewt_adapter(N_Vector y, N_Vector ewt, void *user)
{
    const integrator *it = user;
    const sunrealtype *yd = N_VGetArrayPointer(y);
    sunrealtype *wd = N_VGetArrayPointer(ewt);
    for (size_t i = 0; i < it->n; i++) {
        const sunrealtype d = it->ewt_rtol * fabs(yd[i]) + it->ewt_atol;
        if (!(d > 0.0)) return -1;
        wd[i] = 1.0 / d;
    }
    return 0;
}

static void accumulate(integrator *it);

/* Frees CVODE's memory, keeping its counters in it->acc. */
static void cvode_free(integrator *it)
{
    if (it->cvode) {
        accumulate(it);
        CVodeFree(&it->cvode);
    }
    it->initialised = 0;
}

/* (Re)creates CVODE's memory for the method lmm, which CVODE fixes at creation; the next
 * restart initialises it. 0 or -1. */
static int cvode_create(integrator *it, int lmm)
{
    cvode_free(it);
    it->cvode = CVodeCreate(lmm, it->sunctx);
    if (!it->cvode) {
        snprintf(it->err, sizeof it->err, "CVodeCreate failed");
        return -1;
    }
    it->lmm = lmm;
    it->mem_gen++;
    int flag = CVodeSetErrHandlerFn(it->cvode, err_handler, it);
    if (flag != CV_SUCCESS) {
        set_err(it, "CVodeSetErrHandlerFn", flag);
        return -1;
    }
    return 0;
}

/* Frees CVODE's memory and the vectors, matrix and solvers sized for it->n. */
static void solver_free(integrator *it)
{
    cvode_free(it);
    if (it->LS)
        SUNLinSolFree(it->LS);
    if (it->A)
        SUNMatDestroy(it->A);
    if (it->NLS)
        SUNNonlinSolFree(it->NLS);
    if (it->y)
        N_VDestroy(it->y);
    it->LS = NULL;
    it->A = NULL;
    it->NLS = NULL;
    it->y = NULL;
}

/* Allocates the state vector, the dense matrix and both nonlinear solvers' parts for n
 * states; NULL, or the name of what failed. */
static const char *solver_alloc(integrator *it, size_t n)
{
    it->n = n;
    it->y = N_VNew_Serial((sunindextype)n, it->sunctx);
    if (!it->y)
        return "N_VNew_Serial";
    N_VConst(0.0, it->y);
    it->A = SUNDenseMatrix((sunindextype)n, (sunindextype)n, it->sunctx);
    if (!it->A)
        return "SUNDenseMatrix";
    it->LS = SUNLinSol_Dense(it->y, it->A, it->sunctx);
    if (!it->LS)
        return "SUNLinSol_Dense";
    it->NLS = SUNNonlinSol_FixedPoint(it->y, 0, it->sunctx);
    if (!it->NLS)
        return "SUNNonlinSol_FixedPoint";
    return NULL;
}

integrator *integ_create(size_t n, integ_rhs_fn rhs, void *rhs_user, integ_msg_fn msg,
                         void *msg_user, char *err, size_t errlen)
{
    if (n == 0 || !rhs) {
        snprintf(err, errlen, "integ_create: need n > 0 and a right-hand side");
        return NULL;
    }
    integrator *it = calloc(1, sizeof *it);
    if (!it) {
        snprintf(err, errlen, "integ_create: out of memory");
        return NULL;
    }
    it->n = n;
    it->rhs = rhs;
    it->rhs_user = rhs_user;
    it->msg = msg;
    it->msg_user = msg_user;
    it->rtol = 1e-6;
    it->atol = 1e-8;
    it->hmax = 0.0;
    it->horizon = INTEG_NO_HORIZON;
    it->retry_after = INTEG_ADAMS_RETRY;
    it->adams_since = -1;
    it->n_max = n;
    const char *what = "SUNContext_Create";
    if (SUNContext_Create(NULL, &it->sunctx) != 0)
        goto fail;
    what = "calloc";
    it->x_t = calloc(n, sizeof *it->x_t);
    if (!it->x_t)
        goto fail;
    what = solver_alloc(it, n);
    if (what)
        goto fail;
    it->scratch_len = integ_snapshot_max_bytes(n); /* allocated when first needed */
    what = "calloc";
    if (it->scratch_len > 0 &&
        (!(it->snap_src = calloc(integ_snapshot_max_vectors(n), sizeof *it->snap_src)) ||
         !(it->hist = calloc(integ_snapshot_history_len(n), sizeof *it->hist))))
        goto fail;
    what = "CVodeCreate";
    if (cvode_create(it, CV_ADAMS) != 0)
        goto fail;
    return it;
fail:
    snprintf(err, errlen, "integ_create: %s failed", what);
    integ_free(it);
    return NULL;
}

void integ_free(integrator *it)
{
    if (!it)
        return;
    solver_free(it); /* CVODE's vectors may point into it->hist: freed after them */
    free(it->x_t);
    free(it->scratch);
    free(it->snap_src);
    free(it->hist);
    if (it->sunctx)
        SUNContext_Free(&it->sunctx);
    free(it);
}

int integ_set_dimension(integrator *it, size_t n)
{
    if (n == it->n)
        return 0;
    if (n == 0 || n > it->n_max) {
        snprintf(it->err, sizeof it->err, "dimension %zu outside 1..%zu", n, it->n_max);
        return -1;
    }
    solver_free(it);
    const char *what = solver_alloc(it, n);
    if (what) {
        snprintf(it->err, sizeof it->err, "%s failed", what);
        solver_free(it);
        it->n = 0;
        return -1;
    }
    return cvode_create(it, it->lmm);
}

size_t integ_dimension(const integrator *it) { return it->n; }

int integ_set_tolerances(integrator *it, double rtol, double atol)
{
    if (!(rtol > 0.0) || !(atol > 0.0) || !isfinite(rtol) || !isfinite(atol)) {
        snprintf(it->err, sizeof it->err, "tolerances must be finite and > 0 (rtol %g, atol %g)",
                 rtol, atol);
        return -1;
    }
    it->rtol = rtol;
    it->atol = atol;
    return 0;
}

int integ_set_max_step(integrator *it, double hmax)
{
    if (!(hmax >= 0.0) || !isfinite(hmax)) {
        snprintf(it->err, sizeof it->err, "max step must be finite and >= 0 (got %g)", hmax);
        return -1;
    }
    it->hmax = hmax;
    return 0;
}

int integ_set_horizon(integrator *it, double tstop)
{
    it->horizon = (tstop > 0.0 && isfinite(tstop)) ? tstop : INTEG_NO_HORIZON;
    return 0;
}

/* Adds the counters of the current CVODE run into acc (before a ReInit zeroes them). */
static void accumulate(integrator *it)
{
    long v;
    if (!it->initialised)
        return;
    if (CVodeGetNumSteps(it->cvode, &v) == CV_SUCCESS) it->acc.nsteps += v;
    if (CVodeGetNumRhsEvals(it->cvode, &v) == CV_SUCCESS) it->acc.nrhs += v;
    if (CVodeGetNumJacEvals(it->cvode, &v) == CV_SUCCESS) it->acc.njac += v;
    if (CVodeGetNumErrTestFails(it->cvode, &v) == CV_SUCCESS) it->acc.nerrfails += v;
    if (CVodeGetNumNonlinSolvConvFails(it->cvode, &v) == CV_SUCCESS) it->acc.nconvfails += v;
}

/* Starts a CVODE run at (t, x) with the method the stiffness flag asks for. 0 or -1. */
int integ_start_run(integrator *it, double t, const double *x)
{
    int flag;
    if (!isfinite(t)) {
        snprintf(it->err, sizeof it->err, "restart time is not finite");
        return -1;
    }
    for (size_t i = 0; i < it->n; i++) {
        if (!isfinite(x[i])) {
            snprintf(it->err, sizeof it->err, "restart state component %zu is not finite", i);
            return -1;
        }
    }
    if (!it->y) {
        snprintf(it->err, sizeof it->err, "integrator unusable: its vectors could not be allocated");
        return -1;
    }
    const int lmm = it->stiff ? CV_BDF : CV_ADAMS;
    if ((lmm != it->lmm || !it->cvode) && cvode_create(it, lmm) != 0)
        return -1;
    memcpy(N_VGetArrayPointer(it->y), x, it->n * sizeof *x);
    if (x != it->x_t)
        memcpy(it->x_t, x, it->n * sizeof *x);
    accumulate(it);
    const int fresh = !it->initialised;
    if (fresh) {
        flag = CVodeInit(it->cvode, rhs_adapter, t, it->y);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeInit", flag); return -1; }
        flag = CVodeSetUserData(it->cvode, it);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetUserData", flag); return -1; }
        if (lmm == CV_BDF) {
            flag = CVodeSetLinearSolver(it->cvode, it->LS, it->A);
            if (flag != CV_SUCCESS) { set_err(it, "CVodeSetLinearSolver", flag); return -1; }
            flag = CVodeSetLSetupFrequency(it->cvode, INTEG_LSETUP_FREQ);
            if (flag != CV_SUCCESS) { set_err(it, "CVodeSetLSetupFrequency", flag); return -1; }
            flag = CVodeSetJacEvalFrequency(it->cvode, INTEG_JAC_FREQ);
            if (flag != CV_SUCCESS) { set_err(it, "CVodeSetJacEvalFrequency", flag); return -1; }
        } else {
            flag = CVodeSetNonlinearSolver(it->cvode, it->NLS);
            if (flag != CV_SUCCESS) { set_err(it, "CVodeSetNonlinearSolver", flag); return -1; }
            flag = CVodeSetMaxOrd(it->cvode, INTEG_ADAMS_MAXORD);
            if (flag != CV_SUCCESS) { set_err(it, "CVodeSetMaxOrd", flag); return -1; }
        }
        it->initialised = 1;
    } else {
        flag = CVodeReInit(it->cvode, t, it->y);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeReInit", flag); return -1; }
    }
    /* Options are re-applied at every restart so a run depends only on the restart point
     * and the current settings, never on what happened before it. */
    it->ewt_rtol = it->rtol; /* as CVodeSStolerances would: fixed until the next restart */
    it->ewt_atol = it->atol;
    flag = CVodeWFtolerances(it->cvode, ewt_adapter);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeWFtolerances", flag); return -1; }
    flag = CVodeSetMaxStep(it->cvode, it->hmax);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeSetMaxStep", flag); return -1; }
    double tstop = it->horizon > t ? it->horizon : INTEG_NO_HORIZON;
    flag = CVodeSetStopTime(it->cvode, tstop);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeSetStopTime", flag); return -1; }
    it->tstop = tstop;
    integ_snapshot_measure(it, fresh);
    it->t = t;
    it->stop_at_output = 0;
    it->at_output = 1;
    it->err[0] = '\0';
    return 0;
}

int integ_restart(integrator *it, double t, const double *x)
{
    if (integ_start_run(it, t, x) != 0)
        return -1;
    it->acc.nrestarts++;
    return 0;
}

void integ_reset_method(integrator *it)
{
    it->stiff = 0;
    it->retry_after = INTEG_ADAMS_RETRY;
    it->adams_since = -1;
}

/* Internal steps of all runs so far. */
static long total_steps(const integrator *it)
{
    long v = 0;
    if (it->initialised && CVodeGetNumSteps(it->cvode, &v) != CV_SUCCESS)
        v = 0;
    return it->acc.nsteps + v;
}

/* A restart at (t, x) for a change of method: unlike a caller's restart it keeps the
 * stop-at-output mode and is not counted. 0 or -1. */
static int method_restart(integrator *it, double t, const double *x)
{
    const int stop = it->stop_at_output;
    if (integ_start_run(it, t, x) != 0)
        return -1;
    it->stop_at_output = stop;
    return 0;
}

/* Switches the runs from here on to BDF, restarting at (t, x). 0 or -1. */
static int switch_to_bdf(integrator *it, double t, const double *x, const char *why)
{
    const long now = total_steps(it);
    if (it->adams_since >= 0 && now - it->adams_since < INTEG_ADAMS_RETRY) {
        if (it->retry_after < INTEG_ADAMS_RETRY_MAX)
            it->retry_after *= 2; /* the trial found it still stiff */
    } else {
        it->retry_after = INTEG_ADAMS_RETRY;
    }
    it->adams_since = -1;
    it->stiff = 1;
    it->stiff_since = now;
    it->acc.nswitches++;
    if (it->msg) {
        char m[sizeof it->err + 120];
        snprintf(m, sizeof m, "%s at t = %.17g: switching from Adams (fixed-point iteration) "
                 "to BDF (Newton iteration)", why, t);
        it->msg(it->msg_user, 0, "integrator", "integ_advance", m);
    }
    return method_restart(it, t, x);
}

/* Tries Adams again after a BDF episode, restarting at (t, x). 0 or -1. */
static int switch_to_adams(integrator *it, double t, const double *x)
{
    const long now = total_steps(it);
    if (it->msg) {
        char m[160];
        snprintf(m, sizeof m, "trying Adams again at t = %.17g after %ld BDF steps", t,
                 now - it->stiff_since);
        it->msg(it->msg_user, 0, "integrator", "integ_advance", m);
    }
    it->stiff = 0;
    it->adams_since = now;
    return method_restart(it, t, x);
}

/* 1 when an Adams run has had the convergence failures of a stiff problem. */
static int adams_looks_stiff(integrator *it)
{
    long nsteps = 0, ncf = 0;
    if (it->lmm != CV_ADAMS || CVodeGetNumNonlinSolvConvFails(it->cvode, &ncf) != CV_SUCCESS ||
        CVodeGetNumSteps(it->cvode, &nsteps) != CV_SUCCESS)
        return 0;
    return ncf >= INTEG_STIFF_MIN_FAILS && ncf * INTEG_STIFF_STEPS_PER_FAIL > nsteps;
}

/* One CVode call to tout with the horizon and stop-at-output rules; returns its flag. */
static int run_to(integrator *it, double tout)
{
    /* the horizon, or tout itself when the right-hand side may change there; the stop time
       is only passed to CVODE when it differs from the one CVODE has (a stop time is
       behind CVODE's internal time only when the host went beyond the horizon) */
    double tstop = it->horizon > it->t ? it->horizon : INTEG_NO_HORIZON;
    if (it->stop_at_output && tout < tstop)
        tstop = tout;
    int flag;
    const double hmin_mean = it->hmax > 0.0 && it->hmax < INTEG_MEAN_STEP_MIN ? it->hmax
                                                                             : INTEG_MEAN_STEP_MIN;
    const double budget = INTEG_MIN_BUDGET + (tout - it->t) / hmin_mean;
    const long mxstep = (long)(budget < INTEG_MAX_BUDGET ? budget : INTEG_MAX_BUDGET);
    flag = CVodeSetMaxNumSteps(it->cvode, mxstep);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeSetMaxNumSteps", flag); return flag; }
    if (!(tstop == it->tstop)) {
        flag = CVodeSetStopTime(it->cvode, tstop);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetStopTime", flag); return flag; }
        it->tstop = tstop;
    }
    double tret = it->t;
    flag = CVode(it->cvode, tout, it->y, &tret, CV_NORMAL);
    if (flag == CV_TSTOP_RETURN)
        it->tstop = NAN;
    if (flag == CV_TSTOP_RETURN && tret < tout) {
        /* The host went beyond the announced stop time: go on without a horizon. */
        tstop = it->stop_at_output ? tout : INTEG_NO_HORIZON;
        flag = CVodeSetStopTime(it->cvode, tstop);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetStopTime", flag); return flag; }
        it->tstop = tstop;
        flag = CVode(it->cvode, tout, it->y, &tret, CV_NORMAL);
        if (flag == CV_TSTOP_RETURN)
            it->tstop = NAN;
    }
    if (flag < 0)
        set_err(it, "CVode", flag);
    return flag;
}

int integ_advance(integrator *it, double tout, double *x_out)
{
    if (!it->initialised) {
        snprintf(it->err, sizeof it->err, "integ_advance before integ_restart");
        return CV_MEM_NULL;
    }
    if (!(tout > it->t) || !isfinite(tout)) {
        snprintf(it->err, sizeof it->err, "output time %.17g is not after %.17g", tout, it->t);
        return CV_ILL_INPUT;
    }
    int flag = run_to(it, tout);
    if (flag < 0 && it->lmm == CV_ADAMS && flag != CV_RHSFUNC_FAIL &&
        flag != CV_FIRST_RHSFUNC_ERR && flag != CV_REPTD_RHSFUNC_ERR &&
        flag != CV_UNREC_RHSFUNC_ERR) {
        /* What defeats fixed-point iteration or Adams' small stability region is stiffness:
           try the interval again with BDF (a failing right-hand side would fail there too) */
        char first[sizeof it->err];
        snprintf(first, sizeof first, "%s", it->err);
        if (switch_to_bdf(it, it->t, it->x_t, first) != 0)
            return CV_MEM_FAIL;
        flag = run_to(it, tout);
    }
    if (flag < 0) {
        it->at_output = 0;
        return flag;
    }
    /* CVODE ends a step at a stop time within its round-off (CV_TSTOP_RETURN); otherwise its
       last step ended at or beyond tout */
    sunrealtype tn = tout;
    if (flag != CV_TSTOP_RETURN && CVodeGetCurrentTime(it->cvode, &tn) != CV_SUCCESS)
        tn = INFINITY;
    it->at_output = flag == CV_TSTOP_RETURN || tn <= tout;
    memcpy(x_out, N_VGetArrayPointer(it->y), it->n * sizeof *x_out);
    memcpy(it->x_t, x_out, it->n * sizeof *x_out);
    it->t = tout;
    if (adams_looks_stiff(it)) {
        /* a restart at an output point is what an input change costs: cheap against a stiff
           problem's many convergence failures */
        if (switch_to_bdf(it, tout, x_out, "fixed-point iteration keeps failing (stiff problem)") != 0)
            return CV_MEM_FAIL;
    } else if (it->lmm == CV_BDF && total_steps(it) - it->stiff_since >= it->retry_after) {
        if (switch_to_adams(it, tout, x_out) != 0)
            return CV_MEM_FAIL;
    }
    return 0;
}

double integ_error_norm(const integrator *it, const double *x, const double *v)
{
    if (it->n == 0)
        return INFINITY;
    double s = 0.0;
    for (size_t i = 0; i < it->n; i++) {
        const double e = v[i] / (it->rtol * fabs(x[i]) + it->atol);
        s += e * e;
    }
    return sqrt(s / (double)it->n);
}

void integ_set_stop_at_output(integrator *it, int on) { it->stop_at_output = on != 0; }

int integ_at_output(const integrator *it) { return it->initialised && it->at_output; }

const char *integ_error(const integrator *it) { return it->err; }

void integ_get_stats(const integrator *it, integ_stats *s)
{
    *s = it->acc;
    if (!it->initialised)
        return;
    long v;
    double h;
    if (CVodeGetNumSteps(it->cvode, &v) == CV_SUCCESS) s->nsteps += v;
    if (CVodeGetNumRhsEvals(it->cvode, &v) == CV_SUCCESS) s->nrhs += v;
    if (CVodeGetNumJacEvals(it->cvode, &v) == CV_SUCCESS) s->njac += v;
    if (CVodeGetNumErrTestFails(it->cvode, &v) == CV_SUCCESS) s->nerrfails += v;
    if (CVodeGetNumNonlinSolvConvFails(it->cvode, &v) == CV_SUCCESS) s->nconvfails += v;
    if (CVodeGetLastStep(it->cvode, &h) == CV_SUCCESS) s->last_h = h;
}
