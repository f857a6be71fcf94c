/* Surface waves wired into the full vehicle model (vehicle_derivatives / vehicle_forces_eval),
 * checked against a closed-form regular deep-water Airy wave written out here, independent
 * of waves.c:
 *  (a) a free neutrally buoyant body (W = B, CG = CB, rho Vol = m) with only rigid body,
 *      added mass and waves on, started with the water's velocity, accelerates with the
 *      water (material acceleration) and follows the water particle, for two M_A;
 *  (b) the wave force on REMUS held in place: the closed form at the CB and along the hull,
 *      and its depth dependence: first harmonic e^(-k dz), mean (second order) e^(-2 k dz);
 *      the cross-flow drag with the station wave velocity;
 *  (c) calm water (family off, Hs = 0, sea NULL) is bit-identical over a 20 s manoeuvre. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"
#include "model/waves.h"
#include "coeffs/coeffset.h"

#define PI 3.14159265358979323846
static const double G = 9.81;

/* ---- closed-form regular deep-water wave (docs/model.md 'Surface waves') -------------- */
typedef struct { double A, w, k, beta; } airy;

static airy airy_make(double H, double T, double beta)
{
    airy a = {0.5 * H, 2.0 * PI / T, 0.0, beta};
    a.k = a.w * a.w / G;
    return a;
}

/* Velocity, fixed-point and material acceleration (NED, z down) at p, z >= 0. For a regular
 * deep-water wave (v.grad)v = (0, 0, -k A^2 w^2 e^(-2kz)): steady, no first harmonic. */
static void airy_kin(const airy *a, const double p[3], double t, double v[3], double af[3],
                     double am[3])
{
    const double cb = cos(a->beta), sb = sin(a->beta);
    const double th = a->k * (p[0] * cb + p[1] * sb) - a->w * t;
    const double f = exp(-a->k * p[2]);
    const double uh = a->A * a->w * f * cos(th), ah = a->A * a->w * a->w * f * sin(th);
    const double vf[3] = {uh * cb, uh * sb, -a->A * a->w * f * sin(th)};
    const double aff[3] = {ah * cb, ah * sb, a->A * a->w * a->w * f * cos(th)};
    for (int i = 0; i < 3; i++) {
        if (v) v[i] = vf[i];
        if (af) af[i] = aff[i];
        if (am) am[i] = aff[i];
    }
    if (am) am[2] -= a->k * a->A * a->A * a->w * a->w * f * f;
}

static double airy_zeta(const airy *a, double x, double y, double t)
{
    return a->A * cos(a->k * (x * cos(a->beta) + y * sin(a->beta)) - a->w * t);
}

static void build_sea(veh_sea *s, int kind, double Hs, double Tp, double dir)
{
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = kind; sp.Hs = Hs; sp.Tp = Tp; sp.direction = dir; sp.g = G;
    sp.ncomponents = 80; sp.seed = 2024; sp.spreading = 4.0;
    char err[160];
    CHECK(sea_build(s, &sp, err, sizeof err) == 0, "sea_build: %s", err);
}

