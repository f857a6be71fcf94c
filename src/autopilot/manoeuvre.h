/* Standard (ITTC-style) manoeuvres executed by the autopilot, pure C, no FMI.
 *
 * The vehicle first runs straight on the approach (heading, depth and propeller as in
 * mode 0) until the time of execute; then one channel is taken over:
 *   zig-zag (horizontal on the rudder vs heading, vertical on the stern plane vs pitch):
 *     the fin goes to neutral + deflection, where neutral is the loop's fin angle at the
 *     execute sample (the trim after a steady approach) and the reference angle is the
 *     heading (pitch) at that sample; when the deviation from the reference has grown by
 *     the zig-zag angle in the direction the fin drives it, the fin is reversed to
 *     neutral - deflection, and so on. Positive rudder turns to port (heading falls) and a
 *     positive stern plane pitches nose down (pitch falls), so the first switch of a
 *     +10/+10 zig-zag comes at a deviation of -10 deg. A negative deflection starts to
 *     the other side (the mirror manoeuvre).
 *   turning circle: the rudder is held at a fixed angle.
 * The fins are clamped to the autopilot's limits. The propeller is held at the
 * feed-forward speed throughout (ITTC manoeuvres are run at constant propeller speed, so
 * the speed loss in the turn is a result, not a disturbance to correct). */
#ifndef AUV_AP_MANOEUVRE_H
#define AUV_AP_MANOEUVRE_H

#include <stddef.h>

/* Which channel the manoeuvre takes over. */
enum ap_mnv_kind { AP_MNV_ZIGZAG_HORIZONTAL, AP_MNV_ZIGZAG_VERTICAL, AP_MNV_TURN };

/* Manoeuvre parameters (SI: s, rad). */
typedef struct {
    double execute_time;        /* s after the first sample; >= 0 */
    double zigzag_angle;        /* heading / pitch change that reverses the fin, > 0 */
    double zigzag_deflection;   /* fin deflection from neutral; its sign picks the side */
    double turn_rudder;         /* absolute rudder angle of the turning circle */
} ap_mnv_params;

/* Manoeuvre state (plain data, serializable). */
typedef struct {
    double time;                /* time of the next sample since the reset, s */
    int executed;               /* 1 from the execute sample on */
    int side;                   /* +1: fin at neutral + deflection, -1: neutral - deflection */
    int switches;               /* fin reversals so far */
    double ref;                 /* heading or pitch at the execute sample, rad */
    double neutral;             /* fin angle at the execute sample, rad */
} ap_mnv_state;

/* Fills p with the defaults: execute at 10 s, 10/10 deg zig-zag, 13.6 deg turning rudder
 * (Prestero's REMUS 100 fin limit). */
void ap_mnv_params_default(ap_mnv_params *p);
/* 0 if p is usable for kind (finite, execute_time >= 0, zig-zags: angle > 0 and a nonzero
 * deflection), else -1 with a reason in err. */
int ap_mnv_check(const ap_mnv_params *p, enum ap_mnv_kind kind, char *err, size_t errlen);
/* Back to the approach phase. */
void ap_mnv_reset(ap_mnv_state *s);
/* One sample of length dt. angle is the measured heading (horizontal zig-zag) or pitch
 * (vertical), fin_loop the fin angle the mode-0 loop commands in this sample (used on the
 * approach and as neutral at execute), fin_max the fin limit. Returns the fin command:
 * fin_loop before execute, the manoeuvre's fin after it. */
double ap_mnv_step(const ap_mnv_params *p, enum ap_mnv_kind kind, ap_mnv_state *s,
                   double angle, double fin_loop, double fin_max, double dt);
/* Manoeuvre phase for display: 0 on the approach, 1 + the number of fin reversals after
 * execute. */
int ap_mnv_phase(const ap_mnv_state *s);

#endif
