/* Line-of-sight waypoint guidance (see guidance.h). */
#include "guidance.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int ap_los_check(const ap_waypoints *w, const ap_los_params *p, char *err, size_t errlen)
{
    if (w->count < 1 || w->count > AP_MAX_WAYPOINTS) {
        snprintf(err, errlen, "wp_count = %d, must be in 1..%d", w->count, AP_MAX_WAYPOINTS);
        return -1;
    }
    for (int i = 0; i < w->count; i++) {
        if (!isfinite(w->x[i]) || !isfinite(w->y[i]) || !isfinite(w->z[i])) {
            snprintf(err, errlen, "waypoint %d is not finite", i + 1);
            return -1;
        }
    }
    if (!(p->lookahead > 0.0) || !isfinite(p->lookahead)) {
        snprintf(err, errlen, "lookahead must be > 0 (is %g)", p->lookahead);
        return -1;
    }
    if (!(p->acceptance_radius >= 0.0) || !isfinite(p->acceptance_radius)) {
        snprintf(err, errlen, "acceptance_radius must be >= 0 (is %g)", p->acceptance_radius);
        return -1;
    }
    return 0;
}

void ap_los_reset(ap_los_state *s)
{
    memset(s, 0, sizeof *s);
}

void ap_los_update(const ap_waypoints *w, const ap_los_params *p, ap_los_state *s, double x,
                   double y, ap_los_output *out)
{
    if (!s->started) {
        s->started = 1;
        s->active = 0;
        s->complete = w->count <= 0;
        s->x0 = x;
        s->y0 = y;
        s->hold_heading = 0.0;
    }
    /* advance over every waypoint already inside its acceptance circle */
    while (!s->complete && hypot(w->x[s->active] - x, w->y[s->active] - y)
                               <= p->acceptance_radius) {
        const double lx = w->x[s->active] - s->x0, ly = w->y[s->active] - s->y0;
        if (lx != 0.0 || ly != 0.0)
            s->hold_heading = atan2(ly, lx);
        s->x0 = w->x[s->active];
        s->y0 = w->y[s->active];
        if (++s->active >= w->count) {
            s->active = w->count - 1;
            s->complete = 1;
        }
    }
    const int k = s->active < 0 ? 0 : s->active;
    out->complete = s->complete;
    out->active = k + 1;
    out->z_cmd = w->count > 0 ? w->z[k] : 0.0;
    out->distance = w->count > 0 ? hypot(w->x[k] - x, w->y[k] - y) : 0.0;
    if (s->complete) {
        out->psi_cmd = s->hold_heading;
        out->cross_track = 0.0;
        return;
    }
    const double dx = w->x[k] - s->x0, dy = w->y[k] - s->y0;
    const double L = hypot(dx, dy);
    if (!(L > 0.0)) {
        /* degenerate leg (waypoint on the start point): aim at the waypoint */
        out->cross_track = 0.0;
        out->psi_cmd = atan2(w->y[k] - y, w->x[k] - x);
        return;
    }
    const double tx = dx / L, ty = dy / L;
    const double rx = x - s->x0, ry = y - s->y0;
    const double along = rx * tx + ry * ty;
    out->cross_track = -rx * ty + ry * tx;   /* t x r: positive to starboard (east of north) */
    const double s_los = fmin(along + p->lookahead, L);
    const double xl = s->x0 + s_los * tx, yl = s->y0 + s_los * ty;
    if (xl == x && yl == y)
        out->psi_cmd = atan2(ty, tx);        /* standing on the LOS point: follow the leg */
    else
        out->psi_cmd = atan2(yl - y, xl - x);
}
