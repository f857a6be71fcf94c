/* A set with what the shipped ones lack (tests/unit/data/thruster_profile.xml): density
 * profile with hull compressibility -> rho(z) and Vol(z) tables, K_T/K_Q propeller, two
 * through-body thrusters, a lift/drag fin with drag and stall, a lagged rate-limited
 * actuator, constants used through ref/negate. Expected numbers are worked out here from
 * the file's values. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/coeffset.h"

static const double PI = 3.14159265358979323846;
static vehicle_params P;

static void set(coeffset *cs, const char *name, double v, int ok)
{
    char err[512];
    long i = coeffset_find(cs, name);
    CHECK(i >= 0, "entry %s", name);
    if (i >= 0) CHECK((coeffset_set(cs, (size_t)i, v, err, sizeof err) == 0) == ok, "set %s = %g: %s", name, v, err);
}

int main(void)
{
    char err[1024];
    coeffset *cs = coeffset_load(AUV_TEST_DATA_DIR "/thruster_profile.xml",
                                 AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
    CHECK(cs != NULL, "load: %s", err);
    if (!cs) return tu_finish("test_coeffset_profile");
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "to_params: %s", err);
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);

    /* density table as written */
    CHECK(P.rho.n == 3, "rho rows %d", P.rho.n);
    const double zr[3] = {0, 100, 1000}, rr[3] = {1020, 1025, 1028};
    for (int i = 0; i < 3 && i < P.rho.n; i++)
        CHECK(P.rho.z[i] == zr[i] && P.rho.value[i] == rr[i], "rho row %d", i);

    /* Vol(z) = Vol0 (1 - kappa p(z)), p = g int rho dz (trapezoid exact for linear rho) */
    const double g = 9.81, kap = 3e-10, v0 = 0.1;
    const double p100 = g * 0.5 * (1020 + 1025) * 100;
    const double p1000 = p100 + g * 0.5 * (1025 + 1028) * 900;
    const double p11000 = p1000 + g * 1028 * 10000; /* held constant below the last row */
    const double zv[4] = {0, 100, 1000, 11000}, pv[4] = {0, p100, p1000, p11000};
    CHECK(P.volume.n == 4, "volume rows %d", P.volume.n);
    for (int i = 0; i < 4 && i < P.volume.n; i++) {
        CHECK(P.volume.z[i] == zv[i], "volume row %d depth %g", i, P.volume.z[i]);
        CHECK_REL(P.volume.value[i], v0 * (1.0 - kap * pv[i]), 1e-14, "volume row");
    }
    CHECK_REL(vehicle_volume_at(&P, 50.0), v0 * (1.0 - kap * p100 / 2.0), 1e-14, "Vol(50 m)");
    CHECK_REL(vehicle_rho_at(&P, 50.0), 1022.5, 1e-15, "rho(50 m)");

    /* rigid body */
    CHECK(P.m == 100.0 && P.Ixy == 0.5 && P.Ixz == 0.0 && P.rG[0] == 0.01, "rigid body");

    /* K_T/K_Q propeller with the surface density 1020 */
    CHECK_REL(P.prop.T_nn, 1020 * pow(0.2, 4) * 0.4, 1e-14, "T_nn = rho D^4 a1");
    CHECK_REL(P.prop.T_nU, 1020 * pow(0.2, 3) * -0.3, 1e-14, "T_nU = rho D^3 a2");
    CHECK_REL(P.prop.Q_nn, 1020 * pow(0.2, 5) * 0.05, 1e-14, "Q_nn = rho D^5 b1");
    CHECK_REL(P.prop.Q_nU, 1020 * pow(0.2, 4) * -0.04, 1e-14, "Q_nU = rho D^4 b2");
    CHECK(P.prop.hand == -1.0 && P.prop.wake == 0.1 && P.prop.thrust_deduction == 0.15, "hand, w, t");
    CHECK_REL(P.prop.n_max, 40.0, 1e-15, "2400 rpm");
    CHECK(P.prop.X_uu == -20.0 && P.prop.race_model == 0, "X_uu");

    /* thrusters */
    CHECK(coeffset_thruster_count(cs) == 2 && P.nthrusters == 2, "two thrusters");
    CHECK(strcmp(coeffset_thruster_name(cs, 0), "bow_tunnel") == 0, "name 0");
    CHECK(strcmp(coeffset_thruster_name(cs, 1), "stern_vertical") == 0, "name 1");
    CHECK(strcmp(coeffset_thruster_name(cs, 2), "") == 0, "name out of range");
    const veh_thruster *b = &P.thr[0], *s = &P.thr[1];
    CHECK(b->r[0] == 0.8 && b->e[1] == 1.0 && b->e[0] == 0.0, "bow geometry");
    CHECK_REL(b->T_nn, 1020 * 1e-4 * 0.3, 1e-14, "bow T_nn");
    CHECK_REL(b->T_nU, 1020 * 1e-3 * -0.2, 1e-14, "bow T_nU");
    CHECK_REL(b->n_max, 50.0, 1e-15, "bow n_max");
    CHECK(s->r[0] == -0.9 && s->r[2] == 0.05 && s->e[2] == -1.0, "stern geometry (ref negate)");
    CHECK_REL(s->T_nn, 0.002 * 3600.0, 1e-14, "N/rpm^2 -> N s^2");
    CHECK(s->T_nU == 0.0 && s->n_max == 0.0, "stern defaults");
    {
        double x[VEH_NSTATE];
        vehicle_state_from_euler(x, NULL, 0, 0, 0, NULL);
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        in.thr_n[1] = 10.0;
        vehicle_forces f;
        vehicle_forces_eval(&P, x, &in, &f);
        CHECK_REL(f.tau[VF_THRUSTERS][2], -720.0, 1e-14, "stern thruster force along -z");
        CHECK_REL(f.tau[VF_THRUSTERS][4], -648.0, 1e-14, "its pitch moment r x F");
    }

    /* fin and actuator */
    CHECK(P.nfins == 1 && P.fin_channel_present[FIN_RUDDER] && !P.fin_channel_present[FIN_STERN], "fin");
    const veh_fin *f = &P.fins[0];
    CHECK(f->r[0] == -0.9 && f->r[2] == 0.15 && f->axis[2] == 1.0, "fin geometry");
    CHECK(f->area == 0.02 && f->cl_alpha == 3.0 && f->cd0 == 0.01 && f->cd_k == 0.1, "fin coefficients");
    CHECK_REL(f->alpha_stall, 15.0 * PI / 180.0, 1e-15, "stall 15 deg");
    CHECK_REL(P.act[FIN_RUDDER].max, 25.0 * PI / 180.0, 1e-15, "max");
    CHECK_REL(P.act[FIN_RUDDER].rate_limit, 10.0 * PI / 180.0, 1e-15, "rate limit");
    CHECK_REL(P.act[FIN_RUDDER].time_constant, 0.2, 1e-15, "time constant");
    long ir = coeffset_find(cs, "rudder_rate");
    CHECK(ir >= 0 && strcmp(coeffset_display_unit(cs, (size_t)ir), "deg/s") == 0, "deg/s display");
    CHECK(ir >= 0 && strcmp(coeffset_unit(cs, (size_t)ir), "rad/s") == 0, "rad/s unit");

    /* a cubic term is one line of data */
    CHECK(P.nterms == 2 && P.terms[1].nfactors == 3 && P.terms[1].factor[2] == TF_V &&
          P.terms[1].coeff == -50.0, "cubic term");

    /* overrides: ref propagation, range checks, structural check at rebuild */
    set(cs, "fin_arm", 1.0, 1);
    set(cs, "kappa_hull", 1e-7, 0);
    set(cs, "rho_2", 1200.0, 0);
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "rebuild: %s", err);
    CHECK(P.fins[0].r[0] == -1.0 && P.thr[1].r[0] == -1.0, "fin_arm moves fin and thruster");
    set(cs, "z_2", 2000.0, 1);
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == -1 && strstr(err, "density profile") &&
          strstr(err, "z_3"), "depths out of order: %s", err);
    coeffset_free(cs);
    return tu_finish("test_coeffset_profile");
}
