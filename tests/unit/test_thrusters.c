/* Through-body thrusters: force T e, moment r x (T e) written out component by component,
 * the axial inflow U_A = e . (v_r + omega x r), the n_max limit, and the full model path. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

int main(void)
{
    vehicle_params P, *p = &P;
    vehicle_params_init(p);
    p->nthrusters = 2;
    /* bow vertical thruster (pushes down for n > 0) and a stern lateral one, tilted axis */
    veh_thruster *a = &p->thr[0], *b = &p->thr[1];
    a->r[0] = 1.2; a->r[1] = 0.0; a->r[2] = 0.05;
    a->e[0] = 0.0; a->e[1] = 0.0; a->e[2] = 1.0;
    a->T_nn = 0.8; a->T_nU = -0.3; a->n_max = 40.0;
    b->r[0] = -0.9; b->r[1] = 0.1; b->r[2] = -0.04;
    b->e[0] = 0.0; b->e[1] = 0.6; b->e[2] = 0.8;
    b->T_nn = 0.5; b->T_nU = 0.0; b->n_max = 0.0;

    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.thr_n[0] = 12.0;
    in.thr_n[1] = -7.0;
    veh_ctx c;
    memset(&c, 0, sizeof c);
    c.in = &in;
    double tau[6] = { 0 };

    /* at rest: T = T_nn n|n| */
    thrusters_forces(p, &c, tau);
    {
        const double Ta = 0.8 * 144.0, Tb = -0.5 * 49.0;
        const double F[3] = { 0.0, 0.6 * Tb, Ta + 0.8 * Tb };
        CHECK_NEAR(tau[0], F[0], 1e-12, "X");
        CHECK_NEAR(tau[1], F[1], 1e-12, "Y");
        CHECK_NEAR(tau[2], F[2], 1e-12, "Z");
        /* moments: thruster a: r x (0,0,Ta) = (y Ta, -x Ta, 0) = (0, -1.2 Ta, 0);
           thruster b: r x (0, 0.6Tb, 0.8Tb) = (y*0.8Tb - z*0.6Tb, z*0 - x*0.8Tb, x*0.6Tb - 0) */
        const double K = 0.1 * 0.8 * Tb - (-0.04) * 0.6 * Tb;
        const double M = -1.2 * Ta - (-0.9) * 0.8 * Tb;
        const double N = -0.9 * 0.6 * Tb;
        CHECK_NEAR(tau[3], K, 1e-12, "K");
        CHECK_NEAR(tau[4], M, 1e-12, "M");
        CHECK_NEAR(tau[5], N, 1e-12, "N");
        CHECK(tau[4] < 0.0, "bow thruster pushing down pitches nose down");
    }

    /* axial inflow: U_A = e . (v_r + omega x r) */
    {
        const double nu[6] = { 1.5, 0.2, -0.3, 0.1, -0.25, 0.4 };
        for (int i = 0; i < 6; i++) c.nu_r[i] = nu[i];
        for (int i = 0; i < 6; i++) tau[i] = 0.0;
        p->nthrusters = 1;
        thrusters_forces(p, &c, tau);
        /* (omega x r)_z = p r_y - q r_x = 0.1*0 - (-0.25)(1.2) = 0.3 */
        const double ua = -0.3 + 0.3;
        const double T = 0.8 * 144.0 - 0.3 * 12.0 * ua;
        CHECK_NEAR(tau[2], T, 1e-12, "inflow-corrected thrust (U_A = 0 here)");
        c.nu_r[2] = 0.5;
        for (int i = 0; i < 6; i++) tau[i] = 0.0;
        thrusters_forces(p, &c, tau);
        CHECK_NEAR(tau[2], 0.8 * 144.0 - 0.3 * 12.0 * 0.8, 1e-12, "U_A = 0.8 m/s");
        CHECK_NEAR(tau[4], -1.2 * tau[2], 1e-12, "M = -x Z");
        /* n_max limits the speed; the thrust law is odd in n */
        in.thr_n[0] = -60.0;
        for (int i = 0; i < 6; i++) tau[i] = 0.0;
        thrusters_forces(p, &c, tau);
        CHECK_NEAR(tau[2], -0.8 * 1600.0 - 0.3 * 40.0 * 0.8, 1e-10, "limited to -n_max");
        in.thr_n[0] = 12.0;
        p->nthrusters = 2;
    }

    /* full model path: the thruster family row, with the relative velocity */
    {
        char err[256];
        p->m = 50.0; p->Ixx = 1.0; p->Iyy = 5.0; p->Izz = 5.0;
        for (int f = 0; f < VF_COUNT; f++) p->enable[f] = (f == VF_THRUSTERS);
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        double x[VEH_NSTATE];
        const double nu[6] = { 0.0, 0.0, 0.5, 0.0, 0.0, 0.0 };
        vehicle_state_from_euler(x, NULL, 0.0, 0.0, 0.0, nu);
        in.current_ned[2] = 0.5;  /* sinking with the water: no inflow */
        vehicle_forces fo;
        vehicle_forces_eval(p, x, &in, &fo);
        const double Ta = 0.8 * 144.0, Tb = -0.5 * 49.0;
        CHECK_NEAR(fo.tau[VF_THRUSTERS][2], Ta + 0.8 * Tb, 1e-10, "model: Z with U_A = 0");
        CHECK_NEAR(fo.nu_dot[2], (Ta + 0.8 * Tb) / 50.0, 1e-10, "model: heave acceleration");
    }
    return tu_finish("test_thrusters");
}
