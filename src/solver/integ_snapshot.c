/* Exact integrator snapshots: the one file that reads and writes CVODE's private structures
 * (CVodeMemRec, CVLsMemRec, the dense linear solver's and the nonlinear solvers' contents).
 *
 * Why the coupling is worth it: CVODE's public API can only re-initialise, which throws away
 * the Nordsieck history, the order and step size and the heuristics' counters. A host that
 * takes an FMU state before every step (rollback, iterative masters) then restarts CVODE at
 * every step: 8 times slower, and its trajectory is no longer the one of a host that takes
 * no state. Copying the numbers instead makes a state that is never used change nothing,
 * and costs a few kilobytes of memcpy. The price is that the layout of those structures
 * must be exactly the one of the SUNDIALS release compiled in: this file refuses to build
 * against any other release (the check below), and it is compiled with the internals only
 * when the build has SUNDIALS' source tree (src/solver/CMakeLists.txt: the one built from
 * source, or the source package of the system's library); otherwise it provides no
 * snapshots and the callers restart CVODE as before.
 *
 * Only numbers are copied, never pointers: the vectors' contents, the scalars, the
 * matrices, the pivots; of the work space that every step writes before it reads it, only
 * its place (as zeros). A snapshot is checked completely (ranges of every integer that
 * indexes memory, finiteness of every number) before anything of the live integrator
 * changes, so bytes from outside cannot make CVODE read beyond its arrays. */
#include "integ_impl.h"

#include <math.h>
#include <stddef.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(AUV_CVODE_INTERNALS)

#include <cvode/cvode.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include "cvode_impl.h"
#include "cvode_ls_impl.h"

/* The structures below are those of SUNDIALS 6.4.1 exactly; another release may have moved
 * or added fields, and reading them would misread memory. */
#if SUNDIALS_VERSION_MAJOR != 6 || SUNDIALS_VERSION_MINOR != 4 || SUNDIALS_VERSION_PATCH != 1
#error "integ_snapshot.c reads CVODE 6.4.1's private structures: build against SUNDIALS 6.4.1 or update its field lists"
#endif
#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "snapshots are stored little-endian as the host's own numbers"
#endif
_Static_assert(sizeof(realtype) == 8 && sizeof(sunindextype) == 8, "snapshot slots are 8 bytes");
_Static_assert(sizeof(long) <= 8, "a long fits its 8-byte slot");

#define SNAP_MAGIC 0x50414e5356434e49ULL /* "INCVSNAP" */
#define SNAP_LAYOUT 1u
#define SNAP_VERSION (SNAP_LAYOUT * 1000000u + 60401u) /* layout, SUNDIALS 6.4.1 */
#define SNAP_HEAD 4                                   /* magic, version, n, lmm */

/* Passes, in this order: the reading passes store into their target from SNAP_SHADOW on.
 * SNAP_COPY is apart: it copies a raw snapshot back into the CVODE memory it was taken
 * from, the numbers from the copied structures (x_fields) and the vectors' contents. */
enum { SNAP_COUNT, SNAP_TAKE, SNAP_SAVE, SNAP_VERIFY, SNAP_SHADOW, SNAP_LOAD, SNAP_COPY };

/* COPY: a live structure and the raw snapshot's copy of it. */
typedef struct {
    const void *dst;
    const unsigned char *src;
} copy_span;
#define COPY_SPANS 4

/* One pass over a snapshot: COUNT only measures it, TAKE lists where the vectors' contents
 * are (a raw snapshot copies them after its structures, raw_snap), SAVE writes the live values, VERIFY
 * compares the structural values with the live ones, SHADOW reads into copies (vectors only
 * checked), LOAD into the live integrator (structural values compared, not written). Every
 * field is one 8-byte slot; a vector is n of them. */
typedef struct {
    unsigned char *p;
    size_t len, pos;
    int mode;
    int bad;      /* too short, or a number that is not finite */
    size_t n;     /* vector length */
    int mismatch; /* VERIFY, LOAD: a structural value differs from the live one */
    size_t xt_pos; /* where the state at t (the wrapper's x_t) is */
    unsigned char *raw; /* TAKE: written; SAVE: read instead of the vectors (raw_snap data) */
    size_t rpos;        /* bytes of raw used */
    long pivot_flag;    /* SAVE from raw: the dense solver's last flag */
    integ_vsrc *list;   /* TAKE: where the n numbers of each vector are, in order */
    size_t nlist;
    copy_span span[COPY_SPANS]; /* COPY: where each structure comes from */
} cur;

/* A pass of mode over the len bytes at p from pos on, for vectors of n numbers. */
static cur cur_make(const void *p, size_t len, size_t pos, int mode, size_t n)
{
    cur c;
    memset(&c, 0, sizeof c);
    c.p = (unsigned char *)(uintptr_t)p;
    c.len = len;
    c.pos = pos;
    c.mode = mode;
    c.n = n;
    return c;
}

/* The pass reads or writes the live integrator's vectors and matrices. */
static int live(const cur *c)
{
    return (c->mode == SNAP_SAVE && !c->raw) || c->mode == SNAP_LOAD || c->mode == SNAP_TAKE ||
           c->mode == SNAP_COPY;
}

/* COPY: the raw snapshot's copy of the live structure at base, or NULL (c->bad set). */
static const unsigned char *copy_src(cur *c, const void *base)
{
    for (int k = 0; k < COPY_SPANS; k++)
        if (c->span[k].dst == base && base)
            return c->span[k].src;
    c->bad = 1;
    return NULL;
}

/* TAKE: how many vectors (of n numbers) a raw snapshot copies at most. */
#define SNAP_MAX_VECTORS(n_max) (2 * L_MAX + 16 + 2 * (n_max))

/* TAKE: n bytes from src to the raw data; SAVE from raw: the next n bytes of it. */
static const unsigned char *raw_span(cur *c, const void *src, size_t n)
{
    unsigned char *p = c->raw ? c->raw + c->rpos : NULL;
    if (p && c->mode == SNAP_TAKE) {
        if (src)
            memcpy(p, src, n);
        else
            memset(p, 0, n);
    }
    c->rpos += n;
    return p;
}

static int slot(cur *c, void *v)
{
    if (c->mode == SNAP_COUNT || c->mode == SNAP_TAKE) {
        c->pos += 8;
        return 0;
    }
    if (c->pos + 8 > c->len) {
        c->bad = 1;
        return 0;
    }
    if (c->mode == SNAP_SAVE)
        memcpy(c->p + c->pos, v, 8);
    else
        memcpy(v, c->p + c->pos, 8);
    c->pos += 8;
    return 1;
}

static void x_real(cur *c, realtype *v)
{
    realtype t = *v;
    if (slot(c, &t) && c->mode >= SNAP_SHADOW) {
        if (!isfinite(t))
            c->bad = 1;
        *v = t;
    }
}

/* a real that may legitimately be NaN or infinite */
static void x_real_any(cur *c, realtype *v)
{
    realtype t = *v;
    if (slot(c, &t) && c->mode >= SNAP_SHADOW)
        *v = t;
}

/* a long in an 8-byte slot (long is 4 bytes on win64: a larger count is refused there) */
static void x_long(cur *c, long *v)
{
    int64_t t = *v;
    if (slot(c, &t) && c->mode >= SNAP_SHADOW) {
        if (t < LONG_MIN || t > LONG_MAX)
            c->bad = 1;
        else
            *v = (long)t;
    }
}

static void x_int(cur *c, int *v)
{
    int64_t t = *v;
    if (slot(c, &t) && c->mode >= SNAP_SHADOW) {
        if (t < INT32_MIN || t > INT32_MAX)
            c->bad = 1;
        else
            *v = (int)t;
    }
}

/* A value fixed by the structure (allocation, method, options): LOAD only compares it. */
static void x_fixed(cur *c, int *v)
{
    int64_t t = *v;
    if (!slot(c, &t) || c->mode == SNAP_SAVE)
        return;
    if (c->mode != SNAP_SHADOW)
        c->mismatch |= t != *v;
    else if (t < INT32_MIN || t > INT32_MAX)
        c->bad = 1;
    else
        *v = (int)t;
}

