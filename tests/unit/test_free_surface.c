/* The vehicle at the free surface (REMUS 100, Myring hull), against physics computed here
 * independently of the model's strip code:
 *  - the wet area and moment of a circle cut by a waterline against numerical integration;
 *  - the floating equilibrium (draft and trim) from this file's own integration of the
 *    Myring hull (composite Simpson, asin form of the circular segment, nested bisection);
 *  - the heave and pitch natural periods at the surface against the linearised estimate
 *    (stiffness by differences of this file's hydrostatics, rigid-body + added mass);
 *  - released at depth: rises and settles at that equilibrium, its energy never grows, and
 *    without damping the energy is conserved;
 *  - in long regular waves the heave follows the elevation (response amplitude -> 1);
 *  - fully submerged, every force is bit-identical to the model without a free surface.
 * The set's hull encloses another volume than its B/(rho g); as the model does (and says),
 * the sections are scaled to the set's volume and shifted onto its centre of buoyancy. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/coeffset.h"
#include "model/waves.h"

static const double PI = 3.14159265358979323846;

/* ---- the hull as this test integrates it -------------------------------------------- */

typedef struct {
    const vehicle_params *p;
    double L;          /* hull length, nose tip to tail end */
    double scale;      /* set volume / hull volume */
    double shift;      /* body x = x_nose - xi + shift */
    double W, rhog;
} hull;

/* Myring radius at distance xi aft of the nose tip (Prestero 2001 eqs. 2.1, 2.2), written
 * with normalised coordinates. */
static double radius(const veh_crossflow *cf, double xi)
{
    const double R0 = 0.5 * cf->my_d;
    const double nose = cf->my_a - cf->my_a_offset, lf = nose + cf->my_b;
    if (xi < nose) {
        const double u = (cf->my_a - cf->my_a_offset - xi) / cf->my_a; /* 1 - s at the tip */
        return R0 * pow(fmax(0.0, 1.0 - u * u), 1.0 / cf->my_n);
    }
    if (xi <= lf) return R0;
    const double e = (xi - lf) / cf->my_c, tt = tan(cf->my_theta) * cf->my_c;
    /* r = R0 - (3 R0 - tt) e^2 + (2 R0 - tt) e^3 */
    return fmax(0.0, R0 + e * e * (-(3.0 * R0 - tt) + e * (2.0 * R0 - tt)));
}

/* Wet area and downward first moment of a circle of radius R whose centre is t R below
 * the waterline (asin form, not the model's acos form). */
static void segment(double R, double t, double *A, double *M1)
{
    if (t >= 1.0) { *A = PI * R * R; *M1 = 0.0; return; }
    if (t <= -1.0) { *A = 0.0; *M1 = 0.0; return; }
    const double s = sqrt(1.0 - t * t);
    *A = R * R * (0.5 * PI + t * s + asin(t));
    *M1 = 2.0 / 3.0 * R * R * R * s * s * s;
}

#define NS 20000 /* Simpson intervals over the hull */

/* Integrals over the hull at depth z of the origin and pitch th (calm water, no roll):
 * wet volume V, body-frame first moments Qx, Qz (all times scale); full = everything wet. */
static void integrate(const hull *H, double z, double th, int full, double *V, double *Qx,
                      double *Qz)
{
    const veh_crossflow *cf = &H->p->crossflow;
    const double h = H->L / NS;
    double sv = 0.0, sx = 0.0, sz = 0.0;
    for (int i = 0; i <= NS; i++) {
        const double xi = i * h, w = (i == 0 || i == NS) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        const double R = radius(cf, xi), xb = cf->x_nose - xi + H->shift;
        double A = PI * R * R, M1 = 0.0;
        if (!full && R > 0.0) {
            const double d = z - sin(th) * xb + cos(th) * H->p->rB[2];
            segment(R, d / (R * cos(th)), &A, &M1);
        }
        sv += w * A;
        sx += w * A * xb;
        sz += w * (A * H->p->rB[2] + M1);
    }
    *V = sv * h / 3.0 * H->scale;
    *Qx = sx * h / 3.0 * H->scale;
    *Qz = sz * h / 3.0 * H->scale;
}

