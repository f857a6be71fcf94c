/* Zig-zag and turning-circle fin logic (see manoeuvre.h). */
#include "manoeuvre.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "control.h"

void ap_mnv_params_default(ap_mnv_params *p)
{
    const double deg = AP_PI / 180.0;
    p->execute_time = 10.0;
    p->zigzag_angle = 10.0 * deg;
    p->zigzag_deflection = 10.0 * deg;
    p->turn_rudder = 13.6 * deg;
}

int ap_mnv_check(const ap_mnv_params *p, enum ap_mnv_kind kind, char *err, size_t errlen)
{
    if (!isfinite(p->execute_time) || !isfinite(p->zigzag_angle) ||
        !isfinite(p->zigzag_deflection) || !isfinite(p->turn_rudder)) {
        snprintf(err, errlen, "a manoeuvre parameter is not finite");
        return -1;
    }
    if (p->execute_time < 0.0) {
        snprintf(err, errlen, "execute_time must be >= 0 (%g)", p->execute_time);
        return -1;
    }
    if (kind != AP_MNV_TURN && !(p->zigzag_angle > 0.0)) {
        snprintf(err, errlen, "zigzag_angle must be > 0 (%g rad)", p->zigzag_angle);
        return -1;
    }
    if (kind != AP_MNV_TURN && p->zigzag_deflection == 0.0) {
        snprintf(err, errlen, "zigzag_deflection must not be 0 (its sign picks the first side)");
        return -1;
    }
    return 0;
}

void ap_mnv_reset(ap_mnv_state *s)
{
    memset(s, 0, sizeof *s);
    s->side = 1;
}

double ap_mnv_step(const ap_mnv_params *p, enum ap_mnv_kind kind, ap_mnv_state *s,
                   double angle, double fin_loop, double fin_max, double dt)
{
    /* a sample at or after the execute time executes; the small slack keeps a sample whose
       accumulated time lands a rounding error below execute_time from waiting a step */
    const int due = s->time >= p->execute_time - 1e-9 * fmax(1.0, p->execute_time);
    s->time += dt;
    if (!s->executed) {
        if (!due)
            return fin_loop;
        s->executed = 1;
        s->side = 1;
        s->ref = angle;
        s->neutral = fin_loop;
    }
    if (kind == AP_MNV_TURN)
        return ap_clamp(p->turn_rudder, -fin_max, fin_max);
    /* the fin at neutral + d (d > 0) drives the angle down: reverse once the deviation
       has gone zigzag_angle that way (checked before commanding, so the reversal acts in
       the sample that sees the threshold crossed) */
    const double d = s->side * p->zigzag_deflection;
    const double dev = ap_wrap_pi(angle - s->ref);
    const double drive = d > 0.0 ? -dev : dev;
    if (drive >= p->zigzag_angle) {
        s->side = -s->side;
        s->switches++;
    }
    return ap_clamp(s->neutral + s->side * p->zigzag_deflection, -fin_max, fin_max);
}

int ap_mnv_phase(const ap_mnv_state *s)
{
    return s->executed ? 1 + s->switches : 0;
}