/* c->n numbers: a vector's contents (NULL: zeros, as when the solver has none); finite:
 * the history or the weights, which must be finite numbers (work space may hold anything). */
static void x_data_as(cur *c, realtype *d, int finite)
{
    if (c->mode == SNAP_COPY) {
        const unsigned char *s = raw_span(c, NULL, 8 * c->n);
        if (d)
            memcpy(d, s, 8 * c->n);
        return;
    }
    if (c->mode == SNAP_TAKE) {
        if (c->nlist < c->len) /* len: the list's room */
            c->list[c->nlist].p = d; /* the vector a raw snapshot copies, in this order */
        c->nlist++;
        return;
    }
    if (c->mode == SNAP_COUNT) {
        c->pos += 8 * c->n;
        raw_span(c, d, 8 * c->n);
        return;
    }
    if (c->raw && c->mode == SNAP_SAVE)
        d = (realtype *)(uintptr_t)raw_span(c, NULL, 8 * c->n);
    if (c->mode == SNAP_VERIFY) {
        if (c->pos + 8 * c->n > c->len)
            c->bad = 1;
        else
            c->pos += 8 * c->n;
        return;
    }
    if (c->pos + 8 * c->n > c->len || c->pos + 8 * c->n < c->pos) {
        c->bad = 1;
        return;
    }
    unsigned char *s = c->p + c->pos;
    if (c->mode == SNAP_SAVE) {
        if (d)
            memcpy(s, d, 8 * c->n);
        else
            memset(s, 0, 8 * c->n);
    } else if (c->mode >= SNAP_SHADOW) {
        for (size_t i = 0; i < c->n && finite; i++) {
            realtype t;
            memcpy(&t, s + 8 * i, 8);
            if (!isfinite(t))
                c->bad = 1;
        }
        if (c->mode == SNAP_LOAD && d && !c->bad)
            memcpy(d, s, 8 * c->n);
    }
    c->pos += 8 * c->n;
}

static void x_data(cur *c, realtype *d) { x_data_as(c, d, 1); }

/* Work space that every step writes before it reads it (the nonlinear solvers' iterates,
 * the linear solver's right-hand side and solution, CVODE's temporaries): a snapshot keeps
 * its place as zeros, a raw one keeps nothing of it. */
static void x_work(cur *c)
{
    if (c->mode == SNAP_TAKE || c->mode == SNAP_COPY)
        return;
    const size_t k = 8 * c->n;
    if (c->mode != SNAP_COUNT && (c->pos + k > c->len || c->pos + k < c->pos)) {
        c->bad = 1;
        return;
    }
    if (c->mode == SNAP_SAVE)
        memset(c->p + c->pos, 0, k);
    c->pos += k;
}

/* A work vector. */
static void x_vec(cur *c, N_Vector v)
{
    x_data_as(c, v && live(c) ? NV_DATA_S(v) : NULL, 0);
}

/* A vector of the method's history or the error weights. */
static void x_vec_finite(cur *c, N_Vector v)
{
    x_data_as(c, v && live(c) ? NV_DATA_S(v) : NULL, 1);
}

/* A vector CVODE writes before it reads it again: a history column above the current order
 * (an order increase sets the new column from zero or from the correction saved in
 * zn[qmax]), the error weights, the correction. A raw snapshot copies nothing of it and a
 * snapshot holds zeros there. */
static void x_vec_dead(cur *c, N_Vector v)
{
    if (c->mode != SNAP_SAVE && c->mode != SNAP_COPY) {
        x_vec(c, v);
        return;
    }
    raw_span(c, NULL, 8 * c->n); /* its place in the raw data, never written */
    if (c->mode == SNAP_COPY)
        return;
    if (c->pos + 8 * c->n > c->len) {
        c->bad = 1;
        return;
    }
    memset(c->p + c->pos, 0, 8 * c->n);
    c->pos += 8 * c->n;
}

/* A dense n x n matrix (n columns of n). */
static void x_mat(cur *c, SUNMatrix A)
{
    for (size_t j = 0; j < c->n; j++)
        x_data_as(c, A && live(c) ? SUNDenseMatrix_Column(A, (sunindextype)j) : NULL, 0);
}

/* The dense solver's pivots (each in 0..n-1). */
static void x_pivots(cur *c, SUNLinearSolver LS)
{
    SUNLinearSolverContent_Dense d = LS && live(c) ? LS->content : NULL;
    if (c->mode == SNAP_COPY) {
        const unsigned char *s = raw_span(c, NULL, 8 * c->n);
        for (size_t i = 0; i < c->n && d; i++) {
            int64_t t;
            memcpy(&t, s + 8 * i, 8);
            d->pivots[i] = (sunindextype)t;
        }
        if (d)
            d->last_flag = (sunindextype)c->pivot_flag;
        return;
    }
    if (c->mode == SNAP_TAKE) {
        if (c->nlist < c->len)
            c->list[c->nlist].p = d ? d->pivots : NULL;
        c->nlist++;
        return;
    }
    if (c->mode == SNAP_COUNT) {
        c->pos += 8 * (c->n + 1);
        raw_span(c, NULL, 8 * c->n);
        return;
    }
    const unsigned char *rp = c->raw && c->mode == SNAP_SAVE ? raw_span(c, NULL, 8 * c->n) : NULL;
    for (size_t i = 0; i < c->n; i++) {
        int64_t t = d ? (int64_t)d->pivots[i] : 0;
        if (rp)
            memcpy(&t, rp + 8 * i, 8);
        if (!slot(c, &t) || c->mode < SNAP_SHADOW)
            continue;
        if (t < 0 || (uint64_t)t >= c->n)
            c->bad = 1;
        else if (d)
            d->pivots[i] = (sunindextype)t;
    }
    int64_t lf = d ? (int64_t)d->last_flag : c->raw ? c->pivot_flag : 0;
    if (slot(c, &lf) && d && c->mode == SNAP_LOAD)
        d->last_flag = (sunindextype)lf;
}

/* The numbers of a structure as a table: where each is and how it is stored. */
typedef enum { F_REAL, F_REAL_ANY, F_LONG, F_INT, F_FIXED } field_kind;
typedef struct {
    unsigned short off;   /* offsetof in its structure */
    unsigned char kind;   /* field_kind; F_INT also for booleantype (an int) */
    unsigned char count;  /* consecutive ones (arrays) */
    unsigned char once;   /* set when the memory is created and by no call this wrapper makes
                             later: a take into the same snapshot leaves it (as a fixed one) */
} snap_field;
#define FLD(type, member, kind) {offsetof(type, member), kind, 1, 0}
#define FLDN(type, member, kind, n) {offsetof(type, member), kind, n, 0}
#define FLD_ONCE(type, member, kind) {offsetof(type, member), kind, 1, 1}
_Static_assert(sizeof(booleantype) == sizeof(int), "booleantype is stored as an int");

/* Bytes of one field of kind k. */
static size_t field_size(int k)
{
    return k == F_REAL || k == F_REAL_ANY ? sizeof(realtype) : k == F_LONG ? sizeof(long) : sizeof(int);
}

/* One pass over the n fields of the structure at base. COPY takes them from the raw
 * snapshot's copy of that structure in one run (fixed ones compared, not copied). */
