/* Line-of-sight waypoint guidance in the horizontal plane (NED), pure C.
 *
 * The path runs from the previous waypoint (for the first leg: the vehicle's position when
 * the mission starts) to the active one. The LOS point lies on that leg a lookahead
 * distance ahead of the vehicle's projection onto it, but never beyond the active waypoint;
 * the heading command points at it:
 *     s = (p - p0) . t,   s_los = min(s + lookahead, L),   p_los = p0 + s_los t,
 *     psi_cmd = atan2(y_los - y, x_los - x)
 * which equals alpha + atan(-e / lookahead) while s + lookahead < L (alpha the leg's
 * course, e the cross-track error, positive to starboard of the leg), and pure pursuit of
 * the waypoint on the last lookahead metres. A waypoint counts as reached when the
 * horizontal distance to it is <= the acceptance radius; then the next becomes active.
 * The depth command is the active waypoint's z. After the last waypoint, mission_complete
 * is set and the last leg's course and the last depth are held. */
#ifndef AUV_AP_GUIDANCE_H
#define AUV_AP_GUIDANCE_H

#include <stddef.h>

#define AP_MAX_WAYPOINTS 16

typedef struct {
    int count;                          /* 0..AP_MAX_WAYPOINTS */
    double x[AP_MAX_WAYPOINTS];         /* north, m */
    double y[AP_MAX_WAYPOINTS];         /* east, m */
    double z[AP_MAX_WAYPOINTS];         /* depth, m (down positive) */
} ap_waypoints;

typedef struct {
    double lookahead;                   /* m, > 0 */
    double acceptance_radius;           /* m, >= 0 */
} ap_los_params;

/* Guidance state (plain data, serializable). */
typedef struct {
    int started;                        /* 0 until the first update fixes the start point */
    int active;                         /* 0-based index of the active waypoint */
    int complete;                       /* 1 once the last waypoint was reached */
    double x0, y0;                      /* start of the active leg */
    double hold_heading;                /* course held after completion, rad */
} ap_los_state;

/* Guidance outputs of one update. */
typedef struct {
    double psi_cmd;                     /* heading command, rad in [-pi, pi] */
    double z_cmd;                       /* depth command, m */
    double cross_track;                 /* e, m, positive to starboard of the leg */
    double distance;                    /* horizontal distance to the active waypoint, m */
    int active;                         /* 1-based active waypoint (count after completion) */
    int complete;                       /* mission_complete */
} ap_los_output;

/* 0 if the waypoint list and the parameters are usable (count in 1..max, finite, lookahead
 * > 0, radius >= 0), else -1 with a reason in err. */
int ap_los_check(const ap_waypoints *w, const ap_los_params *p, char *err, size_t errlen);
/* Restarts the mission: the next update takes the vehicle's position as the start. */
void ap_los_reset(ap_los_state *s);
/* One guidance update at vehicle position (x, y). */
void ap_los_update(const ap_waypoints *w, const ap_los_params *p, ap_los_state *s, double x,
                   double y, ap_los_output *out);

/* Reads waypoints from a CSV file: one "x,y,z" per line (m, NED); one header line of
 * non-numeric text before the first row, '#' comments and blank lines are skipped. Returns
 * 0, or -1 with "file:line: reason" in err (too many rows, bad number, wrong column count,
 * no rows). */
int ap_waypoints_read_csv(const char *path, ap_waypoints *w, char *err, size_t errlen);

#endif
