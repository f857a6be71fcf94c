/* The integrator's private structure, shared by integrator.c and integ_snapshot.c (the
 * one file that also knows CVODE's). */
#ifndef AUV_INTEG_IMPL_H
#define AUV_INTEG_IMPL_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "integrator.h"

/* One vector a raw snapshot copies: where it is, and how many of the following ones (this
 * one included) lie one after the other in memory, so that one copy takes them all. */
typedef struct {
    const void *p;
    size_t run;
} integ_vsrc;

/* Bytes [off, off + len) of one of the structures a raw snapshot copies (part: the
 * wrapper, CVODE's memory, its linear solver interface, its nonlinear solver's content). */
typedef struct {
    unsigned short off, len;
    unsigned char part;
} integ_span;
#define INTEG_SNAP_SPANS 16

struct integrator {
    size_t n;         /* states integrated: the leading n of the caller's n_max */
    size_t n_max;
    integ_rhs_fn rhs;
    void *rhs_user;
    integ_msg_fn msg;
    void *msg_user;
    SUNContext sunctx;
    void *cvode;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    SUNNonlinearSolver NLS; /* fixed-point iteration of the Adams runs */
    int lmm;          /* CV_ADAMS or CV_BDF: the method it->cvode was created for */
    unsigned long mem_gen; /* counts CVODE memories created: a raw snapshot of this one
                              can be copied back field by field (integ_snapshot.c) */
    int stiff;        /* BDF from the next restart on */
    long stiff_since; /* internal steps (all runs) when the current BDF episode began */
    long retry_after; /* BDF steps before Adams is tried again */
    long adams_since; /* internal steps when the current Adams trial began, -1: no trial */
    double *x_t;      /* the state at t: where a failed Adams advance is retried with BDF */
    int initialised;  /* CVodeInit done */
    double rtol, atol, hmax, horizon;
    double ewt_rtol, ewt_atol; /* the tolerances of the current CVODE run (ewt_adapter) */
    double t;         /* last restart / output time */
    int stop_at_output; /* the next advances stop at their output time */
    int at_output;    /* CVODE's internal time is at t (not beyond it) */
    double tstop;     /* stop time CVODE was last given; NAN = unknown (reached, so cleared
                         by some SUNDIALS versions) */
    /* counters of the CVODE runs before the last restart (CVodeReInit zeroes them) */
    integ_stats acc;
    size_t snap_len;  /* bytes of an exact snapshot of the current run (integ_snapshot.c) */
    size_t raw_len;   /* bytes of its raw form */
    unsigned char *scratch; /* room for the largest snapshot (restoring a raw one of another
                               CVODE memory); NULL until the first such restore */
    size_t scratch_len;
    integ_vsrc *snap_src;   /* where a raw snapshot copies each vector from, in its order */
    size_t snap_nsrc;
    void *snap_nls;         /* the nonlinear solver's content of this run (NULL: no snapshots) */
    integ_span snap_span[INTEG_SNAP_SPANS]; /* what a take into the same raw snapshot copies */
    size_t snap_nspan;      /* again of the structures (0: everything) */
    size_t snap_span_bytes; /* their bytes, packed (a multiple of 8) */
    const void *snap_savedJ; /* the Jacobian's copy snap_src lists (CVODE allocates it at
                               the first step of a BDF run) */
    size_t snap_rest[INTEG_SNAP_SPANS][2]; /* the vectors after the correction in runs */
    size_t snap_nrest;      /* (first vector, count), which a take copies one run each */
    double *hist;           /* room for CVODE's history, error weights and correction, one
                               vector after the other: a take copies zn[0..q] in one copy */
    char err[256];    /* last: a raw snapshot copies what comes before it */
};

/* Starts a CVODE run at (t, x) with the method the stiffness flag asks for (the work of
 * integ_restart, uncounted and clearing stop-at-output). 0 or -1. */
int integ_start_run(integrator *it, double t, const double *x);

/* Sets snap_len for the current dimension and method and, for a CVODE memory just
 * initialised (fresh), zeroes its work space (integ_snapshot.c). */
void integ_snapshot_measure(integrator *it, int fresh);

/* Bytes of the largest snapshot of an integrator of n_max states (0: no snapshots), and
 * the most vectors a raw one copies. */
size_t integ_snapshot_max_bytes(size_t n_max);
size_t integ_snapshot_max_vectors(size_t n_max);

/* Numbers of room it->hist needs for n_max states (0: none, no snapshots in this build). */
size_t integ_snapshot_history_len(size_t n_max);

#endif