static void x_fields(cur *c, void *base, const snap_field *f, size_t n)
{
    unsigned char *b = base;
    if (c->mode == SNAP_COPY) {
        const unsigned char *src = copy_src(c, b);
        for (size_t i = 0; i < n && src; i++) {
            unsigned char *d = b + f[i].off;
            const unsigned char *s = src + f[i].off;
            switch (f[i].kind) { /* sizes known here, so every copy is a move */
            case F_REAL:
            case F_REAL_ANY:
                for (size_t j = 0; j < f[i].count; j++)
                    memcpy(d + j * sizeof(realtype), s + j * sizeof(realtype), sizeof(realtype));
                break;
            case F_LONG: memcpy(d, s, sizeof(long)); break;
            case F_INT: memcpy(d, s, sizeof(int)); break;
            default: {
                int live_v, snap_v;
                memcpy(&live_v, d, sizeof live_v);
                memcpy(&snap_v, s, sizeof snap_v);
                c->mismatch |= live_v != snap_v;
            }
            }
        }
        return;
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < f[i].count; j++) {
            void *v = b + f[i].off + j * field_size(f[i].kind);
            switch (f[i].kind) {
            case F_REAL: x_real(c, v); break;
            case F_REAL_ANY: x_real_any(c, v); break;
            case F_LONG: x_long(c, v); break;
            case F_INT: x_int(c, v); break;
            default: x_fixed(c, v); break;
            }
        }
}
#define X_FIELDS(c, base, table) x_fields(c, base, table, sizeof table / sizeof table[0])

/* The wrapper's own state: method switching, settings of the current run, counters. */
static const snap_field WRAPPER_FIELDS[] = {
    FLD(integrator, stiff, F_INT),
    FLD(integrator, stiff_since, F_LONG),
    FLD(integrator, retry_after, F_LONG),
    FLD(integrator, adams_since, F_LONG),
    FLD(integrator, initialised, F_FIXED),
    FLD(integrator, rtol, F_REAL),
    FLD(integrator, atol, F_REAL),
    FLD(integrator, hmax, F_REAL),
    FLD(integrator, horizon, F_REAL),
    FLD(integrator, ewt_rtol, F_REAL),
    FLD(integrator, ewt_atol, F_REAL),
    FLD(integrator, t, F_REAL),
    FLD(integrator, stop_at_output, F_INT),
    FLD(integrator, at_output, F_INT),
    FLD(integrator, tstop, F_REAL_ANY), /* NAN: unknown */
    FLD(integrator, acc.nsteps, F_LONG),
    FLD(integrator, acc.nrhs, F_LONG),
    FLD(integrator, acc.njac, F_LONG),
    FLD(integrator, acc.nerrfails, F_LONG),
    FLD(integrator, acc.nconvfails, F_LONG),
    FLD(integrator, acc.nrestarts, F_LONG),
    FLD(integrator, acc.nswitches, F_LONG),
    FLD(integrator, acc.last_h, F_REAL),
};

/* CVODE's memory: every field that is not a pointer. */
static const snap_field CVODE_FIELDS[] = {
    FLD(struct CVodeMemRec, cv_lmm, F_FIXED),
    FLD(struct CVodeMemRec, cv_itol, F_FIXED),
    /* changed only by CVodeSStolerances and CVodeSVtolerances (the wrapper uses
       CVodeWFtolerances) */
    FLD_ONCE(struct CVodeMemRec, cv_reltol, F_REAL),
    FLD_ONCE(struct CVodeMemRec, cv_Sabstol, F_REAL),
    FLD_ONCE(struct CVodeMemRec, cv_atolmin0, F_INT),
    FLD(struct CVodeMemRec, cv_user_efun, F_FIXED),
    FLD(struct CVodeMemRec, cv_constraintsSet, F_FIXED),
    FLD(struct CVodeMemRec, cv_tstopset, F_INT),
    FLD(struct CVodeMemRec, cv_tstop, F_REAL),
    FLD(struct CVodeMemRec, cv_q, F_INT),
    FLD(struct CVodeMemRec, cv_qprime, F_INT),
    FLD(struct CVodeMemRec, cv_next_q, F_INT),
    FLD(struct CVodeMemRec, cv_qwait, F_INT),
    FLD(struct CVodeMemRec, cv_L, F_INT),
    FLD(struct CVodeMemRec, cv_hin, F_REAL),
    FLD(struct CVodeMemRec, cv_h, F_REAL),
    FLD(struct CVodeMemRec, cv_hprime, F_REAL),
    FLD(struct CVodeMemRec, cv_next_h, F_REAL),
    FLD(struct CVodeMemRec, cv_eta, F_REAL),
    FLD(struct CVodeMemRec, cv_hscale, F_REAL),
    FLD(struct CVodeMemRec, cv_tn, F_REAL),
    FLD(struct CVodeMemRec, cv_tretlast, F_REAL),
    FLDN(struct CVodeMemRec, cv_tau, F_REAL, L_MAX + 1),
    FLDN(struct CVodeMemRec, cv_tq, F_REAL, NUM_TESTS + 1),
    FLDN(struct CVodeMemRec, cv_l, F_REAL, L_MAX),
    FLD(struct CVodeMemRec, cv_rl1, F_REAL),
    FLD(struct CVodeMemRec, cv_gamma, F_REAL),
    FLD(struct CVodeMemRec, cv_gammap, F_REAL),
    FLD(struct CVodeMemRec, cv_gamrat, F_REAL),
    FLD(struct CVodeMemRec, cv_crate, F_REAL),
    FLD(struct CVodeMemRec, cv_delp, F_REAL),
    FLD(struct CVodeMemRec, cv_acnrm, F_REAL),
    FLD(struct CVodeMemRec, cv_acnrmcur, F_INT),
    FLD(struct CVodeMemRec, cv_nlscoef, F_REAL),
    FLD(struct CVodeMemRec, cv_qmax, F_FIXED),
    FLD(struct CVodeMemRec, cv_mxstep, F_LONG),
    FLD(struct CVodeMemRec, cv_mxhnil, F_INT),
    FLD(struct CVodeMemRec, cv_maxnef, F_INT),
    FLD(struct CVodeMemRec, cv_maxncf, F_INT),
    FLD(struct CVodeMemRec, cv_hmin, F_REAL),
    FLD(struct CVodeMemRec, cv_hmax_inv, F_REAL),
    FLD(struct CVodeMemRec, cv_etamax, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_min_fx, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_max_fx, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_max_fs, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_max_es, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_max_gs, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_min, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_min_ef, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_max_ef, F_REAL),
    FLD(struct CVodeMemRec, cv_eta_cf, F_REAL),
    FLD(struct CVodeMemRec, cv_small_nst, F_LONG),
    FLD(struct CVodeMemRec, cv_small_nef, F_INT),
    FLD(struct CVodeMemRec, cv_nst, F_LONG),
    FLD(struct CVodeMemRec, cv_nfe, F_LONG),
    FLD(struct CVodeMemRec, cv_ncfn, F_LONG),
    FLD(struct CVodeMemRec, cv_nni, F_LONG),
    FLD(struct CVodeMemRec, cv_nnf, F_LONG),
    FLD(struct CVodeMemRec, cv_netf, F_LONG),
    FLD(struct CVodeMemRec, cv_nsetups, F_LONG),
    FLD(struct CVodeMemRec, cv_nhnil, F_INT),
    FLD(struct CVodeMemRec, cv_etaqm1, F_REAL),
    FLD(struct CVodeMemRec, cv_etaq, F_REAL),
    FLD(struct CVodeMemRec, cv_etaqp1, F_REAL),
    FLD(struct CVodeMemRec, ownNLS, F_FIXED),
    FLD(struct CVodeMemRec, convfail, F_INT),
    FLD(struct CVodeMemRec, cv_msbp, F_LONG),
    FLD(struct CVodeMemRec, cv_dgmax_lsetup, F_REAL),
    FLD(struct CVodeMemRec, cv_qu, F_INT),
    FLD(struct CVodeMemRec, cv_nstlp, F_LONG),
    FLD(struct CVodeMemRec, cv_h0u, F_REAL),
    FLD(struct CVodeMemRec, cv_hu, F_REAL),
    FLD(struct CVodeMemRec, cv_saved_tq5, F_REAL),
    FLD(struct CVodeMemRec, cv_jcur, F_INT),
    FLD(struct CVodeMemRec, cv_tolsf, F_REAL),
    FLD(struct CVodeMemRec, cv_qmax_alloc, F_FIXED),
    FLD(struct CVodeMemRec, cv_indx_acor, F_INT),
    FLD(struct CVodeMemRec, cv_VabstolMallocDone, F_FIXED),
    FLD(struct CVodeMemRec, cv_MallocDone, F_FIXED),
    FLD(struct CVodeMemRec, cv_constraintsMallocDone, F_FIXED),
    FLD(struct CVodeMemRec, cv_monitor_interval, F_LONG),
    FLD(struct CVodeMemRec, cv_sldeton, F_FIXED),
    FLDN(struct CVodeMemRec, cv_ssdat[0][0], F_REAL, 6 * 4),
    FLD(struct CVodeMemRec, cv_nscon, F_INT),
    FLD(struct CVodeMemRec, cv_nor, F_LONG),
    FLD(struct CVodeMemRec, cv_nrtfn, F_FIXED),
    FLD(struct CVodeMemRec, cv_tlo, F_REAL),
    FLD(struct CVodeMemRec, cv_thi, F_REAL),
    FLD(struct CVodeMemRec, cv_trout, F_REAL),
    FLD(struct CVodeMemRec, cv_toutc, F_REAL),
    FLD(struct CVodeMemRec, cv_ttol, F_REAL),
    FLD(struct CVodeMemRec, cv_taskc, F_INT),
    FLD(struct CVodeMemRec, cv_irfnd, F_INT),
    FLD(struct CVodeMemRec, cv_nge, F_LONG),
    FLD(struct CVodeMemRec, cv_mxgnull, F_INT),
    FLD(struct CVodeMemRec, proj_enabled, F_FIXED),
    FLD(struct CVodeMemRec, proj_applied, F_INT),
    FLD(struct CVodeMemRec, cv_usefused, F_FIXED),
};

