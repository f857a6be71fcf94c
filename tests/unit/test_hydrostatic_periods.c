/* Small-angle roll and pitch periods of a neutrally buoyant vehicle with its CG a distance
 * zG below the CB (rigid body, added mass and hydrostatics only; REMUS 100 numbers).
 *
 * Linearised about upright at rest with W = B, rG = (0,0,zG), rB = 0 and a diagonal M_A,
 * the restoring moment is -zG W phi (roll) and -zG W theta (pitch), and each rotation is
 * coupled through M_RB to ONE translation: sway-roll via -m zG (Y row: (m+A22) dv - m zG dp
 * = 0; K row: -m zG dv + (Ixx+A44) dp = -zG W phi), surge-pitch via +m zG. Eliminating the
 * translation gives the exact small-angle result
 *   T_roll  = 2 pi sqrt( (Ixx + A44 - (m zG)^2/(m + A22)) / (zG W) ),
 *   T_pitch = 2 pi sqrt( (Iyy + A55 - (m zG)^2/(m + A11)) / (zG W) ).
 * The often-quoted 2 pi sqrt((Ixx + A44)/(zG W)) holds only if the origin cannot translate;
 * a free body rolls about a point between CB and CG, and for REMUS (small Ixx) the
 * difference is 1.1 % in roll, 0.07 % in pitch. Both values are printed.
 * M_A is diagonal here (in particular its rotational block): off-diagonal rotational terms
 * (A46 = -K_rdot, A45, A56) or translation-rotation terms (A26 = -Y_rdot, A35 = -Z_qdot, A24)
 * would couple roll to yaw or pitch to heave inertially and turn the one-degree formulas
 * into eigenvalue problems of larger blocks; Prestero's Y_rdot/Z_qdot are left out here for
 * that reason only. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/vehicle.h"

static const double PI = 3.14159265358979323846;

typedef struct {
    int idx;        /* 0: roll, 1: pitch */
    double prev, tprev;
    double tc[64];  /* upward zero crossings */
    int nc;
} crossing;

static void watch(double t, const double *x, void *user)
{
    crossing *c = user;
    double ang[3];
    vehicle_state_euler(x, &ang[0], &ang[1], &ang[2]);
    double a = ang[c->idx];
    if (c->prev < 0.0 && a >= 0.0 && c->nc < 64)
        c->tc[c->nc++] = c->tprev + (t - c->tprev) * (-c->prev) / (a - c->prev);
    c->prev = a;
    c->tprev = t;
}

static double measure(const vehicle_params *p, int idx, double amp, double t_end, double dt,
                      int *ncycles)
{
    double x[VEH_NSTATE];
    const double pos[3] = {0, 0, 20};
    vehicle_state_from_euler(x, pos, idx == 0 ? amp : 0.0, idx == 1 ? amp : 0.0, 0.0, NULL);
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    crossing c = {.idx = idx, .prev = amp, .tprev = 0.0, .nc = 0};
    tu_rk4(p, x, &in, t_end, dt, watch, &c);
    *ncycles = c.nc - 1;
    if (c.nc < 2) return NAN;
    return (c.tc[c.nc - 1] - c.tc[0]) / (double)(c.nc - 1);
}

int main(void)
{
    vehicle_params p;
    vehicle_params_init(&p);
    for (int f = 0; f < VF_COUNT; f++)
        p.enable[f] = (f == VF_RIGID_BODY || f == VF_ADDED_MASS || f == VF_HYDROSTATICS);
    /* REMUS 100 (Prestero 2001): m = 30.48 kg, inertia about the CB, zG = 0.0196 m */
    p.m = 30.48;
    p.g = 9.81;
    p.rG[2] = 0.0196;
    p.Ixx = 0.177; p.Iyy = 3.45; p.Izz = 3.45;
    p.rho.value[0] = 1030.0;
    p.volume.value[0] = p.m / 1030.0; /* W = B */
    const double A11 = 0.93, A22 = 35.5, A33 = 35.5, A44 = 0.0704, A55 = 4.88, A66 = 4.88;
    p.MA[0][0] = A11; p.MA[1][1] = A22; p.MA[2][2] = A33;
    p.MA[3][3] = A44; p.MA[4][4] = A55; p.MA[5][5] = A66;
    char err[256];
    if (vehicle_prepare(&p, err, sizeof err) != 0) {
        CHECK(0, "prepare: %s", err);
        return tu_finish("test_hydrostatic_periods");
    }

    const double W = p.m * p.g, mz = p.m * p.rG[2], zW = p.rG[2] * W;
    const double T_roll = 2 * PI * sqrt((p.Ixx + A44 - mz * mz / (p.m + A22)) / zW);
    const double T_pitch = 2 * PI * sqrt((p.Iyy + A55 - mz * mz / (p.m + A11)) / zW);
    const double T_roll_fixed = 2 * PI * sqrt((p.Ixx + A44) / zW);
    const double T_pitch_fixed = 2 * PI * sqrt((p.Iyy + A55) / zW);

    int nr, np;
    const double amp = 0.02; /* rad; the sin(phi) non-linearity shifts T by amp^2/16 */
    double Tr = measure(&p, 0, amp, 8.0 * T_roll_fixed, 1e-3, &nr);
    double Tp = measure(&p, 1, amp, 6.0 * T_pitch_fixed, 2e-3, &np);
    printf("roll : measured %.6f s over %d cycles, analytic %.6f s (err %.2e); "
           "fixed-origin formula %.6f s\n", Tr, nr, T_roll, fabs(Tr - T_roll) / T_roll,
           T_roll_fixed);
    printf("pitch: measured %.6f s over %d cycles, analytic %.6f s (err %.2e); "
           "fixed-origin formula %.6f s\n", Tp, np, T_pitch, fabs(Tp - T_pitch) / T_pitch,
           T_pitch_fixed);
    CHECK(nr >= 5 && np >= 4, "too few cycles (%d roll, %d pitch)", nr, np);
    /* 0.5 % was asked for; 2e-4 is used because the amplitude effect is only 2.5e-5 and the
       tighter bound also rejects the fixed-origin formulas (1.1 % and 0.07 % off) */
    CHECK_REL(Tr, T_roll, 2e-4, "roll period");
    CHECK_REL(Tp, T_pitch, 2e-4, "pitch period");
    return tu_finish("test_hydrostatic_periods");
}
