/* The autopilot as one discrete-time system: mode selection (setpoints or waypoints),
 * LOS guidance and the depth/pitch, heading and speed loops, advanced once per sample.
 * Pure C, no FMI: the FMU wraps it (src/autopilot_fmu). */
#ifndef AUV_AP_AUTOPILOT_H
#define AUV_AP_AUTOPILOT_H

#include <stddef.h>
#include "control.h"
#include "guidance.h"
#include "manoeuvre.h"

/* 0: hold the setpoints; 1: LOS waypoints; 2-4: ITTC manoeuvres (manoeuvre.h) at constant
 * propeller speed: 2 horizontal zig-zag (rudder vs heading, depth held), 3 vertical zig-zag
 * (stern plane vs pitch, heading held), 4 turning circle (fixed rudder, depth held). */
enum ap_mode {
    AP_MODE_SETPOINT = 0,
    AP_MODE_WAYPOINT = 1,
    AP_MODE_ZIGZAG_H = 2,
    AP_MODE_ZIGZAG_V = 3,
    AP_MODE_TURN = 4
};

/* Everything the host may set before the run (SI: m, rad, m/s, rev/s). */
typedef struct {
    int mode;                     /* enum ap_mode */
    double depth_cmd;             /* setpoints of modes 0 and 2-4 */
    double heading_cmd;
    double speed_cmd;             /* both modes */
    double delta_r_trim;          /* initial rudder integral (trimmed start), rad */
    double delta_s_trim;          /* initial stern-plane integral, rad */
    double theta_trim;            /* initial depth-loop integral (pitch), rad */
    ap_gains gains;
    ap_los_params los;
    ap_waypoints wp;
    ap_mnv_params mnv;            /* modes 2-4 */
} ap_params;

/* Inputs of one sample: the vehicle's outputs, named as the vehicle FMU names them. */
typedef struct {
    double x, y, z, theta, psi, U, q, r;
} ap_inputs;

/* Outputs of one sample. */
typedef struct {
    double delta_r, delta_s, n;   /* actuator commands */
    double theta_cmd;             /* pitch command of the depth loop */
    double psi_cmd, z_cmd, U_cmd; /* references actually tracked */
    double cross_track;           /* LOS cross-track error (0 in mode 0) */
    int active_waypoint;          /* 1-based (0 in mode 0) */
    int mission_complete;         /* mode 1 only */
    int manoeuvre_phase;          /* modes 2-4: 0 approach, 1 + fin reversals after execute */
} ap_outputs;

/* Whole controller state (plain data: memcpy-able, serializable field by field). */
typedef struct {
    ap_loops_state loops;
    ap_los_state los;
    ap_mnv_state mnv;
    ap_outputs out;               /* outputs of the last sample */
    long long samples;            /* samples taken since the reset */
} ap_state;

/* Fills p with the defaults (mode 0, 2 m depth, heading 0, 1.54 m/s, REMUS gains, one
 * waypoint 100 m north at 2 m, lookahead 10 m, acceptance radius 5 m). */
void ap_params_default(ap_params *p);
/* 0 when p is usable, else -1 with a reason in err. */
int ap_params_check(const ap_params *p, char *err, size_t errlen);
/* Resets the state to the start of a run: integrators at the trim values, outputs that
 * depend on the parameters only (delta_r/delta_s trims, n = clamped feed-forward). */
void ap_reset(const ap_params *p, ap_state *s);
/* One sample of length dt > 0 with the inputs in; the new outputs are in s->out. */
void ap_step(const ap_params *p, ap_state *s, const ap_inputs *in, double dt);

#endif