/* The vectors, in one order: the wrapper's state at t; CVODE's Nordsieck history
 * zn[0..qmax_alloc], error weights, correction and work space; the linear solver's work
 * vectors, Newton matrix, Jacobian and pivots; the nonlinear solver's vectors. */
static void x_vectors(cur *c, integrator *it, CVodeMem cv, CVLsMem ls, void *nls, int lmm)
{
    c->xt_pos = c->pos;
    x_data(c, live(c) ? it->x_t : NULL);
    for (int j = 0; j <= cv->cv_qmax_alloc && j < L_MAX; j++) {
        if (j <= cv->cv_q)
            x_vec_finite(c, cv->cv_zn[j]);
        else if (j < cv->cv_qmax_alloc)
            x_vec_dead(c, cv->cv_zn[j]);
        else
            x_vec(c, cv->cv_zn[j]); /* zn[qmax]: the correction an order increase uses */
    }
    /* the error weights and the correction: CVODE rewrites both before it reads them again
       (CVode recomputes ewt from zn[0] at the start of every internal step, cvInitialSetup
       before the first; cvNls zeroes acor before using it, cvHin uses it as scratch), so
       they are dead between two calls, as the columns above the order are */
    x_vec_dead(c, cv->cv_ewt);
    x_vec_dead(c, cv->cv_acor);
    for (int k = 0; k < 5; k++) /* tempv, ftemp, vtemp1..3 */
        x_work(c);
    if (lmm == CV_BDF) {
        x_work(c); /* ls->ytemp */
        x_work(c); /* ls->x */
        x_mat(c, ls->A);
        x_mat(c, ls->savedJ);
        x_pivots(c, ls->LS);
        x_work(c); /* the Newton update */
    } else {
        for (int k = 0; k < 5; k++) /* the fixed-point iterates (no acceleration: m = 0) */
            x_work(c);
    }
    (void)nls;
}

/* The linear solver interface of the BDF runs: Newton matrix, Jacobian, their ages. */
static const snap_field LS_FIELDS[] = {
    FLD(struct CVLsMemRec, iterative, F_FIXED),
    FLD(struct CVLsMemRec, matrixbased, F_FIXED),
    FLD(struct CVLsMemRec, jacDQ, F_FIXED),
    FLD(struct CVLsMemRec, jbad, F_INT),
    FLD(struct CVLsMemRec, dgmax_jbad, F_REAL),
    FLD(struct CVLsMemRec, scalesol, F_INT),
    FLD(struct CVLsMemRec, eplifac, F_REAL),
    FLD(struct CVLsMemRec, nrmfac, F_REAL),
    FLD(struct CVLsMemRec, msbj, F_LONG),
    FLD(struct CVLsMemRec, nje, F_LONG),
    FLD(struct CVLsMemRec, nfeDQ, F_LONG),
    FLD(struct CVLsMemRec, nstlj, F_LONG),
    FLD(struct CVLsMemRec, npe, F_LONG),
    FLD(struct CVLsMemRec, nli, F_LONG),
    FLD(struct CVLsMemRec, nps, F_LONG),
    FLD(struct CVLsMemRec, ncfl, F_LONG),
    FLD(struct CVLsMemRec, njtsetup, F_LONG),
    FLD(struct CVLsMemRec, njtimes, F_LONG),
    FLD(struct CVLsMemRec, jtimesDQ, F_FIXED),
    FLD(struct CVLsMemRec, user_linsys, F_FIXED),
    FLD(struct CVLsMemRec, last_flag, F_INT),
};

/* The nonlinear solver: Newton (BDF) or fixed-point iteration (Adams). */
static const snap_field NEWTON_FIELDS[] = {
    FLD(struct _SUNNonlinearSolverContent_Newton, jcur, F_INT),
    FLD(struct _SUNNonlinearSolverContent_Newton, curiter, F_INT),
    FLD(struct _SUNNonlinearSolverContent_Newton, maxiters, F_INT),
    FLD(struct _SUNNonlinearSolverContent_Newton, niters, F_LONG),
    FLD(struct _SUNNonlinearSolverContent_Newton, nconvfails, F_LONG),
};

static const snap_field FIXEDPOINT_FIELDS[] = {
    FLD(struct _SUNNonlinearSolverContent_FixedPoint, m, F_FIXED),
    /* changed only by SUNNonlinSolSetDamping_FixedPoint, which the wrapper does not call */
    FLD_ONCE(struct _SUNNonlinearSolverContent_FixedPoint, damping, F_INT),
    FLD_ONCE(struct _SUNNonlinearSolverContent_FixedPoint, beta, F_REAL),
    FLD(struct _SUNNonlinearSolverContent_FixedPoint, curiter, F_INT),
    FLD(struct _SUNNonlinearSolverContent_FixedPoint, maxiters, F_INT),
    FLD(struct _SUNNonlinearSolverContent_FixedPoint, niters, F_LONG),
    FLD(struct _SUNNonlinearSolverContent_FixedPoint, nconvfails, F_LONG),
};

/* The highest order CVODE's memory is allocated for with each method (integrator.c). */
static int qmax_of(int lmm) { return lmm == CV_BDF ? BDF_Q_MAX : INTEG_ADAMS_MAXORD; }

/* Everything after the header, for the method lmm: the numbers, then the vectors (which
 * alone a TAKE pass visits). */
static void x_body(cur *c, integrator *it, CVodeMem cv, CVLsMem ls, void *nls, int lmm)
{
    X_FIELDS(c, it, WRAPPER_FIELDS);
    X_FIELDS(c, cv, CVODE_FIELDS);
    if (lmm == CV_BDF) {
        X_FIELDS(c, ls, LS_FIELDS);
        X_FIELDS(c, nls, NEWTON_FIELDS);
    } else {
        X_FIELDS(c, nls, FIXEDPOINT_FIELDS);
    }
    x_vectors(c, it, cv, ls, nls, lmm);
}

/* Bytes of a snapshot of dimension n with the method lmm; *raw_data: bytes of the vectors'
 * contents in a raw snapshot (may be NULL). */
