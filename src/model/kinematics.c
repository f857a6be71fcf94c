/* Attitude kinematics (unit quaternion, scalar first, body -> NED) and the per-call context
 * that every force family reads, so that shared quantities are computed once per RHS call. */
#include <math.h>
#include "forces.h"
#include "waves.h"

/* Gain of the pull back to |q| = 1, 1/s. Small enough not to make the ODE stiff, large
 * enough that integration drift of |q| decays within seconds instead of accumulating. */
#define KIN_NORM_GAIN 1.0

/* Normalises q_in into q; a degenerate (zero or non-finite) quaternion becomes the identity
 * rather than spreading NaN through the model. */
void kin_quat_normalise(const double q_in[4], double q[4])
{
    double n2 = q_in[0] * q_in[0] + q_in[1] * q_in[1] + q_in[2] * q_in[2] + q_in[3] * q_in[3];
    if (!(n2 > 1e-300) || !isfinite(n2)) {
        q[0] = 1.0;
        q[1] = q[2] = q[3] = 0.0;
        return;
    }
    double s = 1.0 / sqrt(n2);
    for (int i = 0; i < 4; i++) q[i] = q_in[i] * s;
}

/* Rotation matrix body -> NED of a unit quaternion (v_ned = R v_body). */
void kin_rotation(const double q[4], double R[3][3])
{
    double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
    R[0][0] = 1.0 - 2.0 * (q2 * q2 + q3 * q3);
    R[0][1] = 2.0 * (q1 * q2 - q0 * q3);
    R[0][2] = 2.0 * (q1 * q3 + q0 * q2);
    R[1][0] = 2.0 * (q1 * q2 + q0 * q3);
    R[1][1] = 1.0 - 2.0 * (q1 * q1 + q3 * q3);
    R[1][2] = 2.0 * (q2 * q3 - q0 * q1);
    R[2][0] = 2.0 * (q1 * q3 - q0 * q2);
    R[2][1] = 2.0 * (q2 * q3 + q0 * q1);
    R[2][2] = 1.0 - 2.0 * (q1 * q1 + q2 * q2);
}

/* Euler angles zyx of q. theta comes from atan2 (well conditioned at +-90 deg, unlike asin).
 * psi is taken first; phi is then read from Rz(psi)^T R = Ry(theta) Rx(phi), whose entries
 * are O(1) even at gimbal lock, so the three angles always rebuild R to rounding, including
 * at theta = +-90 deg where only phi -+ psi is defined (there atan2(0,0) = 0 picks psi). */
void kin_quat_to_euler(const double q_in[4], double *phi, double *theta, double *psi)
{
    double q[4], R[3][3];
    kin_quat_normalise(q_in, q);
    kin_rotation(q, R);
    const double ps = atan2(R[1][0], R[0][0]);
    const double cp = cos(ps), sp = sin(ps);
    /* rows 0 and 1 of Rz(psi)^T R */
    const double r00 = cp * R[0][0] + sp * R[1][0];
    const double r11 = cp * R[1][1] - sp * R[0][1];
    const double r12 = cp * R[1][2] - sp * R[0][2];
    *psi = ps;
    *theta = atan2(-R[2][0], r00);
    *phi = atan2(-r12, r11);
}

/* Quaternion of R = Rz(psi) Ry(theta) Rx(phi), i.e. q = qz(psi) (x) qy(theta) (x) qx(phi). */
void kin_euler_to_quat(double phi, double theta, double psi, double q[4])
{
    double cf = cos(0.5 * phi), sf = sin(0.5 * phi);
    double ct = cos(0.5 * theta), st = sin(0.5 * theta);
    double cp = cos(0.5 * psi), sp = sin(0.5 * psi);
    q[0] = cf * ct * cp + sf * st * sp;
    q[1] = sf * ct * cp - cf * st * sp;
    q[2] = cf * st * cp + sf * ct * sp;
    q[3] = cf * ct * sp - sf * st * cp;
}

/* dq/dt = 1/2 q (x) [0, w] for body rates w, plus k (1 - |q|^2) q, which is purely radial:
 * it removes norm drift without changing the attitude the normalised q describes. */
void kin_quat_rate(const double q[4], const double w[3], double dq[4])
{
    double p = w[0], qq = w[1], r = w[2];
    double pull = KIN_NORM_GAIN * (1.0 - (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]));
    dq[0] = 0.5 * (-q[1] * p - q[2] * qq - q[3] * r) + pull * q[0];
    dq[1] = 0.5 * (q[0] * p + q[2] * r - q[3] * qq) + pull * q[1];
    dq[2] = 0.5 * (q[0] * qq + q[3] * p - q[1] * r) + pull * q[2];
    dq[3] = 0.5 * (q[0] * r + q[1] * qq - q[2] * p) + pull * q[3];
}

