/* Surface waves (docs/model.md, 'Surface waves'): a linear (Airy) sea state as a sum of N
 * components, its elevation and orbital kinematics, and the wave loads on the vehicle.
 * Self-contained: vehicle.c calls it through wave_forces.c and kin_context (VF_WAVES).
 *
 * Conventions
 *  - NED frame, z positive DOWN from the mean free surface; elevation zeta positive UP.
 *  - Direction: a component with direction beta TRAVELS TOWARDS beta ("going to"),
 *    measured clockwise from north: propagation unit vector (cos beta, sin beta, 0) in NED.
 *    (Oceanographic reports give the direction waves come FROM = beta + pi.)
 *  - Phase th_i = k_i (x cos beta_i + y sin beta_i) - w_i t + eps_i, zeta = sum A_i cos th_i.
 *  - Water depth h: finite when 0 < h < inf (seabed at z = h), otherwise deep water.
 *  - Kinematics use the finite-depth factors cosh(k(h-z))/sinh(kh) (horizontal) and
 *    sinh(k(h-z))/sinh(kh) (vertical), deep water e^(-kz). The depth used in the factors is
 *    clamped to [0, h]: above the mean surface (z < 0, inside a crest) the value at z = 0 is
 *    used (no Wheeler stretching, which is not needed for a linear model), below the seabed
 *    the seabed value. The fluid acceleration is the fixed-point derivative dv/dt (the
 *    convective part (v.grad)v is second order in the wave amplitude).
 *
 * Discretisation of an irregular sea (JONSWAP / Pierson-Moskowitz)
 *  - Spectrum S(w) in rad/s (DNV-RP-C205 form): S_PM = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4),
 *    S_J = a_g S_PM gamma^exp(-(w-wp)^2 / (2 sig^2 wp^2)), sig = 0.07 (w <= wp) / 0.09.
 *    The normalisation a_g is computed numerically so that int_0^inf S dw = Hs^2/16 exactly
 *    (the usual 1 - 0.287 ln(gamma) is its 1-2 % approximation).
 *  - EQUAL-ENERGY frequency bins: the range [w_min, w_max] is cut into N bins of equal
 *    spectral energy m0_range/N; component i gets amplitude A = sqrt(2 m0_range / N) and a
 *    frequency drawn at random inside its bin, w_i = F^-1((i + U_i)/N) with F the cumulative
 *    spectrum (a stratified jitter: no two realisations share a frequency grid, and the
 *    series never repeats). Components are stored in ascending frequency (and k).
 *  - Energy outside [w_min, w_max] is dropped, not redistributed: hs_realised = 4 sqrt(m0_range)
 *    says what the realisation carries (default range [0.5, 5] wp keeps ~99.8 % of m0).
 *  - Directional spreading (spreading s > 0): D(b) = G(s) cos^2s((b - b0)/2) on (-pi, pi]
 *    (Longuet-Higgins / Mitsuyasu cos-2s model; mean cos(b - b0) = s/(s+1)). Each frequency
 *    component gets ONE direction (single-summation method, no phase locking), drawn by
 *    stratified inverse-CDF sampling of D with the strata randomly permuted over the
 *    frequencies. s = 0 means long-crested (all components along b0), not isotropic.
 *  - Regular wave: one component, A = Hs/2 (Hs is the wave height H), w = 2 pi/Tp, eps = 0
 *    (a crest at the origin at t = 0); gamma, spreading, N, seed and the range are ignored.
 *  - Hs = 0 gives a sea with n = 0: every evaluation returns exact zeros.
 *  - Random numbers: xoshiro256** seeded through splitmix64 from the 64-bit seed (integer
 *    arithmetic only: the same draws on every machine). Draw order per component i
 *    (ascending): frequency jitter, phase, direction jitter; then the direction-strata
 *    permutation (only when s > 0). So switching spreading on keeps frequencies and phases.
 */
#ifndef AUV_WAVES_H
#define AUV_WAVES_H

#include <stddef.h>
#include <stdint.h>
#include "vehicle.h"

#define SEA_MAX_COMPONENTS 256
/* Largest significant wave height accepted, m (four times the highest ever measured). */
#define SEA_HS_MAX 100.0

enum sea_kind { SEA_REGULAR, SEA_JONSWAP, SEA_PM };

