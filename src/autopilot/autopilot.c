/* Mode selection and sequencing of guidance and loops (see autopilot.h). */
#include "autopilot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ap_params_default(ap_params *p)
{
    memset(p, 0, sizeof *p);
    p->mode = AP_MODE_SETPOINT;
    p->depth_cmd = 2.0;
    p->heading_cmd = 0.0;
    p->speed_cmd = 1.54;
    ap_gains_default(&p->gains);
    p->los.lookahead = 10.0;
    p->los.acceptance_radius = 5.0;
    p->wp.count = 1;
    p->wp.x[0] = 100.0;
    p->wp.z[0] = 2.0;
    ap_mnv_params_default(&p->mnv);
}

/* The manoeuvre a mode 2-4 runs. */
static enum ap_mnv_kind mnv_kind(int mode)
{
    return mode == AP_MODE_ZIGZAG_H ? AP_MNV_ZIGZAG_HORIZONTAL
         : mode == AP_MODE_ZIGZAG_V ? AP_MNV_ZIGZAG_VERTICAL : AP_MNV_TURN;
}

static int is_manoeuvre(int mode)
{
    return mode >= AP_MODE_ZIGZAG_H && mode <= AP_MODE_TURN;
}

int ap_params_check(const ap_params *p, char *err, size_t errlen)
{
    if (p->mode < AP_MODE_SETPOINT || p->mode > AP_MODE_TURN) {
        snprintf(err, errlen, "mode = %d, must be 0 (setpoints), 1 (waypoints), 2 (horizontal "
                 "zig-zag), 3 (vertical zig-zag) or 4 (turning circle)", p->mode);
        return -1;
    }
    const double v[] = {p->depth_cmd, p->heading_cmd, p->speed_cmd, p->delta_r_trim,
                        p->delta_s_trim, p->theta_trim};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        if (!isfinite(v[i])) {
            snprintf(err, errlen, "a setpoint or trim value is not finite");
            return -1;
        }
    }
    if (ap_gains_check(&p->gains, err, errlen))
        return -1;
    if (p->mode == AP_MODE_WAYPOINT && ap_los_check(&p->wp, &p->los, err, errlen))
        return -1;
    if (is_manoeuvre(p->mode) && ap_mnv_check(&p->mnv, mnv_kind(p->mode), err, errlen))
        return -1;
    return 0;
}

void ap_reset(const ap_params *p, ap_state *s)
{
    const ap_gains *g = &p->gains;
    memset(s, 0, sizeof *s);
    ap_loops_reset(&s->loops);
    ap_los_reset(&s->los);
    ap_mnv_reset(&s->mnv);
    /* trimmed start: the integrals hold the trim deflections, so the first sample at
       zero error reproduces them instead of kicking the fins to zero */
    s->loops.heading.integ = p->delta_r_trim;
    s->loops.pitch.integ = p->delta_s_trim;
    s->loops.depth.integ = p->theta_trim;
    s->loops.heading.out = ap_clamp(p->delta_r_trim, -g->delta_r_max, g->delta_r_max);
    s->loops.pitch.out = ap_clamp(p->delta_s_trim, -g->delta_s_max, g->delta_s_max);
    s->loops.depth.out = ap_clamp(p->theta_trim, -g->theta_max, g->theta_max);
    s->loops.theta_cmd = s->loops.depth.out;
    ap_outputs *o = &s->out;
    o->delta_r = s->loops.heading.out;
    o->delta_s = s->loops.pitch.out;
    o->n = ap_clamp(p->speed_cmd * g->n_nominal / g->u_nominal, g->n_min, g->n_max);
    s->loops.speed.out = o->n;
    o->theta_cmd = s->loops.theta_cmd;
    o->U_cmd = p->speed_cmd;
    if (p->mode == AP_MODE_WAYPOINT) {
        o->psi_cmd = p->heading_cmd;   /* until the first sample knows the position */
        o->z_cmd = p->wp.count > 0 ? p->wp.z[0] : p->depth_cmd;
        o->active_waypoint = 1;
    } else {
        o->psi_cmd = ap_wrap_pi(p->heading_cmd);
        o->z_cmd = p->depth_cmd;
    }
}

