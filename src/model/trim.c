/* Trim: the steady, level, straight run at a requested speed in still water.
 *
 * Unknowns z = [n, theta, phi, delta_pitch, delta_r, chi]: propeller speed, pitch, roll,
 * the pitch-control fin channel (stern plane, or the bow plane when there is no stern
 * plane), the rudder, and chi, the course of the path relative to the heading (psi = 0),
 * i.e. minus the sideslip. The body velocity is R(phi, theta, 0)^T (U cos chi, U sin chi, 0),
 * so the path stays horizontal; with phi = chi = 0 this is u = U cos(theta),
 * w = U sin(theta). Residual: the six body accelerations nu_dot of vehicle_forces_eval with
 * all enabled families, p = q = r = 0. Six equations, six unknowns when every unknown has
 * authority; an unknown without authority (no propeller, absent fin channel, or a zero
 * Jacobian column at the current point) is held fixed for that step, so the step is a
 * least-squares one. Steps: Levenberg-Marquardt on the finite-difference (central)
 * Jacobian, solved by Householder QR, starting from pure Gauss-Newton.
 * The start for n is the root of (1-t) T(n, (1-w) U) = -X(n = 0), the straight-run surge
 * balance, so a neutral vehicle is already trimmed after the first evaluation. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "forces.h"
#include "trim.h"

enum { Z_N, Z_THETA, Z_PHI, Z_DP, Z_DR, Z_CHI, NZ };

#define TRIM_MAX_ITER 60
#define TRIM_TOL 1e-8

typedef struct {
    const vehicle_params *p;
    vehicle_inputs in;
    double speed;
    int pitch_ch;        /* FIN_STERN, FIN_BOW or -1 */
} trim_problem;

/* The trim is the submerged run: the origin at the depth of the bounding sphere of hull,
 * fins and propeller (0 without a hull profile, where nothing emerges). */
double vehicle_trim_depth(const vehicle_params *p)
{
    if (p->hull.n == 0) return 0.0;
    return p->hull.r_bound + sqrt(p->rB[0] * p->rB[0] + p->rB[1] * p->rB[1] + p->rB[2] * p->rB[2]);
}

/* Builds the state and inputs of unknowns z. */
static void trim_state(trim_problem *tp, const double z[NZ], double x[VEH_NSTATE])
{
    double q[4], R[3][3], nu[6] = { 0.0 };
    kin_euler_to_quat(z[Z_PHI], z[Z_THETA], 0.0, q);
    kin_rotation(q, R);
    const double vn[3] = { tp->speed * cos(z[Z_CHI]), tp->speed * sin(z[Z_CHI]), 0.0 };
    for (int i = 0; i < 3; i++) nu[i] = R[0][i] * vn[0] + R[1][i] * vn[1] + R[2][i] * vn[2];
    const double pos[3] = { 0.0, 0.0, vehicle_trim_depth(tp->p) };
    vehicle_state_from_euler(x, pos, z[Z_PHI], z[Z_THETA], 0.0, nu);
    for (int ch = 0; ch < FIN_NCHAN; ch++) tp->in.delta_cmd[ch] = 0.0;
    tp->in.delta_cmd[FIN_RUDDER] = z[Z_DR];
    if (tp->pitch_ch >= 0) tp->in.delta_cmd[tp->pitch_ch] = z[Z_DP];
    for (int ch = 0; ch < FIN_NCHAN; ch++) x[S_DR + ch] = tp->in.delta_cmd[ch];
    tp->in.n = z[Z_N];
}

/* Residual: body accelerations at z. */
static void trim_residual(trim_problem *tp, const double z[NZ], double res[6])
{
    double x[VEH_NSTATE];
    vehicle_forces out;
    trim_state(tp, z, x);
    vehicle_forces_eval(tp->p, x, &tp->in, &out);
    for (int i = 0; i < 6; i++) res[i] = out.nu_dot[i];
}

static double max_abs(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
    return m;
}

static double sum_sq(const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) s += v[i] * v[i];
    return s;
}