static size_t snap_measure(size_t n, int lmm, size_t *raw_data)
{
    struct CVodeMemRec cv;
    struct CVLsMemRec ls;
    struct _SUNNonlinearSolverContent_Newton nw;
    struct _SUNNonlinearSolverContent_FixedPoint fp;
    integrator w;
    memset(&cv, 0, sizeof cv);
    memset(&ls, 0, sizeof ls);
    memset(&nw, 0, sizeof nw);
    memset(&fp, 0, sizeof fp);
    memset(&w, 0, sizeof w);
    cv.cv_qmax_alloc = qmax_of(lmm);
    cur c = cur_make(NULL, 0, 8 * SNAP_HEAD, SNAP_COUNT, n);
    x_body(&c, &w, &cv, &ls, lmm == CV_BDF ? (void *)&nw : (void *)&fp, lmm);
    if (raw_data)
        *raw_data = c.rpos;
    return c.pos;
}

static size_t snap_bytes(size_t n, int lmm) { return snap_measure(n, lmm, NULL); }

/* A raw snapshot: the structures copied whole (their pointers are never used), then the
 * spans of them that every take copies (w.snap_span: a take into the same snapshot copies
 * only those), packed, then the contents of the vectors, matrices and pivots in the order of
 * x_body. What a take writes is one run of memory after the header. Taking one is a few
 * memcpy; it becomes a snapshot (bytes) only when it is serialized or restored. */
typedef struct {
    uint64_t magic;
    size_t n, len;
    int lmm;
    long pivot_flag;
    const integrator *owner; /* the integrator, CVODE memory and memory generation it was */
    const void *mem;         /* taken from: there it can be copied back field by field */
    unsigned long mem_gen;
    integrator w;
    struct CVodeMemRec cv;
    struct CVLsMemRec ls;
    union {
        struct _SUNNonlinearSolverContent_Newton nw;
        struct _SUNNonlinearSolverContent_FixedPoint fp;
    } nls;
} raw_snap;

/* Raw snapshots are laid out in caller memory aligned for raw_snap. */
_Static_assert(sizeof(raw_snap) % 8 == 0, "raw data follows the structures at 8 bytes");

/* The nonlinear solver CVODE runs with, if it is the one the method should have. */
static void *nls_content(CVodeMem cv, int lmm)
{
    if (!cv->NLS)
        return NULL;
    const SUNNonlinearSolver_Type want =
        lmm == CV_BDF ? SUNNONLINEARSOLVER_ROOTFIND : SUNNONLINEARSOLVER_FIXEDPOINT;
    return SUNNonlinSolGetType(cv->NLS) == want ? cv->NLS->content : NULL;
}

int integ_snapshot_exact(const char **why)
{
    if (why)
        *why = "";
    return 1;
}

static void zero_vec(N_Vector v)
{
    if (v)
        N_VConst(0.0, v);
}

/* Zeroes CVODE's work space of a new run's memory, which is allocated uninitialised: a
 * snapshot copies it, and must hold the same bytes in every run. */
static void zero_work(integrator *it)
{
    CVodeMem cv = it->cvode;
    for (int j = 1; j <= cv->cv_qmax_alloc && j < L_MAX; j++)
        zero_vec(cv->cv_zn[j]);
    zero_vec(cv->cv_ewt);
    zero_vec(cv->cv_acor);
    zero_vec(cv->cv_tempv);
    zero_vec(cv->cv_ftemp);
    zero_vec(cv->cv_vtemp1);
    zero_vec(cv->cv_vtemp2);
    zero_vec(cv->cv_vtemp3);
    CVLsMem ls = cv->cv_lmem;
    if (ls) {
        zero_vec(ls->ytemp);
        zero_vec(ls->x);
        if (ls->A)
            SUNMatZero(ls->A);
        if (ls->savedJ)
            SUNMatZero(ls->savedJ);
        SUNLinearSolverContent_Dense d = ls->LS ? ls->LS->content : NULL;
        if (d && d->pivots)
            memset(d->pivots, 0, (size_t)d->N * sizeof *d->pivots);
    }
    void *nls = nls_content(cv, it->lmm);
    if (nls && it->lmm == CV_BDF) {
        zero_vec(((struct _SUNNonlinearSolverContent_Newton *)nls)->delta);
    } else if (nls) {
        struct _SUNNonlinearSolverContent_FixedPoint *fp = nls;
        zero_vec(fp->yprev);
        zero_vec(fp->gy);
        zero_vec(fp->fold);
        zero_vec(fp->gold);
        zero_vec(fp->delta);
    }
}

/* A vector of a new CVODE memory moved to slot (n numbers): its numbers copied there, its
 * own allocation freed; CVODE uses it as before (a serial vector that does not own its data,
 * which its destruction leaves alone). */
static void move_vector(N_Vector v, double *slot, size_t n)
{
    if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL || (size_t)NV_LENGTH_S(v) != n ||
        !NV_OWN_DATA_S(v) || !NV_DATA_S(v))
        return;
    memcpy(slot, NV_DATA_S(v), n * sizeof *slot);
    free(NV_DATA_S(v));
    NV_DATA_S(v) = slot;
    NV_OWN_DATA_S(v) = SUNFALSE;
}

size_t integ_snapshot_history_len(size_t n_max) { return (size_t)(L_MAX + 2) * n_max; }

/* Puts the history zn[0..qmax_alloc], the error weights and the correction of a CVODE memory
 * just initialised into it->hist, one after the other in the order of x_vectors: a take then
 * copies them in two runs instead of one copy each. Only a new memory is moved (the one before
 * it is freed, so it->hist is unused). */
static void gather_history(integrator *it)
{
    CVodeMem cv = it->cvode;
    const size_t n = it->n;
    if (!it->hist || cv->cv_qmax_alloc < 0 || cv->cv_qmax_alloc >= L_MAX)
        return;
    size_t k = 0;
    for (int j = 0; j <= cv->cv_qmax_alloc; j++)
        move_vector(cv->cv_zn[j], it->hist + n * k++, n);
    move_vector(cv->cv_ewt, it->hist + n * k++, n);
    move_vector(cv->cv_acor, it->hist + n * k++, n);
}

/* Appends to sp the spans of the fields of table f (part: which structure) that a take into
 * the same raw snapshot copies again: all but the fixed ones and those set once, a gap of up
 * to SPAN_GAP bytes between two copied with them (fewer, longer copies). The number of
 * spans, or room + 1 when they do not fit. */
#define SPAN_GAP 64
static size_t plan_spans(integ_span *sp, size_t nsp, size_t room, unsigned char part,
                         const snap_field *f, size_t nf)
{
    size_t off[160], end[160], m = 0;
    for (size_t i = 0; i < nf; i++) {
        if (f[i].kind == F_FIXED || f[i].once)
            continue;
        if (m == sizeof off / sizeof off[0])
            return room + 1;
        size_t j = m++; /* insertion by offset: the tables need not be in the structure's order */
        for (; j > 0 && off[j - 1] > f[i].off; j--) {
            off[j] = off[j - 1];
            end[j] = end[j - 1];
        }
        off[j] = f[i].off;
        end[j] = f[i].off + f[i].count * field_size(f[i].kind);
    }
    for (size_t i = 0; i < m; i++) {
        integ_span *last = nsp > 0 ? &sp[nsp - 1] : NULL;
        const size_t last_end = last ? (size_t)last->off + last->len : 0;
        if (last && last->part == part && off[i] <= last_end + SPAN_GAP) {
            last->len = (unsigned short)((end[i] > last_end ? end[i] : last_end) - last->off);
            continue;
        }
        if (nsp >= room)
            return room + 1;
        sp[nsp++] = (integ_span){(unsigned short)off[i], (unsigned short)(end[i] - off[i]), part};
    }
    return nsp;
}
#define PLAN_SPANS(sp, nsp, room, part, table) \
    plan_spans(sp, nsp, room, part, table, sizeof table / sizeof table[0])

/* The structures a span's part names, in the live integrator and in a raw snapshot. */
enum { PART_WRAPPER, PART_CVODE, PART_LS, PART_NLS };