/* Modes 2-4: the mode-0 loops on the approach, then one fin channel from the manoeuvre.
 * The propeller stays at the feed-forward speed (speed gains zero), and the loops of the
 * channel taken over are frozen after execute (zero gains: the output stays at the
 * integral), so their state does not wind up while unused. */
static void step_manoeuvre(const ap_params *p, ap_state *s, const ap_inputs *in, double dt)
{
    const enum ap_mnv_kind kind = mnv_kind(p->mode);
    ap_gains g = p->gains;
    g.speed_kp = g.speed_ki = 0.0;
    if (s->mnv.executed) {
        if (kind == AP_MNV_ZIGZAG_VERTICAL) {
            g.depth_kp = g.depth_ki = g.depth_kd = 0.0;
            g.pitch_kp = g.pitch_ki = g.pitch_kd = 0.0;
        } else {
            g.heading_kp = g.heading_ki = g.heading_kd = 0.0;
        }
    }
    const ap_meas m = {in->z, in->theta, in->psi, in->U, in->q, in->r};
    ap_actuation a;
    ap_loops_step(&g, &s->loops, &m, p->depth_cmd, p->heading_cmd, p->speed_cmd, dt, &a);
    ap_outputs *o = &s->out;
    if (kind == AP_MNV_ZIGZAG_VERTICAL)
        a.delta_s = ap_mnv_step(&p->mnv, kind, &s->mnv, in->theta, a.delta_s, g.delta_s_max, dt);
    else
        a.delta_r = ap_mnv_step(&p->mnv, kind, &s->mnv, in->psi, a.delta_r, g.delta_r_max, dt);
    o->delta_r = a.delta_r;
    o->delta_s = a.delta_s;
    o->n = a.n;
    o->theta_cmd = a.theta_cmd;
    o->psi_cmd = ap_wrap_pi(p->heading_cmd);
    o->z_cmd = p->depth_cmd;
    o->U_cmd = p->speed_cmd;
    o->cross_track = 0.0;
    o->active_waypoint = 0;
    o->mission_complete = 0;
    o->manoeuvre_phase = ap_mnv_phase(&s->mnv);
    s->samples++;
}

void ap_step(const ap_params *p, ap_state *s, const ap_inputs *in, double dt)
{
    if (is_manoeuvre(p->mode)) {
        step_manoeuvre(p, s, in, dt);
        return;
    }
    ap_outputs *o = &s->out;
    double psi_cmd = p->heading_cmd, z_cmd = p->depth_cmd;
    if (p->mode == AP_MODE_WAYPOINT) {
        ap_los_output lo;
        ap_los_update(&p->wp, &p->los, &s->los, in->x, in->y, &lo);
        psi_cmd = lo.psi_cmd;
        z_cmd = lo.z_cmd;
        o->cross_track = lo.cross_track;
        o->active_waypoint = lo.active;
        o->mission_complete = lo.complete;
    } else {
        o->cross_track = 0.0;
        o->active_waypoint = 0;
        o->mission_complete = 0;
    }
    const ap_meas m = {in->z, in->theta, in->psi, in->U, in->q, in->r};
    ap_actuation a;
    ap_loops_step(&p->gains, &s->loops, &m, z_cmd, psi_cmd, p->speed_cmd, dt, &a);
    o->delta_r = a.delta_r;
    o->delta_s = a.delta_s;
    o->n = a.n;
    o->theta_cmd = a.theta_cmd;
    o->psi_cmd = ap_wrap_pi(psi_cmd);
    o->z_cmd = z_cmd;
    o->U_cmd = p->speed_cmd;
    s->samples++;
}
