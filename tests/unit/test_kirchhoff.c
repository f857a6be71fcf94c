/* Kirchhoff form of the added-mass velocity forces against the explicit expansion of seed
 * eq. (14) for a centre-plane-symmetric M_A (the 18 entries of seed eq. (11), 12 distinct
 * after symmetry), written out here term by term in hydrodynamic-derivative notation.
 *
 * Derivation (by hand, Imlay/Fossen style): with X_udot... the acceleration derivatives,
 *   -a = [Xud u + Xwd w + Xqd q,  Yvd v + Ypd p + Yrd r,  Xwd u + Zwd w + Zqd q]
 *   -b = [Ypd v + Kpd p + Krd r,  Xqd u + Zqd w + Mqd q,  Yrd v + Krd p + Nrd r]
 * (symmetry: Zud = Xwd, Mud = Xqd, Kvd = Ypd, Nvd = Yrd, Mwd = Zqd, Npd = Krd), and the
 * components of a x w, a x v + b x w collected by velocity products give the rows below,
 * which are seed eq. (14) with its lost minus signs restored (Xwq = Zwd, Xvr = -Yvd, ...,
 * Nuva = Yvd - Xud, Muwa = Xud - Zwd, Kvw = Zwd - Yvd). */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

typedef struct {
    double Xud, Xwd, Xqd, Yvd, Ypd, Yrd, Zwd, Zqd, Kpd, Krd, Mqd, Nrd;
} derivs;

