/* Loads on a body: a neutrally buoyant, non-rotating body with only added mass and
 * Froude-Krylov moves with the water whatever its added mass (own point-body ODE using
 * waves_loads), and the along-hull Froude-Krylov integral against closed forms. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/waves.h"

#define PI 3.14159265358979323846
static const double G = 9.81;
static veh_sea S;

static void build(int kind, double Hs, double Tp, double dir, double spread, int n)
{
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = kind; sp.Hs = Hs; sp.Tp = Tp; sp.direction = dir; sp.spreading = spread;
    sp.ncomponents = n; sp.seed = 31337; sp.g = G;
    char err[160];
    CHECK(sea_build(&S, &sp, err, sizeof err) == 0, "sea_build: %s", err);
}

/* Gaussian elimination with partial pivoting, 6x6 (independent of the model's LU) */
static void solve6(const double M[6][6], const double b[6], double x[6])
{
    double a[6][7];
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) a[i][j] = M[i][j];
        a[i][6] = b[i];
    }
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int r = c + 1; r < 6; r++) if (fabs(a[r][c]) > fabs(a[p][c])) p = r;
        for (int j = 0; j < 7; j++) { double t = a[c][j]; a[c][j] = a[p][j]; a[p][j] = t; }
        for (int r = c + 1; r < 6; r++) {
            double f = a[r][c] / a[c][c];
            for (int j = c; j < 7; j++) a[r][j] -= f * a[c][j];
        }
    }
    for (int i = 5; i >= 0; i--) {
        double s = a[i][6];
        for (int j = i + 1; j < 6; j++) s -= a[i][j] * x[j];
        x[i] = s / a[i][i];
    }
}

/* the point body: rigid-body mass matrix about the origin with CG = CB = rB */
typedef struct {
    vehicle_params P;
    double M[6][6];     /* M_RB + M_A */
    double R[3][3];     /* fixed attitude */
    double rho, vol;    /* rho vol = m: neutrally buoyant */
    int with_ma_term;   /* 0: the common mistake (added mass on the absolute acceleration) */
    int accel;          /* enum waves_accel */
} body;