/* Where a raw snapshot copies the vectors from (data bytes of them), in x_vectors' order and
 * in runs of vectors that lie one after the other. Fixed for a CVODE memory but for the
 * copy of the Jacobian, which CVODE allocates at the first step of a BDF run (the take plans
 * again then). x_t, zn[0..qmax] in one run (gather_history), the weights and the correction
 * (dead), then the rest in runs, which a take copies one run each: copies of fixed number,
 * because the branches of a general loop over runs around the dead vectors cost more than
 * the copies. Without that layout, which gather_history always makes, no raw snapshots (a
 * take fails). */
static void plan_vectors(integrator *it, size_t data)
{
    CVodeMem cv = it->cvode;
    CVLsMem ls = cv->cv_lmem;
    it->snap_savedJ = ls ? ls->savedJ : NULL;
    cur c = cur_make(NULL, SNAP_MAX_VECTORS(it->n_max), 0, SNAP_TAKE, it->n);
    c.list = it->snap_src;
    x_vectors(&c, it, cv, ls, it->snap_nls, it->lmm);
    it->snap_nsrc = c.nlist <= c.len && 8 * it->n * c.nlist == data ? c.nlist : 0;
    const size_t vb = 8 * it->n;
    for (size_t v = it->snap_nsrc; v-- > 0;) { /* runs (of zeros where NULL), from the end */
        const unsigned char *p = it->snap_src[v].p, *q = NULL;
        if (v + 1 < it->snap_nsrc)
            q = it->snap_src[v + 1].p;
        const int next = v + 1 < it->snap_nsrc && (p ? q == p + vb : !q);
        it->snap_src[v].run = next ? it->snap_src[v + 1].run + 1 : 1;
    }
    const size_t qidx = 1 + (size_t)cv->cv_qmax_alloc;
    int planned = it->snap_nsrc >= qidx + 3 && it->snap_src[0].p && it->snap_src[1].run >= qidx;
    it->snap_nrest = 0;
    for (size_t v = qidx + 3; planned && v < it->snap_nsrc; v += it->snap_src[v].run) {
        planned = it->snap_nrest < INTEG_SNAP_SPANS;
        if (planned) {
            it->snap_rest[it->snap_nrest][0] = v;
            it->snap_rest[it->snap_nrest++][1] = it->snap_src[v].run;
        }
    }
    if (!planned)
        it->snap_nsrc = 0;
}

void integ_snapshot_measure(integrator *it, int fresh)
{
    size_t data = 0;
    it->snap_len = it->n > 0 ? snap_measure(it->n, it->lmm, &data) : 0;
    /* where a raw snapshot copies the vectors from: fixed for this CVODE memory */
    it->snap_nsrc = 0;
    it->snap_nspan = 0;
    it->snap_span_bytes = 0;
    CVodeMem cv = it->cvode;
    void *nls = cv ? nls_content(cv, it->lmm) : NULL;
    it->snap_nls = nls;
    if (fresh && cv)
        gather_history(it);
    if (cv && nls && it->snap_src && (it->lmm != CV_BDF || cv->cv_lmem)) {
        plan_vectors(it, data);
        integ_span *sp = it->snap_span;
        const size_t room = INTEG_SNAP_SPANS;
        size_t k = PLAN_SPANS(sp, 0, room, PART_WRAPPER, WRAPPER_FIELDS);
        if (k <= room)
            k = PLAN_SPANS(sp, k, room, PART_CVODE, CVODE_FIELDS);
        if (k <= room && it->lmm == CV_BDF) {
            k = PLAN_SPANS(sp, k, room, PART_LS, LS_FIELDS);
            if (k <= room)
                k = PLAN_SPANS(sp, k, room, PART_NLS, NEWTON_FIELDS);
        } else if (k <= room) {
            k = PLAN_SPANS(sp, k, room, PART_NLS, FIXEDPOINT_FIELDS);
        }
        it->snap_nspan = k <= room ? k : 0;
        for (size_t j = 0; j < it->snap_nspan; j++)
            it->snap_span_bytes += sp[j].len;
        it->snap_span_bytes = (it->snap_span_bytes + 7u) & ~(size_t)7u;
    }
    it->raw_len = it->n > 0 ? sizeof(raw_snap) + it->snap_span_bytes + data : 0;
    if (fresh && it->cvode)
        zero_work(it);
}

size_t integ_snapshot_size(const integrator *it)
{
    return it->initialised && it->cvode ? it->snap_len : 0;
}

/* What a SHADOW pass read must be for CVODE to run from it without reading beyond its
 * arrays; NULL, or what is wrong. */
static const char *shadow_wrong(const integrator *w, const struct CVodeMemRec *cv, int lmm,
                                const struct _SUNNonlinearSolverContent_Newton *nw,
                                const struct _SUNNonlinearSolverContent_FixedPoint *fp)
{
    const int qmax = qmax_of(lmm);
    if (w->initialised != 1 || (w->stiff != 0 && w->stiff != 1) ||
        (w->stop_at_output != 0 && w->stop_at_output != 1) ||
        (w->at_output != 0 && w->at_output != 1))
        return "integrator flags";
    if (!(w->rtol > 0.0) || !(w->atol > 0.0) || !(w->hmax >= 0.0) || !(w->horizon > 0.0) ||
        !(w->ewt_rtol > 0.0) || !(w->ewt_atol > 0.0))
        return "integrator settings";
    if (cv->cv_lmm != lmm || cv->cv_qmax != qmax || cv->cv_qmax_alloc != qmax)
        return "method or order limit";
    if (cv->cv_q < 1 || cv->cv_q > qmax || cv->cv_L != cv->cv_q + 1 || cv->cv_qprime < 0 ||
        cv->cv_qprime > qmax || cv->cv_next_q < 0 || cv->cv_next_q > qmax || cv->cv_qu < 0 ||
        cv->cv_qu > qmax || cv->cv_indx_acor < 0 || cv->cv_indx_acor > qmax ||
        cv->cv_qwait < 0 || cv->cv_qwait > L_MAX + 1)
        return "order";
    if (cv->cv_nst < 0 || cv->cv_mxstep < 1 || cv->cv_nrtfn != 0 || cv->cv_sldeton ||
        cv->proj_enabled || cv->cv_constraintsSet)
        return "CVODE counters or options";
    if (lmm == CV_BDF ? nw->curiter < 0 || nw->maxiters < 1
                      : fp->curiter < 0 || fp->maxiters < 1 || fp->m != 0)
        return "nonlinear solver";
    return NULL;
}

/* What a checked snapshot says: its dimension, method, the wrapper's part and where its
 * state at t is. */
typedef struct {
    size_t n;
    int lmm;
    integrator w;
    size_t xt_pos;
} snap_info;

/* Reads a whole snapshot into copies and checks it; 0, or -1 with err. */
static int snap_check(const integrator *it, const void *buf, size_t len, snap_info *si,
                      char *err, size_t errlen)
{
    cur c = cur_make(buf, len, 0, SNAP_SHADOW, 0);
    uint64_t head[SNAP_HEAD] = {0};
    for (int i = 0; i < SNAP_HEAD; i++)
        slot(&c, &head[i]);
    if (c.bad || head[0] != SNAP_MAGIC) {
        snprintf(err, errlen, "not an integrator snapshot");
        return -1;
    }
    if (head[1] != SNAP_VERSION) {
        snprintf(err, errlen, "integrator snapshot of layout %llu, this build reads %u "
                 "(CVODE 6.4.1)", (unsigned long long)head[1], SNAP_VERSION);
        return -1;
    }
    const int lmm = head[3] == CV_BDF ? CV_BDF : CV_ADAMS;
    if (head[2] < 1 || head[2] > it->n_max || head[3] != (uint64_t)lmm ||
        len != snap_bytes((size_t)head[2], lmm)) {
        snprintf(err, errlen, "integrator snapshot for %llu states, method %llu, %zu bytes: "
                 "does not fit", (unsigned long long)head[2], (unsigned long long)head[3], len);
        return -1;
    }
    si->n = c.n = (size_t)head[2];
    si->lmm = lmm;
    struct CVodeMemRec scv;
    struct CVLsMemRec sls;
    struct _SUNNonlinearSolverContent_Newton snw;
    struct _SUNNonlinearSolverContent_FixedPoint sfp;
    si->w = *it;
    memset(&scv, 0, sizeof scv);
    memset(&sls, 0, sizeof sls);
    memset(&snw, 0, sizeof snw);
    memset(&sfp, 0, sizeof sfp);
    x_body(&c, &si->w, &scv, &sls, lmm == CV_BDF ? (void *)&snw : (void *)&sfp, lmm);
    const char *wrong = c.bad || c.pos != len ? "malformed or non-finite number"
                                              : shadow_wrong(&si->w, &scv, lmm, &snw, &sfp);
    if (wrong) {
        snprintf(err, errlen, "integrator snapshot refused: %s", wrong);
        return -1;
    }
    si->xt_pos = c.xt_pos;
    return 0;
}

