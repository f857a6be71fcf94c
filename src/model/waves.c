/* Surface waves: seeded sea-state construction, dispersion relation, Airy kinematics and
 * the wave loads (see waves.h for conventions, discretisation and how the sea acts). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "waves.h"

#define SEA_PI 3.14159265358979323846
/* Components whose depth factor is below e^-46 (~1e-20) are skipped: they cannot change a
 * double sum of O(1) terms, and skipping them keeps a deep vehicle cheap. */
#define SEA_DECAY_CUTOFF 46.0
/* Cells of the tabulated cumulative spectrum / spreading function (build time only). */
#define SEA_TABLE_CELLS 2048

/* ---- random numbers ------------------------------------------------------------------ */

uint64_t sea_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

void sea_rng_seed(sea_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++) r->s[i] = sea_splitmix64(&x);
    /* splitmix64 is a bijection of distinct counters, so four zeros cannot occur */
}

static uint64_t rotl64(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t sea_rng_next(sea_rng *r)
{
    uint64_t *s = r->s;
    const uint64_t result = rotl64(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl64(s[3], 45);
    return result;
}

double sea_rng_uniform(sea_rng *r)
{
    return (double)(sea_rng_next(r) >> 11) * 0x1.0p-53;
}

/* Uniform integer in [0, n) by multiply-shift (integer only, so machine independent). */
static uint32_t rng_below(sea_rng *r, uint32_t n)
{
    return (uint32_t)(((sea_rng_next(r) >> 32) * (uint64_t)n) >> 32);
}

/* ---- dispersion relation --------------------------------------------------------------- */

double sea_wavenumber(double omega, double h, double g)
{
    if (!(omega > 0.0) || !(g > 0.0)) return 0.0;
    const double k0 = omega * omega / g;
    if (!(h > 0.0) || isinf(h)) return k0;
    /* nondimensional: x tanh x = y, x = k h, y = k0 h */
    const double y = k0 * h;
    if (y >= 20.0) return k0;  /* x >= y >= 20: tanh(x) == 1 in double, so x = y exactly */
    /* bracket: tanh x <= x gives x >= sqrt(y); tanh x <= 1 gives x >= y;
       tanh x >= x/(1+x) gives x^2 <= y (1 + x) */
    double lo = fmax(y, sqrt(y)), hi = 0.5 * (y + sqrt(y * y + 4.0 * y));
    double x = y / sqrt(tanh(y));  /* Eckart (1952), within ~5 % */
    if (!(x >= lo && x <= hi)) x = 0.5 * (lo + hi);
    for (int it = 0; it < 100; it++) {
        const double th = tanh(x);
        const double f = x * th - y;
        if (f == 0.0) break;
        if (f > 0.0) hi = x; else lo = x;
        const double df = th + x * (1.0 - th * th);
        double xn = x - f / df;
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi); /* Newton left the bracket: bisect */
        const double dx = fabs(xn - x);
        x = xn;
        if (dx <= 4e-16 * x || hi - lo <= 4e-16 * x) break;
    }
    return x / h;
}

/* ---- spectra --------------------------------------------------------------------------- */

/* Unnormalised spectrum shape (PM times the JONSWAP peak factor), m^2 s. */
static double shape(int kind, double Hs, double wp, double gamma, double w)
{
    if (!(w > 0.0)) return 0.0;
    const double r = wp / w, r4 = r * r * r * r;
    double s = 5.0 / 16.0 * Hs * Hs * r4 / w * exp(-1.25 * r4);
    if (kind == SEA_JONSWAP && gamma != 1.0) {
        const double sig = (w <= wp) ? 0.07 : 0.09;
        const double d = (w - wp) / (sig * wp);
        s *= pow(gamma, exp(-0.5 * d * d));
    }
    return s;
}

/* Normalisation a_g so that int_0^inf S = Hs^2/16. S_PM integrates to Hs^2/16 in closed
 * form, so only the (compact) excess of the peak factor is integrated numerically. */
static double jonswap_norm(double Hs, double wp, double gamma)
{
    if (gamma == 1.0 || Hs == 0.0) return 1.0;
    const int n = 20000;                      /* even: Simpson */
    const double a = 0.2 * wp, b = 3.0 * wp;  /* gamma^r - 1 < 1e-25 outside, S_PM ~ 0 below */
    const double dx = (b - a) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
        const double w = a + dx * i;
        const double e = shape(SEA_JONSWAP, Hs, wp, gamma, w) - shape(SEA_PM, Hs, wp, 1.0, w);
        sum += e * ((i == 0 || i == n) ? 1.0 : (i & 1) ? 4.0 : 2.0);
    }
    const double m0 = Hs * Hs / 16.0;
    return m0 / (m0 + sum * dx / 3.0);
}