static double rnd(unsigned long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

/* seed eq. (14), every term; t[i][k] receives the k-th term of row i so the test can form
 * a scale from the magnitudes of the individual terms (components may cancel) */
static int eq14(const derivs *D, const double nu[6], double F[6], double t[6][16])
{
    const double u = nu[0], v = nu[1], w = nu[2], p = nu[3], q = nu[4], r = nu[5];
    const double Xud = D->Xud, Xwd = D->Xwd, Xqd = D->Xqd, Yvd = D->Yvd, Ypd = D->Ypd,
                 Yrd = D->Yrd, Zwd = D->Zwd, Zqd = D->Zqd, Kpd = D->Kpd, Krd = D->Krd,
                 Mqd = D->Mqd, Nrd = D->Nrd;
    int n[6] = {0};
    memset(t, 0, 6 * sizeof t[0]); /* rows have different numbers of terms */
#define T(row, expr) (t[row][n[row]++] = (expr))
    /* X = Zwd wq + Zqd q^2 - Yvd vr - Yrd r^2 - Ypd rp + Xwd uq */
    T(0, Zwd * w * q); T(0, Zqd * q * q); T(0, -Yvd * v * r); T(0, -Yrd * r * r);
    T(0, -Ypd * r * p); T(0, Xwd * u * q);
    /* Y = Xud ur - Zwd wp - Zqd pq - Xwd up + Xwd wr + Xqd qr */
    T(1, Xud * u * r); T(1, -Zwd * w * p); T(1, -Zqd * p * q); T(1, -Xwd * u * p);
    T(1, Xwd * w * r); T(1, Xqd * q * r);
    /* Z = -Xud uq + Yvd vp + Yrd rp + Ypd p^2 - Xwd wq - Xqd q^2 */
    T(2, -Xud * u * q); T(2, Yvd * v * p); T(2, Yrd * r * p); T(2, Ypd * p * p);
    T(2, -Xwd * w * q); T(2, -Xqd * q * q);
    /* K = (Zwd - Yvd) vw + (Yrd + Zqd)(vq - wr) - Ypd wp + Xwd uv - Xqd ur + Krd pq
     *     - (Mqd - Nrd) qr */
    T(3, (Zwd - Yvd) * v * w); T(3, (Yrd + Zqd) * v * q); T(3, -(Yrd + Zqd) * w * r);
    T(3, -Ypd * w * p); T(3, Xwd * u * v); T(3, -Xqd * u * r); T(3, Krd * p * q);
    T(3, -(Mqd - Nrd) * q * r);
    /* M = -Zqd uq + (Xud - Zwd) uw + Ypd vr - Yrd vp + Krd (r^2 - p^2) + (Kpd - Nrd) rp
     *     + Xqd wq - Xwd u^2 + Xwd w^2 */
    T(4, -Zqd * u * q); T(4, (Xud - Zwd) * u * w); T(4, Ypd * v * r); T(4, -Yrd * v * p);
    T(4, Krd * r * r); T(4, -Krd * p * p); T(4, (Kpd - Nrd) * r * p); T(4, Xqd * w * q);
    T(4, -Xwd * u * u); T(4, Xwd * w * w);
    /* N = (Yvd - Xud) uv + (Ypd + Xqd) up + Yrd ur + Zqd wp - (Ypd + Xqd) vq - (Kpd - Mqd) pq
     *     - Krd qr - Xwd vw */
    T(5, (Yvd - Xud) * u * v); T(5, (Ypd + Xqd) * u * p); T(5, Yrd * u * r); T(5, Zqd * w * p);
    T(5, -(Ypd + Xqd) * v * q); T(5, -(Kpd - Mqd) * p * q); T(5, -Krd * q * r);
    T(5, -Xwd * v * w);
#undef T
    int nmax = 0;
    for (int i = 0; i < 6; i++) {
        F[i] = 0.0;
        for (int k = 0; k < n[i]; k++) F[i] += t[i][k];
        if (n[i] > nmax) nmax = n[i];
    }
    return nmax;
}

/* M_A from the derivatives: M_A = -[derivatives], centre-plane symmetric */
static void fill_MA(const derivs *D, double MA[6][6])
{
    memset(MA, 0, 36 * sizeof(double));
    MA[0][0] = -D->Xud;
    MA[0][2] = MA[2][0] = -D->Xwd;
    MA[0][4] = MA[4][0] = -D->Xqd;
    MA[1][1] = -D->Yvd;
    MA[1][3] = MA[3][1] = -D->Ypd;
    MA[1][5] = MA[5][1] = -D->Yrd;
    MA[2][2] = -D->Zwd;
    MA[2][4] = MA[4][2] = -D->Zqd;
    MA[3][3] = -D->Kpd;
    MA[3][5] = MA[5][3] = -D->Krd;
    MA[4][4] = -D->Mqd;
    MA[5][5] = -D->Nrd;
}

int main(void)
{
    /* REMUS 100 (Prestero) values, plus made-up non-zero Xwd, Xqd, Ypd, Krd so that every
     * entry of eq. (11) takes part (REMUS has these zero by its second symmetry plane). */
    const derivs D = {.Xud = -0.93, .Xwd = -0.41, .Xqd = 0.27, .Yvd = -35.5, .Ypd = 0.13,
                      .Yrd = 1.93, .Zwd = -35.5 * 1.07, .Zqd = -1.93 * 0.9, .Kpd = -0.0704,
                      .Krd = -0.021, .Mqd = -4.88, .Nrd = -4.88 * 1.05};
    vehicle_params P;
    vehicle_params_init(&P);
    P.m = 30.48;
    P.Ixx = 0.177; P.Iyy = P.Izz = 3.45;
    fill_MA(&D, P.MA);

    unsigned long s = 2024;
    double worst = 0.0, worst_cur = 0.0;
    for (int k = 0; k < 100; k++) {
        veh_ctx c;
        memset(&c, 0, sizeof c);
        for (int i = 0; i < 3; i++) c.nu_r[i] = rnd(&s, -2.5, 2.5);
        for (int i = 3; i < 6; i++) c.nu_r[i] = rnd(&s, -1.5, 1.5);
        /* (a) still water: vc_b = 0, nu = nu_r */
        for (int i = 0; i < 6; i++) c.nu[i] = c.nu_r[i];
        double tau[6] = {0}, F[6], t[6][16];
        added_mass_forces(&P, &c, tau);
        int nt = eq14(&D, c.nu_r, F, t);
        for (int i = 0; i < 6; i++) {
            double scale = 0.0;
            for (int j = 0; j < nt; j++) scale += fabs(t[i][j]);
            if (scale == 0.0) scale = 1.0;
            worst = fmax(worst, fabs(tau[i] - F[i]) / scale);
        }

        /* (b) in a current: eq. (14) on nu_r, and -M_A [w x vc_b; 0] expanded by hand */
        for (int i = 0; i < 3; i++) c.vc_b[i] = rnd(&s, -1, 1);
        for (int i = 0; i < 3; i++) c.nu[i] = c.nu_r[i] + c.vc_b[i];
        memset(tau, 0, sizeof tau);
        added_mass_forces(&P, &c, tau);
        const double p = c.nu_r[3], q = c.nu_r[4], r = c.nu_r[5];
        const double e1 = q * c.vc_b[2] - r * c.vc_b[1], e2 = r * c.vc_b[0] - p * c.vc_b[2],
                     e3 = p * c.vc_b[1] - q * c.vc_b[0];
        /* -M_A e = [derivs] e, only the translational columns act */
        const double cur[6] = {D.Xud * e1 + D.Xwd * e3, D.Yvd * e2, D.Xwd * e1 + D.Zwd * e3,
                               D.Ypd * e2, D.Xqd * e1 + D.Zqd * e3, D.Yrd * e2};
        for (int i = 0; i < 6; i++) {
            double scale = fabs(cur[i]);
            for (int j = 0; j < nt; j++) scale += fabs(t[i][j]);
            if (scale == 0.0) scale = 1.0;
            worst_cur = fmax(worst_cur, fabs(tau[i] - (F[i] + cur[i])) / scale);
        }
    }
    printf("Kirchhoff vs eq. (14) at 100 states: max relative error %.2e (with current %.2e)\n",
           worst, worst_cur);
    CHECK(worst < 1e-12, "Kirchhoff form differs from eq. (14): %g", worst);
    CHECK(worst_cur < 1e-12, "current term differs from -M_A [w x vc_b; 0]: %g", worst_cur);

    /* the same through the assembly: family row of vehicle_forces_eval in a current */
    P.enable[VF_HYDROSTATICS] = 0;
    char err[200];
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);
    double x[VEH_NSTATE], nu[6] = {1.4, -0.3, 0.2, 0.3, -0.2, 0.5};
    vehicle_state_from_euler(x, NULL, 0.2, -0.4, 1.1, nu);
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.current_ned[0] = 0.5; in.current_ned[1] = -0.2; in.current_ned[2] = 0.1;
    vehicle_forces f;
    vehicle_forces_eval(&P, x, &in, &f);
    veh_ctx c;
    kin_context(&P, x, &in, &c);
    double F[6], t[6][16];
    eq14(&D, c.nu_r, F, t);
    const double p = nu[3], q = nu[4], r = nu[5];
    const double e1 = q * c.vc_b[2] - r * c.vc_b[1], e2 = r * c.vc_b[0] - p * c.vc_b[2],
                 e3 = p * c.vc_b[1] - q * c.vc_b[0];
    const double cur[6] = {D.Xud * e1 + D.Xwd * e3, D.Yvd * e2, D.Xwd * e1 + D.Zwd * e3,
                           D.Ypd * e2, D.Xqd * e1 + D.Zqd * e3, D.Yrd * e2};
    for (int i = 0; i < 6; i++)
        CHECK_NEAR(f.tau[VF_ADDED_MASS][i], F[i] + cur[i], 1e-12 * 50.0, "assembled row");
    return tu_finish("test_kirchhoff");
}