static void hull_init(hull *H, const vehicle_params *p)
{
    const veh_crossflow *cf = &p->crossflow;
    H->p = p;
    H->L = cf->my_a - cf->my_a_offset + cf->my_b + cf->my_c - cf->my_c_offset;
    H->scale = 1.0;
    H->shift = 0.0;
    double V, Qx, Qz;
    integrate(H, 0.0, 0.0, 1, &V, &Qx, &Qz);
    H->scale = p->volume.value[0] / V;
    H->shift = p->rB[0] - Qx / V;
    H->W = p->m * p->g;
    H->rhog = p->rho.value[0] * p->g;
}

/* Hydrostatic generalized force (X, Z, M) in body axes at (z, th). */
static void hydro(const hull *H, double z, double th, double F[3])
{
    double V, Qx, Qz;
    integrate(H, z, th, 0, &V, &Qx, &Qz);
    const double *rG = H->p->rG, B = H->rhog * V;
    const double kx = -sin(th), kz = cos(th);
    F[0] = (H->W - B) * kx;
    F[1] = (H->W - B) * kz;
    F[2] = (H->W * rG[2] - H->rhog * Qz) * kx - (H->W * rG[0] - H->rhog * Qx) * kz;
}

/* Potential energy of weight and buoyancy (NED z down, water z > 0): rho g int_wet z dV - W zG. */
static double potential(const hull *H, double z, double th)
{
    double V, Qx, Qz;
    integrate(H, z, th, 0, &V, &Qx, &Qz);
    const double *rG = H->p->rG;
    return H->rhog * (V * z - sin(th) * Qx + cos(th) * Qz) -
           H->W * (z - sin(th) * rG[0] + cos(th) * rG[2]);
}