static void body_init(body *b, double MA[6][6], double R[3][3], int with_ma)
{
    memset(b, 0, sizeof *b);
    b->P.m = 45.0;
    b->P.rB[0] = 0.12; b->P.rB[1] = -0.03; b->P.rB[2] = 0.04;
    memcpy(b->P.MA, MA, sizeof b->P.MA);
    memcpy(b->R, R, sizeof b->R);
    b->rho = 1025.0;
    b->vol = b->P.m / b->rho;
    b->with_ma_term = with_ma;
    const double m = b->P.m, *r = b->P.rB;
    const double I[3] = {1.5, 7.0, 7.2};
    double Mrb[6][6] = {{0}};
    /* [m I, -m S(r); m S(r), I_o], S(r) v = r x v */
    const double Sx[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
    for (int i = 0; i < 3; i++) {
        Mrb[i][i] = m;
        Mrb[3 + i][3 + i] = I[i];
        for (int j = 0; j < 3; j++) {
            Mrb[i][3 + j] = -m * Sx[i][j];
            Mrb[3 + i][j] = m * Sx[i][j];
        }
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) b->M[i][j] = Mrb[i][j] + MA[i][j];
}

/* body accelerations nu_dot (body axes) at origin position pos, time t */
static void body_accel(const body *b, const double pos[3], double t, double nd[6], waves_point *w)
{
    waves_loads(&b->P, &S, b->R, pos, t, b->rho, b->vol, b->accel, w);
    double rhs[6];
    for (int i = 0; i < 6; i++) rhs[i] = w->tau_fk[i] + (b->with_ma_term ? w->tau_ma[i] : 0.0);
    solve6(b->M, rhs, nd);
}

/* State y = (pos of the origin, v_ned, q) of a non-rotating body: d pos/dt = v,
 * d v/dt = R nu_dot_lin, and q accumulates -(v.grad) v_f along the path, the rate at which
 * the body's velocity leaves the water's when the loads use the fixed-point acceleration. */
enum { NY = 9 };
static void body_rhs(const body *b, const double y[NY], double t, double dy[NY])
{
    double nd[6];
    waves_point w;
    body_accel(b, y, t, nd, &w);
    double J[3][3], v[3], a[3], zt;
    sea_eval_grad(&S, w.p_ned[0], w.p_ned[1], w.p_ned[2], t, &zt, v, a, J);
    for (int i = 0; i < 3; i++) {
        dy[i] = y[3 + i];
        dy[3 + i] = b->R[i][0] * nd[0] + b->R[i][1] * nd[1] + b->R[i][2] * nd[2];
        dy[6 + i] = -(J[i][0] * y[3] + J[i][1] * y[4] + J[i][2] * y[5]);
    }
}

/* RK4 to t_end; returns max |v - v_f(CB)| / rms v_f, and the final v - v_f in rel_end */
static double body_run(const body *b, double y[NY], double t_end, double dt, double *rms_vf,
                       double rel_end[3])
{
    double k1[NY], k2[NY], k3[NY], k4[NY], tmp[NY];
    const int n = (int)(t_end / dt + 0.5);
    double worst = 0, s2 = 0;
    waves_point w;
    for (int s = 0; s < n; s++) {
        const double t = s * dt;
        body_rhs(b, y, t, k1);
        for (int i = 0; i < NY; i++) tmp[i] = y[i] + 0.5 * dt * k1[i];
        body_rhs(b, tmp, t + 0.5 * dt, k2);
        for (int i = 0; i < NY; i++) tmp[i] = y[i] + 0.5 * dt * k2[i];
        body_rhs(b, tmp, t + 0.5 * dt, k3);
        for (int i = 0; i < NY; i++) tmp[i] = y[i] + dt * k3[i];
        body_rhs(b, tmp, t + dt, k4);
        for (int i = 0; i < NY; i++) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        waves_point_eval(&S, b->R, y, b->P.rB, t + dt, &w); /* the water at the CB now */
        double d = 0, vf = 0;
        for (int i = 0; i < 3; i++) {
            d += (y[3 + i] - w.v_ned[i]) * (y[3 + i] - w.v_ned[i]);
            vf += w.v_ned[i] * w.v_ned[i];
        }
        s2 += vf;
        if (d > worst) worst = d;
    }
    for (int i = 0; i < 3; i++) rel_end[i] = y[3 + i] - w.v_ned[i];
    *rms_vf = sqrt(s2 / n);
    return sqrt(worst) / *rms_vf;
}

static void rot_zyx(double phi, double th, double psi, double R[3][3])
{
    const double cf = cos(phi), sf = sin(phi), ct = cos(th), st = sin(th), cp = cos(psi), sp = sin(psi);
    const double r[3][3] = {{cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st},
                            {sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf},
                            {-st, ct * sf, ct * cf}};
    memcpy(R, r, sizeof r);
}

/* (5) the body moves with the water, whatever M_A */
static void test_moves_with_water(void)
{
    build(SEA_JONSWAP, 0.5, 6.0, 0.6, 5.0, 120);
    /* several added-mass matrices: zero, diagonal, full symmetric positive definite with
       linear-angular coupling */
    static double MA[4][6][6];
    memset(MA, 0, sizeof MA);
    const double diag[6] = {1.9, 45.0, 46.0, 0.1, 4.9, 5.1};
    for (int i = 0; i < 6; i++) MA[1][i][i] = diag[i];
    for (int i = 0; i < 6; i++) MA[2][i][i] = 10 * diag[i];
    /* full: L L^T + diag with a fixed pseudo-random L */
    unsigned long st = 12345;
    double L[6][6];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            st = st * 6364136223846793005UL + 1442695040888963407UL;
            L[i][j] = (j <= i) ? 6.0 * ((double)(st >> 11) / 9007199254740992.0 - 0.5) : 0.0;
        }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0;
            for (int k = 0; k < 6; k++) s += L[i][k] * L[j][k];
            MA[3][i][j] = s + (i == j ? diag[i] : 0.0);
        }
    double R[3][3];
    rot_zyx(0.1, -0.15, 2.0, R);

    /* instantaneous: nu_dot = [R^T a_f(CB); 0] exactly, for each M_A */
    for (int m = 0; m < 4; m++) {
        body b;
        body_init(&b, MA[m], R, 1);
        for (double t = 0; t < 30; t += 2.3) {
            const double pos[3] = {5.0 - t, 2.0 * t, 2.0};
            double nd[6];
            waves_point w;
            body_accel(&b, pos, t, nd, &w);
            const double sc = sqrt(w.a_b[0] * w.a_b[0] + w.a_b[1] * w.a_b[1] + w.a_b[2] * w.a_b[2]);
            for (int i = 0; i < 3; i++) CHECK_NEAR(nd[i], w.a_b[i], 1e-11 * sc, "linear acc = a_f");
            for (int i = 3; i < 6; i++) CHECK_NEAR(nd[i], 0.0, 1e-11 * sc, "no angular acc");
        }
    }

    /* integrated over 60 s (10 peak periods), started with the water's velocity at the CB */
    static double y0[NY], ym[2][4][NY];
    {
        waves_point w;
        const double pos[3] = {0.0, 0.0, 2.0};
        body b;
        body_init(&b, MA[0], R, 1);
        waves_point_eval(&S, (const double (*)[3])R, pos, b.P.rB, 0.0, &w);
        for (int i = 0; i < 3; i++) { y0[i] = pos[i]; y0[3 + i] = w.v_ned[i]; y0[6 + i] = 0; }
    }
    const double T = 60.0, dt = 0.02;
    double rel[2][4], rms = 0, wend[2][4][3];
    for (int acc = 0; acc < 2; acc++)
        for (int m = 0; m < 4; m++) {
            body b;
            body_init(&b, MA[m], R, 1);
            b.accel = acc ? WAVES_ACC_MATERIAL : WAVES_ACC_FIXED_POINT;
            memcpy(ym[acc][m], y0, sizeof y0);
            rel[acc][m] = body_run(&b, ym[acc][m], T, dt, &rms, wend[acc][m]);
        }
    /* the trajectory does not depend on M_A (either acceleration) */
    for (int acc = 0; acc < 2; acc++)
        for (int m = 1; m < 4; m++)
            for (int i = 0; i < 6; i++)
                CHECK_NEAR(ym[acc][m][i], ym[acc][0][i], 1e-9, "trajectory independent of M_A");
    /* material acceleration: the body IS a water particle (w = v - v_f obeys w' = -J w, w0 = 0) */
    for (int m = 0; m < 4; m++)
        CHECK(rel[1][m] < 1e-6, "material: body follows the water, max |v - v_f| / rms = %g",
              rel[1][m]);
    /* fixed-point acceleration (docs/model.md): it leaves the water only through the neglected
       convective term, exactly w(t) = -int (v.grad) v_f dt (second order) */
    for (int i = 0; i < 3; i++)
        CHECK_NEAR(wend[0][0][i], ym[0][0][6 + i], 1e-6 * rms, "fixed point: w = -int J v dt");
    double wmag = sqrt(wend[0][0][0] * wend[0][0][0] + wend[0][0][1] * wend[0][0][1] +
                       wend[0][0][2] * wend[0][0][2]);
    printf("moves with water (rms v_f %.3f m/s, 60 s): material accel max |v - v_f| = %.2g rms; "
           "fixed-point accel max %.2g rms, final v - v_f = (%.4f, %.4f, %.4f) m/s (second-order "
           "drift, depth %.2f m -> %.2f m); spread over M_A %.2g m\n",
           rms, rel[1][0], rel[0][0], wend[0][0][0], wend[0][0][1], wend[0][0][2], y0[2],
           ym[0][0][2], fabs(ym[0][3][0] - ym[0][0][0]));
    CHECK(wmag < rms, "second-order drift stays below the orbital speed in 60 s");
    CHECK(wend[0][0][2] > 0.0, "the missing wave suction lets the body sink relative to the water");

    /* negative control over one peak period: added mass on the absolute acceleration (no
       M_A a_f term) makes a heavy-added-mass body lag the water far more than the drift */
    body good, bad;
    body_init(&good, MA[2], R, 1);
    body_init(&bad, MA[2], R, 0);
    double yg[NY], yb[NY], rmsg, rmsb, wg[3], wb[3];
    memcpy(yg, y0, sizeof y0);
    memcpy(yb, y0, sizeof y0);
    const double relg = body_run(&good, yg, 6.0, dt, &rmsg, wg);
    const double relb = body_run(&bad, yb, 6.0, dt, &rmsb, wb);
    CHECK(relb > 0.5 && relb > 3.0 * relg, "without M_A a_f the body lags: %g vs %g", relb, relg);
    /* and at one instant its acceleration is m/(m + M_A) a_f for a diagonal M_A, R = I,
       CB at the origin */
    {
        double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        body_init(&bad, MA[1], I3, 0);
        memset(bad.P.rB, 0, sizeof bad.P.rB);
        memset(bad.M, 0, sizeof bad.M);
        for (int i = 0; i < 6; i++) bad.M[i][i] = (i < 3 ? bad.P.m : 1.0) + MA[1][i][i];
        double nd[6];
        waves_point w;
        const double pos[3] = {1.0, 1.0, 1.0};
        body_accel(&bad, pos, 3.0, nd, &w);
        for (int i = 0; i < 3; i++)
            CHECK_REL(nd[i], bad.P.m / (bad.P.m + MA[1][i][i]) * w.a_b[i], 1e-12, "lagging body");
    }
}