/* min |A x - b| for A m x k (m >= k, row stride NZ), by Householder QR; -1 if rank deficient. */
static int lsq_solve(double A[2 * NZ][NZ], double b[2 * NZ], int m, int k, double x[NZ])
{
    for (int j = 0; j < k; j++) {
        double nrm = 0.0;
        for (int i = j; i < m; i++) nrm += A[i][j] * A[i][j];
        nrm = sqrt(nrm);
        if (!(nrm > 0.0)) return -1;
        const double alpha = A[j][j] > 0.0 ? -nrm : nrm;
        double v[2 * NZ];
        for (int i = j; i < m; i++) v[i] = A[i][j];
        v[j] -= alpha;
        const double vv = sum_sq(v + j, m - j);
        if (vv > 0.0) {
            for (int c = j; c < k; c++) {
                double s = 0.0;
                for (int i = j; i < m; i++) s += v[i] * A[i][c];
                s = 2.0 * s / vv;
                for (int i = j; i < m; i++) A[i][c] -= s * v[i];
            }
            double s = 0.0;
            for (int i = j; i < m; i++) s += v[i] * b[i];
            s = 2.0 * s / vv;
            for (int i = j; i < m; i++) b[i] -= s * v[i];
        }
    }
    double rmax = 0.0;
    for (int j = 0; j < k; j++) rmax = fmax(rmax, fabs(A[j][j]));
    for (int j = k - 1; j >= 0; j--) {
        if (!(fabs(A[j][j]) > 1e-13 * rmax)) return -1;
        double s = b[j];
        for (int c = j + 1; c < k; c++) s -= A[j][c] * x[c];
        x[j] = s / A[j][j];
    }
    return 0;
}

/* Start value of n: the surge balance at zero attitude and fins with the other forces
 * evaluated at n = 0 (exact when nothing else depends on n). */
static double trim_start_n(trim_problem *tp)
{
    const vehicle_params *p = tp->p;
    if (!p->has_propeller) return 0.0;
    double z[NZ] = { 0.0 }, x[VEH_NSTATE];
    vehicle_forces out;
    trim_state(tp, z, x);
    vehicle_forces_eval(p, x, &tp->in, &out);
    const double tded = 1.0 - p->prop.thrust_deduction;
    if (tded == 0.0) return 0.0;
    const double treq = -out.total[0] / tded;
    const double s = treq < 0.0 ? -1.0 : 1.0;
    /* s T_nn m^2 + T_nU U_A m - treq = 0 for m = |n| >= 0, n = s m */
    const double a = s * p->prop.T_nn, b = p->prop.T_nU * (1.0 - p->prop.wake) * tp->speed;
    const double c = -treq;
    double m = 0.0;
    if (fabs(a) > 0.0) {
        const double disc = b * b - 4.0 * a * c;
        if (disc >= 0.0) {
            const double sq = sqrt(disc);
            const double r1 = (-b + sq) / (2.0 * a), r2 = (-b - sq) / (2.0 * a);
            m = r1 >= 0.0 && (r2 < 0.0 || r1 <= r2) ? r1 : (r2 >= 0.0 ? r2 : 0.0);
        }
    } else if (b != 0.0) {
        m = fmax(-c / b, 0.0);
    }
    double n = s * m;
    if (p->prop.n_max > 0.0) n = fmax(-p->prop.n_max, fmin(p->prop.n_max, n));
    return n;
}

