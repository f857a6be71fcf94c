/* Cross-flow drag of the main hull, seed eq. (16) and the NPS two-coefficient form
 * (36a) (docs/model.md, "Cross-flow drag"), by Gauss-Legendre quadrature over the hull length.
 *
 * Station x (body axes) moves through the water with (u, v + x r, w - x q). The strip drag
 * dF = (0, dY, dZ) acts at (x, 0, 0), so its moment is r x dF = (0, -x dZ, x dY):
 *   M = -int x dZ,  N = +int x dY.
 * With dY = -rho/2 Cd h (v+xr) U_cf dx this gives N = -rho/2 Cd int x h (v+xr) U_cf dx and
 * M = +rho/2 Cd int x b (w-xq) U_cf dx, which are the signs of (16).
 *
 * The quadrature is prepared once (nodes x_k, w_k h(x_k), w_k b(x_k)); the RHS is one loop.
 * With along-hull waves (WAVES_ALONG_HULL) the strip's water-relative velocity also holds the
 * variation of the wave velocity along the hull (station_crossflow); the section-area weights
 * w_k pi h b / 4 are prepared here for the wave module's Froude-Krylov strip integral.
 * The integrand has a kink where U_cf = 0 (x = -v/r in pure yaw-sway), so the rule is
 * spectrally accurate only when the cross-flow does not vanish on the hull. */
#include <math.h>
#include <stdio.h>
#include "forces.h"

#define PI 3.14159265358979323846

/* P_n(x) and P_n'(x) by the three-term recurrence (|x| < 1). */
static void legendre(int n, double x, double *pn, double *dpn)
{
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; k++) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    *pn = p1;
    *dpn = n * (x * p1 - p0) / (x * x - 1.0);
}

/* Gauss-Legendre nodes/weights of order n on [-1, 1], by Newton on P_n (n <= VEH_HULL_SECTIONS). */
static void gauss_legendre(int n, double *xn, double *wn)
{
    for (int i = 0; i < n; i++) {
        double x = cos(PI * (i + 0.75) / (n + 0.5)); /* start near the i-th root from +1 */
        double pn, dpn;
        for (int it = 0; it < 100; it++) {
            legendre(n, x, &pn, &dpn);
            double dx = pn / dpn;
            x -= dx;
            if (fabs(dx) < 1e-15) break;
        }
        legendre(n, x, &pn, &dpn);
        xn[i] = x;
        wn[i] = 2.0 / ((1.0 - x * x) * dpn * dpn);
    }
}

/* Linear interpolation of a station table, held constant outside (never used outside). */
static double table_interp(int n, const double *xs, const double *ys, double x)
{
    if (x <= xs[0]) return ys[0];
    if (x >= xs[n - 1]) return ys[n - 1];
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (xs[mid] <= x) lo = mid; else hi = mid;
    }
    double s = (x - xs[lo]) / (xs[hi] - xs[lo]);
    return ys[lo] + s * (ys[hi] - ys[lo]);
}

/* Myring radius at nose coordinate xi (0 at the nose tip, growing aft). */
static double myring_radius(const veh_crossflow *cf, double xi)
{
    const double a = cf->my_a, ao = cf->my_a_offset, d = cf->my_d;
    const double lf = cf->my_a + cf->my_b - ao;
    if (xi < a - ao) {
        double s = (xi + ao - a) / a;
        double base = 1.0 - s * s;
        if (base < 0.0) base = 0.0;
        return 0.5 * d * pow(base, 1.0 / cf->my_n);
    }
    if (xi <= lf) return 0.5 * d;
    const double c = cf->my_c, tt = tan(cf->my_theta), e = xi - lf;
    double r = 0.5 * d - (1.5 * d / (c * c) - tt / c) * e * e + (d / (c * c * c) - tt / (c * c)) * e * e * e;
    return r > 0.0 ? r : 0.0;
}

/* Appends an m-point Gauss rule on [x0, x1] to the node arrays starting at k. */
static int append_rule(double *gx, double *gw, int k, int m, double x0, double x1)
{
    double t[VEH_HULL_SECTIONS], w[VEH_HULL_SECTIONS];
    gauss_legendre(m, t, w);
    double half = 0.5 * (x1 - x0), mid = 0.5 * (x1 + x0);
    for (int i = 0; i < m; i++) {
        gx[k + i] = mid + half * t[i];
        gw[k + i] = half * w[i];
    }
    return k + m;
}

/* Validates the hull description and fills gx, gwh, gwb, gws (crossflow_sections' rule).
 * ngauss == 0 selects VEH_MAX_GAUSS. */
