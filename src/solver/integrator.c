/* CVODE wrapper: see integrator.h for the stepping strategy. */
#include "integrator.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

/* "No horizon": a stop time CVODE never reaches (SUNDIALS 6.4 cannot clear a stop time). */
#define INTEG_NO_HORIZON 1e300
/* Internal steps allowed in one advance call before CVODE gives up. */
#define INTEG_MAX_STEPS 100000L
/* Most internal steps between Newton matrix factorisations and between Jacobians (CVODE's
 * defaults: 20 and 51). The vehicle's Jacobian changes slowly, and CVODE still refreshes
 * both after a convergence failure or a large change of h*gamma, so reusing them longer
 * keeps the end-point accuracy of the benchmark manoeuvre (tests/bench) with 18 % fewer
 * RHS calls and 6.5 % fewer instructions. */
#define INTEG_LSETUP_FREQ 100L
#define INTEG_JAC_FREQ 200L

struct integrator {
    size_t n;
    integ_rhs_fn rhs;
    void *rhs_user;
    integ_msg_fn msg;
    void *msg_user;
    SUNContext sunctx;
    void *cvode;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    int initialised;  /* CVodeInit done */
    double rtol, atol, hmax, horizon;
    double t;         /* last restart / output time */
    int stop_at_output; /* the next advances stop at their output time */
    int at_output;    /* CVODE's internal time is at t (not beyond it) */
    double tstop;     /* stop time CVODE was last given; NAN = unknown (reached, so cleared
                         by some SUNDIALS versions) */
    /* counters of the CVODE runs before the last restart (CVodeReInit zeroes them) */
    integ_stats acc;
    char err[256];
};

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
    const char *what = "SUNContext_Create";
    if (SUNContext_Create(NULL, &it->sunctx) != 0)
        goto fail;
    what = "N_VNew_Serial";
    it->y = N_VNew_Serial((sunindextype)n, it->sunctx);
    if (!it->y)
        goto fail;
    N_VConst(0.0, it->y);
    what = "SUNDenseMatrix";
    it->A = SUNDenseMatrix((sunindextype)n, (sunindextype)n, it->sunctx);
    if (!it->A)
        goto fail;
    what = "SUNLinSol_Dense";
    it->LS = SUNLinSol_Dense(it->y, it->A, it->sunctx);
    if (!it->LS)
        goto fail;
    what = "CVodeCreate";
    it->cvode = CVodeCreate(CV_BDF, it->sunctx);
    if (!it->cvode)
        goto fail;
    what = "CVodeSetErrHandlerFn";
    if (CVodeSetErrHandlerFn(it->cvode, err_handler, it) != CV_SUCCESS)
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
    if (it->cvode)
        CVodeFree(&it->cvode);
    if (it->LS)
        SUNLinSolFree(it->LS);
    if (it->A)
        SUNMatDestroy(it->A);
    if (it->y)
        N_VDestroy(it->y);
    if (it->sunctx)
        SUNContext_Free(&it->sunctx);
    free(it);
}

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

int integ_restart(integrator *it, double t, const double *x)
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
    memcpy(N_VGetArrayPointer(it->y), x, it->n * sizeof *x);
    accumulate(it);
    if (!it->initialised) {
        flag = CVodeInit(it->cvode, rhs_adapter, t, it->y);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeInit", flag); return -1; }
        flag = CVodeSetUserData(it->cvode, it);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetUserData", flag); return -1; }
        flag = CVodeSetLinearSolver(it->cvode, it->LS, it->A);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetLinearSolver", flag); return -1; }
        flag = CVodeSetMaxNumSteps(it->cvode, INTEG_MAX_STEPS);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetMaxNumSteps", flag); return -1; }
        flag = CVodeSetLSetupFrequency(it->cvode, INTEG_LSETUP_FREQ);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetLSetupFrequency", flag); return -1; }
        flag = CVodeSetJacEvalFrequency(it->cvode, INTEG_JAC_FREQ);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeSetJacEvalFrequency", flag); return -1; }
        it->initialised = 1;
    } else {
        flag = CVodeReInit(it->cvode, t, it->y);
        if (flag != CV_SUCCESS) { set_err(it, "CVodeReInit", flag); return -1; }
    }
    /* Options are re-applied at every restart so a run depends only on the restart point
     * and the current settings, never on what happened before it. */
    flag = CVodeSStolerances(it->cvode, it->rtol, it->atol);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeSStolerances", flag); return -1; }
    flag = CVodeSetMaxStep(it->cvode, it->hmax);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeSetMaxStep", flag); return -1; }
    double tstop = it->horizon > t ? it->horizon : INTEG_NO_HORIZON;
    flag = CVodeSetStopTime(it->cvode, tstop);
    if (flag != CV_SUCCESS) { set_err(it, "CVodeSetStopTime", flag); return -1; }
    it->tstop = tstop;
    it->t = t;
    it->stop_at_output = 0;
    it->at_output = 1;
    it->acc.nrestarts++;
    it->err[0] = '\0';
    return 0;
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
    /* the horizon, or tout itself when the right-hand side may change there; the stop time
       is only passed to CVODE when it differs from the one CVODE has (a stop time is
       behind CVODE's internal time only when the host went beyond the horizon) */
    double tstop = it->horizon > it->t ? it->horizon : INTEG_NO_HORIZON;
    if (it->stop_at_output && tout < tstop)
        tstop = tout;
    int flag;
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
    if (flag < 0) {
        it->at_output = 0;
        set_err(it, "CVode", flag);
        return flag;
    }
    /* CVODE ends a step at a stop time within its round-off (CV_TSTOP_RETURN); otherwise its
       last step ended at or beyond tout */
    sunrealtype tn = tout;
    if (flag != CV_TSTOP_RETURN && CVodeGetCurrentTime(it->cvode, &tn) != CV_SUCCESS)
        tn = INFINITY;
    it->at_output = flag == CV_TSTOP_RETURN || tn <= tout;
    memcpy(x_out, N_VGetArrayPointer(it->y), it->n * sizeof *x_out);
    it->t = tout;
    return 0;
}

double integ_error_norm(const integrator *it, const double *x, const double *v)
{
    double s = 0.0;
    for (size_t i = 0; i < it->n; i++) {
        const double e = v[i] / (it->rtol * fabs(x[i]) + it->atol);
        s += e * e;
    }
    return sqrt(s / (double)it->n);
}

void integ_set_stop_at_output(integrator *it, int on) { it->stop_at_output = on != 0; }

int integ_at_output(const integrator *it) { return it->initialised && it->at_output; }

double integ_time(const integrator *it) { return it->t; }

int integ_started(const integrator *it) { return it->initialised; }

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
