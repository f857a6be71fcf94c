/* PID, rate estimate and the depth/pitch, heading and speed loops (see control.h). */
#include "control.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ap_pid_reset(ap_pid_state *s)
{
    memset(s, 0, sizeof *s);
}

double ap_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

double ap_pid_update(const ap_pid_params *p, ap_pid_state *s, double e, double y_rate,
                     double ff, double dt)
{
    /* derivative on the measurement: a setpoint step gives no derivative kick */
    const double base = ff + p->kp * e - p->kd * y_rate;
    const double di = p->ki * e * dt;
    const double trial = base + s->integ + di;
    /* conditional integration: integrate unless the output would be saturated AND the
       increment drives it further out; an increment back towards the range is accepted */
    int allow = 1;
    if (trial > p->out_max && di > 0.0)
        allow = 0;
    if (trial < p->out_min && di < 0.0)
        allow = 0;
    if (allow)
        s->integ += di;
    const double v = base + s->integ;
    s->out = ap_clamp(v, p->out_min, p->out_max);
    s->saturated = v > p->out_max ? 1 : (v < p->out_min ? -1 : 0);
    return s->out;
}

void ap_diff_reset(ap_diff_state *d)
{
    memset(d, 0, sizeof *d);
}

double ap_diff_update(ap_diff_state *d, double y, double dt, double tf)
{
    if (!d->primed || !(dt > 0.0)) {
        d->prev = y;
        d->rate = 0.0;
        d->primed = 1;
        return 0.0;
    }
    const double raw = (y - d->prev) / dt;
    d->prev = y;
    /* backward-Euler first-order filter: exact steady state, stable for any dt */
    const double a = tf > 0.0 ? dt / (tf + dt) : 1.0;
    d->rate += a * (raw - d->rate);
    return d->rate;
}

double ap_wrap_pi(double a)
{
    if (!isfinite(a))
        return a;
    /* atan2 of (sin, cos) is exact to rounding and handles any number of turns */
    return atan2(sin(a), cos(a));
}

void ap_gains_default(ap_gains *g)
{
    /* Chosen on Prestero's REMUS 100: reduced vertical and horizontal models first, then
       the depth loop refined on the full 6-DOF FMU at 1.3, 1.54 and 2 m/s (README of the
       autopilot); both fin limits are Prestero's 13.6 deg. */
    const double deg = AP_PI / 180.0;
    g->depth_kp = 0.4;
    g->depth_ki = 0.005;
    g->depth_kd = 0.5;
    g->theta_max = 20.0 * deg;
    g->depth_rate_tf = 0.0;
    g->pitch_kp = 2.0;
    g->pitch_ki = 0.3;
    g->pitch_kd = 2.0;
    g->delta_s_max = 13.6 * deg;
    g->heading_kp = 2.0;
    g->heading_ki = 0.05;
    g->heading_kd = 2.0;
    g->delta_r_max = 13.6 * deg;
    g->speed_kp = 10.0;
    g->speed_ki = 2.0;
    g->n_nominal = 25.0;   /* 1500 rpm */
    g->u_nominal = 1.54;   /* Prestero Table 8.1 */
    g->n_min = 0.0;
    g->n_max = 30.0;       /* 1800 rpm: 20 % above the only published operating point */
}

int ap_gains_check(const ap_gains *g, char *err, size_t errlen)
{
    const double v[] = {g->depth_kp, g->depth_ki, g->depth_kd, g->theta_max, g->depth_rate_tf,
                        g->pitch_kp, g->pitch_ki, g->pitch_kd, g->delta_s_max,
                        g->heading_kp, g->heading_ki, g->heading_kd, g->delta_r_max,
                        g->speed_kp, g->speed_ki, g->n_nominal, g->u_nominal, g->n_min,
                        g->n_max};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        if (!isfinite(v[i])) {
            snprintf(err, errlen, "a gain or limit is not finite");
            return -1;
        }
    }
    if (g->theta_max < 0.0 || g->delta_s_max < 0.0 || g->delta_r_max < 0.0) {
        snprintf(err, errlen, "theta_max, delta_s_max and delta_r_max must be >= 0");
        return -1;
    }
    if (g->depth_rate_tf < 0.0) {
        snprintf(err, errlen, "depth_rate_tf must be >= 0");
        return -1;
    }
    if (g->n_min > g->n_max) {
        snprintf(err, errlen, "n_min (%g) > n_max (%g)", g->n_min, g->n_max);
        return -1;
    }
    if (!(g->u_nominal > 0.0)) {
        snprintf(err, errlen, "u_nominal must be > 0");
        return -1;
    }
    return 0;
}

void ap_loops_reset(ap_loops_state *s)
{
    memset(s, 0, sizeof *s);
}

void ap_loops_step(const ap_gains *g, ap_loops_state *s, const ap_meas *m, double z_cmd,
                   double psi_cmd, double U_cmd, double dt, ap_actuation *out)
{
    /* depth -> pitch command: deeper needs nose down, hence the negated gains */
    const ap_pid_params pz = {-g->depth_kp, -g->depth_ki, -g->depth_kd,
                              -g->theta_max, g->theta_max};
    const double z_rate = ap_diff_update(&s->depth_rate, m->z, dt, g->depth_rate_tf);
    const double theta_c = ap_pid_update(&pz, &s->depth, z_cmd - m->z, z_rate, 0.0, dt);
    s->theta_cmd = theta_c;

    /* pitch -> stern plane: positive delta_s pitches nose down */
    const ap_pid_params pt = {-g->pitch_kp, -g->pitch_ki, -g->pitch_kd,
                              -g->delta_s_max, g->delta_s_max};
    out->delta_s = ap_pid_update(&pt, &s->pitch, theta_c - m->theta, m->q, 0.0, dt);

    /* heading -> rudder: positive delta_r turns to port (psi decreases); yaw rate r
       stands for dpsi/dt (exact at zero roll and pitch) */
    const ap_pid_params ph = {-g->heading_kp, -g->heading_ki, -g->heading_kd,
                              -g->delta_r_max, g->delta_r_max};
    out->delta_r = ap_pid_update(&ph, &s->heading, ap_wrap_pi(psi_cmd - m->psi), m->r, 0.0, dt);

    /* speed -> propeller speed, feed-forward from the straight-run ratio n_nom/u_nom */
    const ap_pid_params ps = {g->speed_kp, g->speed_ki, 0.0, g->n_min, g->n_max};
    const double n_ff = U_cmd * g->n_nominal / g->u_nominal;
    out->n = ap_pid_update(&ps, &s->speed, U_cmd - m->U, 0.0, n_ff, dt);
    out->theta_cmd = theta_c;
}