/* ---- helpers ------------------------------------------------------------------------- */
static void rot_zyx(double phi, double th, double psi, double R[3][3])
{
    const double cf = cos(phi), sf = sin(phi), ct = cos(th), st = sin(th), cp = cos(psi),
                 sp = sin(psi);
    const double r[3][3] = {{cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf},
                            {sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf},
                            {-st, ct * sf, ct * cf}};
    memcpy(R, r, sizeof r);
}
static void mul(double R[3][3], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}
static void mul_t(double R[3][3], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
}
static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* ---- (a) the free neutrally buoyant body moves with the water -------------------------- */
static void free_body(const double MA[6][6], const char *label)
{
    const airy W = airy_make(0.5, 6.0, 0.5);
    veh_sea sea;
    build_sea(&sea, SEA_REGULAR, 0.5, 6.0, 0.5);

    vehicle_params P;
    vehicle_params_init(&P);
    for (int f = 0; f < VF_COUNT; f++)
        P.enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS || f == VF_WAVES);
    P.m = 45.0;
    const double r[3] = {0.12, -0.03, 0.04};
    memcpy(P.rG, r, sizeof r);
    memcpy(P.rB, r, sizeof r);
    P.Ixx = 2.0; P.Iyy = 8.0; P.Izz = 8.5; P.Ixz = 0.3;
    P.rho.value[0] = 1025.0;
    P.volume.value[0] = P.m / 1025.0;
    memcpy(P.MA, MA, sizeof P.MA);
    P.sea = &sea;
    char err[256];
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);

    const double phi = 0.1, th = -0.2, psi = 0.7;
    double R[3][3];
    rot_zyx(phi, th, psi, R);
    double xp[3] = {3.0, -1.0, 2.0}; /* the water particle, starting at the CB */
    double vf[3], af[3], am[3], Rr[3], nu[6] = {0}, pos[3];
    airy_kin(&W, xp, 0.0, vf, NULL, NULL);
    mul_t(R, vf, nu);
    mul(R, r, Rr);
    for (int i = 0; i < 3; i++) pos[i] = xp[i] - Rr[i];
    double x[VEH_NSTATE];
    vehicle_state_from_euler(x, pos, phi, th, psi, nu);

    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    const double h = 0.005, T = 3.0 * 6.0;
    const int n = (int)(T / h + 0.5);
    double worst_pos = 0.0, worst_acc = 0.0, worst_rot = 0.0, worst_w = 0.0, amax = 0.0;
    double drift = 0.0; /* |material - fixed-point| acceleration: what the check resolves */
    for (int s = 0; s <= n; s++) {
        const double t = s * h;
        /* body CB against the particle */
        double Rc[3][3], cb[3];
        double ph, tt, ps;
        vehicle_state_euler(x, &ph, &tt, &ps);
        rot_zyx(ph, tt, ps, Rc);
        mul(Rc, r, Rr);
        for (int i = 0; i < 3; i++) cb[i] = x[S_X + i] + Rr[i];
        double d[3] = {cb[0] - xp[0], cb[1] - xp[1], cb[2] - xp[2]};
        if (norm3(d) > worst_pos) worst_pos = norm3(d);
        for (int i = 3; i < 6; i++)
            if (fabs(x[S_U + i]) > worst_w) worst_w = fabs(x[S_U + i]);
        if (s % 20 == 0) { /* acceleration = the water's material acceleration at the CB */
            vehicle_forces F;
            in.t = t;
            vehicle_forces_eval(&P, x, &in, &F);
            /* NED acceleration of the origin (= of the CB while w = 0): R (dv_b/dt + w x v_b) */
            const double *v = x + S_U, *w = x + S_P;
            const double ab[3] = {F.nu_dot[0] + w[1] * v[2] - w[2] * v[1],
                                  F.nu_dot[1] + w[2] * v[0] - w[0] * v[2],
                                  F.nu_dot[2] + w[0] * v[1] - w[1] * v[0]};
            double a_ned[3];
            mul(Rc, ab, a_ned);
            airy_kin(&W, cb, t, NULL, af, am);
            for (int i = 0; i < 3; i++) {
                if (fabs(a_ned[i] - am[i]) > worst_acc) worst_acc = fabs(a_ned[i] - am[i]);
                if (fabs(am[i] - af[i]) > drift) drift = fabs(am[i] - af[i]);
            }
            for (int i = 3; i < 6; i++)
                if (fabs(F.nu_dot[i]) > worst_rot) worst_rot = fabs(F.nu_dot[i]);
            if (norm3(am) > amax) amax = norm3(am);
        }
        if (s == n) break;
        tu_rk4_step_t(&P, x, &in, t, h);
        /* the particle path x' = v_f(x, t), same RK4 */
        double k1[3], k2[3], k3[3], k4[3], y[3];
        airy_kin(&W, xp, t, k1, NULL, NULL);
        for (int i = 0; i < 3; i++) y[i] = xp[i] + 0.5 * h * k1[i];
        airy_kin(&W, y, t + 0.5 * h, k2, NULL, NULL);
        for (int i = 0; i < 3; i++) y[i] = xp[i] + 0.5 * h * k2[i];
        airy_kin(&W, y, t + 0.5 * h, k3, NULL, NULL);
        for (int i = 0; i < 3; i++) y[i] = xp[i] + h * k3[i];
        airy_kin(&W, y, t + h, k4, NULL, NULL);
        for (int i = 0; i < 3; i++) xp[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    printf("(a) %s: 3 periods: |CB - particle| max %.3g m (orbit radius %.3f m); "
           "|a - Dv/Dt| max %.3g m/s^2 of %.3f (Dv/Dt - dv/dt up to %.3g); |dw/dt| %.2g, |w| %.2g\n",
           label, worst_pos, W.A * exp(-W.k * 2.0), worst_acc, amax, drift, worst_rot, worst_w);
    CHECK(worst_acc <= 1e-12 * amax, "%s: body acceleration = material fluid acceleration", label);
    /* rounding of the 6x6 solve lets w random-walk at ~1e-13 rad/s^2 with the coupled M_A */
    CHECK(worst_rot <= 1e-12 * amax && worst_w <= 1e-10, "%s: the body does not rotate", label);
    CHECK(worst_pos <= 2e-9, "%s: body CB follows the water particle (%.3g m)", label, worst_pos);
}

static void test_free_body(void)
{
    double MA[6][6] = {{0}};
    const double d1[6] = {22.5, 22.5, 22.5, 0.0, 0.0, 0.0}; /* sphere: half the displaced mass */
    for (int i = 0; i < 6; i++) MA[i][i] = d1[i];
    free_body((const double (*)[6])MA, "sphere-like M_A");

    /* slender hull with the sway-yaw / heave-pitch couplings and a surge-heave coupling */
    const double d2[6] = {1.5, 52.0, 53.0, 0.1, 7.0, 7.2};
    memset(MA, 0, sizeof MA);
    for (int i = 0; i < 6; i++) MA[i][i] = d2[i];
    MA[1][5] = MA[5][1] = -2.8;
    MA[2][4] = MA[4][2] = 2.8;
    MA[0][2] = MA[2][0] = 3.0;
    free_body((const double (*)[6])MA, "coupled slender M_A");
}

/* ---- (b) REMUS held in place ------------------------------------------------------------ */
static int load_remus(vehicle_params *P)
{
    char err[512];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml", NULL, err, sizeof err);
    CHECK(cs != NULL, "load remus100.xml: %s", err);
    if (!cs) return -1;
    const int rc = coeffset_to_params(cs, P, err, sizeof err);
    CHECK(rc == 0, "to_params: %s", err);
    coeffset_free(cs);
    return rc;
}

/* Independent Myring radius (Prestero eqs. 2.1/2.2) at distance xi aft of the nose tip. */
static double myring_r(double xi)
{
    const double a = 0.191, ao = 0.0165, b = 0.654, c = 0.541, n = 2.0, th = 0.436, d = 0.191;
    const double lf = a + b - ao;
    if (xi <= a - ao) {
        const double s = (xi + ao - a) / a;
        return 0.5 * d * pow(1.0 - s * s, 1.0 / n);
    }
    if (xi <= lf) return 0.5 * d;
    const double e = xi - lf;
    return 0.5 * d - (3.0 * d / (2.0 * c * c) - tan(th) / c) * e * e +
           (d / (c * c * c) - tan(th) / (c * c)) * e * e * e;
}

/* Expected wave-family force at one instant, from the closed form: at the CB, or summed over
 * the hull nodes with the area weights rescaled to rho Vol; plus M_A [a_CB; 0]. */
static void expected_wave_tau(const vehicle_params *P, const airy *W, double R[3][3],
                              const double pos[3], double t, int along, double tau[6])
{
    const double rv = vehicle_rho_at(P, pos[2]) * vehicle_volume_at(P, pos[2]);
    double p[3], Rr[3], a[3], ab[3];
    mul(R, P->rB, Rr);
    for (int i = 0; i < 3; i++) p[i] = pos[i] + Rr[i];
    airy_kin(W, p, t, NULL, NULL, a);
    mul_t(R, a, ab);
    for (int i = 0; i < 6; i++)
        tau[i] = P->MA[i][0] * ab[0] + P->MA[i][1] * ab[1] + P->MA[i][2] * ab[2];
    if (!along) {
        const double F[3] = {rv * ab[0], rv * ab[1], rv * ab[2]};
        const double *r = P->rB;
        for (int i = 0; i < 3; i++) tau[i] += F[i];
        tau[3] += r[1] * F[2] - r[2] * F[1];
        tau[4] += r[2] * F[0] - r[0] * F[2];
        tau[5] += r[0] * F[1] - r[1] * F[0];
        return;
    }
    const veh_crossflow *cf = &P->crossflow;
    double ws = 0.0;
    for (int k = 0; k < cf->ngauss; k++) ws += cf->gws[k];
    for (int k = 0; k < cf->ngauss; k++) {
        const double rb[3] = {cf->gx[k], 0.0, 0.0};
        double pk[3], ak[3], akb[3];
        mul(R, rb, pk);
        for (int i = 0; i < 3; i++) pk[i] += pos[i];
        airy_kin(W, pk, t, NULL, NULL, ak);
        mul_t(R, ak, akb);
        const double c = rv * cf->gws[k] / ws;
        for (int i = 0; i < 3; i++) tau[i] += c * akb[i];
        tau[4] += -cf->gx[k] * c * akb[2]; /* (x,0,0) x f = (0, -x f_z, x f_y) */
        tau[5] += cf->gx[k] * c * akb[1];
    }
}

static void test_held_in_place(void)
{
    vehicle_params P;
    if (load_remus(&P)) return;
    /* the hull's section-area weights against an independent integral of pi r(x)^2 */
    {
        CHECK(vehicle_prepare(&P, NULL, 0) == 0, "prepare REMUS");
        const veh_crossflow *cf = &P.crossflow;
        double ws = 0.0, wsx = 0.0, vol = 0.0, volx = 0.0;
        for (int k = 0; k < cf->ngauss; k++) { ws += cf->gws[k]; wsx += cf->gws[k] * cf->gx[k]; }
        const double L = 0.191 - 0.0165 + 0.654 + 0.541 - 0.0368;
        const int m = 200000; /* midpoint rule */
        for (int i = 0; i < m; i++) {
            const double xi = (i + 0.5) * L / m, A = PI * myring_r(xi) * myring_r(xi) * L / m;
            vol += A;
            volx += A * (cf->x_nose - xi);
        }
        printf("(b) REMUS hull: sum w_k S_k = %.7g m^3 (midpoint %.7g), centroid x %.5g m (%.5g)\n",
               ws, vol, wsx / ws, volx / vol);
        CHECK_REL(ws, vol, 2e-5, "hull volume from the area weights");
        CHECK_NEAR(wsx / ws, volx / vol, 2e-5, "hull volume centroid");
    }
    const airy W = airy_make(0.8, 5.0, 2.2); /* lambda 39 m: 30 x the hull length */
    veh_sea sea;
    build_sea(&sea, SEA_REGULAR, 0.8, 5.0, 2.2);
    for (int f = 0; f < VF_COUNT; f++) P.enable[f] = 1;
    P.sea = &sea;
    const double phi = 0.05, th = 0.1, psi = 1.0;
    double R[3][3];
    rot_zyx(phi, th, psi, R);
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    const double depths[4] = {1.5, 3.0, 6.0, 12.0};
    enum { NT = 64 };
    for (int mode = 0; mode < 2; mode++) {
        P.wave_mode = mode ? WAVES_ALONG_HULL : WAVES_AT_CB;
        char err[256];
        CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);
        double c_re[4][6], c_im[4][6], mean[4][6], worst = 0.0, scale = 0.0;
        for (int iz = 0; iz < 4; iz++) {
            const double pos[3] = {4.0, -7.0, depths[iz]};
            double x[VEH_NSTATE];
            vehicle_state_from_euler(x, pos, phi, th, psi, NULL);
            for (int i = 0; i < 6; i++) c_re[iz][i] = c_im[iz][i] = mean[iz][i] = 0.0;
            for (int j = 0; j < NT; j++) {
                const double t = 17.0 + j * (5.0 / NT);
                vehicle_forces F;
                in.t = t;
                vehicle_forces_eval(&P, x, &in, &F);
                double e[6];
                expected_wave_tau(&P, &W, R, pos, t, mode, e);
                for (int i = 0; i < 6; i++) {
                    const double f = F.tau[VF_WAVES][i];
                    if (fabs(f - e[i]) > worst) worst = fabs(f - e[i]);
                    if (fabs(e[i]) > scale) scale = fabs(e[i]);
                    c_re[iz][i] += 2.0 / NT * f * cos(W.w * t);
                    c_im[iz][i] += 2.0 / NT * f * sin(W.w * t);
                    mean[iz][i] += f / NT;
                }
            }
        }
        const char *name = mode ? "along the hull" : "at the CB";
        CHECK(worst <= 1e-11 * scale, "wave force %s = closed form (%.3g of %.3g)", name, worst,
              scale);
        /* depth dependence, every dof */
        double amp0 = 0.0, amp3 = 0.0, mean0 = 0.0, werr1 = 0.0, werr2 = 0.0;
        for (int i = 0; i < 6; i++) {
            amp0 = fmax(amp0, hypot(c_re[0][i], c_im[0][i]));
            amp3 = fmax(amp3, hypot(c_re[3][i], c_im[3][i]));
            mean0 = fmax(mean0, fabs(mean[0][i]));
        }
        for (int iz = 1; iz < 4; iz++) {
            const double e1 = exp(-W.k * (depths[iz] - depths[0])), e2 = e1 * e1;
            for (int i = 0; i < 6; i++) {
                werr1 = fmax(werr1, hypot(c_re[iz][i] - e1 * c_re[0][i], c_im[iz][i] - e1 * c_im[0][i]));
                werr2 = fmax(werr2, fabs(mean[iz][i] - e2 * mean[0][i]));
            }
        }
        const double dz = depths[3] - depths[0];
        printf("(b) %s: first harmonic max %.4g -> %.4g over %.1f m (ratio %.6f, e^-k dz %.6f), "
               "error %.2g; mean Z %.4g N, e^-2kz error %.2g; vs closed form %.2g\n",
               name, amp0, amp3, dz, amp3 / amp0, exp(-W.k * dz), werr1 / amp0, mean[0][2],
               werr2 / mean0, worst / scale);
        CHECK(amp0 > 10.0, "a sizable wave force (%g N)", amp0);
        CHECK(werr1 <= 1e-12 * amp0, "%s: first harmonic decays as e^(-k z)", name);
        CHECK(mean0 > 1e-3 * amp0 && werr2 <= 1e-10 * mean0,
              "%s: second-order mean decays as e^(-2 k z)", name);
    }

    /* cross-flow drag with the wave velocity: at the CB, and per station along the hull */
    for (int f = 0; f < VF_COUNT; f++) P.enable[f] = (f == VF_CROSSFLOW || f == VF_WAVES);
    const airy S = airy_make(1.2, 3.0, 0.3); /* lambda 14 m: the velocity varies along the hull */
    build_sea(&sea, SEA_REGULAR, 1.2, 3.0, 0.3);
    for (int mode = 0; mode < 2; mode++) {
        P.wave_mode = mode ? WAVES_ALONG_HULL : WAVES_AT_CB;
        CHECK(vehicle_prepare(&P, NULL, 0) == 0, "prepare");
        const veh_crossflow *cf = &P.crossflow;
        const double pos[3] = {1.0, 2.0, 1.2};
        double x[VEH_NSTATE], worst = 0.0, scale = 0.0;
        vehicle_state_from_euler(x, pos, phi, th, psi, NULL);
        for (double t = 0.0; t < 3.0; t += 0.37) {
            vehicle_forces F;
            in.t = t;
            vehicle_forces_eval(&P, x, &in, &F);
            double e[6] = {0};
            for (int k = 0; k < cf->ngauss; k++) {
                const double rb[3] = {mode ? cf->gx[k] : P.rB[0], mode ? 0.0 : P.rB[1],
                                      mode ? 0.0 : P.rB[2]};
                double pk[3], v[3], vb[3];
                mul(R, rb, pk);
                for (int i = 0; i < 3; i++) pk[i] += pos[i];
                airy_kin(&S, pk, t, v, NULL, NULL);
                mul_t(R, v, vb);
                const double vy = -vb[1], vz = -vb[2], U = hypot(vy, vz); /* body at rest */
                const double rho = vehicle_rho_at(&P, pos[2]);
                const double dY = -0.5 * rho * cf->cd * cf->gwh[k] * vy * U;
                const double dZ = -0.5 * rho * cf->cd * cf->gwb[k] * vz * U;
                e[1] += dY;
                e[2] += dZ;
                e[4] -= cf->gx[k] * dZ;
                e[5] += cf->gx[k] * dY;
            }
            for (int i = 0; i < 6; i++) {
                worst = fmax(worst, fabs(F.tau[VF_CROSSFLOW][i] - e[i]));
                scale = fmax(scale, fabs(e[i]));
            }
        }
        printf("(b) cross-flow drag with wave velocity %s: max %.3g N, error %.2g\n",
               mode ? "per station" : "at the CB", scale, worst / scale);
        CHECK(scale > 1.0 && worst <= 1e-12 * scale, "cross-flow %s", mode ? "per station" : "CB");
    }
}

