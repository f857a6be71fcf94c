/* Rigid body against seed eqs. (1)-(6) (docs/model.md) written out term by term, the mass-matrix
 * solve, and vehicle_prepare's validation. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static double rnd(unsigned long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void make_params(vehicle_params *p)
{
    vehicle_params_init(p);
    p->m = 30.48;
    p->rG[0] = 0.013; p->rG[1] = -0.007; p->rG[2] = 0.0196;
    p->Ixx = 0.177; p->Iyy = 3.45; p->Izz = 3.45;
    p->Ixy = 0.011; p->Ixz = -0.035; p->Iyz = 0.021;
}

/* seed eqs. (1)-(6): left sides with accelerations da and velocities nu, as printed */
static void eqs_1_6(const vehicle_params *P, const double nu[6], const double d[6], double L[6])
{
    const double m = P->m, xG = P->rG[0], yG = P->rG[1], zG = P->rG[2];
    const double u = nu[0], v = nu[1], w = nu[2], p = nu[3], q = nu[4], r = nu[5];
    const double du = d[0], dv = d[1], dw = d[2], dp = d[3], dq = d[4], dr = d[5];
    const double Ixx = P->Ixx, Iyy = P->Iyy, Izz = P->Izz, Ixy = P->Ixy, Ixz = P->Ixz,
                 Iyz = P->Iyz, Izx = P->Ixz;
    L[0] = m * (du - v * r + w * q - xG * (q * q + r * r) + yG * (p * q - dr) + zG * (p * r + dq));
    L[1] = m * (dv - w * p + u * r - yG * (r * r + p * p) + zG * (q * r - dp) + xG * (q * p + dr));
    L[2] = m * (dw - u * q + v * p - zG * (p * p + q * q) + xG * (r * p - dq) + yG * (r * q + dp));
    L[3] = Ixx * dp + (Izz - Iyy) * q * r - (dr + p * q) * Ixz + (r * r - q * q) * Iyz +
           (p * r - dq) * Ixy + m * (yG * (dw - u * q + v * p) - zG * (dv - w * p + u * r));
    L[4] = Iyy * dq + (Ixx - Izz) * r * p - (dp + q * r) * Ixy + (p * p - r * r) * Izx +
           (q * p - dr) * Iyz + m * (zG * (du - v * r + w * q) - xG * (dw - u * q + v * p));
    L[5] = Izz * dr + (Iyy - Ixx) * p * q - (dq + r * p) * Iyz + (q * q - p * p) * Ixy +
           (r * q - dp) * Izx + m * (xG * (dv - w * p + u * r) - yG * (du - v * r + w * q));
}

static void test_against_eqs_1_6(void)
{
    vehicle_params p;
    make_params(&p);
    double M[6][6];
    rigid_body_mass_matrix(&p, M);
    unsigned long s = 12345;
    double worst = 0.0;
    for (int k = 0; k < 100; k++) {
        double nu[6], d[6], zero[6] = {0}, L[6], Lacc[6];
        for (int i = 0; i < 6; i++) {
            nu[i] = rnd(&s, -2, 2);
            d[i] = rnd(&s, -3, 3);
        }
        /* (1)-(6) = M_RB d + C_RB(nu) nu: split into the acceleration and velocity parts */
        eqs_1_6(&p, nu, d, L);
        eqs_1_6(&p, zero, d, Lacc);
        veh_ctx c;
        memset(&c, 0, sizeof c);
        for (int i = 0; i < 6; i++) c.nu[i] = c.nu_r[i] = nu[i];
        double tau[6] = {0};
        rigid_body_coriolis(&p, &c, tau);
        for (int i = 0; i < 6; i++) {
            double Md = 0.0, scale = 0.0;
            for (int j = 0; j < 6; j++) {
                Md += M[i][j] * d[j];
                scale += fabs(M[i][j] * d[j]);
            }
            scale += fabs(L[i]) + fabs(tau[i]) + 1.0;
            double e1 = fabs(Md - Lacc[i]) / scale;            /* M_RB d = accel. part */
            double e2 = fabs((L[i] - Lacc[i]) + tau[i]) / scale; /* -C nu = -(vel. part) */
            worst = fmax(worst, fmax(e1, e2));
        }
    }
    printf("rigid body vs eqs (1)-(6): max relative error %.2e\n", worst);
    CHECK(worst < 1e-13, "M_RB / C_RB differ from eqs (1)-(6): %g", worst);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) CHECK_NEAR(M[i][j], M[j][i], 0.0, "M_RB symmetric");
}