int crossflow_prepare(veh_crossflow *cf, char *err, size_t errlen)
{
    if (cf->kind == CF_NONE) return 0;
    if (cf->kind != CF_TABLE && cf->kind != CF_MYRING) {
        snprintf(err, errlen, "crossflow: unknown hull kind %d", cf->kind);
        return -1;
    }
    if (cf->law != CF_SINGLE_CD && cf->law != CF_TWO_CD) {
        snprintf(err, errlen, "crossflow: unknown drag law %d", cf->law);
        return -1;
    }
    if (cf->ngauss == 0) cf->ngauss = VEH_MAX_GAUSS;
    if (cf->ngauss < 1 || cf->ngauss > VEH_MAX_GAUSS) {
        snprintf(err, errlen, "crossflow: ngauss %d outside 1..%d", cf->ngauss, VEH_MAX_GAUSS);
        return -1;
    }
    const double cds[3] = { cf->cd, cf->cdy, cf->cdz };
    for (int i = 0; i < 3; i++)
        if (!isfinite(cds[i]) || cds[i] < 0.0) {
            snprintf(err, errlen, "crossflow: drag coefficients must be finite and >= 0");
            return -1;
        }
    if (cf->kind == CF_TABLE) {
        const int n = cf->nstations;
        if (n < 2 || n > VEH_MAX_STATIONS) {
            snprintf(err, errlen, "crossflow: %d stations (need 2..%d)", n, VEH_MAX_STATIONS);
            return -1;
        }
        for (int i = 0; i < n; i++) {
            if (!isfinite(cf->st_x[i]) || !isfinite(cf->st_h[i]) || !isfinite(cf->st_b[i]) ||
                cf->st_h[i] < 0.0 || cf->st_b[i] < 0.0) {
                snprintf(err, errlen, "crossflow: station %d has a bad x, h or b", i + 1);
                return -1;
            }
            if (i > 0 && !(cf->st_x[i] > cf->st_x[i - 1])) {
                snprintf(err, errlen, "crossflow: station x must be strictly ascending (station %d)", i + 1);
                return -1;
            }
        }
    } else {
        const double a = cf->my_a, ao = cf->my_a_offset, b = cf->my_b, c = cf->my_c,
                     co = cf->my_c_offset;
        const double vals[9] = { a, ao, b, c, co, cf->my_n, cf->my_theta, cf->my_d, cf->x_nose };
        for (int i = 0; i < 9; i++)
            if (!isfinite(vals[i])) {
                snprintf(err, errlen, "crossflow: Myring parameters must be finite");
                return -1;
            }
        if (!(a > 0.0) || ao < 0.0 || ao >= a || b < 0.0 || !(c > 0.0) || co < 0.0 || co >= c ||
            !(cf->my_n > 0.0) || !(cf->my_d > 0.0) || cf->my_theta < 0.0 || cf->my_theta >= 1.5707963) {
            snprintf(err, errlen, "crossflow: Myring parameters out of range (need a, c, d, n > 0, "
                     "0 <= offsets < lengths, b >= 0, 0 <= theta < pi/2)");
            return -1;
        }
    }
    double gw[VEH_MAX_GAUSS], h[VEH_MAX_GAUSS], b[VEH_MAX_GAUSS];
    const int k = crossflow_sections(cf, cf->ngauss, cf->gx, gw, h, b);
    if (k < 0) {
        snprintf(err, errlen, "crossflow: cannot split %d Gauss points over the hull", cf->ngauss);
        return -1;
    }
    for (int i = 0; i < k; i++) {
        cf->gwh[i] = gw[i] * h[i];
        cf->gwb[i] = gw[i] * b[i];
        /* the same products as before the rule was shared (results bit-identical) */
        cf->gws[i] = cf->kind == CF_TABLE ? 0.25 * PI * cf->gwh[i] * b[i]
                                          : 0.25 * PI * h[i] * h[i] * gw[i];
    }
    return 0;
}

/* Quadrature of a validated hull: ng nodes (body x), weights and section height h and
 * breadth b at each node; returns the node count or -1. CF_MYRING splits the points over
 * nose, midbody and tail (each smooth) in proportion to their lengths, the nose counted
 * twice; CF_TABLE uses one rule from st_x[0] to st_x[n-1]. ng <= VEH_HULL_SECTIONS. */