/* What the user asks for (FMU parameters wave_*). SI units, angles in rad. */
typedef struct {
    int kind;            /* enum sea_kind */
    double Hs;           /* significant wave height (regular: wave height H = 2A), m; 0 = calm */
    double Tp;           /* peak period (regular: period), s */
    double gamma;        /* JONSWAP peak enhancement, 1..20 (1 = PM); ignored for PM */
    double direction;    /* mean direction of TRAVEL ("going to"), clockwise from north, rad */
    double spreading;    /* s of cos^2s((b-b0)/2), >= 0; 0 = long-crested */
    int ncomponents;     /* 1..SEA_MAX_COMPONENTS (irregular seas) */
    uint64_t seed;       /* phases, frequency and direction jitter */
    double water_depth;  /* m; <= 0 or infinite = deep water */
    double omega_min, omega_max; /* rad/s; both <= 0: default [0.5, 5] * 2 pi/Tp */
    double g;            /* gravity, m/s^2 (use the vehicle's p->g) */
} sea_spec;

/* A built sea state: per-component constants precomputed for the hot path.
 * Named struct tag so that vehicle.h can hold a pointer without including this header. */
typedef struct veh_sea_s {
    int n;                   /* number of components; 0 = calm water */
    int deep;                /* 1: deep-water factors e^(-kz) */
    double g, h;             /* gravity; water depth (INFINITY when deep) */
    double omega_p;          /* 2 pi / Tp */
    double hs_target;        /* the requested Hs */
    double hs_realised;      /* 4 sqrt(sum A_i^2 / 2): what this discretisation carries */
    double norm;             /* spectrum normalisation a_g (1 for PM, 0 for regular/calm) */
    sea_spec spec;           /* copy of the request */
    /* per component, ascending frequency */
    double A[SEA_MAX_COMPONENTS];     /* amplitude, m */
    double omega[SEA_MAX_COMPONENTS]; /* rad/s */
    double k[SEA_MAX_COMPONENTS];     /* wave number, rad/m */
    double beta[SEA_MAX_COMPONENTS];  /* direction of travel, rad */
    double eps[SEA_MAX_COMPONENTS];   /* phase, rad */
    double kx[SEA_MAX_COMPONENTS], ky[SEA_MAX_COMPONENTS];   /* k cos b, k sin b */
    double awx[SEA_MAX_COMPONENTS], awy[SEA_MAX_COMPONENTS]; /* A w cos b, A w sin b */
    double aw[SEA_MAX_COMPONENTS], aw2[SEA_MAX_COMPONENTS];  /* A w, A w^2 */
    double e2h[SEA_MAX_COMPONENTS];   /* e^(-2kh) (0 when deep) */
    double fd[SEA_MAX_COMPONENTS];    /* 1 / (1 - e^(-2kh)) (1 when deep) */
} veh_sea;

/* ---- random numbers (exposed so that tests can check them against reference values) -- */
typedef struct { uint64_t s[4]; } sea_rng;
/* One splitmix64 step: advances *state and returns the next output. */
uint64_t sea_splitmix64(uint64_t *state);
/* Seeds xoshiro256** with four splitmix64 outputs of seed (never the all-zero state). */
void sea_rng_seed(sea_rng *r, uint64_t seed);
/* Next xoshiro256** output. */
uint64_t sea_rng_next(sea_rng *r);
/* Uniform double in [0, 1) from the top 53 bits. */
double sea_rng_uniform(sea_rng *r);

/* ---- building ---------------------------------------------------------------------- */
/* Fills spec with defaults: JONSWAP, Hs 0 (calm), Tp 8 s, gamma 3.3, direction 0,
 * long-crested, 100 components, seed 1, deep water, default range, g = 9.81. */
void sea_spec_init(sea_spec *spec);
/* Validates spec and builds the sea; 0 on success, else -1 with a message in err (s is then
 * a calm sea). Not for the hot path (a few ms for 256 components); uses no heap. */
int sea_build(veh_sea *s, const sea_spec *spec, char *err, size_t errlen);
/* Wave number k > 0 of w^2 = g k tanh(k h) (deep water when h <= 0 or infinite);
 * 0 for w <= 0. Safeguarded Newton, converged to a few ulp for any k h. */
double sea_wavenumber(double omega, double h, double g);
/* The normalised one-sided spectrum S(w) of the built sea, m^2 s (0 for regular/calm). */
double sea_spectrum(const veh_sea *s, double omega);
/* 1 when the sea has components (evaluating it can change anything). */
int sea_active(const veh_sea *s);
/* Upper bound of the surface slope |grad zeta| (sum of A_i k_i; 0 when calm). */
double sea_slope_bound(const veh_sea *s);

/* ---- evaluation (hot path: no allocation, O(n) with one sin, cos and exp each) ------ */
/* Elevation (up positive) at NED (x, y), time t. */
double sea_elevation(const veh_sea *s, double x, double y, double t);
/* Orbital velocity and fixed-point acceleration (NED, down positive) at (x, y, z), time t. */
void sea_kinematics(const veh_sea *s, double x, double y, double z, double t,
                    double vel_ned[3], double acc_ned[3]);