/* Depth at pitch th where the wet volume carries the weight (bisection). */
static double float_depth(const hull *H, double th)
{
    double lo = -0.3, hi = 0.3;
    for (int it = 0; it < 60; it++) {
        const double mid = 0.5 * (lo + hi);
        double V, Qx, Qz;
        integrate(H, mid, th, 0, &V, &Qx, &Qz);
        if (H->rhog * V > H->W) hi = mid; else lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* Floating equilibrium: the pitch where the moment vanishes at weight-carrying depth. */
static void equilibrium(const hull *H, double *z, double *th)
{
    double lo = -0.2, hi = 0.2, F[3];
    hydro(H, float_depth(H, lo), lo, F);
    const double slo = F[2];
    for (int it = 0; it < 50; it++) {
        const double mid = 0.5 * (lo + hi);
        hydro(H, float_depth(H, mid), mid, F);
        if ((F[2] > 0.0) == (slo > 0.0)) lo = mid; else hi = mid;
    }
    *th = 0.5 * (lo + hi);
    *z = float_depth(H, *th);
}

/* ---- helpers on the model ---------------------------------------------------------------- */

static void state_at(double x[VEH_NSTATE], double z, double th)
{
    const double pos[3] = {0.0, 0.0, z};
    vehicle_state_from_euler(x, pos, 0.0, th, 0.0, NULL);
}

static double pitch_of(const double x[VEH_NSTATE])
{
    double ph, th, ps;
    vehicle_state_euler(x, &ph, &th, &ps);
    return th;
}

/* Mass matrix of (u, w, q): rigid body + added mass, from the set's values. */
static void mass_uwq(const vehicle_params *p, double M[3][3])
{
    const int idx[3] = {0, 2, 4};
    const double m = p->m, xG = p->rG[0], zG = p->rG[2];
    const double Mrb[3][3] = {{m, 0.0, m * zG}, {0.0, m, -m * xG}, {m * zG, -m * xG, p->Iyy}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[i][j] = Mrb[i][j] + p->MA[idx[i]][idx[j]];
}

static double kinetic(const vehicle_params *p, const double x[VEH_NSTATE])
{
    double M[3][3];
    mass_uwq(p, M);
    const double nu[3] = {x[S_U], x[S_W], x[S_Q]};
    double e = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) e += 0.5 * nu[i] * M[i][j] * nu[j];
    return e;
}

/* ---- the checks ---------------------------------------------------------------------- */

static void check_disc(void)
{
    /* wet part of the unit disc centred t below the line: s > -t along the downward normal */
    for (int i = 0; i <= 40; i++) {
        const double t = -1.2 + 2.4 * i / 40.0;
        const int n = 200000;
        double a = 0.0, m = 0.0;
        for (int k = 0; k < n; k++) {
            const double s = -1.0 + (k + 0.5) * 2.0 / n;
            if (s > -t) {
                const double c = 2.0 * sqrt(1.0 - s * s) * 2.0 / n;
                a += c;
                m += s * c;
            }
        }
        /* midpoint rule with a cut inside a cell: error ~ one cell, 2/n */
        CHECK_NEAR(surface_disc_wet(t), a / PI, 2e-5, "wet fraction of the unit disc");
        CHECK_NEAR(surface_disc_moment(t), m / PI, 2e-5, "first moment of the wet part");
        double A, M1;
        segment(1.0, t, &A, &M1);
        CHECK_NEAR(A / PI, a / PI, 2e-5, "this test's own segment formula");
    }
    CHECK(surface_disc_wet(0.0) == 0.5, "half immersed: %.17g", surface_disc_wet(0.0));
}

/* Fully submerged: the same forces, bit for bit, as the model without a free surface. */
static void check_submerged(const vehicle_params *p, const veh_sea *sea)
{
    vehicle_params q = *p, r;
    q.sea = sea;
    q.enable[VF_WAVES] = 1;
    char err[256];
    CHECK(vehicle_prepare(&q, err, sizeof err) == 0, "prepare: %s", err);
    r = q;
    r.hull.n = 0; /* no hull sections: the constant-buoyancy model */
    double s = 0.0;
    CHECK(fabs(q.hull.wv[0]) > 0.0, "hull prepared");
    for (int k = 0; k < q.hull.n; k++) s += q.hull.wv[k];
    CHECK_NEAR(s, 1.0, 4e-16, "section weights sum to the set's volume");
    s = 0.0;
    for (int k = 0; k < q.hull.n; k++) s += q.hull.wv[k] * q.hull.x[k];
    CHECK_NEAR(s, p->rB[0], 1e-16, "section centroid at the set's CB");
    /* the level states (i >= 200) lie inside the bounding sphere (r_bound), so they take
       the station loop, with every section wet */
    CHECK(q.hull.r_bound > 0.32, "bounding radius %g", q.hull.r_bound);
    srand(7);
    int same = 1;
    for (int i = 0; i < 400; i++) {
        double x[VEH_NSTATE];
        const double z = i < 200 ? 0.25 + 0.02 * i : 0.12 + 0.001 * (i - 200);
        const double th = 0.4 * (rand() / (double)RAND_MAX - 0.5) * (i < 200);
        const double nu[6] = {1.5, 0.1, -0.05, 0.2, 0.1, -0.1};
        const double pos[3] = {3.0, -2.0, z};
        const double ph = 0.3 * (rand() / (double)RAND_MAX - 0.5);
        vehicle_state_from_euler(x, pos, ph, th, 1.0, nu);
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        in.n = 25.0;
        in.delta_cmd[FIN_RUDDER] = 0.1;
        in.delta_cmd[FIN_STERN] = -0.1;
        in.t = 0.37 * i;
        vehicle_forces a, b;
        vehicle_forces_eval(&q, x, &in, &a);
        vehicle_forces_eval(&r, x, &in, &b);
        /* hull (radius 0.0955 m, half length 0.72 m) and propeller disc wholly submerged:
           level and 0.024 m deep at the least, or pitched by < 0.2 rad and 0.8 m deep
           (in waves the crest is 0.5 m higher at most: those states start at 1.3 m) */
        const double safe = sea ? 1.3 : 0.8;
        if (i >= 200 ? !sea : z > safe) same &= memcmp(&a, &b, sizeof a) == 0;
        /* the draft at the CB (x = 0, in REMUS's parallel midbody, radius d/2), calm water:
           the CB's depth plus the radius times the section's vertical extent cos(theta) */
        if (!sea) {
            vehicle_output_values o;
            vehicle_outputs(&q, x, &in, &o);
            CHECK_NEAR(o.draft, z + 0.5 * q.crossflow.my_d * cos(th), 1e-12, "draft at the CB");
        }
    }
    CHECK(same, "submerged forces differ from the constant-buoyancy model");
}

/* A fin out of the water gives no lift, a propeller out of the water no thrust: REMUS 100
 * pitched 30 deg nose down at the surface lifts its tail (and propeller) clear; pitched
 * nose up the tail is deep. Coefficient-form fins (remus100.xml). */
static void check_dry_tail(const vehicle_params *p)
{
    const double U = 1.5, dr = 0.1, n = 25.0;
    for (int up = 0; up < 2; up++) {
        double x[VEH_NSTATE];
        const double th = up ? 0.5 : -0.5, pos[3] = {0.0, 0.0, 0.2};
        /* tail end at x = -0.72 m: depth 0.2 - 0.72 sin(th), +-0.35 m, radius 0.0955 m */
        const double nu[6] = {U, 0, 0, 0, 0, 0};
        vehicle_state_from_euler(x, pos, 0.0, th, 0.0, nu);
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        in.n = n;
        in.delta_cmd[FIN_RUDDER] = dr;
        vehicle_forces F;
        vehicle_forces_eval(p, x, &in, &F);
        const double wet = up ? 1.0 : 0.0;
        /* Yuudr u^2 delta_r from the set, thrust T_nn n^2 (1 - t) of its propeller law */
        double Yuudr = NAN;
        for (int k = 0; k < p->nterms; k++)
            if (p->terms[k].family == VF_FINS && p->terms[k].dof == 1) Yuudr = p->terms[k].coeff;
        CHECK_NEAR(F.tau[VF_FINS][1], wet * Yuudr * U * U * dr, 1e-12,
                   up ? "rudder force with the tail deep" : "no rudder force with the tail dry");
        const double T = p->prop.T_nn * n * n * (1.0 - p->prop.thrust_deduction);
        CHECK_NEAR(F.tau[VF_PROPULSION][0] - p->prop.X_uu * U * U, wet * T, 1e-12,
                   up ? "thrust with the tail deep" : "no thrust with the propeller dry");
        CHECK_NEAR(F.tau[VF_PROPULSION][3], wet * p->prop.hand * p->prop.Q_nn * n * n, 1e-12,
                   "propeller torque on the hull");
    }
}

int main(void)
{
    check_disc();
    char err[512];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml", NULL, err, sizeof err);
    CHECK(cs != NULL, "load: %s", err);
    if (!cs) return tu_finish("test_free_surface");
    vehicle_params p;
    CHECK(coeffset_to_params(cs, &p, err, sizeof err) == 0, "params: %s", err);
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "prepare: %s", err);
    CHECK(p.crossflow.kind == CF_MYRING && p.hull.n > 0, "REMUS has a Myring hull");

    hull H;
    hull_init(&H, &p);
    printf("Myring hull: %.6g m^3 against the set's %.6g m^3 (scale %.5f), centroid shift %.4g m\n",
           p.volume.value[0] / H.scale, p.volume.value[0], H.scale, H.shift);

    /* 1. floating equilibrium */
    double zs, ths;
    equilibrium(&H, &zs, &ths);
    printf("floating equilibrium (independent): z %.6f m, pitch %.4f deg\n", zs, ths * 180 / PI);
    double x[VEH_NSTATE];
    state_at(x, zs, ths);
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    vehicle_forces F;
    vehicle_forces_eval(&p, x, &in, &F);
    /* stiffness from this file's hydrostatics, for residuals in metres and radians */
    double Fp[3], Fm[3];
    const double dz = 1e-5, dth = 1e-5;
    double C[2][2];
    hydro(&H, zs + dz, ths, Fp);
    hydro(&H, zs - dz, ths, Fm);
    C[0][0] = -(Fp[1] - Fm[1]) / (2 * dz);
    C[1][0] = -(Fp[2] - Fm[2]) / (2 * dz);
    hydro(&H, zs, ths + dth, Fp);
    hydro(&H, zs, ths - dth, Fm);
    C[0][1] = -(Fp[1] - Fm[1]) / (2 * dth);
    C[1][1] = -(Fp[2] - Fm[2]) / (2 * dth);
    const double *tau = F.tau[VF_HYDROSTATICS];
    printf("model residual there: Z %.3g N (%.3g m), M %.3g N m (%.3g deg)\n", tau[2],
           tau[2] / C[0][0], tau[4], tau[4] / C[1][1] * 180 / PI);
    /* 64 Gauss sections across the kinks where the waterline meets R(x): 1e-6 m, 1e-5 rad */
    CHECK_NEAR(tau[2] / C[0][0], 0.0, 2e-6, "model heave force at the equilibrium, in m");
    CHECK_NEAR(tau[4] / C[1][1], 0.0, 2e-5, "model pitch moment at the equilibrium, in rad");
    vehicle_output_values o;
    vehicle_outputs(&p, x, &in, &o);
    CHECK_NEAR(o.wet, H.W / (H.rhog * p.volume.value[0]), 2e-6, "submerged fraction = W/B");
    printf("draft %.5f m, submerged fraction %.6f (W/B %.6f)\n", o.draft, o.wet,
           H.W / (H.rhog * p.volume.value[0]));
    CHECK(o.draft > zs && o.draft < zs + 0.2, "draft %.6f", o.draft);

    /* 2. natural periods: M (x, z, theta) = G^T M_body G at the trim, C from above */
    {
        double Mb[3][3], G[3][3] = {{cos(ths), -sin(ths), 0}, {sin(ths), cos(ths), 0}, {0, 0, 1}};
        mass_uwq(&p, Mb);
        double Me[3][3] = {{0}};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++) Me[i][j] += G[a][i] * Mb[a][b] * G[b][j];
        /* the NED generalized forces: G^T tau; at the equilibrium tau = 0, so the stiffness
           is G^T dtau */
        double Ce[2][2];
        for (int j = 0; j < 2; j++) {
            /* rows z, theta of G^T [X Z M]: z row = -sin X + cos Z, theta row = M */
            double Xp, Xm;
            hydro(&H, zs + (j == 0) * dz, ths + (j == 1) * dth, Fp);
            hydro(&H, zs - (j == 0) * dz, ths - (j == 1) * dth, Fm);
            Xp = Fp[0]; Xm = Fm[0];
            const double hstep = j == 0 ? dz : dth;
            Ce[0][j] = -(G[0][1] * (Xp - Xm) + G[1][1] * (Fp[1] - Fm[1])) / (2 * hstep);
            Ce[1][j] = -(Fp[2] - Fm[2]) / (2 * hstep);
        }
        /* surge has no stiffness: eliminate it from the mass matrix */
        double Mr[2][2];
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                Mr[i][j] = Me[i + 1][j + 1] - Me[i + 1][0] * Me[0][j + 1] / Me[0][0];
        const double Cs = 0.5 * (Ce[0][1] + Ce[1][0]);
        /* det(C - l M) = 0 */
        const double a2 = Mr[0][0] * Mr[1][1] - Mr[0][1] * Mr[1][0];
        const double a1 = -(Ce[0][0] * Mr[1][1] + Ce[1][1] * Mr[0][0] - Cs * Mr[0][1] - Cs * Mr[1][0]);
        const double a0 = Ce[0][0] * Ce[1][1] - Cs * Cs;
        const double disc = sqrt(a1 * a1 - 4 * a2 * a0);
        const double lam[2] = {(-a1 - disc) / (2 * a2), (-a1 + disc) / (2 * a2)};
        vehicle_params q = p;
        for (int f = 0; f < VF_COUNT; f++)
            q.enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS || f == VF_HYDROSTATICS);
        CHECK(vehicle_prepare(&q, err, sizeof err) == 0, "prepare: %s", err);
        for (int mode = 0; mode < 2; mode++) {
            const double T = 2 * PI / sqrt(lam[mode]);
            double v[2] = {-(Cs - lam[mode] * Mr[0][1]), Ce[0][0] - lam[mode] * Mr[0][0]};
            const double nv = fabs(v[0]) > fabs(v[1]) * 0.1 ? fabs(v[0]) / 3e-4 : fabs(v[1]) / 3e-3;
            v[0] /= nv; v[1] /= nv; /* ~0.3 mm heave or ~0.2 deg pitch */
            state_at(x, zs + v[0], ths + v[1]);
            memset(&in, 0, sizeof in);
            const int watch_pitch = fabs(v[1]) * 0.1 > fabs(v[0]);
            double prev = watch_pitch ? v[1] : v[0], tc[64];
            int nc = 0;
            const double h = 1e-3;
            for (int s = 1; s <= (int)(8.5 * T / h) && nc < 64; s++) {
                const double tprev = (s - 1) * h;
                tu_rk4_step_t(&q, x, &in, tprev, h);
                const double cur = watch_pitch ? pitch_of(x) - ths : x[S_Z] - zs;
                if (prev < 0.0 && cur >= 0.0) tc[nc++] = tprev + h * (-prev) / (cur - prev);
                prev = cur;
            }
            const double Tm = nc >= 2 ? (tc[nc - 1] - tc[0]) / (nc - 1) : NAN;
            printf("%s mode: linearised period %.5f s, simulated %.5f s (%d cycles)\n",
                   watch_pitch ? "pitch" : "heave", T, Tm, nc - 1);
            /* amplitude 0.3 mm / 0.2 deg: the waterline breadth changes by ~1 % over it */
            CHECK_REL(Tm, T, 3e-3, watch_pitch ? "pitch period" : "heave period");
        }
    }

    /* 3. released at rest at 5 m: rises, settles at the equilibrium, never gains energy */
    {
        state_at(x, 5.0, 0.0);
        memset(&in, 0, sizeof in);
        double E0 = kinetic(&p, x) + potential(&H, x[S_Z], pitch_of(x)), Eprev = E0;
        double grow = 0.0, zmin = 5.0;
        const double h = 2e-3, t_end = 240.0, win = 20.0;
        int surfaced_at = -1;
        /* oscillation about the waterline in the first 20 s after surfacing and in the last 20 s */
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, zsum = 0.0;
        long nlast = 0;
        for (int s = 1; s <= (int)(t_end / h); s++) {
            tu_rk4_step_t(&p, x, &in, (s - 1) * h, h);
            const double t = s * h;
            zmin = fmin(zmin, x[S_Z]);
            if (surfaced_at < 0 && x[S_Z] < zs + 0.1) surfaced_at = s;
            const int w = surfaced_at > 0 && t < surfaced_at * h + win ? 0 : t > t_end - win ? 1 : -1;
            if (w >= 0) {
                lo[w] = fmin(lo[w], x[S_Z]);
                hi[w] = fmax(hi[w], x[S_Z]);
            }
            if (w == 1) {
                zsum += x[S_Z];
                nlast++;
            }
            if (s % 50 == 0) {
                const double E = kinetic(&p, x) + potential(&H, x[S_Z], pitch_of(x));
                grow = fmax(grow, E - Eprev);
                Eprev = E;
            }
        }
        const double a0 = 0.5 * (hi[0] - lo[0]), a1 = 0.5 * (hi[1] - lo[1]);
        printf("released at 5 m: surfaced after %.1f s, highest z %.5f m; heave amplitude "
               "%.4f m in the first 20 s at the surface, %.5f m in the last 20 s; mean z there "
               "%.6f m; pitch %.4f deg; largest energy rise between samples %.3g J\n",
               surfaced_at * h, zmin, a0, a1, zsum / nlast, pitch_of(x) * 180 / PI, grow);
        CHECK(surfaced_at > 0 && surfaced_at * h < 40.0, "reaches the surface");
        /* the set's damping is quadratic (Zww w|w|, no radiation damping at the surface), so
           the amplitude falls like 1/t, not exponentially: 2 mm left after 4 minutes */
        CHECK(a1 < 0.1 * a0 && a1 < 3e-3, "the oscillation decays: %.4f -> %.5f m", a0, a1);
        CHECK_NEAR(zsum / nlast, zs, 1e-4, "oscillates about the floating depth");
        CHECK_NEAR(pitch_of(x), ths, 1e-3, "settles at the floating trim");
        /* energy sampled every 0.1 s; RK4 at 2 ms and the difference between this file's
           hull and the model's sections stay below 1e-6 J */
        CHECK(grow < 1e-6, "energy grew by %.3g J", grow);
        CHECK(zmin > zs - 0.1, "does not fly out of the water (highest z %.4f)", zmin);
    }
    /* 3b. without dissipation (hydrostatics, rigid body and added mass only) the energy is
       conserved through emerging and sinking back */
    {
        vehicle_params q = p;
        for (int f = 0; f < VF_COUNT; f++)
            q.enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS || f == VF_HYDROSTATICS);
        CHECK(vehicle_prepare(&q, err, sizeof err) == 0, "prepare: %s", err);
        state_at(x, 0.6, 0.02);
        memset(&in, 0, sizeof in);
        const double E0 = kinetic(&q, x) + potential(&H, x[S_Z], pitch_of(x));
        double dev = 0.0, zmin = 1.0;
        const double h = 1e-3;
        for (int s = 1; s <= 30000; s++) {
            tu_rk4_step_t(&q, x, &in, (s - 1) * h, h);
            zmin = fmin(zmin, x[S_Z]);
            if (s % 100 == 0)
                dev = fmax(dev, fabs(kinetic(&q, x) + potential(&H, x[S_Z], pitch_of(x)) - E0));
        }
        printf("undamped from 0.6 m: highest z %.4f m, energy deviation %.3g J of %.3g J\n",
               zmin, dev, E0);
        CHECK(zmin < zs - 0.02, "the undamped hull jumps above its waterline");
        /* the test's Simpson hull and the model's 64 sections differ by ~1e-7 in volume */
        CHECK(dev < 2e-5, "energy not conserved: %.3g J", dev);
    }

    /* 4. long regular waves: the heave follows the elevation */
    {
        double prev_err = 1.0;
        const double periods[3] = {10.0, 20.0, 40.0};
        for (int iw = 0; iw < 3; iw++) {
            const double Tw = periods[iw], om = 2 * PI / Tw;
            sea_spec sp;
            sea_spec_init(&sp);
            sp.kind = SEA_REGULAR;
            sp.Hs = 0.1;
            sp.Tp = Tw;
            sp.g = p.g;
            veh_sea S;
            CHECK(sea_build(&S, &sp, err, sizeof err) == 0, "sea: %s", err);
            vehicle_params q = p;
            q.sea = &S;
            q.enable[VF_WAVES] = 1;
            CHECK(vehicle_prepare(&q, err, sizeof err) == 0, "prepare: %s", err);
            state_at(x, zs, ths);
            memset(&in, 0, sizeof in);
            const double h = 5e-3;
            const int nper = 12, nsteps = (int)(nper * Tw / h + 0.5), from = nsteps / 2;
            double zc = 0, zsn = 0, ec = 0, es = 0;
            for (int s = 1; s <= nsteps; s++) {
                tu_rk4_step_t(&q, x, &in, (s - 1) * h, h);
                if (s <= from) continue;
                const double t = s * h;
                in.t = t;
                vehicle_outputs(&q, x, &in, &o);
                zc += x[S_Z] * cos(om * t);
                zsn += x[S_Z] * sin(om * t);
                ec += o.zeta * cos(om * t);
                es += o.zeta * sin(om * t);
            }
            const double rao = hypot(zc, zsn) / hypot(ec, es);
            const double e = fabs(rao - 1.0);
            printf("regular wave T %.0f s: heave response amplitude %.5f\n", Tw, rao);
            CHECK(e < prev_err, "response approaches 1 as the waves lengthen");
            prev_err = e;
            if (Tw >= 40.0) CHECK_NEAR(rao, 1.0, 0.01, "heave RAO in long waves");
        }
    }

    check_dry_tail(&p);

    /* 5. submerged: bit-identical, calm and in waves */
    check_submerged(&p, NULL);
    {
        sea_spec sp;
        sea_spec_init(&sp);
        sp.g = p.g;
        veh_sea S;
        CHECK(sea_build(&S, &sp, err, sizeof err) == 0, "sea: %s", err);
        check_submerged(&p, &S);
    }
    coeffset_free(cs);
    return tu_finish("test_free_surface");
}