double sea_spectrum(const veh_sea *s, double omega)
{
    if (!s || s->spec.kind == SEA_REGULAR || s->hs_target == 0.0) return 0.0;
    return s->norm * shape(s->spec.kind, s->hs_target, s->omega_p, s->spec.gamma, omega);
}

/* ---- tabulated inverse CDF of a piecewise-linear density ------------------------------ */

typedef struct {
    double x0, dx;
    double f[SEA_TABLE_CELLS + 1];   /* density at the nodes */
    double c[SEA_TABLE_CELLS + 1];   /* cumulative (trapezoid), c[0] = 0 */
} cdf_table;

static void table_cumulate(cdf_table *t)
{
    t->c[0] = 0.0;
    for (int j = 0; j < SEA_TABLE_CELLS; j++)
        t->c[j + 1] = t->c[j] + 0.5 * t->dx * (t->f[j] + t->f[j + 1]);
}

/* x with cumulative(x) = u * total, exact for the piecewise-linear density. */
static double table_inverse(const cdf_table *t, double u)
{
    const double target = u * t->c[SEA_TABLE_CELLS];
    int lo = 0, hi = SEA_TABLE_CELLS;      /* c[lo] <= target <= c[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (t->c[mid] <= target) lo = mid; else hi = mid;
    }
    /* within the cell: f0 tau + (f1 - f0) tau^2 / 2 = r / dx */
    const double f0 = t->f[lo], f1 = t->f[lo + 1];
    const double r = (target - t->c[lo]) / t->dx;
    const double disc = f0 * f0 + 2.0 * (f1 - f0) * r;
    const double den = f0 + sqrt(disc > 0.0 ? disc : 0.0);
    double tau = (den > 0.0) ? 2.0 * r / den : 0.5;
    if (tau < 0.0) tau = 0.0;
    if (tau > 1.0) tau = 1.0;
    return t->x0 + t->dx * ((double)lo + tau);
}

/* ---- building -------------------------------------------------------------------------- */

void sea_spec_init(sea_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    spec->kind = SEA_JONSWAP;
    spec->Hs = 0.0;
    spec->Tp = 8.0;
    spec->gamma = 3.3;
    spec->direction = 0.0;
    spec->spreading = 0.0;
    spec->ncomponents = 100;
    spec->seed = 1;
    spec->water_depth = 0.0;
    spec->omega_min = spec->omega_max = 0.0;
    spec->g = 9.81;
}

static int fail(veh_sea *s, char *err, size_t n, const char *msg)
{
    if (err && n) snprintf(err, n, "sea_build: %s", msg);
    s->n = 0;
    return -1;
}

/* Per-component constants of component i from A, omega, beta, eps already set. */
static void finish_component(veh_sea *s, int i)
{
    const double k = sea_wavenumber(s->omega[i], s->h, s->g);
    const double cb = cos(s->beta[i]), sb = sin(s->beta[i]);
    s->k[i] = k;
    s->kx[i] = k * cb;
    s->ky[i] = k * sb;
    s->aw[i] = s->A[i] * s->omega[i];
    s->aw2[i] = s->aw[i] * s->omega[i];
    s->awx[i] = s->aw[i] * cb;
    s->awy[i] = s->aw[i] * sb;
    if (s->deep) {
        s->e2h[i] = 0.0;
        s->fd[i] = 1.0;
    } else {
        s->e2h[i] = exp(-2.0 * k * s->h);
        s->fd[i] = -1.0 / expm1(-2.0 * k * s->h); /* 1/(1 - e^-2kh) without cancellation */
    }
}