/* along-hull Froude-Krylov: closed forms for a uniform cylinder in a regular head/following
 * sea, the long-wave limit equals the point result, and the stations' kinematics */
static void test_strip(void)
{
    const double T = 6.0, H = 1.0;
    build(SEA_REGULAR, H, T, 0.0, 0.0, 1); /* travelling north = body +x with R = I */
    const double w = 2 * PI / T, k = w * w / G, A = H / 2;
    const double Lh = 12.0, rad = 0.3, rho = 1025.0, vol = PI * rad * rad * Lh;
    enum { NST = 33 };
    double xs[NST], wS[NST], vb[NST][3], ab[NST][3];
    const double hstep = Lh / (NST - 1);
    for (int i = 0; i < NST; i++) {
        xs[i] = -Lh / 2 + i * hstep;
        wS[i] = hstep / 3 * ((i == 0 || i == NST - 1) ? 1 : (i % 2 ? 4 : 2)) * PI * rad * rad;
    }
    const double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double r0[3] = {0, 0, 0};
    for (double t = 0; t < T; t += 0.55) {
        const double pos[3] = {2.0, -1.0, 3.0};
        waves_stations(&S, I3, pos, r0, t, NST, xs, vb, ab);
        double tau[6] = {0};
        waves_strip_fk(NST, xs, r0, wS, (const double (*)[3])ab, rho, vol, tau);
        const double amp = A * w * w * exp(-k * pos[2]), c = rho * vol / Lh * amp;
        const double p0 = k * pos[0] - w * t; /* phase at the origin */
        const double Iz = (sin(p0 + k * Lh / 2) - sin(p0 - k * Lh / 2)) / k;       /* int cos */
        const double Ix = -(cos(p0 + k * Lh / 2) - cos(p0 - k * Lh / 2)) / k;      /* int sin */
        const double xc = Lh / 2;
        const double Ixz = (xc * sin(p0 + k * xc) + cos(p0 + k * xc) / k) / k -
                           (-xc * sin(p0 - k * xc) + cos(p0 - k * xc) / k) / k;   /* int x cos */
        CHECK_NEAR(tau[0], c * Ix, 1e-7 * c * Lh, "strip X");
        CHECK_NEAR(tau[1], 0.0, 1e-9 * c * Lh, "strip Y");
        CHECK_NEAR(tau[2], c * Iz, 1e-7 * c * Lh, "strip Z");
        CHECK_NEAR(tau[4], -c * Ixz, 1e-7 * c * Lh * Lh, "strip M = -int x dZ");
        CHECK_NEAR(tau[3], 0.0, 1e-9 * c * Lh * Lh, "strip K");
        CHECK_NEAR(tau[5], 0.0, 1e-9 * c * Lh * Lh, "strip N");
    }
    /* long waves: strip -> point FK at the centroid (rB = 0 here) */
    build(SEA_JONSWAP, 1.0, 40.0, 0.8, 3.0, 60);
    double R[3][3];
    rot_zyx(0.05, 0.1, -1.0, R);
    vehicle_params P;
    memset(&P, 0, sizeof P);
    for (double t = 0; t < 100; t += 7.7) {
        const double pos[3] = {30.0, 10.0, 4.0};
        waves_stations(&S, (const double (*)[3])R, pos, r0, t, NST, xs, vb, ab);
        double tau[6] = {0};
        waves_strip_fk(NST, xs, r0, wS, (const double (*)[3])ab, rho, vol, tau);
        waves_point wp;
        waves_loads(&P, &S, (const double (*)[3])R, pos, t, rho, vol, WAVES_ACC_FIXED_POINT, &wp);
        const double F = sqrt(wp.tau_fk[0] * wp.tau_fk[0] + wp.tau_fk[1] * wp.tau_fk[1] +
                              wp.tau_fk[2] * wp.tau_fk[2]);
        for (int i = 0; i < 3; i++) CHECK_NEAR(tau[i], wp.tau_fk[i], 0.02 * F, "long-wave limit");
        /* stations against direct evaluation at pos + R (x_k, 0, 0) */
        for (int kk = 0; kk < NST; kk += 8) {
            double p[3], v[3], a[3];
            for (int i = 0; i < 3; i++) p[i] = pos[i] + R[i][0] * xs[kk];
            sea_kinematics(&S, p[0], p[1], p[2], t, v, a);
            for (int i = 0; i < 3; i++) {
                const double vbi = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
                CHECK_NEAR(vb[kk][i], vbi, 1e-14, "station velocity in body axes");
            }
        }
    }
    /* uniform acceleration field: strip equals the point FK exactly when the centroid = rB */
    {
        double au[NST][3];
        for (int i = 0; i < NST; i++) { au[i][0] = 0.3; au[i][1] = -0.2; au[i][2] = 0.7; }
        const double r1[3] = {0.0, 0.01, 0.02};
        double tau[6] = {0};
        waves_strip_fk(NST, xs, r1, wS, (const double (*)[3])au, rho, vol, tau);
        const double rv = rho * vol, Fp[3] = {rv * 0.3, -rv * 0.2, rv * 0.7};
        for (int i = 0; i < 3; i++) CHECK_REL(tau[i], Fp[i], 1e-13, "uniform: force");
        CHECK_NEAR(tau[3], r1[1] * Fp[2] - r1[2] * Fp[1], 1e-9, "uniform: K about centroid r1");
        CHECK_NEAR(tau[4], r1[2] * Fp[0] - 0.0 * Fp[2], 1e-9, "uniform: M");
        CHECK_NEAR(tau[5], 0.0 * Fp[1] - r1[1] * Fp[0], 1e-9, "uniform: N");
    }
}

int main(void)
{
    test_moves_with_water();
    test_strip();
    return tu_finish("test_waves_body");
}
