/* Control fins in lift/drag form (seed (25)-(32) as vectors; docs/model.md "Fins")
 * and the first-order / rate-limited actuators of the three fin channels.
 *
 * Geometry and signs of fin j (axis a = fin->axis, unit; r = centre of pressure):
 *   e1 = chord direction at zero deflection = body x projected on the plane normal to a
 *        (leading edge forward); e2 = a x e1 completes the plane of action.
 *   The fin turns by d = gain * delta[channel] about +a (right-hand rule): its chord is
 *   cos(d) e1 + sin(d) e2.
 *   Flow seen by the fin: W = -(v_r + omega x r) projected on the plane, speed V = |W|,
 *   unit flow direction w_hat = W / V, upstream direction s = -w_hat at angle beta from e1
 *   (beta = atan2(s.e2, s.e1)), and alpha = d - beta, wrapped into [-pi/2, pi/2] (the
 *   section is symmetric, so flow from behind sees the trailing edge as leading edge).
 *   C_L = cl_alpha alpha (held at +-cl_alpha alpha_stall when alpha_stall > 0 and
 *   |alpha| > alpha_stall); C_D = cd0 + cd_k C_L^2.
 *   Lift L = rho/2 C_L V^2 A along l_hat = w_hat x a (the upstream direction turned +90 deg
 *   about a, i.e. toward the side the leading edge turns to for alpha > 0);
 *   drag D = rho/2 C_D V^2 A along w_hat, so its power D . (fin velocity) = -D V <= 0.
 * Consequences at straight forward motion (s = e1 = +x, beta = 0, alpha = d):
 *   axis +z (rudder), gain +1: l_hat = (-x) x z = +y, so +delta gives +Y; at the tail
 *     (x < 0) N = x Y < 0: the vehicle turns to PORT (Prestero: Yuudr > 0, Nuudr < 0).
 *   axis +y (stern plane), gain +1: l_hat = (-x) x y = -z, so +delta gives -Z; at the tail
 *     M = -x Z < 0: nose down, the vehicle DIVES (Prestero: Zuuds < 0, Muuds < 0).
 *   Small d: Y = rho/2 cl_alpha A U^2 d, the coefficient form's Y_d u^2 delta with
 *   Y_d = rho/2 cl_alpha A. A side-slipping tail fin (v > 0 at d = 0) gets alpha < 0 and a
 *   -Y force: the fins stabilise, as Prestero's Yuvf < 0. */
#include <math.h>
#include "forces.h"

/* Internal lag used for a rate-limited actuator without a time constant (see below). */
#define FIN_RATE_ONLY_TAU 0.01

static double clampd(double x, double lim) { return lim > 0.0 ? fmax(-lim, fmin(lim, x)) : x; }

/* Adds lift and drag of every lift/drag fin, as forces at r_j and moments r_j x F. */
void fins_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const double pi = 3.14159265358979323846;
    const double *vr = c->nu_r, *om = c->nu_r + 3;
    for (int j = 0; j < p->nfins; j++) {
        const veh_fin *f = &p->fins[j];
        if (f->channel < 0 || f->channel >= FIN_NCHAN) continue;
        const double *a = f->axis, *r = f->r;
        /* e1 = x_body - (x_body . a) a, normalised; e2 = a x e1 */
        double e1[3] = { 1.0 - a[0] * a[0], -a[0] * a[1], -a[0] * a[2] };
        const double n1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        if (n1 < 1e-9) continue;  /* axis along x: no plane of action containing the chord */
        e1[0] /= n1; e1[1] /= n1; e1[2] /= n1;
        const double e2[3] = { a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2],
                               a[0] * e1[1] - a[1] * e1[0] };
        /* water velocity relative to the fin, in the plane of action */
        const double W3[3] = { -(vr[0] + om[1] * r[2] - om[2] * r[1]),
                               -(vr[1] + om[2] * r[0] - om[0] * r[2]),
                               -(vr[2] + om[0] * r[1] - om[1] * r[0]) };
        const double w1 = W3[0] * e1[0] + W3[1] * e1[1] + W3[2] * e1[2];
        const double w2 = W3[0] * e2[0] + W3[1] * e2[1] + W3[2] * e2[2];
        const double V2 = w1 * w1 + w2 * w2;
        if (!(V2 > 1e-24)) continue;
        const double V = sqrt(V2);
        const double beta = atan2(-w2, -w1);   /* angle of the upstream direction from e1 */
        double alpha = f->gain * c->delta[f->channel] - beta;
        alpha = remainder(alpha, 2.0 * pi);    /* (-pi, pi] */
        if (alpha > 0.5 * pi) alpha -= pi;
        else if (alpha < -0.5 * pi) alpha += pi;
        if (f->alpha_stall > 0.0) alpha = fmax(-f->alpha_stall, fmin(f->alpha_stall, alpha));
        const double CL = f->cl_alpha * alpha;
        const double CD = f->cd0 + f->cd_k * CL * CL;
        const double qA = 0.5 * c->rho * V2 * f->area;
        /* in-plane components: w_hat = (w1, w2)/V; l_hat = w_hat x a = (w2, -w1)/V in
           (e1, e2), because e1 x a = -e2 and e2 x a = e1 */
        const double f1 = qA * (CD * w1 + CL * w2) / V;
        const double f2 = qA * (CD * w2 - CL * w1) / V;
        double F[3] = { f1 * e1[0] + f2 * e2[0], f1 * e1[1] + f2 * e2[1],
                              f1 * e1[2] + f2 * e2[2] };
        if (c->surfaced && c->fin_wet[j] != 1.0) /* out of the water: no lift, no drag */
            for (int i = 0; i < 3; i++) F[i] *= c->fin_wet[j];
        forces_add_at(tau, r, F);
    }
}

/* An actuator is ideal when it has neither a time constant nor a rate limit. */
static int actuator_ideal(const veh_actuator *act)
{
    return !(act->time_constant > 0.0) && !(act->rate_limit > 0.0);
}

int vehicle_active_states(const vehicle_params *p)
{
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        if (!actuator_ideal(&p->act[ch]))
            return VEH_NSTATE;
    return S_DR;
}

/* Fin-state rates of the three channels. The command is clamped to +-act.max (max <= 0:
 * no limit). time_constant > 0: first-order lag (cmd - delta)/tau, then clamped to
 * +-rate_limit if that is > 0. Rate limit only: a fast internal lag of 10 ms
 * (FIN_RATE_ONLY_TAU) clamped to +-rate_limit, so the fin slews at the limit and settles
 * smoothly instead of chattering around the command. Ideal actuator: rate 0; the fin then
 * follows the command at once through fins_effective_delta(), and its state is unused. */
void fins_actuator_rates(const vehicle_params *p, const double delta[FIN_NCHAN],
                         const double cmd[FIN_NCHAN], double ddelta[FIN_NCHAN])
{
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        const veh_actuator *act = &p->act[ch];
        const double target = clampd(cmd[ch], act->max);
        double rate;
        if (act->time_constant > 0.0) rate = (target - delta[ch]) / act->time_constant;
        else if (act->rate_limit > 0.0) rate = (target - delta[ch]) / FIN_RATE_ONLY_TAU;
        else rate = 0.0;
        ddelta[ch] = clampd(rate, act->rate_limit);
    }
}

/* The deflection the fins of channel ch actually have: the clamped command for an ideal
 * actuator, else the integrated state (clamped to +-max). */
double fins_effective_delta(const vehicle_params *p, int ch, double state, double cmd)
{
    const veh_actuator *act = &p->act[ch];
    return clampd(actuator_ideal(act) ? cmd : state, act->max);
}
