/* CVODE wrapper for one model instance. Each integrator owns its own SUNContext, so any
 * number of them may live in one process and in different threads (one per thread).
 *
 * Method: Adams-Moulton with fixed-point iteration, the method for non-stiff problems, which
 * the vehicle is (its fastest mode, the roll oscillation of about 1 s, sets the step): no
 * Jacobian and no linear algebra, and 25 % fewer instructions than BDF + Newton on the
 * benchmark manoeuvre, with fewer steps and a smaller error. Stiffness comes only from
 * settings (a fast fin actuator, an extreme coefficient set); as in LSODA, the integrator
 * then switches to BDF with Newton iteration and a dense difference-quotient Jacobian:
 * when an Adams run keeps failing to converge, or when an Adams advance fails (it is retried
 * with BDF from its start). The switch holds until integ_reset_method.
 *
 * Stepping strategy ("step past and interpolate", see docs/fmi.md): CVODE runs in
 * CV_NORMAL mode and may step beyond a requested output time; the state at that time is
 * interpolated from its Nordsieck history. That history is only valid while the
 * right-hand side stays the same, so a caller whose right-hand side may change at the next
 * output time asks CVODE to stop there (integ_set_stop_at_output). If it then changes by a
 * little, CVODE simply continues: its history covers no time after the change, and its error
 * control handles a small jump in the derivative (a restart would throw away the order and
 * step size and begin again at order 1 with a tiny step). The caller restarts the integrator
 * (integ_restart) when the state itself was replaced, when the right-hand side changed while
 * CVODE had already stepped past the output time (integ_at_output() == 0), and when it
 * changed by so much (integ_error_norm) that CVODE's error estimate, which assumes a smooth
 * solution, would no longer hold across the jump.
 * Between restarts the sequence of internal steps depends only on the restart point, the
 * output times and which of them were stop points, the tolerances, the maximum step, the
 * horizon and the right-hand side. */
#ifndef AUV_INTEGRATOR_H
#define AUV_INTEGRATOR_H

#include <stddef.h>

/* CVODE settings of the integrator (public so that tests/bench replays the same ones). */
/* Most internal steps between Newton matrix factorisations and between Jacobians (CVODE's
 * defaults: 20 and 51). The vehicle's Jacobian changes slowly, and CVODE still refreshes
 * both after a convergence failure or a large change of h*gamma, so reusing them longer
 * keeps the end-point accuracy of the benchmark manoeuvre (tests/bench) with 18 % fewer
 * RHS calls and 6.5 % fewer instructions. */
#define INTEG_LSETUP_FREQ 100L
#define INTEG_JAC_FREQ 200L
/* Highest Adams-Moulton order: CVODE's default. The benchmark manoeuvre never goes above 6
 * (tests/bench: bench_solver); a cap of 5 makes its steps cheaper (the predictor costs
 * O(q^2) vector operations) and the run 8 % faster at rtol 1e-6, but 1.8 times less
 * accurate, which is the same cost per unit of accuracy. */
#define INTEG_ADAMS_MAXORD 12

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
    long nswitches;   /* switches from Adams to BDF (stiffness found) */
    double last_h;    /* last internal step size */
} integ_stats;

/* Creates an integrator for n states; nothing is integrated until integ_restart.
 * Returns NULL with a message in err on failure. */
integrator *integ_create(size_t n, integ_rhs_fn rhs, void *rhs_user, integ_msg_fn msg,
                         void *msg_user, char *err, size_t errlen);

/* Releases everything the integrator owns (NULL is a no-op). */
void integ_free(integrator *it);

/* Integrates only the leading n (1..n of integ_create) components of the caller's state
 * vectors from the next restart on: states whose derivative is identically 0 need no
 * place in CVODE's vectors, whose operations are most of a step's cost. The right-hand
 * side then gets and fills n components. 0 or -1 (the integrator is then unusable until
 * a successful call). */
int integ_set_dimension(integrator *it, size_t n);

/* The number of leading components integrated (0 after a failed integ_set_dimension). */
size_t integ_dimension(const integrator *it);

/* Scalar relative and absolute tolerance (> 0); applied at the next restart. */
int integ_set_tolerances(integrator *it, double rtol, double atol);

/* Largest internal step, 0 = unlimited; applied at the next restart. */
int integ_set_max_step(integrator *it, double hmax);