int integ_snapshot_check(const integrator *it, const void *buf, size_t len, char *err,
                         size_t errlen)
{
    snap_info si;
    return snap_check(it, buf, len, &si, err, errlen);
}

/* What CVode's first call does before stepping (cvInitialSetup), for a CVODE memory that
 * has not stepped since its restart: the snapshot may continue a run that has. 0 or -1. */
static int first_step_setup(integrator *it)
{
    CVodeMem cv = it->cvode;
    cv->cv_e_data = cv->cv_user_efun ? cv->cv_user_data : (void *)cv;
    if (cv->cv_linit && cv->cv_linit(cv) != 0) {
        snprintf(it->err, sizeof it->err, "integrator snapshot: linear solver setup failed");
        return -1;
    }
    if (cvNlsInit(cv) != 0) {
        snprintf(it->err, sizeof it->err, "integrator snapshot: nonlinear solver setup failed");
        return -1;
    }
    return 0;
}

int integ_snapshot_restore(integrator *it, const void *buf, size_t len)
{
    /* 1. everything read into copies and checked */
    snap_info si;
    if (snap_check(it, buf, len, &si, it->err, sizeof it->err) != 0)
        return -1;
    const size_t n = si.n;
    const int lmm = si.lmm;
    cur c = cur_make(buf, len, 0, SNAP_VERIFY, n);
    /* 2. CVODE's memory made for that dimension and method, set up as a first step would */
    if (n != it->n && integ_set_dimension(it, n) != 0)
        return -1;
    CVodeMem cv = it->cvode;
    int setup = 0;
    if (!it->initialised || it->lmm != lmm || !cv) {
        it->stiff = lmm == CV_BDF;
        memcpy(it->x_t, (const unsigned char *)buf + si.xt_pos, n * sizeof *it->x_t);
        if (integ_start_run(it, si.w.t, it->x_t) != 0)
            return -1;
        cv = it->cvode;
        setup = 1;
    } else {
        setup = cv->cv_nst == 0;
    }
    if (setup && first_step_setup(it) != 0)
        return -1;
    void *nls = nls_content(cv, lmm);
    if (!nls || (lmm == CV_BDF && !cv->cv_lmem)) {
        snprintf(it->err, sizeof it->err, "integrator snapshot: CVODE has not the solvers of "
                 "the snapshot's method");
        return -1;
    }
    /* 3. the structure compared, then the numbers loaded */
    c.pos = 8 * SNAP_HEAD;
    c.mode = SNAP_VERIFY;
    x_body(&c, it, cv, cv->cv_lmem, nls, lmm);
    if (c.bad || c.mismatch) {
        snprintf(it->err, sizeof it->err, "integrator snapshot does not fit CVODE's memory "
                 "(options differ); a restart is needed");
        return -1;
    }
    c.pos = 8 * SNAP_HEAD;
    c.mode = SNAP_LOAD;
    x_body(&c, it, cv, cv->cv_lmem, nls, lmm);
    if (c.bad || c.mismatch) {
        snprintf(it->err, sizeof it->err, "integrator snapshot: load failed; a restart is needed");
        it->initialised = 0;
        return -1;
    }
    it->err[0] = '\0';
    return 0;
}

size_t integ_snapshot_raw_size(const integrator *it)
{
    return it->initialised && it->cvode ? it->raw_len : 0;
}

size_t integ_snapshot_max_bytes(size_t n_max)
{
    return n_max > 0 ? snap_bytes(n_max, CV_BDF) : 0;
}

size_t integ_snapshot_max_vectors(size_t n_max) { return SNAP_MAX_VECTORS(n_max); }

/* The live structure of a span's part, and the raw snapshot's copy of it. */
static unsigned char *part_live(const integrator *it, int part)
{
    CVodeMem cv = it->cvode;
    switch (part) {
    case PART_WRAPPER: return (unsigned char *)(uintptr_t)it;
    case PART_CVODE: return (unsigned char *)cv;
    case PART_LS: return (unsigned char *)cv->cv_lmem;
    default: return it->snap_nls;
    }
}

static unsigned char *part_raw(raw_snap *r, int part)
{
    switch (part) {
    case PART_WRAPPER: return (unsigned char *)&r->w;
    case PART_CVODE: return (unsigned char *)&r->cv;
    case PART_LS: return (unsigned char *)&r->ls;
    default: return (unsigned char *)&r->nls;
    }
}

int integ_snapshot_take(integrator *it, void *raw, size_t len, int again)
{
    if (!it->initialised || !it->cvode || len != it->raw_len || len == 0 || !it->snap_nls)
        return -1;
    CVodeMem cv = it->cvode;
    CVLsMem ls = cv->cv_lmem;
    const size_t n = it->n, vb = 8 * n;
    if (ls && ls->savedJ != it->snap_savedJ) /* the Jacobian's copy, allocated since */
        plan_vectors(it, len - sizeof(raw_snap) - it->snap_span_bytes);
    if ((it->lmm == CV_BDF && !ls) ||
        sizeof(raw_snap) + it->snap_span_bytes + vb * it->snap_nsrc != len)
        return -1;
    raw_snap *r = raw;
    /* taken again from the same CVODE memory: its fixed fields and the pointers are those
       already there, so only the spans of the others are copied (below) */
    if (!(again && it->snap_nspan > 0 && r->magic == SNAP_MAGIC && r->len == len &&
          r->owner == it && r->mem == cv && r->mem_gen == it->mem_gen)) {
        r->magic = 0; /* set when complete */
        r->n = n;
        r->len = len;
        r->lmm = it->lmm;
        r->owner = it;
        r->mem = cv;
        r->mem_gen = it->mem_gen;
        memcpy(&r->w, it, offsetof(integrator, err)); /* the message is not state */
        r->w.err[0] = '\0';
        r->cv = *cv;
        if (it->lmm == CV_BDF) {
            r->ls = *ls;
            r->nls.nw = *(struct _SUNNonlinearSolverContent_Newton *)it->snap_nls;
        } else {
            r->nls.fp = *(struct _SUNNonlinearSolverContent_FixedPoint *)it->snap_nls;
        }
    }
    SUNLinearSolverContent_Dense d = it->lmm == CV_BDF && ls->LS ? ls->LS->content : NULL;
    r->pivot_flag = d ? (long)d->last_flag : 0;
    unsigned char *pk = (unsigned char *)raw + sizeof *r;
    for (size_t k = 0; k < it->snap_nspan; k++) {
        const integ_span *sp = &it->snap_span[k];
        memcpy(pk, part_live(it, sp->part) + sp->off, sp->len);
        pk += sp->len;
    }
    /* the vectors listed by integ_snapshot_measure, n numbers each, but for the dead ones
       (x_vec_dead): the history columns zn[q+1..qmax-1] and, after zn[qmax], the error
       weights and the correction. x_t, zn[0..q] (one run), zn[qmax], the rest's runs. */
    unsigned char *dst = (unsigned char *)raw + sizeof *r + it->snap_span_bytes;
    const size_t q1 = 1 + (size_t)cv->cv_q, qmax = 1 + (size_t)cv->cv_qmax_alloc;
    const integ_vsrc *src = it->snap_src;
    memcpy(dst, src[0].p, vb);
    memcpy(dst + vb, src[1].p, vb * q1);
    memcpy(dst + vb * qmax, src[qmax].p, vb);
    for (size_t k = 0; k < it->snap_nrest; k++) {
        const size_t v = it->snap_rest[k][0];
        if (src[v].p)
            memcpy(dst + vb * v, src[v].p, vb * it->snap_rest[k][1]);
        else /* what the solver does not have (yet): zeros */
            memset(dst + vb * v, 0, vb * it->snap_rest[k][1]);
    }
    r->magic = SNAP_MAGIC;
    return 0;
}

