/* Own kernels for CVODE's vector, matrix and dense LU operations (see fastops.h). */
#include "fastops.h"

#include <math.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

static void v_linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    const sunindextype n = LEN(x);
    const realtype *xd = DAT(x), *yd = DAT(y);
    realtype *zd = DAT(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = a * xd[i] + b * yd[i];
}

static void v_const(realtype c, N_Vector z)
{
    realtype *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(z); i++)
        zd[i] = c;
}

static void v_prod(N_Vector x, N_Vector y, N_Vector z)
{
    for (sunindextype i = 0; i < LEN(x); i++)
        DAT(z)[i] = DAT(x)[i] * DAT(y)[i];
}

static void v_div(N_Vector x, N_Vector y, N_Vector z)
{
    for (sunindextype i = 0; i < LEN(x); i++)
        DAT(z)[i] = DAT(x)[i] / DAT(y)[i];
}

static void v_scale(realtype c, N_Vector x, N_Vector z)
{
    const sunindextype n = LEN(x);
    const realtype *xd = DAT(x);
    realtype *zd = DAT(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c * xd[i];
}

static void v_abs(N_Vector x, N_Vector z)
{
    for (sunindextype i = 0; i < LEN(x); i++)
        DAT(z)[i] = fabs(DAT(x)[i]);
}

static void v_inv(N_Vector x, N_Vector z)
{
    for (sunindextype i = 0; i < LEN(x); i++)
        DAT(z)[i] = 1.0 / DAT(x)[i];
}

static void v_addconst(N_Vector x, realtype b, N_Vector z)
{
    for (sunindextype i = 0; i < LEN(x); i++)
        DAT(z)[i] = DAT(x)[i] + b;
}

static realtype v_dotprod(N_Vector x, N_Vector y)
{
    realtype s = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++)
        s += DAT(x)[i] * DAT(y)[i];
    return s;
}

static realtype v_maxnorm(N_Vector x)
{
    realtype m = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++)
        m = fmax(m, fabs(DAT(x)[i]));
    return m;
}

static realtype v_wrmsnorm(N_Vector x, N_Vector w)
{
    const sunindextype n = LEN(x);
    const realtype *xd = DAT(x), *wd = DAT(w);
    realtype s = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        const realtype p = xd[i] * wd[i];
        s += p * p;
    }
    return sqrt(s / (realtype)n);
}

static realtype v_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
    const sunindextype n = LEN(x);
    realtype s = 0.0;
    for (sunindextype i = 0; i < n; i++)
        if (DAT(id)[i] > 0.0) {
            const realtype p = DAT(x)[i] * DAT(w)[i];
            s += p * p;
        }
    return sqrt(s / (realtype)n);
}

static realtype v_min(N_Vector x)
{
    realtype m = DAT(x)[0];
    for (sunindextype i = 1; i < LEN(x); i++)
        m = fmin(m, DAT(x)[i]);
    return m;
}

static realtype v_wl2norm(N_Vector x, N_Vector w)
{
    realtype s = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++) {
        const realtype p = DAT(x)[i] * DAT(w)[i];
        s += p * p;
    }
    return sqrt(s);
}

static realtype v_l1norm(N_Vector x)
{
    realtype s = 0.0;
    for (sunindextype i = 0; i < LEN(x); i++)
        s += fabs(DAT(x)[i]);
    return s;
}

static void v_compare(realtype c, N_Vector x, N_Vector z)
{
    for (sunindextype i = 0; i < LEN(x); i++)
        DAT(z)[i] = fabs(DAT(x)[i]) >= c ? 1.0 : 0.0;
}

static booleantype v_invtest(N_Vector x, N_Vector z)
{
    booleantype ok = SUNTRUE;
    for (sunindextype i = 0; i < LEN(x); i++) {
        if (DAT(x)[i] == 0.0)
            ok = SUNFALSE;
        else
            DAT(z)[i] = 1.0 / DAT(x)[i];
    }
    return ok;
}

static int v_linearcombination(int nv, realtype *c, N_Vector *X, N_Vector z)
{
    const sunindextype n = LEN(z);
    realtype *zd = DAT(z);
    /* z may be X[0]: start from c[0] X[0] in place */
    const realtype *x0 = DAT(X[0]);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c[0] * x0[i];
    for (int k = 1; k < nv; k++) {
        const realtype *xk = DAT(X[k]);
        const realtype ck = c[k];
        for (sunindextype i = 0; i < n; i++)
            zd[i] += ck * xk[i];
    }
    return 0;
}

static int v_scaleaddmulti(int nv, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    const sunindextype n = LEN(x);
    const realtype *xd = DAT(x);
    for (int k = 0; k < nv; k++) {
        const realtype *yd = DAT(Y[k]);
        realtype *zd = DAT(Z[k]);
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a[k] * xd[i] + yd[i];
    }
    return 0;
}

static int v_scalevectorarray(int nv, realtype *c, N_Vector *X, N_Vector *Z)
{
    for (int k = 0; k < nv; k++)
        v_scale(c[k], X[k], Z[k]);
    return 0;
}