int crossflow_sections(const veh_crossflow *cf, int ng, double x[], double w[], double h[],
                       double b[])
{
    if (ng < 1 || ng > VEH_HULL_SECTIONS) return -1;
    if (cf->kind == CF_TABLE) {
        const int n = cf->nstations;
        append_rule(x, w, 0, ng, cf->st_x[0], cf->st_x[n - 1]);
        for (int k = 0; k < ng; k++) {
            h[k] = table_interp(n, cf->st_x, cf->st_h, x[k]);
            b[k] = table_interp(n, cf->st_x, cf->st_b, x[k]);
        }
        return ng;
    }
    const double len[3] = { cf->my_a - cf->my_a_offset, cf->my_b, cf->my_c - cf->my_c_offset };
    /* the nose counts double: its radius has a square-root-like rise near the tip
       (with 32 points the nose gets 7 and its area error is ~1e-7) */
    const double weight[3] = { 2.0 * len[0], len[1], len[2] };
    const double total = len[0] + len[1] + len[2];
    const double wtotal = weight[0] + weight[1] + weight[2];
    int m[3] = { 0, 0, 0 }, nsec = 0;
    for (int s = 0; s < 3; s++) nsec += len[s] > 0.0;
    if (ng < nsec) {
        m[0] = ng; /* too few points to split: one rule over the whole hull */
    } else {
        int used = 0, big = 0;
        for (int s = 0; s < 3; s++) {
            if (len[s] <= 0.0) continue;
            m[s] = (int)floor(ng * weight[s] / wtotal + 0.5);
            if (m[s] < 1) m[s] = 1;
            used += m[s];
            if (m[s] > m[big]) big = s;
        }
        m[big] += ng - used; /* rounding remainder goes to the largest section */
        if (m[big] < 1) return -1;
    }
    int k = 0;
    if (m[1] == 0 && m[2] == 0) {
        k = append_rule(x, w, 0, ng, 0.0, total);
    } else {
        double xi0 = 0.0;
        for (int s = 0; s < 3; s++) {
            if (m[s] > 0) k = append_rule(x, w, k, m[s], xi0, xi0 + len[s]);
            xi0 += len[s];
        }
    }
    for (int i = 0; i < k; i++) {
        const double xi = x[i];
        h[i] = b[i] = 2.0 * myring_radius(cf, xi);
        x[i] = cf->x_nose - xi;  /* body x: the hull runs aft (-x) from the nose */
    }
    return k;
}

/* Water-relative cross-flow (vy, vz) of node k at body x. nu_r holds the wave velocity at
 * the CB; along the hull only its variation from that value is added. */
static inline void station_crossflow(const veh_ctx *c, int k, double x, double *vy, double *vz)
{
    *vy = c->nu_r[1] + x * c->nu_r[5];
    *vz = c->nu_r[2] - x * c->nu_r[4];
    if (c->wave_nst > 0) {
        *vy -= c->vw_st[k][1] - c->vw_b[1];
        *vz -= c->vw_st[k][2] - c->vw_b[2];
    }
}

/* Adds the cross-flow drag of eq. (16) / (36a) using the water-relative v, w, q, r. */
void crossflow_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const veh_crossflow *cf = &p->crossflow;
    if (cf->kind == CF_NONE) return;
    double sy = 0.0, sz = 0.0, sm = 0.0, sn = 0.0; /* int dY, int dZ, int x dZ, int x dY (unscaled) */
    if (cf->law == CF_TWO_CD) {
        for (int k = 0; k < cf->ngauss; k++) {
            const double x = cf->gx[k];
            double vy, vz;
            station_crossflow(c, k, x, &vy, &vz);
            const double U = sqrt(vy * vy + vz * vz);
            if (U == 0.0) continue;  /* no cross-flow, no drag (integrand -> 0 continuously) */
            const double s = (cf->cdy * cf->gwh[k] * vy * vy + cf->cdz * cf->gwb[k] * vz * vz) / U;
            sy += s * vy;
            sz += s * vz;
            sn += x * s * vy;
            sm += x * s * vz;
        }
    } else {
        for (int k = 0; k < cf->ngauss; k++) {
            const double x = cf->gx[k];
            double vy, vz;
            station_crossflow(c, k, x, &vy, &vz);
            const double U = sqrt(vy * vy + vz * vz);
            const double fy = cf->gwh[k] * vy * U, fz = cf->gwb[k] * vz * U;
            sy += fy;
            sz += fz;
            sn += x * fy;
            sm += x * fz;
        }
        sy *= cf->cd; sz *= cf->cd; sn *= cf->cd; sm *= cf->cd;
    }
    const double k = -0.5 * c->rho;   /* dF = k * integrand */
    tau[1] += k * sy;                 /* Y */
    tau[2] += k * sz;                 /* Z */
    tau[4] += -k * sm;                /* M = -int x dZ */
    tau[5] += k * sn;                 /* N = +int x dY */
}