/* The structures of raw snapshot r as its last take left them: its copies of them, with
 * the packed spans laid over (into *m). */
static void raw_structures(const raw_snap *r, raw_snap *m)
{
    *m = *r;
    const unsigned char *p = (const unsigned char *)(r + 1);
    const size_t size[] = {sizeof m->w, sizeof m->cv, sizeof m->ls, sizeof m->nls};
    for (size_t k = 0; k < r->w.snap_nspan && k < INTEG_SNAP_SPANS; k++) {
        const integ_span *sp = &r->w.snap_span[k];
        if (sp->part < sizeof size / sizeof size[0] && (size_t)sp->off + sp->len <= size[sp->part])
            memcpy(part_raw(m, sp->part) + sp->off, p, sp->len);
        p += sp->len;
    }
}

/* Where the vectors' contents of raw snapshot r are. */
static const unsigned char *raw_vectors(const raw_snap *r)
{
    return (const unsigned char *)(r + 1) + r->w.snap_span_bytes;
}

/* The raw snapshot raw of len bytes, if it is one. */
static const raw_snap *raw_of(const void *raw, size_t len)
{
    const raw_snap *r = raw;
    if (!raw || len < sizeof *r || r->magic != SNAP_MAGIC || r->len != len)
        return NULL;
    return r;
}

size_t integ_snapshot_raw_bytes(const void *raw, size_t len)
{
    const raw_snap *r = raw_of(raw, len);
    return r ? snap_bytes(r->n, r->lmm) : 0;
}

int integ_snapshot_raw_serialize(const void *raw, size_t len, void *buf, size_t buflen)
{
    const raw_snap *r = raw_of(raw, len);
    if (!r || buflen != snap_bytes(r->n, r->lmm))
        return -1;
    /* a SAVE pass over the copied structures; the vectors come from the raw data */
    raw_snap m;
    raw_structures(r, &m);
    cur c = cur_make(buf, buflen, 0, SNAP_SAVE, r->n);
    c.raw = (unsigned char *)(uintptr_t)raw_vectors(r);
    c.pivot_flag = r->pivot_flag;
    uint64_t head[SNAP_HEAD] = {SNAP_MAGIC, SNAP_VERSION, r->n, (uint64_t)r->lmm};
    for (int i = 0; i < SNAP_HEAD; i++)
        slot(&c, &head[i]);
    x_body(&c, &m.w, &m.cv, &m.ls, &m.nls, r->lmm);
    return c.bad || c.pos != buflen || sizeof *r + r->w.snap_span_bytes + c.rpos != len ? -1 : 0;
}

/* A raw snapshot taken from this integrator's current CVODE memory, copied back field by
 * field: the numbers a serialize-and-restore would load, without writing and checking the
 * bytes in between (the snapshot is this build's own copy of this memory). 0, or -1 when
 * the memory does not fit it after all (then the full restore decides). */
static int copy_back(integrator *it, const raw_snap *r)
{
    CVodeMem cv = it->cvode;
    void *nls = nls_content(cv, it->lmm);
    CVLsMem ls = cv->cv_lmem;
    if (!nls || (it->lmm == CV_BDF && !ls))
        return -1;
    if (cv->cv_nst == 0 && first_step_setup(it) != 0)
        return -1;
    raw_snap m;
    raw_structures(r, &m);
    cur c = cur_make(NULL, 0, 0, SNAP_COPY, r->n);
    c.raw = (unsigned char *)(uintptr_t)raw_vectors(r);
    c.pivot_flag = r->pivot_flag;
    _Static_assert(PART_NLS + 1 == COPY_SPANS, "one copy span for each part");
    for (int part = PART_WRAPPER; part <= PART_NLS; part++) /* (no LS in an Adams run) */
        c.span[part] = (copy_span){part_live(it, part), part_raw(&m, part)};
    x_body(&c, it, cv, ls, nls, it->lmm);
    return c.bad || c.mismatch || sizeof *r + r->w.snap_span_bytes + c.rpos != r->len ? -1 : 0;
}

int integ_snapshot_restore_raw(integrator *it, const void *raw, size_t len)
{
    const raw_snap *r = raw_of(raw, len);
    if (r && r->owner == it && it->cvode && r->mem == it->cvode && r->mem_gen == it->mem_gen &&
        it->initialised && r->lmm == it->lmm && r->n == it->n && len == it->raw_len &&
        copy_back(it, r) == 0) {
        it->err[0] = '\0';
        return 0;
    }
    const size_t n = integ_snapshot_raw_bytes(raw, len);
    if (n > 0 && n <= it->scratch_len && !it->scratch && !(it->scratch = malloc(it->scratch_len))) {
        snprintf(it->err, sizeof it->err, "integrator snapshot: out of memory");
        return -1;
    }
    if (n == 0 || n > it->scratch_len || !it->scratch ||
        integ_snapshot_raw_serialize(raw, len, it->scratch, n) != 0) {
        snprintf(it->err, sizeof it->err, "not a raw integrator snapshot of this build");
        return -1;
    }
    return integ_snapshot_restore(it, it->scratch, n);
}

#else /* no CVODE internals in this build */

int integ_snapshot_exact(const char **why)
{
    if (why)
        *why = "built without CVODE's private headers (no SUNDIALS source tree): its "
               "structures are unknown here, so an FMU state restarts CVODE";
    return 0;
}

void integ_snapshot_measure(integrator *it, int fresh)
{
    (void)fresh;
    it->snap_len = 0;
    it->raw_len = 0;
}

size_t integ_snapshot_size(const integrator *it)
{
    (void)it;
    return 0;
}

int integ_snapshot_check(const integrator *it, const void *buf, size_t len, char *err,
                         size_t errlen)
{
    (void)it;
    (void)buf;
    (void)len;
    snprintf(err, errlen, "this build takes no integrator snapshots");
    return -1;
}

int integ_snapshot_restore(integrator *it, const void *buf, size_t len)
{
    (void)buf;
    (void)len;
    snprintf(it->err, sizeof it->err, "this build takes no integrator snapshots");
    return -1;
}

size_t integ_snapshot_raw_size(const integrator *it)
{
    (void)it;
    return 0;
}

size_t integ_snapshot_max_bytes(size_t n_max)
{
    (void)n_max;
    return 0;
}

size_t integ_snapshot_max_vectors(size_t n_max)
{
    (void)n_max;
    return 0;
}

int integ_snapshot_take(integrator *it, void *raw, size_t len, int again)
{
    (void)it;
    (void)raw;
    (void)len;
    (void)again;
    return -1;
}

size_t integ_snapshot_history_len(size_t n_max)
{
    (void)n_max;
    return 0;
}

size_t integ_snapshot_raw_bytes(const void *raw, size_t len)
{
    (void)raw;
    (void)len;
    return 0;
}

int integ_snapshot_raw_serialize(const void *raw, size_t len, void *buf, size_t buflen)
{
    (void)raw;
    (void)len;
    (void)buf;
    (void)buflen;
    return -1;
}

int integ_snapshot_restore_raw(integrator *it, const void *raw, size_t len)
{
    (void)raw;
    (void)len;
    snprintf(it->err, sizeof it->err, "this build takes no integrator snapshots");
    return -1;
}

#endif