static int v_linearsumvectorarray(int nv, realtype a, N_Vector *X, realtype b, N_Vector *Y,
                                  N_Vector *Z)
{
    for (int k = 0; k < nv; k++)
        v_linearsum(a, X[k], b, Y[k], Z[k]);
    return 0;
}

void fastops_vector(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = v_linearsum;
    o->nvconst = v_const;
    o->nvprod = v_prod;
    o->nvdiv = v_div;
    o->nvscale = v_scale;
    o->nvabs = v_abs;
    o->nvinv = v_inv;
    o->nvaddconst = v_addconst;
    o->nvdotprod = v_dotprod;
    o->nvmaxnorm = v_maxnorm;
    o->nvwrmsnorm = v_wrmsnorm;
    o->nvwrmsnormmask = v_wrmsnormmask;
    o->nvmin = v_min;
    o->nvwl2norm = v_wl2norm;
    o->nvl1norm = v_l1norm;
    o->nvcompare = v_compare;
    o->nvinvtest = v_invtest;
    o->nvlinearcombination = v_linearcombination;
    o->nvscaleaddmulti = v_scaleaddmulti;
    o->nvscalevectorarray = v_scalevectorarray;
    o->nvlinearsumvectorarray = v_linearsumvectorarray;
}

/* ---- dense matrix ------------------------------------------------------------------------ */
static int m_zero(SUNMatrix A)
{
    realtype *d = SM_DATA_D(A);
    for (sunindextype i = 0; i < SM_LDATA_D(A); i++)
        d[i] = 0.0;
    return 0;
}

static int m_copy(SUNMatrix A, SUNMatrix B)
{
    const realtype *a = SM_DATA_D(A);
    realtype *b = SM_DATA_D(B);
    for (sunindextype i = 0; i < SM_LDATA_D(A); i++)
        b[i] = a[i];
    return 0;
}

static int m_scaleaddi(realtype c, SUNMatrix A)
{
    const sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
    realtype *d = SM_DATA_D(A);
    for (sunindextype i = 0; i < m * n; i++)
        d[i] *= c;
    for (sunindextype j = 0; j < n && j < m; j++)
        d[j * m + j] += 1.0;
    return 0;
}

static SUNMatrix m_clone(SUNMatrix A)
{
    SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
    if (B)
        fastops_matrix(B);
    return B;
}

void fastops_matrix(SUNMatrix A)
{
    A->ops->zero = m_zero;
    A->ops->copy = m_copy;
    A->ops->scaleaddi = m_scaleaddi;
    A->ops->clone = m_clone;
}

/* ---- dense LU: column-major, partial pivoting, pivot row of column k in piv[k] ---------- */
static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
    SUNLinearSolverContent_Dense c = S->content;
    const sunindextype n = SM_COLUMNS_D(A);
    realtype *a = SM_DATA_D(A);
    sunindextype *piv = c->pivots;
    for (sunindextype k = 0; k < n; k++) {
        realtype *ck = a + k * n;
        sunindextype p = k;
        for (sunindextype i = k + 1; i < n; i++)
            if (fabs(ck[i]) > fabs(ck[p]))
                p = i;
        piv[k] = p;
        if (ck[p] == 0.0) {
            c->last_flag = k + 1;
            return SUNLS_LUFACT_FAIL;
        }
        if (p != k)
            for (sunindextype j = 0; j < n; j++) {
                realtype *cj = a + j * n;
                const realtype t = cj[k];
                cj[k] = cj[p];
                cj[p] = t;
            }
        const realtype inv = 1.0 / ck[k];
        for (sunindextype i = k + 1; i < n; i++)
            ck[i] *= inv;
        for (sunindextype j = k + 1; j < n; j++) {
            realtype *cj = a + j * n;
            const realtype akj = cj[k];
            if (akj != 0.0)
                for (sunindextype i = k + 1; i < n; i++)
                    cj[i] -= ck[i] * akj;
        }
    }
    c->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol)
{
    (void)tol;
    SUNLinearSolverContent_Dense c = S->content;
    const sunindextype n = SM_COLUMNS_D(A);
    const realtype *a = SM_DATA_D(A);
    realtype *xd = DAT(x);
    if (x != b)
        for (sunindextype i = 0; i < n; i++)
            xd[i] = DAT(b)[i];
    for (sunindextype k = 0; k < n; k++) {
        const sunindextype p = c->pivots[k];
        if (p != k) {
            const realtype t = xd[k];
            xd[k] = xd[p];
            xd[p] = t;
        }
    }
    for (sunindextype k = 0; k < n; k++) {      /* L y = Pb, unit diagonal */
        const realtype *ck = a + k * n, xk = xd[k];
        for (sunindextype i = k + 1; i < n; i++)
            xd[i] -= ck[i] * xk;
    }
    for (sunindextype k = n - 1; k >= 0; k--) { /* U x = y */
        const realtype *ck = a + k * n;
        xd[k] /= ck[k];
        const realtype xk = xd[k];
        for (sunindextype i = 0; i < k; i++)
            xd[i] -= ck[i] * xk;
    }
    c->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

void fastops_dense_solver(SUNLinearSolver S)
{
    S->ops->setup = ls_setup;
    S->ops->solve = ls_solve;
}
