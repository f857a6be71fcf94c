/* Lift/drag fins and the fin actuators: Prestero's signs at the tail, the small-angle
 * equivalence with the coefficient form Y_d u^2 delta, symmetry, stall clamp, drag power,
 * an independent Rodrigues-rotation formulation for random cases, and the actuator
 * responses (first-order lag, rate-limited slope, ideal). */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/forces.h"

static const double RHO = 1030.0, PI = 3.14159265358979323846;
static const double S_FIN = 0.00665, CLA = 3.12, XFIN = -0.638; /* Prestero Table A.5 */

static void set_fin(veh_fin *f, int ch, double gain, double x, double y, double z,
                    double ax, double ay, double az)
{
    memset(f, 0, sizeof *f);
    f->channel = ch;
    f->gain = gain;
    f->r[0] = x; f->r[1] = y; f->r[2] = z;
    double n = sqrt(ax * ax + ay * ay + az * az);
    f->axis[0] = ax / n; f->axis[1] = ay / n; f->axis[2] = az / n;
    f->area = S_FIN;
    f->cl_alpha = CLA;
    f->cd0 = 0.0065;
    f->cd_k = 1.0 / (PI * 0.9 * 2.21);
    f->alpha_stall = 0.0;
}

static void fin_eval(const vehicle_params *p, const double nu[6], const double delta[3], double tau[6])
{
    veh_ctx c;
    memset(&c, 0, sizeof c);
    c.rho = RHO;
    for (int i = 0; i < 6; i++) c.nu_r[i] = nu[i];
    for (int i = 0; i < 3; i++) c.delta[i] = delta[i];
    for (int i = 0; i < 6; i++) tau[i] = 0.0;
    fins_forces(p, &c, tau);
}

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Independent model of one fin: chord by Rodrigues rotation, angle of attack from the
 * signed angle between upstream direction and chord, lift on w_hat x a, drag on w_hat. */
static void fin_reference(const veh_fin *f, const double nu[6], double d, double F[3],
                          double *power)
{
    const double *a = f->axis;
    double om_r[3], vf[3], W[3];
    cross(nu + 3, f->r, om_r);
    for (int i = 0; i < 3; i++) { vf[i] = nu[i] + om_r[i]; W[i] = -vf[i]; }
    const double wa = dot(W, a);
    double Wp[3];
    for (int i = 0; i < 3; i++) Wp[i] = W[i] - wa * a[i];
    const double V = sqrt(dot(Wp, Wp));
    double e1[3] = { 1.0 - a[0] * a[0], -a[0] * a[1], -a[0] * a[2] };
    const double n1 = sqrt(dot(e1, e1));
    for (int i = 0; i < 3; i++) e1[i] /= n1;
    double axe1[3], chord[3];
    cross(a, e1, axe1);
    for (int i = 0; i < 3; i++) chord[i] = cos(d) * e1[i] + sin(d) * axe1[i]; /* Rodrigues, e1 _|_ a */
    double wh[3], s[3], sxc[3], lh[3];
    for (int i = 0; i < 3; i++) { wh[i] = Wp[i] / V; s[i] = -wh[i]; }
    cross(s, chord, sxc);
    double alpha = atan2(dot(sxc, a), dot(s, chord));
    if (alpha > PI / 2) alpha -= PI;
    if (alpha < -PI / 2) alpha += PI;
    if (f->alpha_stall > 0.0 && fabs(alpha) > f->alpha_stall) alpha = alpha > 0 ? f->alpha_stall : -f->alpha_stall;
    const double CL = f->cl_alpha * alpha, CD = f->cd0 + f->cd_k * CL * CL;
    cross(wh, a, lh);
    const double qA = 0.5 * RHO * V * V * f->area;
    for (int i = 0; i < 3; i++) F[i] = qA * (CL * lh[i] + CD * wh[i]);
    *power = dot(F, vf);
}

static double t_last, d_last[3];
static void keep(double t, const double *x, void *user)
{
    (void)user;
    t_last = t;
    for (int i = 0; i < 3; i++) d_last[i] = x[S_DR + i];
}

