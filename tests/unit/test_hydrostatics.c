/* Hydrostatics against seed eq. (8) in Euler-angle form (docs/model.md), and the
 * depth-profile interpolation of density and volume. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static double rnd(unsigned long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void test_eq8(void)
{
    vehicle_params P;
    vehicle_params_init(&P);
    P.m = 30.48;
    P.Ixx = 0.177; P.Iyy = P.Izz = 3.45;
    P.rho.value[0] = 1030.0;
    P.volume.value[0] = 306.0 / (1030.0 * 9.81); /* REMUS: B = 306 N > W = 299 N */
    unsigned long s = 99;
    double worst = 0.0;
    for (int k = 0; k < 200; k++) {
        for (int i = 0; i < 3; i++) {
            P.rG[i] = rnd(&s, -0.05, 0.05);
            P.rB[i] = rnd(&s, -0.05, 0.05);
        }
        double phi = rnd(&s, -3.1, 3.1), th = rnd(&s, -1.55, 1.55), psi = rnd(&s, -3, 3);
        double x[VEH_NSTATE];
        vehicle_state_from_euler(x, NULL, phi, th, psi, NULL);
        x[S_Z] = rnd(&s, 0, 100);
        veh_ctx c;
        kin_context(&P, x, NULL, &c);
        double tau[6] = {0};
        hydrostatics_forces(&P, &c, tau);

        const double W = P.m * P.g, B = 1030.0 * P.g * P.volume.value[0];
        const double xG = P.rG[0], yG = P.rG[1], zG = P.rG[2];
        const double xB = P.rB[0], yB = P.rB[1], zB = P.rB[2];
        const double st = sin(th), ct = cos(th), sf = sin(phi), cf = cos(phi);
        const double e[6] = {
            -(W - B) * st,
            (W - B) * ct * sf,
            (W - B) * ct * cf,
            (yG * W - yB * B) * ct * cf - (zG * W - zB * B) * ct * sf,
            -(zG * W - zB * B) * st - (xG * W - xB * B) * ct * cf,
            (xG * W - xB * B) * ct * sf + (yG * W - yB * B) * st,
        };
        for (int i = 0; i < 6; i++) worst = fmax(worst, fabs(tau[i] - e[i]) / (W * 0.1));
    }
    printf("hydrostatics vs eq. (8): max error %.2e (relative to 0.1 m x W)\n", worst);
    CHECK(worst < 1e-13, "eq. (8) mismatch %g", worst);
}

static void test_profiles(void)
{
    vehicle_params P;
    vehicle_params_init(&P);
    CHECK_NEAR(vehicle_rho_at(&P, 37.0), 1025.0, 0.0, "default rho");
    CHECK_NEAR(vehicle_volume_at(&P, 37.0), 0.0, 0.0, "default volume");
    P.rho.n = 3;
    P.rho.z[0] = 0.0;  P.rho.value[0] = 1020.0;
    P.rho.z[1] = 50.0; P.rho.value[1] = 1025.0;
    P.rho.z[2] = 200.0; P.rho.value[2] = 1028.0;
    CHECK_NEAR(vehicle_rho_at(&P, -5.0), 1020.0, 0.0, "above the table");
    CHECK_NEAR(vehicle_rho_at(&P, 0.0), 1020.0, 1e-12, "first row");
    CHECK_NEAR(vehicle_rho_at(&P, 25.0), 1022.5, 1e-12, "mid first interval");
    CHECK_NEAR(vehicle_rho_at(&P, 50.0), 1025.0, 1e-12, "second row");
    CHECK_NEAR(vehicle_rho_at(&P, 125.0), 1026.5, 1e-12, "mid second interval");
    CHECK_NEAR(vehicle_rho_at(&P, 500.0), 1028.0, 0.0, "below the table");
    P.volume.n = 2;
    P.volume.z[0] = 0.0;   P.volume.value[0] = 0.0300;
    P.volume.z[1] = 100.0; P.volume.value[1] = 0.0298;
    CHECK_NEAR(vehicle_volume_at(&P, 10.0), 0.02998, 1e-15, "volume interpolation");

    /* buoyancy uses rho and Vol at the origin's depth: upright, Z = W - rho(z) g Vol(z) */
    P.m = 30.0; P.Ixx = P.Iyy = P.Izz = 1.0;
    double x[VEH_NSTATE];
    vehicle_state_from_euler(x, NULL, 0, 0, 0, NULL);
    x[S_Z] = 50.0;
    veh_ctx c;
    kin_context(&P, x, NULL, &c);
    CHECK_NEAR(c.rho, 1025.0, 1e-12, "context rho");
    double tau[6] = {0};
    hydrostatics_forces(&P, &c, tau);
    CHECK_NEAR(tau[2], 30.0 * 9.81 - 1025.0 * 9.81 * 0.0299, 1e-10, "Z(z)");
    x[S_Z] = 150.0; /* beyond the volume table: held at its last row */
    kin_context(&P, x, NULL, &c);
    tau[2] = 0.0;
    hydrostatics_forces(&P, &c, tau);
    CHECK_NEAR(tau[2], 30.0 * 9.81 - 1027.0 * 9.81 * 0.0298, 1e-10, "Z(z) beyond table");
}

int main(void)
{
    test_eq8();
    test_profiles();
    return tu_finish("test_hydrostatics");
}
