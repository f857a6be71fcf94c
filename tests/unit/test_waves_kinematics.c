/* Airy kinematics against closed forms: depth decay e^(-kz) (deep) and the cosh/sinh forms
 * (finite depth), velocity/acceleration/elevation consistency by finite differences,
 * incompressibility and irrotationality, the direction convention, the surface clamp, the
 * Froude-Krylov force decay, the calm sea (exact zeros) and the cost per evaluation. */
#include <math.h>
#include <string.h>
#include <time.h>
#include "testutil.h"
#include "model/waves.h"

#define PI 3.14159265358979323846
static const double G = 9.81;

static veh_sea S; /* large: keep off the stack of each test */

static void build(veh_sea *s, int kind, double Hs, double Tp, double depth, double dir,
                  double spread, int n, uint64_t seed)
{
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = kind;
    sp.Hs = Hs;
    sp.Tp = Tp;
    sp.water_depth = depth;
    sp.direction = dir;
    sp.spreading = spread;
    sp.ncomponents = n;
    sp.seed = seed;
    sp.g = G;
    char err[160];
    int rc = sea_build(s, &sp, err, sizeof err);
    CHECK(rc == 0, "sea_build: %s", err);
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* (4) deep water: |v| and |a| decay as e^(-k dz); components too; and the closed form */
static void test_deep_decay(void)
{
    const double H = 0.6, T = 7.0, beta = 0.7;
    build(&S, SEA_REGULAR, H, T, 0.0, beta, 0.0, 1, 1);
    const double w = 2 * PI / T, k = w * w / G, A = H / 2;
    CHECK(S.n == 1 && S.k[0] == k, "regular deep wave: k = w^2/g");
    const double x = 3.1, y = -2.4;
    for (double t = 0.0; t < 7.0; t += 0.37) {
        double v1[3], a1[3], v2[3], a2[3];
        const double z1 = 0.8, z2 = 6.3;
        sea_kinematics(&S, x, y, z1, t, v1, a1);
        sea_kinematics(&S, x, y, z2, t, v2, a2);
        const double ratio = exp(-k * (z2 - z1));
        CHECK_REL(norm3(v2) / norm3(v1), ratio, 1e-9, "|v| decay");
        CHECK_REL(norm3(a2) / norm3(a1), ratio, 1e-9, "|a| decay");
        /* circular orbits: |v| = A w e^-kz, |a| = A w^2 e^-kz at every phase */
        CHECK_REL(norm3(v1), A * w * exp(-k * z1), 1e-12, "|v| = A w e^-kz");
        CHECK_REL(norm3(a1), A * w * w * exp(-k * z1), 1e-12, "|a| = A w^2 e^-kz");
        /* closed form (docs/model.md) */
        const double th = k * (x * cos(beta) + y * sin(beta)) - w * t;
        const double uh = A * w * exp(-k * z2) * cos(th);
        const double ref[3] = {uh * cos(beta), uh * sin(beta), -A * w * exp(-k * z2) * sin(th)};
        for (int i = 0; i < 3; i++) CHECK_NEAR(v2[i], ref[i], 1e-13, "deep closed form");
    }
}

/* (4) finite depth against cosh(k(h-z))/sinh(kh) and sinh(k(h-z))/sinh(kh), directly */
static void test_finite_depth(void)
{
    const double H = 0.8, T = 8.0, h = 9.0, beta = -2.1;
    build(&S, SEA_REGULAR, H, T, h, beta, 0.0, 1, 1);
    const double w = 2 * PI / T, k = S.k[0], A = H / 2;
    CHECK(k * h < 1.5 && k * h > 0.3, "intermediate depth, kh = %g", k * h);
    const double zs[] = {0.0, 1.5, 4.0, 8.9, 9.0};
    for (int iz = 0; iz < 5; iz++) {
        for (double t = 0.0; t < 8.0; t += 0.61) {
            const double x = 5.0, y = 1.0, z = zs[iz];
            double v[3], a[3];
            sea_kinematics(&S, x, y, z, t, v, a);
            const double th = k * (x * cos(beta) + y * sin(beta)) - w * t;
            const double fh = cosh(k * (h - z)) / sinh(k * h), fv = sinh(k * (h - z)) / sinh(k * h);
            const double vr[3] = {A * w * fh * cos(th) * cos(beta), A * w * fh * cos(th) * sin(beta),
                                  -A * w * fv * sin(th)};
            const double ar[3] = {A * w * w * fh * sin(th) * cos(beta),
                                  A * w * w * fh * sin(th) * sin(beta), A * w * w * fv * cos(th)};
            for (int i = 0; i < 3; i++) {
                CHECK_NEAR(v[i], vr[i], 1e-12 * A * w * fh, "finite-depth velocity");
                CHECK_NEAR(a[i], ar[i], 1e-12 * A * w * w * fh, "finite-depth acceleration");
            }
        }
    }
    /* vertical velocity vanishes at the seabed; horizontal does not */
    double v[3], a[3];
    sea_kinematics(&S, 0.3, 0.2, h, 1.1, v, a);
    CHECK(fabs(v[2]) < 1e-15 && fabs(a[2]) < 1e-15, "w = 0 at the seabed: %g", v[2]);
    /* below the seabed: clamped to the seabed value */
    double vb[3], ab[3];
    sea_kinematics(&S, 0.3, 0.2, h + 3.0, 1.1, vb, ab);
    CHECK(memcmp(v, vb, sizeof v) == 0 && memcmp(a, ab, sizeof a) == 0, "seabed clamp");
}

/* above the mean surface (in a crest) the z = 0 values are used */
static void test_surface_clamp(void)
{
    build(&S, SEA_JONSWAP, 1.5, 7.0, 0.0, 0.3, 4.0, 80, 7);
    for (double t = 0.0; t < 20.0; t += 1.3) {
        double v0[3], a0[3], v1[3], a1[3];
        sea_kinematics(&S, 1.0, 2.0, 0.0, t, v0, a0);
        sea_kinematics(&S, 1.0, 2.0, -0.4, t, v1, a1);
        CHECK(memcmp(v0, v1, sizeof v0) == 0 && memcmp(a0, a1, sizeof a0) == 0, "z < 0 clamp");
    }
}

/* consistency by finite differences: a = dv/dt, surface w_down = -dzeta/dt,
 * div v = 0 and curl v = 0 (potential flow), on an irregular short-crested finite-depth sea */
static void test_field_identities(void)
{
    build(&S, SEA_JONSWAP, 1.0, 6.0, 25.0, 1.1, 6.0, 120, 42);
    const double d = 1e-4;
    double worst_a = 0.0, worst_div = 0.0, worst_curl = 0.0, worst_kin = 0.0, worst_grad = 0.0;
    for (int j = 0; j < 40; j++) {
        const double x = 3.0 * j - 40.0, y = 17.0 - 1.7 * j, z = 0.1 + 0.2 * (j % 10), t = 5.3 * j;
        double v[3], a[3], vp[3], vm[3], dummy[3];
        sea_kinematics(&S, x, y, z, t, v, a);
        sea_kinematics(&S, x, y, z, t + d, vp, dummy);
        sea_kinematics(&S, x, y, z, t - d, vm, dummy);
        const double scale = norm3(a) + 1e-3;
        for (int i = 0; i < 3; i++) {
            double e = fabs((vp[i] - vm[i]) / (2 * d) - a[i]) / scale;
            if (e > worst_a) worst_a = e;
        }
        /* spatial gradient J[i][m] = dv_i/dx_m */
        double J[3][3];
        for (int m = 0; m < 3; m++) {
            double pp[3] = {x, y, z}, pm[3] = {x, y, z};
            pp[m] += d;
            pm[m] -= d;
            sea_kinematics(&S, pp[0], pp[1], pp[2], t, vp, dummy);
            sea_kinematics(&S, pm[0], pm[1], pm[2], t, vm, dummy);
            for (int i = 0; i < 3; i++) J[i][m] = (vp[i] - vm[i]) / (2 * d);
        }
        /* analytic gradient against the finite differences; symmetric, traceless */
        double Ja[3][3], zt, va[3], aa[3];
        sea_eval_grad(&S, x, y, z, t, &zt, va, aa, Ja);
        for (int i = 0; i < 3; i++) {
            CHECK(va[i] == v[i] && aa[i] == a[i], "sea_eval_grad: same v, a as sea_kinematics");
            for (int m = 0; m < 3; m++) {
                double e = fabs(Ja[i][m] - J[i][m]);
                if (e > worst_grad) worst_grad = e;
                CHECK_NEAR(Ja[i][m], Ja[m][i], 1e-14, "grad v symmetric (irrotational)");
            }
        }
        CHECK_NEAR(Ja[0][0] + Ja[1][1] + Ja[2][2], 0.0, 1e-14, "grad v traceless");
        CHECK(zt == sea_elevation(&S, x, y, t), "sea_eval_grad: same zeta");
        double gs = 0.0;
        for (int i = 0; i < 3; i++)
            for (int m = 0; m < 3; m++) gs += fabs(J[i][m]);
        gs += 1e-3;
        const double div = J[0][0] + J[1][1] + J[2][2];
        const double curl = fabs(J[2][1] - J[1][2]) + fabs(J[0][2] - J[2][0]) + fabs(J[1][0] - J[0][1]);
        if (fabs(div) / gs > worst_div) worst_div = fabs(div) / gs;
        if (curl / gs > worst_curl) worst_curl = curl / gs;
        /* linear kinematic surface condition: dzeta/dt = upward velocity at z = 0 */
        double vs[3];
        sea_kinematics(&S, x, y, 0.0, t, vs, dummy);
        const double dzdt = (sea_elevation(&S, x, y, t + d) - sea_elevation(&S, x, y, t - d)) / (2 * d);
        const double e = fabs(dzdt + vs[2]) / (fabs(vs[2]) + 1e-3);
        if (e > worst_kin) worst_kin = e;
    }
    printf("identities: |dv/dt - a| %.2g, |div| %.2g, |curl| %.2g, |dzeta/dt + w| %.2g (rel),"
           " |grad - FD| %.2g 1/s\n", worst_a, worst_div, worst_curl, worst_kin, worst_grad);
    CHECK(worst_grad < 1e-8, "analytic grad v vs finite differences (%g 1/s)", worst_grad);
    CHECK(worst_a < 1e-6, "a = dv/dt (%g)", worst_a);
    CHECK(worst_div < 1e-6, "div v = 0 (%g)", worst_div);
    CHECK(worst_curl < 1e-6, "curl v = 0 (%g)", worst_curl);
    CHECK(worst_kin < 1e-6, "dzeta/dt = -w_down at the surface (%g)", worst_kin);
}

/* direction convention: a wave with direction beta travels towards beta (clockwise from
 * north), crest speed w/k; at a crest the water moves forward along beta */
static void test_direction(void)
{
    const double beta = PI / 2.0; /* travelling towards east */
    build(&S, SEA_REGULAR, 1.0, 5.0, 0.0, beta, 0.0, 1, 1);
    const double w = 2 * PI / 5.0, k = w * w / G, c = w / k;
    for (double tau = 0.5; tau < 5.0; tau += 0.5) {
        CHECK_NEAR(sea_elevation(&S, 2.0, 1.0 + c * tau, tau), sea_elevation(&S, 2.0, 1.0, 0.0),
                   1e-12, "pattern moves east at c");
        CHECK(fabs(sea_elevation(&S, 2.0 + c * tau, 1.0, tau) - sea_elevation(&S, 2.0, 1.0, 0.0)) > 1e-3,
              "and not north");
    }
    double v[3], a[3];
    sea_kinematics(&S, 0.0, 0.0, 0.0, 0.0, v, a); /* crest at the origin at t = 0 */
    CHECK_NEAR(sea_elevation(&S, 0.0, 0.0, 0.0), 0.5, 1e-15, "regular: crest at origin, A = H/2");
    CHECK_NEAR(v[1], 0.5 * w, 1e-14, "crest: forward (east) velocity A w");
    CHECK_NEAR(v[0], 0.0, 1e-14, "no north velocity");
    CHECK_NEAR(a[2], 0.5 * w * w, 1e-14, "crest: downward acceleration A w^2");
}

/* (4) Froude-Krylov force of a body held in place decays as e^(-k dz), any attitude */
static void test_fk_decay(void)
{
    build(&S, SEA_REGULAR, 1.0, 6.0, 0.0, 0.4, 0.0, 1, 1);
    const double k = S.k[0];
    vehicle_params P;
    memset(&P, 0, sizeof P);
    P.rB[0] = 0.1; P.rB[2] = 0.02;
    for (int i = 0; i < 6; i++) P.MA[i][i] = 1.0 + i;
    /* rotation: yaw 0.5, pitch 0.2, roll -0.1 */
    const double ps = 0.5, th = 0.2, ph = -0.1;
    const double cps = cos(ps), sps = sin(ps), cth = cos(th), sth = sin(th), cph = cos(ph), sph = sin(ph);
    const double R[3][3] = {
        {cps * cth, -sps * cph + cps * sth * sph, sps * sph + cps * cph * sth},
        {sps * cth, cps * cph + sph * sth * sps, -cps * sph + sth * sps * cph},
        {-sth, cth * sph, cth * cph}};
    for (double t = 0.0; t < 6.0; t += 0.7) {
        waves_point w1, w2;
        const double p1[3] = {4.0, 3.0, 2.0}, p2[3] = {4.0, 3.0, 7.5};
        waves_loads(&P, &S, R, p1, t, 1025.0, 0.03, WAVES_ACC_FIXED_POINT, &w1);
        waves_loads(&P, &S, R, p2, t, 1025.0, 0.03, WAVES_ACC_FIXED_POINT, &w2);
        const double ratio = exp(-k * (w2.p_ned[2] - w1.p_ned[2]));
        CHECK_REL(norm3(w2.tau_fk) / norm3(w1.tau_fk), ratio, 1e-9, "|F_FK| decays as e^-kz");
        CHECK_REL(norm3(w1.tau_fk), 1025.0 * 0.03 * 0.5 * S.omega[0] * S.omega[0] *
                  exp(-k * w1.p_ned[2]), 1e-12, "|F_FK| = rho Vol A w^2 e^-kz");
        /* body-axes force = R^T (rho Vol a_ned); moment = rB x F */
        for (int i = 0; i < 3; i++) {
            double f = 0.0;
            for (int j = 0; j < 3; j++) f += R[j][i] * 1025.0 * 0.03 * w1.a_ned[j];
            CHECK_NEAR(w1.tau_fk[i], f, 1e-12, "F_FK in body axes");
            CHECK_NEAR(w1.tau_ma[i], (1.0 + i) * w1.a_b[i], 1e-12, "M_A a_b (diagonal M_A)");
        }
        const double *F = w1.tau_fk, *r = P.rB;
        CHECK_NEAR(w1.tau_fk[3], r[1] * F[2] - r[2] * F[1], 1e-12, "K");
        CHECK_NEAR(w1.tau_fk[4], r[2] * F[0] - r[0] * F[2], 1e-12, "M");
        CHECK_NEAR(w1.tau_fk[5], r[0] * F[1] - r[1] * F[0], 1e-12, "N");
        CHECK(w1.tau_ma[3] == 0.0 && w1.tau_ma[4] == 0.0 && w1.tau_ma[5] == 0.0, "diag M_A: no moment");
    }
}

/* (6) Hs = 0: exact zeros from every function, for every kind */
static void test_calm(void)
{
    const int kinds[] = {SEA_REGULAR, SEA_JONSWAP, SEA_PM};
    vehicle_params P;
    memset(&P, 0, sizeof P);
    P.rB[2] = 0.05;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) P.MA[i][j] = (i == j) ? 3.0 : 0.5;
    const double R[3][3] = {{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
    const double pos[3] = {10.0, -5.0, 1.0};
    for (int kk = 0; kk < 3; kk++) {
        build(&S, kinds[kk], 0.0, 6.0, 20.0, 0.3, 2.0, 50, 3);
        CHECK(S.n == 0 && !sea_active(&S), "calm sea has no components");
        const double zero3[3] = {0.0, 0.0, 0.0};
        for (double t = 0.0; t < 10.0; t += 0.9) {
            double v[3] = {1, 1, 1}, a[3] = {1, 1, 1}, zt = 1.0;
            sea_kinematics(&S, 1.0, 2.0, 3.0, t, v, a);
            CHECK(memcmp(v, zero3, sizeof v) == 0 && memcmp(a, zero3, sizeof a) == 0, "v, a = +0");
            sea_eval(&S, 1.0, 2.0, 3.0, t, &zt, v, a);
            double e = sea_elevation(&S, 1.0, 2.0, t);
            CHECK(memcmp(&zt, &zero3[0], sizeof zt) == 0 && memcmp(&e, &zero3[0], sizeof e) == 0,
                  "zeta = +0");
            waves_point w;
            waves_loads(&P, &S, R, pos, t, 1025.0, 0.03, WAVES_ACC_MATERIAL, &w);
            static const double z6[6];
            CHECK(memcmp(w.tau_fk, z6, sizeof z6) == 0 && memcmp(w.tau_ma, z6, sizeof z6) == 0 &&
                  memcmp(w.v_b, z6, 3 * sizeof(double)) == 0 &&
                  memcmp(w.a_b, z6, 3 * sizeof(double)) == 0 && w.zeta == 0.0, "loads = +0");
        }
        CHECK(sea_spectrum(&S, 1.0) == 0.0, "calm spectrum");
    }
    CHECK(!sea_active(NULL), "NULL sea inactive");
    double v[3], a[3];
    sea_kinematics(NULL, 0, 0, 1, 0, v, a);
    CHECK(v[0] == 0.0 && a[2] == 0.0, "NULL sea gives zeros");
}

/* invalid specs are refused with a message */
static void test_validation(void)
{
    sea_spec sp;
    char err[160];
    sea_spec_init(&sp);
    sp.Hs = 1.0;
    sp.Tp = 0.0;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0 && S.n == 0, "Tp = 0 refused");
    sp.Tp = 6.0; sp.gamma = 0.5;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "gamma < 1 refused");
    sp.gamma = 3.3; sp.ncomponents = SEA_MAX_COMPONENTS + 1;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "too many components refused");
    sp.ncomponents = 10; sp.Hs = -1.0;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "Hs < 0 refused");
    sp.Hs = NAN;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "Hs NaN refused");
    sp.Hs = 1.0; sp.omega_min = 2.0; sp.omega_max = 1.0;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "empty range refused");
    sp.omega_min = 0.0; sp.omega_max = 0.0; sp.spreading = -1.0;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "negative spreading refused");
    sp.spreading = 0.0; sp.water_depth = NAN;
    CHECK(sea_build(&S, &sp, err, sizeof err) != 0, "NaN depth refused");
    sp.water_depth = 0.0;
    CHECK(sea_build(&S, &sp, err, sizeof err) == 0, "valid spec accepted: %s", err);
    /* finite but absurd: k = omega^2/g overflows (a fuzzed FMU state had Tp = 1.4e-158 s,
       and its elevation output came out NaN); Hs beyond any sea */
    for (int kind = SEA_REGULAR; kind <= SEA_PM; kind++) {
        sp.kind = kind;
        sp.Tp = 1.4e-158;
        CHECK(sea_build(&S, &sp, err, sizeof err) != 0 && S.n == 0,
              "kind %d: Tp = 1.4e-158 s refused", kind);
        sp.Tp = 6.0;
        sp.Hs = 100.5;
        CHECK(sea_build(&S, &sp, err, sizeof err) != 0 && S.n == 0,
              "kind %d: Hs = 100.5 m refused (the limit is %g m)", kind, SEA_HS_MAX);
        sp.Hs = 1.0;
        CHECK(sea_build(&S, &sp, err, sizeof err) == 0, "kind %d: valid again: %s", kind, err);
    }
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* cost per evaluation, 100 components (printed; timing is not checked: shared machine) */
static void test_cost(void)
{
    const double depths[2] = {0.0, 30.0};
    for (int d = 0; d < 2; d++) {
        build(&S, SEA_JONSWAP, 1.0, 6.0, depths[d], 0.0, 5.0, 100, 11);
        const int n = 20000;
        double acc = 0.0, v[3], a[3], zt;
        double t0 = now_s();
        for (int i = 0; i < n; i++) {
            sea_kinematics(&S, 0.01 * i, 0.0, 2.0, 0.25 * i, v, a);
            acc += v[0] + a[2];
        }
        double t1 = now_s();
        for (int i = 0; i < n; i++) {
            sea_eval(&S, 0.01 * i, 0.0, 2.0, 0.25 * i, &zt, v, a);
            acc += zt + v[0];
        }
        double t2 = now_s();
        for (int i = 0; i < n; i++) acc += sea_elevation(&S, 0.01 * i, 0.0, 0.25 * i);
        double t3 = now_s();
        double J[3][3];
        for (int i = 0; i < n; i++) {
            sea_eval_grad(&S, 0.01 * i, 0.0, 2.0, 0.25 * i, &zt, v, a, J);
            acc += J[0][2] + v[1];
        }
        double t4 = now_s();
        printf("cost (%s, 100 comp.): kinematics %.0f ns, eval (zeta+v+a) %.0f ns, elevation %.0f ns,"
               " eval+grad %.0f ns [checksum %.3g]\n", d ? "depth 30 m" : "deep", 1e9 * (t1 - t0) / n,
               1e9 * (t2 - t1) / n, 1e9 * (t3 - t2) / n, 1e9 * (t4 - t3) / n, acc);
        CHECK(isfinite(acc), "finite");
    }
}

int main(void)
{
    test_deep_decay();
    test_finite_depth();
    test_surface_clamp();
    test_field_identities();
    test_direction();
    test_fk_decay();
    test_calm();
    test_validation();
    test_cost();
    return tu_finish("test_waves_kinematics");
}