/* ---- (c) calm water is bit-identical ---------------------------------------------------- */
static void manoeuvre(const vehicle_params *P, double traj[][VEH_NSTATE], int n, double h,
                      vehicle_forces *last)
{
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.n = 1500.0 / 60.0;
    in.delta_cmd[FIN_RUDDER] = 0.12;
    in.delta_cmd[FIN_STERN] = -0.06;
    in.current_ned[0] = 0.25; in.current_ned[1] = -0.15; in.current_ned[2] = 0.01;
    const double pos[3] = {0.0, 0.0, 1.5}, nu[6] = {1.4, 0.0, 0.05, 0.0, 0.0, 0.0};
    double x[VEH_NSTATE];
    vehicle_state_from_euler(x, pos, 0.0, 0.02, 0.3, nu);
    for (int s = 0; s < n; s++) {
        tu_rk4_step_t(P, x, &in, s * h, h);
        memcpy(traj[s], x, sizeof x);
    }
    in.t = n * h;
    vehicle_forces_eval(P, x, &in, last);
}

static void test_calm_identity(void)
{
    static vehicle_params P[5];
    if (load_remus(&P[0])) return;
    P[0].enable[VF_CROSSFLOW] = 1; /* exercise the cross-flow path too */
    static veh_sea calm, rough;
    build_sea(&calm, SEA_JONSWAP, 0.0, 6.0, 0.4);
    build_sea(&rough, SEA_JONSWAP, 1.0, 6.0, 0.4);
    CHECK(!sea_active(&calm) && sea_active(&rough), "Hs = 0 builds a calm sea");
    for (int r = 1; r < 5; r++) P[r] = P[0];
    /* 0: sea NULL (reference); 1: Hs = 0, along-hull mode; 2: waves off with a rough sea;
       3: waves off, sea NULL; 4: the rough sea on (must differ) */
    P[1].sea = &calm; P[1].wave_mode = WAVES_ALONG_HULL;
    P[2].sea = &rough; P[2].enable[VF_WAVES] = 0; P[2].wave_mode = WAVES_ALONG_HULL;
    P[3].enable[VF_WAVES] = 0;
    P[4].sea = &rough;
    enum { N = 2000 };
    const double h = 0.01; /* 20 s */
    static double traj[5][N][VEH_NSTATE];
    vehicle_forces last[5];
    for (int r = 0; r < 5; r++) {
        char err[256];
        CHECK(vehicle_prepare(&P[r], err, sizeof err) == 0, "prepare run %d: %s", r, err);
        manoeuvre(&P[r], traj[r], N, h, &last[r]);
    }
    const char *what[4] = {"", "Hs = 0 (along-hull mode)", "enable[VF_WAVES] = 0, Hs = 1 m",
                           "enable[VF_WAVES] = 0, sea NULL"};
    for (int r = 1; r < 4; r++) {
        CHECK(memcmp(traj[r], traj[0], sizeof traj[0]) == 0,
              "%s: trajectory bit-identical to sea = NULL", what[r]);
        CHECK(memcmp(&last[r], &last[0], sizeof last[0]) == 0, "%s: force breakdown identical",
              what[r]);
    }
    int zero = 1;
    for (int r = 0; r < 4; r++)
        for (int i = 0; i < 6; i++) zero &= last[r].tau[VF_WAVES][i] == 0.0;
    CHECK(zero, "waves row exactly 0 in calm water");
    double dmax = 0.0;
    for (int i = 0; i < 3; i++) dmax = fmax(dmax, fabs(traj[4][N - 1][S_X + i] - traj[0][N - 1][S_X + i]));
    printf("(c) 20 s REMUS manoeuvre: 4 calm variants bit-identical (end %.6f %.6f %.6f m); "
           "Hs = 1 m moves the end by %.3g m, wave force %.3g N\n",
           traj[0][N - 1][0], traj[0][N - 1][1], traj[0][N - 1][2], dmax,
           norm3(last[4].tau[VF_WAVES]));
    CHECK(dmax > 1e-3, "the rough sea does change the run");
}

