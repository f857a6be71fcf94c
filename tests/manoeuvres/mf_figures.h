/* ITTC-style manoeuvre figures computed from a run's CSV (mf_csv), as a list of named
 * values with units. Angles are reported in degrees, times in seconds from the execute,
 * lengths in metres. Conventions: NED (x north, y east, z down), heading clockwise from
 * north; positive rudder turns to port, positive stern plane pitches nose down.
 *
 * The execute of a manoeuvre is found in the data: the first row at or after the nominal
 * execute time whose fin command differs from the one before that time by more than
 * 1e-3 rad; the vehicle's state in that row is the reference (heading, pitch, position,
 * speed). */
#ifndef MF_FIGURES_H
#define MF_FIGURES_H

#include "mf_csv.h"

#define MF_MAX_FIGS 96

typedef struct {
    char name[48];
    double value;
    char unit[16];
    char desc[200];
} mf_fig;

typedef struct {
    int n;
    mf_fig f[MF_MAX_FIGS];
} mf_figs;

/* Appends a figure (silently dropped past MF_MAX_FIGS). */
void mf_add(mf_figs *F, const char *name, double value, const char *unit, const char *desc);
/* The figure called name, or NULL. */
const mf_fig *mf_find(const mf_figs *F, const char *name);

/* Turning circle with the rudder fixed from execute: advance and transfer at 90 deg,
 * tactical diameter at 180 deg, steady diameter, rate, speed loss, drift, heel, over the
 * last full 360 deg of the run (the run must turn at least 540 deg). length > 0 adds
 * the figures divided by the vehicle length. 0 or -1 with a message. */
int mf_turning(const mf_csv *c, double execute, double length, mf_figs *F);

/* Zig-zag: vertical = 0 on the rudder vs heading, 1 on the stern plane vs pitch; angle is
 * the zig-zag angle (rad). Overshoot angles, initial turning time, period (first to third
 * fin reversal), switching lag. Needs three reversals. */
int mf_zigzag(const mf_csv *c, int vertical, double execute, double angle, mf_figs *F);

/* Depth change to target (m) commanded at execute: rise time 10-90 %, overshoot,
 * settling times (+-0.1 m and +-2 % of the step). */
int mf_depth(const mf_csv *c, double execute, double target, mf_figs *F);

/* Waypoint survey: for each waypoint of wp_file (CSV x,y,z) in order, the closest
 * horizontal approach after the previous one was reached and the time it came within
 * radius; cross-track and depth errors along the legs. */
int mf_survey(const mf_csv *c, const char *wp_file, double radius, mf_figs *F);

/* Steady straight run: means and spreads over t >= from (speed, roll, pitch, fins, n). */
int mf_steady(const mf_csv *c, double from, mf_figs *F);

/* Heading hold against heading_cmd (rad): largest heading error overall and after from,
 * ground velocity over t >= from. */
int mf_hold(const mf_csv *c, double from, double heading_cmd, mf_figs *F);

#endif
