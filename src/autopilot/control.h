/* Discrete-time control laws of the autopilot: a PID with derivative on measurement,
 * output saturation and anti-windup by conditional integration, and the three loops built
 * from it (depth through pitch, heading, speed). Pure C, SI units, no FMI.
 *
 * Sign conventions (Prestero's REMUS 100 and Healey's NPS AUV II; docs/model.md):
 * positive rudder delta_r turns the vehicle to PORT (heading psi decreases); positive
 * stern plane delta_s pitches the nose DOWN (theta decreases) and so dives (z increases).
 * The loops therefore apply the gains with a minus sign:
 *   delta_r = -(Kp e_psi + Ki sum e_psi dt) + Kd r,          e_psi = wrap(psi_cmd - psi)
 *   theta_c = -(Kp e_z + Ki sum e_z dt) + Kd dz/dt,          e_z = z_cmd - z
 *   delta_s = -(Kp e_theta + Ki sum e_theta dt) + Kd q,      e_theta = theta_c - theta
 *   n       = n_ff + Kp e_U + Ki sum e_U dt,                 n_ff = U_cmd n_nom / U_nom
 * Every gain is entered as a positive magnitude; a vehicle with the opposite fin
 * convention uses negative gains (the anti-windup logic holds for either sign). */
#ifndef AUV_AP_CONTROL_H
#define AUV_AP_CONTROL_H

#include <stddef.h>

#define AP_PI 3.14159265358979323846

/* ---- generic PID -------------------------------------------------------------------- */

/* u = sat(ff + kp e + I - kd y_dot), I_k = I_{k-1} + ki e_k dt unless that would push a
 * saturated output further into saturation (conditional integration). */
typedef struct {
    double kp, ki, kd;        /* gains (any sign) */
    double out_min, out_max;  /* output saturation, out_min <= out_max */
} ap_pid_params;

typedef struct {
    double integ;             /* integral term, already multiplied by ki (so ki may change
                                 between steps without a bump) */
    double out;               /* last output (saturated) */
    int saturated;            /* -1 at out_min, +1 at out_max, 0 inside */
} ap_pid_state;

/* Clears the integral and the last output. */
void ap_pid_reset(ap_pid_state *s);

/* One sample: error e = setpoint - measurement, y_rate = d(measurement)/dt (measured or
 * estimated), ff = feed-forward added before saturation, dt > 0 the sample time.
 * Returns the saturated output (also stored in s->out). */
double ap_pid_update(const ap_pid_params *p, ap_pid_state *s, double e, double y_rate,
                     double ff, double dt);

/* ---- rate estimate by backward difference, optionally low-pass filtered ------------- */
typedef struct {
    double prev;              /* last sample */
    double rate;              /* last (filtered) rate */
    int primed;               /* 0 until the first sample: the first rate is 0, no kick */
} ap_diff_state;

/* Forgets the history (next sample gives rate 0). */
void ap_diff_reset(ap_diff_state *d);
/* Feeds sample y after dt; tf is the filter time constant (0 = none). Returns the rate. */
double ap_diff_update(ap_diff_state *d, double y, double dt, double tf);

/* ---- helpers ------------------------------------------------------------------------ */

/* Wraps an angle to [-pi, pi] so that a heading error turns the short way. */
double ap_wrap_pi(double a);
/* Clamps x to [lo, hi]. */
double ap_clamp(double x, double lo, double hi);

/* ---- the loops ---------------------------------------------------------------------- */

/* Gains and limits of all loops, positive magnitudes (see the sign table above). */
typedef struct {
    /* depth (outer): depth error -> pitch command */
    double depth_kp, depth_ki, depth_kd;      /* rad/m, rad/(m s), rad s/m */
    double theta_max;                         /* |theta_cmd| limit, rad */
    double depth_rate_tf;                     /* filter of the differenced depth, s */
    /* pitch (inner): pitch error + pitch rate -> stern plane */
    double pitch_kp, pitch_ki, pitch_kd;      /* rad/rad, 1/s, s */
    double delta_s_max;                       /* |delta_s| limit, rad */
    /* heading: wrapped heading error + yaw rate -> rudder */
    double heading_kp, heading_ki, heading_kd;/* rad/rad, 1/s, s */
    double delta_r_max;                       /* |delta_r| limit, rad */
    /* speed: speed error -> propeller speed, with feed-forward */
    double speed_kp, speed_ki;                /* (rev/s)/(m/s), (rev/s)/m */
    double n_nominal, u_nominal;              /* feed-forward ratio n_ff = U_cmd n_nom/u_nom */
    double n_min, n_max;                      /* propeller speed limits, rev/s */
} ap_gains;

/* Controller state: everything that persists between samples (plain data, serializable). */
typedef struct {
    ap_pid_state depth, pitch, heading, speed;
    ap_diff_state depth_rate;
    double theta_cmd;                          /* last pitch command, rad */
} ap_loops_state;

/* Measurements the loops use (names as the vehicle FMU's outputs). */
typedef struct {
    double z, theta, psi, U, q, r;
} ap_meas;

/* Loop outputs. */
typedef struct {
    double delta_r, delta_s, n;                /* rad, rad, rev/s */
    double theta_cmd;                          /* pitch command of the depth loop, rad */
} ap_actuation;

/* Fills g with the documented REMUS 100 defaults (autopilot README / report). */
void ap_gains_default(ap_gains *g);
/* 0 if the gains and limits are usable (finite, limits >= 0, n_min <= n_max, u_nom > 0),
 * else -1 with a reason in err. */
int ap_gains_check(const ap_gains *g, char *err, size_t errlen);
/* Clears all integrators and rate histories. */
void ap_loops_reset(ap_loops_state *s);
/* One sample of the three loops towards (z_cmd, psi_cmd, U_cmd) at sample time dt > 0. */
void ap_loops_step(const ap_gains *g, ap_loops_state *s, const ap_meas *m, double z_cmd,
                   double psi_cmd, double U_cmd, double dt, ap_actuation *out);

#endif
