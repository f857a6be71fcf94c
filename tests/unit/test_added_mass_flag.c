/* added_mass_coriolis_in_terms: a set whose term table already holds the added-mass velocity
 * products (NPS AUV II, as in MSS npsauv.m) gets only the current term -M_A [w x v_c; 0]. */
#include <math.h>
#include "model/forces.h"
#include "testutil.h"

int main(void)
{
    vehicle_params p;
    vehicle_params_init(&p);
    p.m = 30.0; p.Ixx = 0.2; p.Iyy = p.Izz = 3.5;
    const double d[6] = {0.93, 35.5, 35.5, 0.0704, 4.88, 4.88};
    for (int i = 0; i < 6; i++) p.MA[i][i] = d[i];
    p.MA[1][5] = p.MA[5][1] = -1.93;
    p.MA[2][4] = p.MA[4][2] = 1.93;
    char err[256];
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "%s", err);

    double x[VEH_NSTATE] = {0};
    const double pos[3] = {0, 0, 5}, nu[6] = {1.4, 0.1, -0.05, 0.2, -0.1, 0.3};
    vehicle_state_from_euler(x, pos, 0.1, -0.2, 0.7, nu);
    vehicle_inputs in = {0};
    in.current_ned[0] = 0.3; in.current_ned[1] = -0.2; in.current_ned[2] = 0.05;

    veh_ctx c;
    kin_context(&p, x, &in, &c);
    /* independent current term: -M_A [w x vc_b; 0] */
    const double *w = c.nu + 3, *vc = c.vc_b;
    const double wxv[3] = {w[1] * vc[2] - w[2] * vc[1], w[2] * vc[0] - w[0] * vc[2],
                           w[0] * vc[1] - w[1] * vc[0]};
    double want[6];
    for (int i = 0; i < 6; i++)
        want[i] = -(p.MA[i][0] * wxv[0] + p.MA[i][1] * wxv[1] + p.MA[i][2] * wxv[2]);

    double full[6] = {0}, only[6] = {0};
    added_mass_forces(&p, &c, full);
    p.added_mass_coriolis_in_terms = 1;
    added_mass_forces(&p, &c, only);
    double diff = 0.0;
    for (int i = 0; i < 6; i++) {
        CHECK_NEAR(only[i], want[i], 1e-12, "flag on: current term only");
        diff += fabs(full[i] - only[i]);
    }
    CHECK(diff > 1e-3, "flag off still adds the Kirchhoff part (|diff| %g)", diff);
    return tu_finish("test_added_mass_flag");
}
