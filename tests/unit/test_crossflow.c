/* Cross-flow drag (eq. 16 / 36a): Gauss-Legendre rule, closed-form integrals for a
 * cylinder, moment signs from r x F, the NPS two-coefficient law, the Myring hull of REMUS
 * against its data sheet, and relative (current) velocities through the full model. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static const double RHO = 1030.0;

static void cylinder(vehicle_params *p, double x0, double x1, double d, double cd, int ng)
{
    char err[256];
    vehicle_params_init(p);
    veh_crossflow *cf = &p->crossflow;
    cf->kind = CF_TABLE;
    cf->law = CF_SINGLE_CD;
    cf->cd = cd;
    cf->nstations = 2;
    cf->st_x[0] = x0; cf->st_x[1] = x1;
    cf->st_h[0] = cf->st_h[1] = d;
    cf->st_b[0] = cf->st_b[1] = d;
    cf->ngauss = ng;
    int rc = crossflow_prepare(cf, err, sizeof err);
    CHECK(rc == 0, "crossflow_prepare: %s", err);
}

static void eval(const vehicle_params *p, double v, double w, double q, double r, double tau[6])
{
    veh_ctx c;
    memset(&c, 0, sizeof c);
    c.rho = RHO;
    c.nu_r[0] = 1.3; /* surge must not matter */
    c.nu_r[1] = v; c.nu_r[2] = w; c.nu_r[4] = q; c.nu_r[5] = r;
    c.nu_r[3] = 0.7; /* roll rate must not matter */
    for (int i = 0; i < 6; i++) tau[i] = 0.0;
    crossflow_forces(p, &c, tau);
}

/* antiderivatives in s = v + x r (or w - x q) for the closed forms */
static double F_ss(double s) { return s * s * fabs(s) / 3.0; }             /* int s|s| ds */
static double F_sss(double s) { return s * s * s * fabs(s) / 4.0; }        /* int s^2|s| ds */
static double G1(double s, double a) { return pow(s * s + a * a, 1.5) / 3.0; }      /* int s sqrt(s^2+a^2) */
static double G0(double s, double a)                                              /* int sqrt(s^2+a^2) */
{
    double R = sqrt(s * s + a * a);
    return 0.5 * s * R + 0.5 * a * a * log(s + R);
}
static double G2(double s, double a)                                              /* int s^2 sqrt(s^2+a^2) */
{
    double R = sqrt(s * s + a * a);
    return s * (2.0 * s * s + a * a) * R / 8.0 - pow(a, 4) / 8.0 * log(s + R);
}

/* Independent Myring radius (Prestero eqs. 2.1/2.2) at distance xi aft of the nose tip. */
static double myring_r(double xi)
{
    const double a = 0.191, ao = 0.0165, b = 0.654, c = 0.541, n = 2.0, th = 0.436, d = 0.191;
    const double lf = a + b - ao;
    if (xi <= a - ao) {
        double s = (xi + ao - a) / a;
        return 0.5 * d * pow(1.0 - s * s, 1.0 / n);
    }
    if (xi <= lf) return 0.5 * d;
    double e = xi - lf;
    return 0.5 * d - (3.0 * d / (2.0 * c * c) - tan(th) / c) * e * e +
           (d / (c * c * c) - tan(th) / (c * c)) * e * e * e;
}

