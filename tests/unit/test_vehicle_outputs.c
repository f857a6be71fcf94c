/* vehicle_outputs(): the quantities the FMU shows, against independent calculations:
 * speed through the water from zyx Euler angles and the current; the fin deflections
 * (clamped command for ideal actuators, clamped state otherwise); the limited propeller and
 * thruster speeds; the elevation and orbital velocity of a deep-water regular wave at the
 * CB from the closed-form Airy solution; calm water exact zeros; NaN when unprepared. */
#include <math.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "model/vehicle.h"
#include "model/waves.h"
#include "testutil.h"

static void euler_R(double ph, double th, double ps, double R[3][3])
{
    const double cph = cos(ph), sph = sin(ph), cth = cos(th), sth = sin(th), cps = cos(ps),
                 sps = sin(ps);
    const double M[3][3] = {{cps * cth, cps * sth * sph - sps * cph, cps * sth * cph + sps * sph},
                            {sps * cth, sps * sth * sph + cps * cph, sps * sth * cph - cps * sph},
                            {-sth, cth * sph, cth * cph}};
    memcpy(R, M, sizeof M);
}

int main(void)
{
    char err[512];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml",
                                 AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
    CHECK(cs != NULL, "%s", err);
    if (!cs)
        return tu_finish("vehicle_outputs");
    vehicle_params p;
    CHECK(coeffset_to_params(cs, &p, err, sizeof err) == 0, "%s", err);
    coeffset_free(cs);
    /* actuators: rudder ideal, stern plane with a lag, all limited to 0.3 rad */
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p.act[ch].max = 0.3;
        p.act[ch].rate_limit = 0.0;
        p.act[ch].time_constant = ch == FIN_RUDDER ? 0.0 : 0.2;
    }
    p.prop.n_max = 20.0;
    p.nthrusters = 2;
    for (int j = 0; j < 2; j++) {
        memset(&p.thr[j], 0, sizeof p.thr[j]);
        p.thr[j].r[0] = j ? -0.4 : 0.4;
        p.thr[j].e[1] = 1.0;
        p.thr[j].T_nn = 0.01;
        p.thr[j].n_max = j ? 0.0 : 5.0;
    }
    vehicle_output_values o;
    vehicle_outputs(&p, (const double[VEH_NSTATE]){0}, NULL, &o);
    CHECK(isnan(o.U) && isnan(o.n) && isnan(o.zeta) && isnan(o.delta[0]), "unprepared: NaN");
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "%s", err);

    const double ph = 0.1, th = -0.2, ps = 2.0, pos[3] = {3.0, -4.0, 6.0};
    const double nu[6] = {1.4, 0.1, -0.05, 0.02, 0.03, -0.04};
    double x[VEH_NSTATE];
    vehicle_state_from_euler(x, pos, ph, th, ps, nu);
    x[S_DR] = 0.25;  /* ignored: the rudder is ideal */
    x[S_DS] = 0.35;  /* beyond the limit: clamped */
    x[S_DB] = -0.1;
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.delta_cmd[FIN_RUDDER] = -0.5;
    in.delta_cmd[FIN_STERN] = 0.0;
    in.delta_cmd[FIN_BOW] = 0.2;
    in.n = 25.0;
    in.thr_n[0] = -7.0;
    in.thr_n[1] = 9.0;
    in.thr_n[2] = 4.0; /* beyond nthrusters: not a thruster */
    in.current_ned[0] = 0.3;
    in.current_ned[1] = -0.2;
    in.current_ned[2] = 0.05;
    in.t = 12.5;

    double R[3][3], vc[3], vr[3];
    euler_R(ph, th, ps, R);
    for (int i = 0; i < 3; i++) {
        vc[i] = R[0][i] * in.current_ned[0] + R[1][i] * in.current_ned[1] +
                R[2][i] * in.current_ned[2];
        vr[i] = nu[i] - vc[i];
    }
    const double U = sqrt(vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]);

    /* calm water (no sea): the current only */
    vehicle_outputs(&p, x, &in, &o);
    CHECK_NEAR(o.U, U, 1e-14, "U through the water");
    for (int i = 0; i < 3; i++) {
        CHECK_NEAR(o.v_water[i], vc[i], 1e-14, "v_water = R^T current");
        CHECK_NEAR(o.v_rel[i], vr[i], 1e-14, "v_rel");
    }
    CHECK(o.delta[FIN_RUDDER] == -0.3, "ideal rudder: clamped command (%g)", o.delta[FIN_RUDDER]);
    CHECK(o.delta[FIN_STERN] == 0.3, "lagged stern plane: clamped state (%g)", o.delta[FIN_STERN]);
    CHECK(o.delta[FIN_BOW] == -0.1, "lagged bow plane: its state (%g)", o.delta[FIN_BOW]);
    CHECK(o.n == 20.0, "propeller limited to n_max (%g)", o.n);
    CHECK(o.thr_n[0] == -5.0 && o.thr_n[1] == 9.0 && o.thr_n[2] == 0.0,
          "thrusters: limited, unlimited, absent (%g %g %g)", o.thr_n[0], o.thr_n[1], o.thr_n[2]);
    CHECK(o.zeta == 0.0, "no sea: zeta 0");
    in.n = -25.0;
    vehicle_outputs(&p, x, &in, &o);
    CHECK(o.n == -20.0, "reverse limited (%g)", o.n);
    in.n = 12.0;
    vehicle_outputs(&p, x, &in, &o);
    CHECK(o.n == 12.0, "within the limit (%g)", o.n);

    /* a deep-water regular wave travelling towards beta: closed-form Airy solution */
    static veh_sea sea;
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = SEA_REGULAR;
    sp.Hs = 0.6;
    sp.Tp = 5.0;
    sp.direction = 0.8;
    sp.g = p.g;
    CHECK(sea_build(&sea, &sp, err, sizeof err) == 0, "%s", err);
    p.sea = &sea;
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "%s", err);
    const double A = 0.3, w = 2 * 3.14159265358979323846 / 5.0, k = w * w / p.g;
    double cb[3];
    for (int i = 0; i < 3; i++)
        cb[i] = pos[i] + R[i][0] * p.rB[0] + R[i][1] * p.rB[1] + R[i][2] * p.rB[2];
    const double phase = k * (cb[0] * cos(0.8) + cb[1] * sin(0.8)) - w * in.t;
    const double ek = exp(-k * cb[2]);
    const double vw[3] = {A * w * ek * cos(phase) * cos(0.8), A * w * ek * cos(phase) * sin(0.8),
                          -A * w * ek * sin(phase)}; /* NED: down positive, zeta up */
    p.enable[VF_WAVES] = 0;
    vehicle_outputs(&p, x, &in, &o);
    CHECK(o.zeta == 0.0 && fabs(o.v_water[0] - vc[0]) < 1e-14, "waves family off: calm");
    p.enable[VF_WAVES] = 1;
    vehicle_outputs(&p, x, &in, &o);
    CHECK_NEAR(o.zeta, A * cos(phase), 1e-12, "zeta at the CB");
    for (int i = 0; i < 3; i++) {
        const double vwb = R[0][i] * vw[0] + R[1][i] * vw[1] + R[2][i] * vw[2];
        CHECK_NEAR(o.v_water[i], vc[i] + vwb, 1e-12, "v_water = R^T (current + wave)");
        CHECK_NEAR(o.v_rel[i], nu[i] - vc[i] - vwb, 1e-12, "v_rel with the wave");
    }
    CHECK(fabs(A * cos(phase)) > 0.01 && fabs(vw[2]) > 0.01, "a non-trivial phase");
    printf("vehicle_outputs: U %.6f m/s, zeta %.6f m (Airy %.6f)\n", o.U, o.zeta, A * cos(phase));
    return tu_finish("vehicle_outputs");
}
