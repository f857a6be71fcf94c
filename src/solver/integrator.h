/* CVODE wrapper for one model instance: BDF, Newton iteration, dense direct linear solver
 * with CVODE's difference-quotient Jacobian. Each integrator owns its own SUNContext, so
 * any number of them may live in one process and in different threads (one per thread).
 *
 * Stepping strategy ("step past and interpolate", see shared/FMI-NOTES.md): CVODE runs in
 * CV_NORMAL mode and may step beyond a requested output time; the state at that time is
 * interpolated from its Nordsieck history. The caller restarts the integrator (integ_restart)
 * whenever the right-hand side changes discontinuously (an input jump, a restored state);
 * between restarts the sequence of internal steps depends only on the restart point, the
 * first output time after it, the tolerances, the maximum step and the horizon. */
#ifndef AUV_INTEGRATOR_H
#define AUV_INTEGRATOR_H

#include <stddef.h>

/* Right-hand side dx = f(t, x). Return 0 on success, > 0 for a recoverable failure (CVODE
 * retries with a smaller step), < 0 to abort the step. Must not allocate. */
typedef int (*integ_rhs_fn)(double t, const double *x, double *dx, void *user);

/* Receives CVODE's own error and warning messages (error_code < 0: error, > 0: warning). */
typedef void (*integ_msg_fn)(void *user, int error_code, const char *module,
                             const char *function, const char *msg);

typedef struct integrator integrator;

typedef struct {
    long nsteps;      /* internal steps since creation */
    long nrhs;        /* right-hand-side evaluations (without those of the Jacobian) */
    long njac;        /* Jacobian evaluations */
    long nerrfails;   /* local error test failures */
    long nconvfails;  /* nonlinear convergence failures */
    long nrestarts;   /* integ_restart calls */
    double last_h;    /* last internal step size */
} integ_stats;

/* Creates an integrator for n states; nothing is integrated until integ_restart.
 * Returns NULL with a message in err on failure. */
integrator *integ_create(size_t n, integ_rhs_fn rhs, void *rhs_user, integ_msg_fn msg,
                         void *msg_user, char *err, size_t errlen);

/* Releases everything the integrator owns (NULL is a no-op). */
void integ_free(integrator *it);

/* Scalar relative and absolute tolerance (> 0); applied at the next restart. */
int integ_set_tolerances(integrator *it, double rtol, double atol);

/* Largest internal step, 0 = unlimited; applied at the next restart. */
int integ_set_max_step(integrator *it, double hmax);

/* Time beyond which CVODE must not step (inputs unknown there); <= 0 or INFINITY = none.
 * Applied at the next restart. */
int integ_set_horizon(integrator *it, double tstop);

/* (Re)initialises CVODE at (t, x): the method's history is discarded. 0 or -1. */
int integ_restart(integrator *it, double t, const double *x);

/* Advances to tout (> the last output time) and writes x(tout) into x_out.
 * Returns 0 on success, else the (negative) CVODE flag; the message is in integ_error(). */
int integ_advance(integrator *it, double tout, double *x_out);

/* Time of the last restart or successful output. */
double integ_time(const integrator *it);

/* 1 once integ_restart has succeeded at least once. */
int integ_started(const integrator *it);

/* Last error message ("" if none). */
const char *integ_error(const integrator *it);

/* Counters for logging and benchmarks. */
void integ_get_stats(const integrator *it, integ_stats *s);

#endif