/* A built sea whose numbers overflowed (a period of 1e-158 s gives k = inf) would give
 * NaN elevations while the decayed kinematics stay finite: refuse it. 0, or -1 through
 * fail(). */
static int check_finite(veh_sea *s, char *err, size_t errlen)
{
    for (int i = 0; i < s->n; i++) {
        const double v[] = {s->A[i], s->omega[i], s->k[i], s->eps[i], s->kx[i], s->ky[i],
                            s->awx[i], s->awy[i], s->aw[i], s->aw2[i], s->e2h[i], s->fd[i]};
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++)
            if (!isfinite(v[j]))
                return fail(s, err, errlen, "Tp and water_depth give a wave component with a "
                            "non-finite wave number (is Tp far too short?)");
    }
    return 0;
}

int sea_build(veh_sea *s, const sea_spec *sp, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->spec = *sp;
    s->h = INFINITY;
    s->deep = 1;
    s->g = sp->g;
    if (!(sp->g > 0.0) || !isfinite(sp->g)) return fail(s, err, errlen, "g must be > 0");
    if (sp->kind != SEA_REGULAR && sp->kind != SEA_JONSWAP && sp->kind != SEA_PM)
        return fail(s, err, errlen, "unknown sea kind");
    /* 100 m: four times the highest Hs ever measured, and far below any overflow */
    if (!(sp->Hs >= 0.0 && sp->Hs <= SEA_HS_MAX))
        return fail(s, err, errlen, "Hs must be in [0, 100] m");
    if (isnan(sp->water_depth)) return fail(s, err, errlen, "water_depth is NaN");
    if (!isfinite(sp->direction)) return fail(s, err, errlen, "direction must be finite");
    if (sp->water_depth > 0.0 && isfinite(sp->water_depth)) {
        s->h = sp->water_depth;
        s->deep = 0;
    }
    s->hs_target = sp->Hs;
    if (sp->Hs == 0.0) return 0;  /* calm: n = 0, every evaluation is exactly zero */

    if (!(sp->Tp > 0.0) || !isfinite(sp->Tp)) return fail(s, err, errlen, "Tp must be > 0");
    const double wp = 2.0 * SEA_PI / sp->Tp;
    s->omega_p = wp;

    if (sp->kind == SEA_REGULAR) {
        s->n = 1;
        s->A[0] = 0.5 * sp->Hs;
        s->omega[0] = wp;
        s->beta[0] = sp->direction;
        s->eps[0] = 0.0;
        finish_component(s, 0);
        s->hs_realised = sp->Hs;  /* the wave height H of the regular wave */
        return check_finite(s, err, errlen);
    }

    if (sp->kind == SEA_JONSWAP && !(sp->gamma >= 1.0 && sp->gamma <= 20.0))
        return fail(s, err, errlen, "gamma must be in [1, 20]");
    if (!(sp->spreading >= 0.0) || !isfinite(sp->spreading))
        return fail(s, err, errlen, "spreading must be >= 0");
    if (sp->ncomponents < 1 || sp->ncomponents > SEA_MAX_COMPONENTS)
        return fail(s, err, errlen, "ncomponents must be in [1, 256] (SEA_MAX_COMPONENTS)");
    double wmin = sp->omega_min, wmax = sp->omega_max;
    if (wmin <= 0.0 && wmax <= 0.0) {
        wmin = 0.5 * wp;
        wmax = 5.0 * wp;
    }
    if (!(wmin > 0.0 && wmax > wmin) || !isfinite(wmax))
        return fail(s, err, errlen, "need 0 < omega_min < omega_max (or both <= 0)");

    const int kind = sp->kind;
    const double gamma = (kind == SEA_JONSWAP) ? sp->gamma : 1.0;
    s->norm = (kind == SEA_JONSWAP) ? jonswap_norm(sp->Hs, wp, gamma) : 1.0;

    /* one table, used first for the frequencies, then for the directions */
    cdf_table tab;   /* ~33 kB of stack, build time only */
    tab.x0 = wmin;
    tab.dx = (wmax - wmin) / SEA_TABLE_CELLS;
    for (int j = 0; j <= SEA_TABLE_CELLS; j++)
        tab.f[j] = s->norm * shape(kind, sp->Hs, wp, gamma, wmin + tab.dx * j);
    table_cumulate(&tab);
    const double m0 = tab.c[SEA_TABLE_CELLS];
    if (!(m0 > 0.0)) return fail(s, err, errlen, "no spectral energy in [omega_min, omega_max]");

    const int n = sp->ncomponents;
    s->n = n;
    const double A = sqrt(2.0 * m0 / n);
    double ud[SEA_MAX_COMPONENTS];
    sea_rng rng;
    sea_rng_seed(&rng, sp->seed);
    for (int i = 0; i < n; i++) {
        const double uf = sea_rng_uniform(&rng);
        s->eps[i] = 2.0 * SEA_PI * sea_rng_uniform(&rng);
        ud[i] = sea_rng_uniform(&rng);
        s->A[i] = A;
        s->omega[i] = table_inverse(&tab, ((double)i + uf) / n);
        s->beta[i] = sp->direction;
    }
    s->hs_realised = 4.0 * sqrt(0.5 * A * A * n);

    if (sp->spreading > 0.0) {
        /* cos^2s(b/2) on (-W, W): W = 10 standard deviations (~sqrt(2/s)) or pi */
        const double ss = sp->spreading;
        const double W = fmin(SEA_PI, 10.0 * sqrt(2.0 / (ss + 1.0)));
        tab.x0 = -W;
        tab.dx = 2.0 * W / SEA_TABLE_CELLS;
        for (int j = 0; j <= SEA_TABLE_CELLS; j++)
            tab.f[j] = pow(fabs(cos(0.5 * (tab.x0 + tab.dx * j))), 2.0 * ss);
        table_cumulate(&tab);
        int perm[SEA_MAX_COMPONENTS];
        for (int i = 0; i < n; i++) perm[i] = i;
        for (int i = n - 1; i > 0; i--) { /* Fisher-Yates */
            const int j = (int)rng_below(&rng, (uint32_t)(i + 1));
            const int tmp = perm[i];
            perm[i] = perm[j];
            perm[j] = tmp;
        }
        for (int i = 0; i < n; i++)
            s->beta[i] = sp->direction + table_inverse(&tab, ((double)perm[i] + ud[i]) / n);
    }
    for (int i = 0; i < n; i++) finish_component(s, i);
    return check_finite(s, err, errlen);
}