static void test_solve(void)
{
    vehicle_params p;
    make_params(&p);
    p.MA[0][0] = 0.93; p.MA[1][1] = 35.5; p.MA[2][2] = 35.5;
    p.MA[3][3] = 0.0704; p.MA[4][4] = 4.88; p.MA[5][5] = 4.88;
    p.MA[1][5] = p.MA[5][1] = -1.93; p.MA[2][4] = p.MA[4][2] = 1.93;
    p.volume.value[0] = p.m / 1025.0;
    char err[256];
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "prepare: %s", err);
    double x[VEH_NSTATE], nu[6] = {1.3, 0.2, -0.1, 0.4, -0.3, 0.25};
    vehicle_state_from_euler(x, NULL, 0.3, 0.2, 0.1, nu);
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    vehicle_forces f;
    vehicle_forces_eval(&p, x, &in, &f);
    /* (M_RB + M_A) nu_dot = total, with M built here from the parameters */
    double M[6][6];
    rigid_body_mass_matrix(&p, M);
    for (int i = 0; i < 6; i++) {
        double r = -f.total[i];
        for (int j = 0; j < 6; j++) r += (M[i][j] + p.MA[i][j]) * f.nu_dot[j];
        CHECK(fabs(r) < 1e-12 * (1.0 + fabs(f.total[i])), "residual %g in row %d", r, i);
    }
    double sum[6] = {0};
    for (int k = 0; k < VF_COUNT; k++)
        for (int i = 0; i < 6; i++) sum[i] += f.tau[k][i];
    for (int i = 0; i < 6; i++) CHECK_NEAR(sum[i], f.total[i], 1e-12, "total = sum of rows");
    /* derivatives carry the same accelerations */
    double dx[VEH_NSTATE];
    vehicle_derivatives(&p, x, &in, dx);
    for (int i = 0; i < 6; i++) CHECK_NEAR(dx[S_U + i], f.nu_dot[i], 0.0, "dx = nu_dot");

    /* a disabled family contributes nothing and M loses M_A when added mass is off */
    p.enable[VF_HYDROSTATICS] = 0;
    p.enable[VF_ADDED_MASS] = 0;
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "prepare: %s", err);
    vehicle_forces_eval(&p, x, &in, &f);
    for (int i = 0; i < 6; i++) {
        CHECK(f.tau[VF_HYDROSTATICS][i] == 0.0 && f.tau[VF_ADDED_MASS][i] == 0.0, "disabled");
        CHECK_NEAR(p.M[i][i], M[i][i], 0.0, "M without M_A");
    }
}

static void test_validation(void)
{
    vehicle_params p;
    char err[256];
    make_params(&p);
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "valid set rejected: %s", err);
    CHECK(p.prepared == 1, "prepared flag");

    vehicle_params_init(&p); /* m = 0 */
    CHECK(vehicle_prepare(&p, err, sizeof err) != 0 && p.prepared == 0, "m = 0 accepted");
    double dx[VEH_NSTATE], x[VEH_NSTATE] = {0};
    x[S_Q0] = 1.0;
    vehicle_derivatives(&p, x, NULL, dx);
    CHECK(isnan(dx[S_U]), "unprepared params must give NaN");

    make_params(&p);
    p.Ixz = 1.0; /* Ixx Izz < Ixz^2 */
    CHECK(vehicle_prepare(&p, err, sizeof err) != 0, "indefinite inertia accepted");
    printf("rejected as expected: %s\n", err);

    make_params(&p);
    p.MA[1][5] = -1.93; p.MA[5][1] = 1.93;
    CHECK(vehicle_prepare(&p, err, sizeof err) != 0, "asymmetric M_A accepted");
    printf("rejected as expected: %s\n", err);

    make_params(&p);
    p.MA[3][3] = -0.5; /* Ixx + A44 < 0 */
    CHECK(vehicle_prepare(&p, err, sizeof err) != 0, "indefinite M accepted");
    p.enable[VF_ADDED_MASS] = 0; /* without added mass the same set is fine */
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "M_RB alone rejected: %s", err);

    make_params(&p);
    p.rho.n = 3;
    p.rho.z[0] = 0; p.rho.z[1] = 10; p.rho.z[2] = 5;
    p.rho.value[0] = p.rho.value[1] = p.rho.value[2] = 1025;
    CHECK(vehicle_prepare(&p, err, sizeof err) != 0, "unsorted profile accepted");

    make_params(&p);
    p.nterms = 1;
    p.terms[0].family = VF_HYDROSTATICS;
    CHECK(vehicle_prepare(&p, err, sizeof err) != 0, "term of a wrong family accepted");

    const char *names[VF_COUNT] = {"rigid_body", "hydrostatics", "added_mass", "damping",
                                   "crossflow", "propulsion", "thrusters", "fins",
                                   "waves"};
    for (int f = 0; f < VF_COUNT; f++)
        CHECK(vehicle_family_name(f) && strcmp(vehicle_family_name(f), names[f]) == 0,
              "family name %d", f);
    CHECK(vehicle_family_name(VF_COUNT) == NULL && vehicle_family_name(-1) == NULL, "range");
}

int main(void)
{
    test_against_eqs_1_6();
    test_solve();
    test_validation();
    return tu_finish("test_rigid_body");
}