int main(void)
{
    vehicle_params P, *p = &P;
    double tau[6];

    /* --- Gauss-Legendre rule: exact for polynomials of degree 2n-1, known 5-point values */
    for (int n = 1; n <= VEH_MAX_GAUSS; n++) {
        cylinder(p, -1.0, 1.0, 1.0, 1.0, n);
        double s0 = 0.0, s2 = 0.0, sh = 0.0, sodd = 0.0;
        for (int k = 0; k < n; k++) {
            double x = p->crossflow.gx[k], w = p->crossflow.gwh[k];
            s0 += w;
            sh += w * pow(x, 2 * n - 2);
            s2 += w * x * x;
            sodd += w * pow(x, 2 * n - 1);
            CHECK(w > 0.0 && fabs(x) < 1.0, "n=%d node %d: x=%g w=%g", n, k, x, w);
        }
        CHECK_NEAR(s0, 2.0, 1e-13, "sum of weights");
        CHECK_NEAR(sh, 2.0 / (2 * n - 1), 1e-13, "int x^(2n-2)");
        CHECK_NEAR(sodd, 0.0, 1e-13, "int x^(2n-1)");
        if (n >= 2) CHECK_NEAR(s2, 2.0 / 3.0, 1e-13, "int x^2");
    }
    cylinder(p, -1.0, 1.0, 1.0, 1.0, 5);
    {
        int found = 0;
        for (int k = 0; k < 5; k++)
            if (fabs(p->crossflow.gx[k] - 0.9061798459386640) < 1e-14) {
                CHECK_NEAR(p->crossflow.gwh[k], 0.2369268850561891, 1e-14, "5-pt weight");
                found = 1;
            }
        CHECK(found, "5-point node 0.90617984593866 not found");
    }

    /* --- cylinder h = b = d, asymmetric about the origin so sign slips show */
    const double x0 = -0.72, x1 = 0.61, d = 0.191, cd = 1.1, L = x1 - x0;
    const double k = -0.5 * RHO * cd * d;   /* dY = k s|s| dx etc. */
    cylinder(p, x0, x1, d, cd, 32);

    /* pure v */
    for (double v = -0.4; v <= 0.41; v += 0.8) {
        eval(p, v, 0.0, 0.0, 0.0, tau);
        CHECK_REL(tau[1], k * v * fabs(v) * L, 1e-12, "pure v: Y");
        CHECK_REL(tau[5], k * v * fabs(v) * 0.5 * (x1 * x1 - x0 * x0), 1e-12, "pure v: N = int x dY");
        CHECK(tau[0] == 0.0 && tau[3] == 0.0, "X, K must be 0");
        CHECK_NEAR(tau[2], 0.0, 1e-15, "pure v: Z");
        CHECK_NEAR(tau[4], 0.0, 1e-15, "pure v: M");
    }
    /* pure w: Z = k w|w| L; M = -int x dZ (r x F), which is eq. (16)'s +rho/2 Cd int x b (w-xq) U */
    {
        double w = 0.3;
        eval(p, 0.0, w, 0.0, 0.0, tau);
        CHECK_REL(tau[2], k * w * w * L, 1e-12, "pure w: Z");
        CHECK_REL(tau[4], -k * w * w * 0.5 * (x1 * x1 - x0 * x0), 1e-12, "pure w: M = -int x dZ");
        CHECK(tau[2] < 0.0, "w > 0 (moving down) must give Z < 0 (drag up)");
        /* x1^2 < x0^2: more hull aft, drag up acts aft of the origin: nose-down pitch?  M =
           -int x dZ with dZ < 0: aft part (x<0) contributes negative M (nose down) */
        CHECK(tau[4] < 0.0, "longer aft hull with w > 0 gives nose-down (M < 0)");
    }
    /* smooth combined cases: U_cf never 0 (w != 0), closed forms in s = v + x r */
    {
        const double v = 0.25, w = 0.3, r = 0.5;
        eval(p, v, w, 0.0, r, tau);
        const double s0 = v + x0 * r, s1 = v + x1 * r;
        const double Y = k * (G1(s1, w) - G1(s0, w)) / r;
        const double N = k * ((G2(s1, w) - G2(s0, w)) - v * (G1(s1, w) - G1(s0, w))) / (r * r);
        const double Z = k * w * (G0(s1, w) - G0(s0, w)) / r;
        const double Mz = k * w * ((G1(s1, w) - G1(s0, w)) - v * (G0(s1, w) - G0(s0, w))) / (r * r);
        CHECK_REL(tau[1], Y, 1e-10, "v,w,r: Y");
        CHECK_REL(tau[5], N, 1e-10, "v,w,r: N");
        CHECK_REL(tau[2], Z, 1e-10, "v,w,r: Z");
        CHECK_REL(tau[4], -Mz, 1e-10, "v,w,r: M");
        /* symmetric counterpart: w, q with v constant; w - x q = s, x = (w - s)/q */
        const double q = -0.4;
        eval(p, v, w, q, 0.0, tau);
        const double t0 = w - x0 * q, t1 = w - x1 * q;   /* dx = -dt/q */
        const double Zq = -k * (G1(t1, v) - G1(t0, v)) / q;
        const double Mq = k * ((G2(t1, v) - G2(t0, v)) - w * (G1(t1, v) - G1(t0, v))) / (q * q);
        /* int x t U dx = int ((w - t)/q) t U (-dt/q) = (1/q^2) int (t - w) t U dt */
        CHECK_REL(tau[2], Zq, 1e-10, "v,w,q: Z");
        CHECK_REL(tau[4], -Mq, 1e-10, "v,w,q: M");
    }
    /* v, r with the root x = -v/r outside the hull: smooth, s|s| with fixed sign */
    {
        const double v = 0.5, r = 0.3;  /* root at -1.67 m */
        eval(p, v, 0.0, 0.0, r, tau);
        const double s0 = v + x0 * r, s1 = v + x1 * r;
        CHECK_REL(tau[1], k * (F_ss(s1) - F_ss(s0)) / r, 1e-12, "v,r (no root): Y");
        CHECK_REL(tau[5], k * ((F_sss(s1) - F_sss(s0)) - v * (F_ss(s1) - F_ss(s0))) / (r * r),
                  1e-12, "v,r (no root): N");
    }
    /* non-smooth: pure r (root at x = 0) and v, r with the root inside. The antiderivatives
       are C1 across the root, so the closed form holds; the Gauss rule loses accuracy at the
       kink of s|s| (error ~ n^-3). Measured with 32 points: see the printed values. */
    {
        double worst = 0.0;
        const double cases[3][2] = { { 0.0, 0.6 }, { 0.1, 0.5 }, { -0.2, -0.8 } };
        for (int i = 0; i < 3; i++) {
            const double v = cases[i][0], r = cases[i][1];
            eval(p, v, 0.0, 0.0, r, tau);
            const double s0 = v + x0 * r, s1 = v + x1 * r;
            const double Y = k * (F_ss(s1) - F_ss(s0)) / r;
            const double N = k * ((F_sss(s1) - F_sss(s0)) - v * (F_ss(s1) - F_ss(s0))) / (r * r);
            const double eY = fabs(tau[1] - Y) / fabs(Y), eN = fabs(tau[5] - N) / fabs(N);
            worst = fmax(worst, fmax(eY, eN));
            CHECK(eY < 2e-4 && eN < 2e-4, "kinked case v=%g r=%g: rel err Y %.2e N %.2e", v, r, eY, eN);
        }
        printf("cross-flow with U_cf = 0 inside the hull, 32 Gauss points: worst rel. error %.2e\n",
               worst);
        /* pure r: Y = -rho/2 Cd d r|r| int x|x| dx */
        const double r = 0.6;
        eval(p, 0.0, 0.0, 0.0, r, tau);
        const double I2 = (x1 * x1 * fabs(x1) - x0 * x0 * fabs(x0)) / 3.0;
        CHECK_REL(tau[1], k * r * fabs(r) * I2, 2e-4, "pure r: Y");
        CHECK(tau[5] < 0.0, "pure r > 0: yaw damping N < 0");
    }
    /* guard: no cross-flow at all, and a Gauss node exactly on the root */
    {
        eval(p, 0.0, 0.0, 0.0, 0.0, tau);
        for (int i = 0; i < 6; i++) CHECK(tau[i] == 0.0, "no flow: tau[%d] = %g", i, tau[i]);
        p->crossflow.law = CF_TWO_CD;
        p->crossflow.cdy = p->crossflow.cdz = cd;
        const double r = 0.4, v = -p->crossflow.gx[7] * r;
        eval(p, v, 0.0, 0.0, r, tau);
        for (int i = 0; i < 6; i++) CHECK(isfinite(tau[i]), "node on root: tau[%d] = %g", i, tau[i]);
        eval(p, 0.0, 0.0, 0.0, 0.0, tau);
        for (int i = 0; i < 6; i++) CHECK(tau[i] == 0.0, "two-Cd, no flow: tau[%d] = %g", i, tau[i]);
    }
    /* NPS (36a): cdy with h, cdz with b. Equal coefficients and h = b: same as (16) */
    {
        double t16[6], t36[6];
        const double v = 0.3, w = -0.2, q = 0.15, r = 0.45;
        cylinder(p, x0, x1, d, cd, 32);
        eval(p, v, w, q, r, t16);
        p->crossflow.law = CF_TWO_CD;
        p->crossflow.cdy = p->crossflow.cdz = cd;
        eval(p, v, w, q, r, t36);
        for (int i = 0; i < 6; i++) CHECK_NEAR(t36[i], t16[i], 1e-12 * (1.0 + fabs(t16[i])), "36a = 16");
        /* different coefficients, v and w only: integrand constant along the hull */
        const double cdy = 0.5, cdz = 0.6;
        p->crossflow.cdy = cdy;
        p->crossflow.cdz = cdz;
        eval(p, v, w, 0.0, 0.0, t36);
        const double U = sqrt(v * v + w * w), S = -0.5 * RHO * d * (cdy * v * v + cdz * w * w) / U;
        CHECK_REL(t36[1], S * v * L, 1e-12, "36a: Y");
        CHECK_REL(t36[2], S * w * L, 1e-12, "36a: Z");
        CHECK_REL(t36[5], S * v * 0.5 * (x1 * x1 - x0 * x0), 1e-12, "36a: N");
        CHECK_REL(t36[4], -S * w * 0.5 * (x1 * x1 - x0 * x0), 1e-12, "36a: M");
        eval(p, v, 0.0, 0.0, 0.0, t36);
        CHECK_REL(t36[1], -0.5 * RHO * d * cdy * v * v * L, 1e-12, "36a pure v uses cdy");
        eval(p, 0.0, w, 0.0, 0.0, t36);
        CHECK_REL(t36[2], 0.5 * RHO * d * cdz * w * w * L, 1e-12, "36a pure w uses cdz");
    }
    /* tapered table (2 stations): h, b linear, pure v / pure w integrate exactly */
    {
        char err[256];
        vehicle_params_init(p);
        veh_crossflow *cf = &p->crossflow;
        cf->kind = CF_TABLE; cf->law = CF_SINGLE_CD; cf->cd = 0.8; cf->ngauss = 8;
        cf->nstations = 2;
        cf->st_x[0] = -1.0; cf->st_x[1] = 2.0;
        cf->st_h[0] = 0.2; cf->st_h[1] = 0.5;
        cf->st_b[0] = 0.4; cf->st_b[1] = 0.1;
        CHECK(crossflow_prepare(cf, err, sizeof err) == 0, "%s", err);
        eval(p, 0.2, 0.0, 0.0, 0.0, tau);
        /* int h dx = 3 * 0.35; int x h dx with h = 0.3 + 0.1 x: int_{-1}^{2} 0.3x + 0.1x^2 = 0.45 + 0.3 */
        CHECK_REL(tau[1], -0.5 * RHO * 0.8 * 0.04 * 1.05, 1e-13, "taper: Y");
        CHECK_REL(tau[5], -0.5 * RHO * 0.8 * 0.04 * 0.75, 1e-13, "taper: N");
        eval(p, 0.0, 0.2, 0.0, 0.0, tau);
        /* b = 0.3 - 0.1 x: int b = 0.75; int x b = 0.45 - 0.3 = 0.15 */
        CHECK_REL(tau[2], -0.5 * RHO * 0.8 * 0.04 * 0.75, 1e-13, "taper: Z");
        CHECK_REL(tau[4], 0.5 * RHO * 0.8 * 0.04 * 0.15, 1e-13, "taper: M");
        /* bad tables are refused */
        cf->st_x[1] = -1.0;
        CHECK(crossflow_prepare(cf, err, sizeof err) != 0, "descending x accepted");
        cf->st_x[1] = 2.0; cf->nstations = 1;
        CHECK(crossflow_prepare(cf, err, sizeof err) != 0, "1 station accepted");
        cf->nstations = 2; cf->ngauss = VEH_MAX_GAUSS + 1;
        CHECK(crossflow_prepare(cf, err, sizeof err) != 0, "too many Gauss points accepted");
    }

    /* --- REMUS Myring hull (Prestero Table 2.1), nose tip at x = +0.610 m (Table A.2) */
    {
        char err[256];
        vehicle_params_init(p);
        veh_crossflow *cf = &p->crossflow;
        cf->kind = CF_MYRING; cf->law = CF_SINGLE_CD; cf->cd = 1.1; cf->ngauss = 32;
        cf->my_a = 0.191; cf->my_a_offset = 0.0165; cf->my_b = 0.654; cf->my_c = 0.541;
        cf->my_c_offset = 0.0368; cf->my_n = 2.0; cf->my_theta = 0.436; cf->my_d = 0.191;
        cf->x_nose = 0.610;
        CHECK(crossflow_prepare(cf, err, sizeof err) == 0, "%s", err);
        const double len = 0.191 - 0.0165 + 0.654 + 0.541 - 0.0368;
        double area = 0.0, vol = 0.0, wsum = 0.0, xmin = 1e9, xmax = -1e9;
        for (int i = 0; i < cf->ngauss; i++) {
            const double xi = cf->x_nose - cf->gx[i];
            const double rr = myring_r(xi);
            CHECK_NEAR(cf->gwh[i], cf->gwb[i], 1e-15, "axisymmetric: h = b");
            const double w = cf->gwh[i] / (2.0 * rr);
            wsum += w;
            area += cf->gwh[i];
            vol += w * 3.14159265358979323846 * rr * rr;
            xmin = fmin(xmin, cf->gx[i]);
            xmax = fmax(xmax, cf->gx[i]);
        }
        CHECK_NEAR(wsum, len, 1e-12, "Myring: weights sum to the hull length 1.3327 m");
        CHECK(xmax < 0.610 && xmin > 0.610 - len, "nodes inside the hull: %g..%g", xmin, xmax);
        printf("REMUS Myring hull: projected area %.5f m^2 (data sheet 0.226), volume %.6f m^3 "
               "(data sheet estimate 0.0315)\n", area, vol);
        CHECK_REL(area, 0.226, 0.01, "Myring projected area vs Prestero A_projected_xz");
        CHECK_REL(vol, 0.0315, 0.02, "Myring volume vs Prestero V_hull_est");
        /* the same area from the force: pure sway Y = -rho/2 Cd v|v| A_proj */
        eval(p, 0.2, 0.0, 0.0, 0.0, tau);
        CHECK_REL(tau[1], -0.5 * RHO * 1.1 * 0.04 * area, 1e-13, "Myring pure v: Y");
        /* independent fine midpoint integral of 2 r(x): piecewise Gauss must agree closely */
        double amid = 0.0;
        const int NM = 200000;
        for (int i = 0; i < NM; i++) amid += 2.0 * myring_r((i + 0.5) * len / NM) * len / NM;
        CHECK_REL(area, amid, 1e-6, "Myring area: Gauss vs fine midpoint");
    }

    /* --- through the full model: cross-flow sees the velocity relative to the current */
    {
        char err[256];
        cylinder(p, x0, x1, d, cd, 16);
        p->m = 30.0; p->Ixx = 0.2; p->Iyy = 3.0; p->Izz = 3.0;
        p->rho.value[0] = RHO;
        for (int f = 0; f < VF_COUNT; f++) p->enable[f] = (f == VF_CROSSFLOW);
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        double x[VEH_NSTATE];
        const double nu[6] = { 1.0, 0.3, 0.0, 0.0, 0.0, 0.0 };
        vehicle_state_from_euler(x, NULL, 0.0, 0.0, 0.0, nu);
        vehicle_forces fo;
        in.current_ned[1] = 0.3;  /* heading north: body v = east current */
        vehicle_forces_eval(p, x, &in, &fo);
        CHECK_NEAR(fo.tau[VF_CROSSFLOW][1], 0.0, 1e-12, "drifting with the current: no cross-flow");
        in.current_ned[1] = 0.0;
        vehicle_forces_eval(p, x, &in, &fo);
        CHECK_REL(fo.tau[VF_CROSSFLOW][1], k * 0.09 * L, 1e-12, "still water: cross-flow Y");
    }
    return tu_finish("test_crossflow");
}