/* Elevation, velocity and acceleration in one pass (shares sin/cos). Any output may be NULL. */
void sea_eval(const veh_sea *s, double x, double y, double z, double t, double *zeta,
              double vel_ned[3], double acc_ned[3]);
/* As sea_eval plus the velocity gradient grad[i][m] = d v_i / d x_m (NED; symmetric and
 * traceless: potential flow), e.g. for the material acceleration a + grad v. Above the
 * surface it is the gradient of the field continued from z = 0 (not of the clamped field). */
void sea_eval_grad(const veh_sea *s, double x, double y, double z, double t, double *zeta,
                   double vel_ned[3], double acc_ned[3], double grad[3][3]);

/* ---- loads on the vehicle ---------------------------------------------------------- */
/* Wave quantities at the centre of buoyancy and the loads they cause. */
typedef struct {
    double p_ned[3];  /* evaluation point: the CB in NED, pos + R rB */
    double zeta;      /* elevation above the CB's (x, y), up positive */
    double v_ned[3], a_ned[3];   /* fluid velocity and acceleration, NED */
    double v_b[3], a_b[3];       /* the same in body axes: R^T v, R^T a */
    double am_ned[3], am_b[3];   /* material acceleration Dv/Dt = a + (v.grad) v */
    double tau_fk[6]; /* Froude-Krylov: [rho Vol a ; rB x rho Vol a], about the origin */
    double tau_ma[6]; /* added-mass reaction to the fluid acceleration: M_A [a ; 0] */
    /* (a = a_b or am_b as selected in waves_loads; both 0 from waves_point_eval) */
} waves_point;

/* Kinematics only: fills p_ned, zeta, v_*, a_* of *w at the body point rB (tau_* = 0).
 * An inactive sea gives +0.0 everywhere except p_ned. */
void waves_point_eval(const veh_sea *s, const double R[3][3], const double pos[3],
                      const double rB[3], double t, waves_point *w);

/* Which fluid acceleration drives the loads. FIXED_POINT is the plain dv/dt at a fixed
 * point (first-order consistent). MATERIAL adds (v.grad)v, i.e. the Bernoulli |v|^2/2
 * pressure of the same linear field: a neutrally buoyant body then follows the water
 * particles exactly, whereas with FIXED_POINT it drifts relative to them at second order
 * (mean downward k<|v|^2>, see test_waves_body.c and the note at the end). */
enum waves_accel { WAVES_ACC_FIXED_POINT, WAVES_ACC_MATERIAL };

/* Evaluates the sea at the CB (R body->NED, pos = NED position of the body origin, rho and
 * vol = density and displaced volume at depth, accel = enum waves_accel) and fills *w
 * including both loads. An inactive sea gives +0.0 everywhere except p_ned. Uses p->rB and
 * p->MA only. */
void waves_loads(const vehicle_params *p, const veh_sea *s, const double R[3][3],
                 const double pos[3], double t, double rho, double vol, int accel,
                 waves_point *w);

/* Station-wise option for long hulls: fluid velocity and acceleration (body axes) at the body
 * points r0 + xs[k] e_x, k < n (e.g. the cross-flow Gauss nodes gx[] with r0 = 0). */
void waves_stations(const veh_sea *s, const double R[3][3], const double pos[3],
                    const double r0[3], double t, int n, const double xs[],
                    double v_b[][3], double a_b[][3]);

/* ADDS to tau the Froude-Krylov force and moment (body axes, about the origin) of a hull
 * discretised at the stations: wS[k] = quadrature weight * section area at xs[k]. The
 * weights act as a volume distribution rescaled to rho*vol, so a uniform a_b gives exactly
 * the CB result when the distribution's centroid is rB. */
void waves_strip_fk(int n, const double xs[], const double r0[3], const double wS[],
                    const double a_b[][3], double rho, double vol, double tau[6]);

/* How the sea acts (kinematics.c, wave_forces.c): the orbital velocity at the CB is added to
 * the current, so nu_r and the added-mass Coriolis term see it; the wave family adds the
 * Froude-Krylov force rho Vol R^T a_f (at the CB, or along the hull with waves_strip_fk)
 * and M_A [R^T a_f; 0]. a_f is the material acceleration (waves_point.am_b), not the
 * fixed-point dv/dt (a_b): with a_b a neutrally buoyant body leaves the water at second
 * order, sinking 0.15 m/s relative to it after 60 s in test_waves_body (Hs 0.5 m, Tp 6 s).
 * Submerged, the hydrostatics keep the still-water depth (the wave's dynamic pressure is the
 * Froude-Krylov term); a hull piercing the surface is immersed below the local elevation,
 * section by section, and Vol is its wet volume (hydrostatics.c). */

#endif