/* Finds the steady level straight run at `speed`; see the file comment for the method. */
int vehicle_trim(const vehicle_params *p, double speed, const vehicle_inputs *in,
                 veh_trim *out, char *err, size_t errlen)
{
    if (!p || !out) {
        snprintf(err, errlen, "trim: NULL argument");
        return -1;
    }
    if (!p->prepared) {
        snprintf(err, errlen, "trim: vehicle parameters not prepared");
        return -1;
    }
    if (!isfinite(speed)) {
        snprintf(err, errlen, "trim: speed is not finite");
        return -1;
    }
    trim_problem tp;
    memset(&tp, 0, sizeof tp);
    tp.p = p;
    if (in) tp.in = *in;
    for (int i = 0; i < 3; i++) tp.in.current_ned[i] = 0.0;
    tp.speed = speed;
    tp.pitch_ch = p->fin_channel_present[FIN_STERN] ? FIN_STERN
                : (p->fin_channel_present[FIN_BOW] ? FIN_BOW : -1);

    int can[NZ];
    can[Z_N] = p->has_propeller;
    can[Z_THETA] = can[Z_PHI] = can[Z_CHI] = 1;
    can[Z_DP] = tp.pitch_ch >= 0;
    can[Z_DR] = p->fin_channel_present[FIN_RUDDER];

    double z[NZ] = { 0.0 }, r[6];
    z[Z_N] = trim_start_n(&tp);
    trim_residual(&tp, z, r);
    double f = sum_sq(r, 6);
    double lambda = 0.0;
    int it = 0;
    for (; it < TRIM_MAX_ITER && max_abs(r, 6) > 1e-14; it++) {
        /* central-difference Jacobian of the candidate unknowns */
        double J[6][NZ], cn[NZ];
        int act[NZ], k = 0;
        double cmax = 0.0;
        for (int j = 0; j < NZ; j++) {
            cn[j] = 0.0;
            if (!can[j]) continue;
            const double h = (j == Z_N) ? 1e-6 * fmax(1.0, fabs(z[j])) : 1e-6;
            double zp[NZ], zm[NZ], rp[6], rm[6];
            memcpy(zp, z, sizeof zp);
            memcpy(zm, z, sizeof zm);
            zp[j] += h;
            zm[j] -= h;
            trim_residual(&tp, zp, rp);
            trim_residual(&tp, zm, rm);
            for (int i = 0; i < 6; i++) J[i][j] = (rp[i] - rm[i]) / (2.0 * h);
            for (int i = 0; i < 6; i++) cn[j] += J[i][j] * J[i][j];
            cn[j] = sqrt(cn[j]);
            cmax = fmax(cmax, cn[j]);
        }
        for (int j = 0; j < NZ; j++)
            if (can[j] && cn[j] > 1e-10 * cmax && cn[j] > 0.0) act[k++] = j;
        if (k == 0) break;
        /* LM steps with growing damping until the residual drops */
        int accepted = 0;
        for (int tries = 0; tries < 20 && !accepted; tries++) {
            double A[2 * NZ][NZ], b[2 * NZ], dz[NZ];
            int m = 6;
            for (int i = 0; i < 6; i++) {
                for (int c = 0; c < k; c++) A[i][c] = J[i][act[c]];
                b[i] = -r[i];
            }
            if (lambda > 0.0) {
                for (int c = 0; c < k; c++) {
                    for (int c2 = 0; c2 < k; c2++) A[6 + c][c2] = 0.0;
                    A[6 + c][c] = sqrt(lambda) * cn[act[c]];
                    b[6 + c] = 0.0;
                }
                m = 6 + k;
            }
            if (m < k || lsq_solve(A, b, m, k, dz) != 0) {
                lambda = lambda > 0.0 ? lambda * 10.0 : 1e-6;
                continue;
            }
            double zn[NZ], rn[6];
            memcpy(zn, z, sizeof zn);
            for (int c = 0; c < k; c++) zn[act[c]] += dz[c];
            if (p->prop.n_max > 0.0)
                zn[Z_N] = fmax(-p->prop.n_max, fmin(p->prop.n_max, zn[Z_N]));
            trim_residual(&tp, zn, rn);
            const double fn = sum_sq(rn, 6);
            if (isfinite(fn) && fn < f) {
                memcpy(z, zn, sizeof z);
                memcpy(r, rn, sizeof r);
                f = fn;
                lambda = lambda > 1e-6 ? lambda / 10.0 : 0.0;
                accepted = 1;
            } else {
                lambda = lambda > 0.0 ? lambda * 10.0 : 1e-6;
            }
        }
        if (!accepted) break;  /* no descent left: at a (local) minimum or at round-off */
    }

    memset(out, 0, sizeof *out);
    out->speed = speed;
    out->n = z[Z_N];
    out->phi = z[Z_PHI];
    out->theta = z[Z_THETA];
    trim_state(&tp, z, out->x);
    for (int ch = 0; ch < FIN_NCHAN; ch++) out->delta[ch] = tp.in.delta_cmd[ch];
    out->residual = max_abs(r, 6);
    out->iterations = it;
    if (!(out->residual <= TRIM_TOL)) {
        snprintf(err, errlen, "trim: no steady state at %g m/s: max |acceleration| %.3g after "
                 "%d iterations (n = %g rev/s, theta = %g rad, phi = %g rad)%s", speed,
                 out->residual, it, z[Z_N], z[Z_THETA], z[Z_PHI],
                 (p->has_propeller && p->prop.n_max > 0.0 && fabs(z[Z_N]) >= p->prop.n_max)
                     ? "; the propeller is at n_max" : "");
        return -1;
    }
    return 0;
}