static double clamp_sym(double v, double lim)
{
    if (!(lim > 0.0)) return v; /* no limit configured */
    return v > lim ? lim : (v < -lim ? -lim : v);
}

/* Wave kinematics of one RHS call, evaluated once here for every family (waves.h, wiring
 * recipe 2 and 4). The CB wave velocity is added to vc_b BEFORE nu_r is formed, so the
 * hydrodynamic families see current + waves and added_mass.c's -M_A [w x vc_b; 0] covers
 * the rotation part of the relative acceleration. The family off or a calm sea returns
 * before anything else in the context is touched: calm runs stay bit-identical. */
static void wave_context(const vehicle_params *p, const double x[VEH_NSTATE], veh_ctx *c)
{
    c->zeta = 0.0;
    c->wave_nst = 0;
    for (int i = 0; i < 3; i++) c->vw_b[i] = c->aw_b[i] = 0.0;
    if (!p->enable[VF_WAVES] || !sea_active(p->sea)) return;

    const double (*R)[3] = (const double (*)[3])c->R;
    waves_point wp;
    waves_point_eval(p->sea, R, x + S_X, p->rB, c->t, &wp);
    c->zeta = wp.zeta;
    for (int i = 0; i < 3; i++) {
        c->vw_b[i] = wp.v_b[i];
        c->aw_b[i] = wp.am_b[i]; /* material acceleration: see veh_ctx (MODEL-deviation) */
        c->vc_b[i] += wp.v_b[i];
    }
    if (p->wave_mode != WAVES_ALONG_HULL || p->crossflow.kind == CF_NONE) return;
    /* the cross-flow Gauss nodes lie on the hull axis (body y = z = 0) */
    const veh_crossflow *cf = &p->crossflow;
    for (int k = 0; k < cf->ngauss; k++) {
        const double rs[3] = {cf->gx[k], 0.0, 0.0};
        waves_point_eval(p->sea, R, x + S_X, rs, c->t, &wp);
        for (int i = 0; i < 3; i++) {
            c->vw_st[k][i] = wp.v_b[i];
            c->aw_st[k][i] = wp.am_b[i];
        }
    }
    c->wave_nst = cf->ngauss;
}

/* The single place that turns state + inputs into the shared quantities of one RHS call.
 * Environment velocities (current and waves) enter only through vc_b and nu_r. */
void kin_context(const vehicle_params *p, const double x[VEH_NSTATE],
                 const vehicle_inputs *in, veh_ctx *c)
{
    static const vehicle_inputs still = {{0.0}, 0.0, {0.0}, {0.0}, 0.0};
    if (!in) in = &still;
    c->in = in;
    c->t = in->t;

    kin_quat_normalise(x + S_Q0, c->q);
    kin_rotation(c->q, c->R);
    for (int i = 0; i < 6; i++) c->nu[i] = x[S_U + i];

    /* current in body axes: vc_b = R^T v_c */
    for (int i = 0; i < 3; i++)
        c->vc_b[i] = c->R[0][i] * in->current_ned[0] + c->R[1][i] * in->current_ned[1] +
                     c->R[2][i] * in->current_ned[2];
    wave_context(p, x, c);
    for (int i = 0; i < 3; i++) c->nu_r[i] = c->nu[i] - c->vc_b[i];
    for (int i = 3; i < 6; i++) c->nu_r[i] = c->nu[i];

    c->z = x[S_Z];
    c->rho = vehicle_rho_at(p, c->z);
    surface_context(p, x, c);

    /* ideal actuators follow the command at once; others use the integrated state */
    for (int ch = 0; ch < FIN_NCHAN; ch++)
        c->delta[ch] = fins_effective_delta(p, ch, x[S_DR + ch], in->delta_cmd[ch]);

    c->n = (p->prop.n_max > 0.0) ? clamp_sym(in->n, p->prop.n_max) : in->n;
    c->eps = (p->has_propeller && p->prop.race_model) ? propulsion_race_eps(p, c->nu_r[0], c->n)
                                                      : 0.0;

    double *f = c->factor;
    for (int i = 0; i < 6; i++) {
        f[TF_U + i] = c->nu_r[i];
        f[TF_ABS_U + i] = fabs(c->nu_r[i]);
    }
    f[TF_VW] = sqrt(c->nu_r[1] * c->nu_r[1] + c->nu_r[2] * c->nu_r[2]);
    f[TF_SPEED] = sqrt(c->nu_r[0] * c->nu_r[0] + c->nu_r[1] * c->nu_r[1] +
                       c->nu_r[2] * c->nu_r[2]);
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        f[TF_DR + ch] = c->delta[ch];
        f[TF_ABS_DR + ch] = fabs(c->delta[ch]);
    }
    f[TF_N] = c->n;
    f[TF_ABS_N] = fabs(c->n);
    f[TF_EPS] = c->eps;
}