int main(void)
{
    vehicle_params P, *p = &P;
    double tau[6];
    vehicle_params_init(p);
    p->nfins = 1;

    /* --- rudder at the tail, axis +z, gain +1: +delta gives +Y, N < 0 (turns to port) */
    set_fin(&p->fins[0], FIN_RUDDER, 1.0, XFIN, 0.0, 0.0, 0.0, 0.0, 1.0);
    const double U = 1.54;
    const double nu_fwd[6] = { U, 0, 0, 0, 0, 0 };
    for (int s = -1; s <= 1; s += 2) {
        const double d = s * 0.01, dl[3] = { d, 0.0, 0.0 };
        fin_eval(p, nu_fwd, dl, tau);
        const double q = 0.5 * RHO * U * U * S_FIN;
        const double Yd = 0.5 * RHO * CLA * S_FIN;  /* coefficient form: Y = Yd u^2 delta */
        CHECK_NEAR(tau[1], Yd * U * U * d, 1e-12, "rudder: Y = rho/2 CLa A U^2 delta");
        CHECK_NEAR(tau[5], XFIN * Yd * U * U * d, 1e-12, "rudder: N = x_fin Y");
        const double CL = CLA * d;
        CHECK_NEAR(tau[0], -q * (0.0065 + p->fins[0].cd_k * CL * CL), 1e-13, "rudder: X = -drag");
        CHECK(fabs(tau[2]) < 1e-15 && fabs(tau[3]) < 1e-15 && fabs(tau[4]) < 1e-15, "rudder: no Z K M");
        if (s > 0) CHECK(tau[1] > 0.0 && tau[5] < 0.0, "+rudder: +Y at tail, N < 0 (to port)");
    }
    {   /* symmetric +-delta at a larger angle */
        double tp[6], tm[6];
        const double dp[3] = { 0.2, 0, 0 }, dm[3] = { -0.2, 0, 0 };
        fin_eval(p, nu_fwd, dp, tp);
        fin_eval(p, nu_fwd, dm, tm);
        CHECK_NEAR(tp[1], -tm[1], 1e-13, "Y odd in delta");
        CHECK_NEAR(tp[5], -tm[5], 1e-13, "N odd in delta");
        CHECK_NEAR(tp[0], tm[0], 1e-13, "X even in delta");
        /* gain -1 mirrors the deflection */
        p->fins[0].gain = -1.0;
        fin_eval(p, nu_fwd, dp, tm);
        CHECK_NEAR(tm[1], -tp[1], 1e-13, "gain -1");
        p->fins[0].gain = 1.0;
    }
    /* sideslip at the tail: v > 0 and delta = 0 gives -Y (stabilising, like Yuvf < 0) */
    {
        const double nu[6] = { U, 0.1, 0, 0, 0, 0 }, dl[3] = { 0, 0, 0 };
        fin_eval(p, nu, dl, tau);
        CHECK(tau[1] < 0.0, "sideslip: fin side force opposes v (Y = %g)", tau[1]);
        /* and yaw rate r > 0 at the tail (x < 0) is a local v = x r < 0: Y > 0, N < 0 (damping) */
        const double nu2[6] = { U, 0, 0, 0, 0, 0.2 };
        fin_eval(p, nu2, dl, tau);
        CHECK(tau[1] > 0.0 && tau[5] < 0.0, "yaw rate damped by the tail fin (Y %g N %g)", tau[1], tau[5]);
    }
    /* going astern, +rudder: the trailing edge leads, side force reverses */
    {
        const double nu[6] = { -1.0, 0, 0, 0, 0, 0 }, dl[3] = { 0.1, 0, 0 };
        fin_eval(p, nu, dl, tau);
        CHECK_NEAR(tau[1], -0.5 * RHO * S_FIN * CLA * 0.1, 1e-12, "astern: Y = -q A CLa delta");
        CHECK(tau[0] > 0.0, "astern: drag pushes forward");
    }
    /* stall clamp */
    {
        p->fins[0].alpha_stall = 0.2;
        const double d1[3] = { 0.3, 0, 0 }, d2[3] = { 0.5, 0, 0 }, d3[3] = { 0.15, 0, 0 };
        double t1[6], t2[6], t3[6];
        fin_eval(p, nu_fwd, d1, t1);
        fin_eval(p, nu_fwd, d2, t2);
        fin_eval(p, nu_fwd, d3, t3);
        CHECK_NEAR(t1[1], 0.5 * RHO * U * U * S_FIN * CLA * 0.2, 1e-12, "stall: CL held at CLa alpha_stall");
        CHECK_NEAR(t1[1], t2[1], 1e-13, "stall: same force beyond the stall angle");
        CHECK_NEAR(t3[1], 0.5 * RHO * U * U * S_FIN * CLA * 0.15, 1e-12, "below stall: linear");
        p->fins[0].alpha_stall = 0.0;
    }

    /* --- stern plane at the tail, axis +y, gain +1: +delta gives -Z, M < 0 (dives) */
    set_fin(&p->fins[0], FIN_STERN, 1.0, XFIN, 0.0, 0.0, 0.0, 1.0, 0.0);
    {
        const double d = 0.02, dl[3] = { 0.0, d, 0.0 };
        fin_eval(p, nu_fwd, dl, tau);
        const double Zd = -0.5 * RHO * CLA * S_FIN;
        CHECK_NEAR(tau[2], Zd * U * U * d, 1e-12, "stern: Z = -rho/2 CLa A U^2 delta");
        CHECK_NEAR(tau[4], -XFIN * tau[2], 1e-12, "stern: M = -x Z");
        CHECK(tau[2] < 0.0 && tau[4] < 0.0, "+stern plane: -Z, nose down (dives)");
        CHECK(fabs(tau[1]) < 1e-15 && fabs(tau[5]) < 1e-15, "stern: no Y N");
        /* the rudder channel does not move the stern plane */
        const double dr[3] = { 0.2, 0.0, 0.0 };
        fin_eval(p, nu_fwd, dr, tau);
        CHECK(fabs(tau[2]) < 1e-15, "stern plane ignores the rudder channel");
    }

    /* --- random cases: independent formulation; lift does no work, drag power <= 0 */
    {
        unsigned long long seed = 12345;
        int n_ok = 0;
        double worst = 0.0;
        for (int it = 0; it < 2000; it++) {
            double rnd[16];
            for (int i = 0; i < 16; i++) {
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                rnd[i] = (double)(seed >> 11) / 9007199254740992.0 * 2.0 - 1.0;
            }
            /* axis anywhere in the y-z plane plus a small x tilt (X-tail, canted fins) */
            set_fin(&p->fins[0], FIN_BOW, 0.5 + rnd[0], rnd[1], 0.2 * rnd[2], 0.2 * rnd[3],
                    0.3 * rnd[4], cos(PI * rnd[5]), sin(PI * rnd[5]));
            if (it % 3 == 0) p->fins[0].alpha_stall = 0.3;
            const double nu[6] = { 2.0 * rnd[7], rnd[8], rnd[9], rnd[10], rnd[11], rnd[12] };
            const double dl[3] = { 0.0, 0.0, 0.6 * rnd[13] };
            fin_eval(p, nu, dl, tau);
            double F[3], pw;
            fin_reference(&p->fins[0], nu, p->fins[0].gain * dl[2], F, &pw);
            const double *r = p->fins[0].r;
            double M[3];
            cross(r, F, M);
            const double scale = 1e-12 * (1.0 + sqrt(dot(F, F)));
            int ok = 1;
            for (int i = 0; i < 3; i++) {
                ok &= fabs(tau[i] - F[i]) <= scale;
                ok &= fabs(tau[3 + i] - M[i]) <= scale;
                worst = fmax(worst, fmax(fabs(tau[i] - F[i]), fabs(tau[3 + i] - M[i])));
            }
            CHECK(ok, "random case %d differs from the Rodrigues reference", it);
            /* power of the fin force on the fin's motion: only drag works, and it is <= 0 */
            double om_r[3], vf[3];
            cross(nu + 3, r, om_r);
            for (int i = 0; i < 3; i++) vf[i] = nu[i] + om_r[i];
            const double power = tau[0] * vf[0] + tau[1] * vf[1] + tau[2] * vf[2];
            CHECK(power <= 1e-14, "case %d: fin force does positive work %g", it, power);
            CHECK_NEAR(power, pw, 1e-12 * (1.0 + fabs(pw)), "power vs reference");
            n_ok += ok;
        }
        printf("fins: %d/2000 random cases match the independent formulation (worst %.2e)\n", n_ok, worst);
    }
    /* no flow: no force and no NaN */
    {
        const double nu0[6] = { 0 }, dl[3] = { 0.3, 0.3, 0.3 };
        fin_eval(p, nu0, dl, tau);
        for (int i = 0; i < 6; i++) CHECK(tau[i] == 0.0, "no flow: tau[%d] = %g", i, tau[i]);
    }

    /* --- actuators */
    {
        char err[256];
        vehicle_params_init(p);
        p->m = 30.48; p->Ixx = 0.177; p->Iyy = 3.45; p->Izz = 3.45;
        for (int f = 0; f < VF_COUNT; f++) p->enable[f] = 0;
        p->act[FIN_RUDDER].max = 0.2374; p->act[FIN_RUDDER].time_constant = 0.1;
        p->act[FIN_RUDDER].rate_limit = 0.0;
        p->act[FIN_STERN].max = 0.2374; p->act[FIN_STERN].time_constant = 0.1;
        p->act[FIN_STERN].rate_limit = 0.5;
        p->act[FIN_BOW].max = 0.35; p->act[FIN_BOW].time_constant = 0.0;
        p->act[FIN_BOW].rate_limit = 1.0;
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        vehicle_inputs in;
        memset(&in, 0, sizeof in);
        in.delta_cmd[FIN_RUDDER] = 0.15;
        in.delta_cmd[FIN_STERN] = 0.2;
        in.delta_cmd[FIN_BOW] = 0.9;  /* clamped to 0.35 */
        double dd[3];
        const double st[3] = { 0.05, 0.0, 0.0 };
        fins_actuator_rates(p, st, in.delta_cmd, dd);
        CHECK_NEAR(dd[0], (0.15 - 0.05) / 0.1, 1e-14, "lag rate");
        CHECK_NEAR(dd[1], 0.5, 1e-15, "rate limited");
        CHECK_NEAR(dd[2], 1.0, 1e-15, "rate-only actuator slews at the limit");
        in.delta_cmd[FIN_RUDDER] = 0.5;
        fins_actuator_rates(p, st, in.delta_cmd, dd);
        CHECK_NEAR(dd[0], (0.2374 - 0.05) / 0.1, 1e-14, "lag toward the clamped command");
        in.delta_cmd[FIN_RUDDER] = 0.15;

        double x[VEH_NSTATE];
        vehicle_state_from_euler(x, NULL, 0.0, 0.0, 0.0, NULL);
        /* 0.2 s in small steps: rudder exp response; stern slope 0.5 rad/s until the
           lag takes over at delta = 0.2 - 0.5*0.1 = 0.15 (t = 0.3 s); bow slope 1 rad/s */
        tu_rk4(p, x, &in, 0.2, 1e-4, keep, NULL);
        CHECK_NEAR(t_last, 0.2, 1e-12, "time");
        CHECK_NEAR(d_last[0], 0.15 * (1.0 - exp(-0.2 / 0.1)), 1e-9, "first-order lag exp response");
        CHECK_NEAR(d_last[1], 0.5 * 0.2, 1e-9, "rate-limited slope");
        CHECK_NEAR(d_last[2], 1.0 * 0.2, 1e-9, "rate-only slope");
        tu_rk4(p, x, &in, 0.3, 1e-4, keep, NULL);  /* now t = 0.5 s */
        CHECK_NEAR(d_last[1], 0.2 - 0.05 * exp(-(0.5 - 0.3) / 0.1), 1e-6, "lag after the ramp");
        /* the rate-only actuator reaches the clamped command (0.35 at t = 0.35 s, then the
           10 ms lag): after 0.5 s it is within exp(-15) of it */
        CHECK_NEAR(d_last[2], 0.35, 0.35 * exp(-14.0), "rate-only actuator settles on the command");

        /* ideal actuator: rate 0, the fins take the clamped command at once */
        p->act[FIN_RUDDER].time_constant = 0.0;
        p->act[FIN_RUDDER].rate_limit = 0.0;
        fins_actuator_rates(p, st, in.delta_cmd, dd);
        CHECK(dd[0] == 0.0, "ideal actuator: state rate 0");
        CHECK_NEAR(fins_effective_delta(p, FIN_RUDDER, 0.05, 0.15), 0.15, 0, "ideal: the command");
        CHECK_NEAR(fins_effective_delta(p, FIN_RUDDER, 0.05, -0.9), -0.2374, 0, "ideal: clamped");
        CHECK_NEAR(fins_effective_delta(p, FIN_STERN, 0.05, 0.15), 0.05, 0, "lagged: the state");
        CHECK_NEAR(fins_effective_delta(p, FIN_STERN, 0.5, 0.15), 0.2374, 0, "lagged: state clamped");

        /* and the model uses it: an ideal rudder with state 0 and command 0.1 acts at 0.1 */
        p->nfins = 1;
        set_fin(&p->fins[0], FIN_RUDDER, 1.0, XFIN, 0.0, 0.0, 0.0, 0.0, 1.0);
        p->fin_channel_present[FIN_RUDDER] = 1;
        p->enable[VF_FINS] = 1;
        p->rho.value[0] = RHO;
        CHECK(vehicle_prepare(p, err, sizeof err) == 0, "prepare: %s", err);
        const double nu[6] = { U, 0, 0, 0, 0, 0 };
        vehicle_state_from_euler(x, NULL, 0.0, 0.0, 0.0, nu);
        x[S_DR] = 0.0;
        in.delta_cmd[FIN_RUDDER] = 0.1;
        vehicle_forces fo;
        vehicle_forces_eval(p, x, &in, &fo);
        CHECK_NEAR(fo.tau[VF_FINS][1], 0.5 * RHO * U * U * S_FIN * CLA * 0.1, 1e-12,
                   "model: ideal rudder acts at the command");
    }
    return tu_finish("test_fins");
}