int sea_active(const veh_sea *s) { return s != NULL && s->n > 0; }

/* sum A_i k_i: no slope of the surface is steeper, so over a horizontal distance r the
 * elevation changes by at most r times this. */
double sea_slope_bound(const veh_sea *s)
{
    double b = 0.0;
    for (int i = 0; s && i < s->n; i++) b += s->A[i] * s->k[i];
    return b;
}

/* ---- evaluation ------------------------------------------------------------------------ */

/* One pass over the components. The flags are compile-time constants at every call site,
 * so each public function gets its own specialised loop. grad[i][m] = d v_i / d x_m. */
static inline void eval_core(const veh_sea *s, double x, double y, double z, double t,
                             int want_el, int want_kin, int want_grad, double *zeta,
                             double vel[3], double acc[3], double grad[3][3])
{
    double el = 0.0, v0 = 0.0, v1 = 0.0, v2 = 0.0, a0 = 0.0, a1 = 0.0, a2 = 0.0;
    double g[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    const int n = s ? s->n : 0;
    int i = 0;
    if (want_kin && n > 0) {
        const int deep = s->deep;
        double zc = z > 0.0 ? z : 0.0;             /* crest region: the z = 0 value */
        if (!deep && zc > s->h) zc = s->h;          /* below the seabed: the seabed value */
        for (; i < n; i++) {
            const double kz = s->k[i] * zc;
            if (kz > SEA_DECAY_CUTOFF) break;       /* ascending k: the rest is smaller still */
            const double th = s->kx[i] * x + s->ky[i] * y - s->omega[i] * t + s->eps[i];
            const double c = cos(th), sn = sin(th);
            if (want_el) el += s->A[i] * c;
            const double ez = exp(-kz);
            double fh = ez, fv = ez;
            if (!deep) {
                /* cosh(k(h-z))/sinh(kh) = (e^-kz + e^-k(2h-z)) / (1 - e^-2kh), same for sinh */
                const double ep = s->e2h[i] / ez;
                fh = (ez + ep) * s->fd[i];
                fv = (ez - ep) * s->fd[i];
            }
            const double uh = fh * c, wv = fv * sn;
            v0 += s->awx[i] * uh;
            v1 += s->awy[i] * uh;
            v2 -= s->aw[i] * wv;
            const double w = s->omega[i];
            const double ah = fh * sn * w, av = fv * c * w;
            a0 += s->awx[i] * ah;
            a1 += s->awy[i] * ah;
            a2 += s->aw[i] * av;
            if (want_grad) {
                /* d th/dx = kx, d th/dy = ky; d fh/dz = -k fv, d fv/dz = -k fh */
                const double k = s->k[i], kx = s->kx[i], ky = s->ky[i];
                const double hs = -fh * sn, vc = -fv * c * k;  /* d(uh)/dth, d(uh)/dz */
                const double hx = s->awx[i], hy = s->awy[i];
                g[0][0] += hx * hs * kx; g[0][1] += hx * hs * ky; g[0][2] += hx * vc;
                g[1][0] += hy * hs * kx; g[1][1] += hy * hs * ky; g[1][2] += hy * vc;
                const double dc = -s->aw[i] * fv * c;          /* d(v2)/dth */
                g[2][0] += dc * kx; g[2][1] += dc * ky; g[2][2] += s->aw[i] * k * fh * sn;
            }
        }
    }
    if (want_el) /* components past the depth cutoff still lift the surface */
        for (; i < n; i++)
            el += s->A[i] * cos(s->kx[i] * x + s->ky[i] * y - s->omega[i] * t + s->eps[i]);
    if (zeta) *zeta = el;
    if (vel) { vel[0] = v0; vel[1] = v1; vel[2] = v2; }
    if (acc) { acc[0] = a0; acc[1] = a1; acc[2] = a2; }
    if (grad) memcpy(grad, g, sizeof g);
}

double sea_elevation(const veh_sea *s, double x, double y, double t)
{
    double el;
    eval_core(s, x, y, 0.0, t, 1, 0, 0, &el, NULL, NULL, NULL);
    return el;
}

void sea_kinematics(const veh_sea *s, double x, double y, double z, double t,
                    double vel_ned[3], double acc_ned[3])
{
    eval_core(s, x, y, z, t, 0, 1, 0, NULL, vel_ned, acc_ned, NULL);
}

void sea_eval(const veh_sea *s, double x, double y, double z, double t, double *zeta,
              double vel_ned[3], double acc_ned[3])
{
    eval_core(s, x, y, z, t, 1, 1, 0, zeta, vel_ned, acc_ned, NULL);
}

void sea_eval_grad(const veh_sea *s, double x, double y, double z, double t, double *zeta,
                   double vel_ned[3], double acc_ned[3], double grad[3][3])
{
    eval_core(s, x, y, z, t, 1, 1, 1, zeta, vel_ned, acc_ned, grad);
}

/* ---- loads ----------------------------------------------------------------------------- */

static void rot_t(const double R[3][3], const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
}

void waves_point_eval(const veh_sea *s, const double R[3][3], const double pos[3],
                      const double rB[3], double t, waves_point *w)
{
    memset(w, 0, sizeof *w);
    for (int i = 0; i < 3; i++)
        w->p_ned[i] = pos[i] + R[i][0] * rB[0] + R[i][1] * rB[1] + R[i][2] * rB[2];
    if (!sea_active(s)) return; /* exact +0.0 everywhere */
    double J[3][3];
    sea_eval_grad(s, w->p_ned[0], w->p_ned[1], w->p_ned[2], t, &w->zeta, w->v_ned, w->a_ned, J);
    for (int i = 0; i < 3; i++)
        w->am_ned[i] = w->a_ned[i] + J[i][0] * w->v_ned[0] + J[i][1] * w->v_ned[1] +
                       J[i][2] * w->v_ned[2];
    rot_t(R, w->v_ned, w->v_b);
    rot_t(R, w->a_ned, w->a_b);
    rot_t(R, w->am_ned, w->am_b);
}

void waves_loads(const vehicle_params *p, const veh_sea *s, const double R[3][3],
                 const double pos[3], double t, double rho, double vol, int accel,
                 waves_point *w)
{
    waves_point_eval(s, R, pos, p->rB, t, w);
    if (!sea_active(s)) return;
    const double rv = rho * vol, *rB = p->rB;
    const double *a = (accel == WAVES_ACC_MATERIAL) ? w->am_b : w->a_b;
    double *f = w->tau_fk;
    f[0] = rv * a[0];
    f[1] = rv * a[1];
    f[2] = rv * a[2];
    f[3] = rB[1] * f[2] - rB[2] * f[1];
    f[4] = rB[2] * f[0] - rB[0] * f[2];
    f[5] = rB[0] * f[1] - rB[1] * f[0];
    for (int i = 0; i < 6; i++)
        w->tau_ma[i] = p->MA[i][0] * a[0] + p->MA[i][1] * a[1] + p->MA[i][2] * a[2];
}

void waves_stations(const veh_sea *s, const double R[3][3], const double pos[3],
                    const double r0[3], double t, int n, const double xs[],
                    double v_b[][3], double a_b[][3])
{
    for (int k = 0; k < n; k++) {
        const double rb[3] = {r0[0] + xs[k], r0[1], r0[2]};
        double p[3], v[3], a[3];
        for (int i = 0; i < 3; i++)
            p[i] = pos[i] + R[i][0] * rb[0] + R[i][1] * rb[1] + R[i][2] * rb[2];
        sea_kinematics(s, p[0], p[1], p[2], t, v, a);
        rot_t(R, v, v_b[k]);
        rot_t(R, a, a_b[k]);
    }
}

void waves_strip_fk(int n, const double xs[], const double r0[3], const double wS[],
                    const double a_b[][3], double rho, double vol, double tau[6])
{
    double wsum = 0.0;
    for (int k = 0; k < n; k++) wsum += wS[k];
    if (!(wsum > 0.0)) return;
    const double scale = rho * vol / wsum;
    double F[3] = {0.0, 0.0, 0.0}, M[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < n; k++) {
        const double c = scale * wS[k];
        const double f[3] = {c * a_b[k][0], c * a_b[k][1], c * a_b[k][2]};
        const double r[3] = {r0[0] + xs[k], r0[1], r0[2]};
        F[0] += f[0]; F[1] += f[1]; F[2] += f[2];
        M[0] += r[1] * f[2] - r[2] * f[1];
        M[1] += r[2] * f[0] - r[0] * f[2];
        M[2] += r[0] * f[1] - r[1] * f[0];
    }
    for (int i = 0; i < 3; i++) {
        tau[i] += F[i];
        tau[3 + i] += M[i];
    }
}