/* ---- elevation helper, names, validation ------------------------------------------------- */
static void test_api(void)
{
    const airy W = airy_make(0.6, 7.0, -0.8);
    veh_sea sea;
    build_sea(&sea, SEA_REGULAR, 0.6, 7.0, -0.8);
    vehicle_params P;
    vehicle_params_init(&P);
    P.m = 10.0; P.Ixx = P.Iyy = P.Izz = 1.0;
    P.volume.value[0] = 0.01;
    P.rB[0] = 0.3; P.rB[1] = 0.1; P.rB[2] = -0.05;
    CHECK(P.sea == NULL && P.wave_mode == WAVES_AT_CB && P.enable[VF_WAVES] == 1, "defaults");
    CHECK(strcmp(vehicle_family_name(VF_WAVES), "waves") == 0, "family name");
    CHECK(VF_WAVES == VF_FINS + 1 && VF_COUNT == VF_WAVES + 1, "waves appended last");
    char err[256];
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);
    double x[VEH_NSTATE];
    const double pos[3] = {12.0, -3.0, 2.0};
    vehicle_state_from_euler(x, pos, 0.2, -0.3, 2.5, NULL);
    CHECK(vehicle_wave_elevation(&P, x, 3.0) == 0.0, "no sea: elevation 0");
    P.sea = &sea;
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);
    double R[3][3], Rr[3], worst = 0.0;
    rot_zyx(0.2, -0.3, 2.5, R);
    mul(R, P.rB, Rr);
    for (double t = 0.0; t < 14.0; t += 0.9) {
        const double e = airy_zeta(&W, pos[0] + Rr[0], pos[1] + Rr[1], t);
        worst = fmax(worst, fabs(vehicle_wave_elevation(&P, x, t) - e));
    }
    CHECK(worst <= 1e-14, "elevation at the CB = A cos(theta) (%.3g)", worst);
    P.enable[VF_WAVES] = 0;
    CHECK(vehicle_wave_elevation(&P, x, 3.0) == 0.0, "waves off: elevation 0");
    P.enable[VF_WAVES] = 1;

    P.wave_mode = WAVES_ALONG_HULL;
    CHECK(vehicle_prepare(&P, err, sizeof err) != 0, "along-hull without a hull accepted");
    P.wave_mode = 7;
    CHECK(vehicle_prepare(&P, err, sizeof err) != 0, "unknown wave_mode accepted");
    P.wave_mode = WAVES_AT_CB;
    P.g = 9.80665;
    CHECK(vehicle_prepare(&P, err, sizeof err) != 0, "sea built for another g accepted");
}

int main(void)
{
    test_free_body();
    test_held_in_place();
    test_calm_identity();
    test_api();
    return tu_finish("test_waves_vehicle");
}