/* Time beyond which CVODE must not step (inputs unknown there); <= 0 or INFINITY = none.
 * Applied at the next restart. */
int integ_set_horizon(integrator *it, double tstop);

/* (Re)initialises CVODE at (t, x): the method's history is discarded. 0 or -1. */
int integ_restart(integrator *it, double t, const double *x);

/* Makes the next restart begin with Adams again, forgetting a stiffness found earlier (a
 * run from a restored state then takes the same steps in any instance). */
void integ_reset_method(integrator *it);

/* on != 0: from the next integ_advance on, CVODE must not step beyond the output time (the
 * caller may change the right-hand side there); 0: it may step past and interpolate. Cleared
 * by integ_restart. */
void integ_set_stop_at_output(integrator *it, int on);

/* 1 if CVODE's internal time is at the last restart or output time (not beyond it), so the
 * right-hand side may change from that time on without a restart. */
int integ_at_output(const integrator *it);

/* v in the weighted RMS norm of CVODE's error test at the state x (1 = the tolerance,
 * rtol |x| + atol per component), over the integrated components. */
double integ_error_norm(const integrator *it, const double *x, const double *v);

/* Advances to tout (> the last output time) and writes x(tout) into x_out (its leading
 * n components; the others are left as they are).
 * Returns 0 on success, else the (negative) CVODE flag; the message is in integ_error(). */
int integ_advance(integrator *it, double tout, double *x_out);

/* Last error message ("" if none). */
const char *integ_error(const integrator *it);

/* Counters for logging and benchmarks. */
void integ_get_stats(const integrator *it, integ_stats *s);

/* Exact snapshots (integ_snapshot.c): the integrator's whole state, CVODE's history and
 * heuristics included, as bytes in caller-provided memory. Restoring one makes the next
 * advances bit-identical to those of the integrator it was taken from, in any instance of
 * this build. Only a build against SUNDIALS' own source tree can take them (they read
 * CVODE's private structures); otherwise integ_snapshot_exact() is 0 and the caller must
 * restart from (t, x) instead. */

/* 1 when this build takes exact snapshots; 0 with the reason in why (may be NULL). */
int integ_snapshot_exact(const char **why);

/* Bytes of a snapshot of the integrator as it is now (what integ_snapshot_raw_serialize
 * writes): a function of the dimension and the method only; 0 when there is nothing to take
 * (not started, or no exact snapshots in this build). */
size_t integ_snapshot_size(const integrator *it);

/* Raw snapshots: the same state, taken with a few memcpy (the structures' numbers, the
 * vectors' contents) for a host that takes a state at every step; they become snapshot
 * bytes only when serialized or restored. Bytes integ_snapshot_take needs now (0 as for
 * integ_snapshot_size). */
size_t integ_snapshot_raw_size(const integrator *it);

/* Copies the integrator's state into raw (len = integ_snapshot_raw_size, 8-byte aligned);
 * allocates nothing. again: raw holds what an earlier take of the caller wrote (FMI's reuse
 * form), so what cannot have changed since, if it came from the same CVODE memory, is not
 * copied again. 0 or -1. */
int integ_snapshot_take(integrator *it, void *raw, size_t len, int again);

/* Bytes of the snapshot a raw snapshot of len bytes serializes to (0: not a raw snapshot). */
size_t integ_snapshot_raw_bytes(const void *raw, size_t len);

/* Writes the snapshot of a raw one into buf (buflen = integ_snapshot_raw_bytes). 0 or -1. */
int integ_snapshot_raw_serialize(const void *raw, size_t len, void *buf, size_t buflen);

/* integ_snapshot_restore from a raw snapshot (through the integrator's own scratch room:
 * no allocation). 0, or -1 with integ_error(). */
int integ_snapshot_restore_raw(integrator *it, const void *raw, size_t len);

/* Checks a snapshot without changing anything: 0, or -1 with err. */
int integ_snapshot_check(const integrator *it, const void *buf, size_t len, char *err,
                         size_t errlen);

/* Checks a snapshot (from any instance, or bytes from outside) and, if it fits, makes the
 * integrator exactly what it was; the settings (tolerances, maximum step, horizon) come
 * with it. 0, or -1 with integ_error() (the integrator is then unchanged, or, if the
 * snapshot was refused only after CVODE's memory had to be re-created for its method,
 * needs a restart). */
int integ_snapshot_restore(integrator *it, const void *buf, size_t len);

#endif
