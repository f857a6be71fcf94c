/* LOS guidance against plane geometry worked by hand, waypoint switching and completion,
 * the waypoint CSV reader, and a kinematic vehicle that must pass every waypoint. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "testutil.h"
#include "guidance.h"
#include "control.h"

static const double DEG = AP_PI / 180.0;

static void test_geometry(void)
{
    ap_waypoints w = {0};
    ap_los_params p = {10.0, 5.0};
    ap_los_state s;
    ap_los_output o;

    /* leg (0,0) -> (100,0) due north; vehicle starts at the origin, then sits 5 m east
       (starboard) of the leg at 20 m: LOS point (30, 0), psi = atan2(-5, 10) */
    w.count = 1;
    w.x[0] = 100.0;
    w.z[0] = 7.0;
    ap_los_reset(&s);
    ap_los_update(&w, &p, &s, 0.0, 0.0, &o);
    CHECK_NEAR(o.psi_cmd, 0.0, 1e-15, "on the leg: follow its course");
    ap_los_update(&w, &p, &s, 20.0, 5.0, &o);
    CHECK_NEAR(o.cross_track, 5.0, 1e-12, "cross-track 5 m to starboard");
    CHECK_NEAR(o.psi_cmd, -atan(0.5), 1e-12, "psi = atan2(-5, 10)");
    CHECK_NEAR(o.psi_cmd, 0.0 + atan(-5.0 / 10.0), 1e-12, "psi = alpha + atan(-e/lookahead)");
    CHECK_NEAR(o.z_cmd, 7.0, 0, "depth command = active waypoint z");
    CHECK(o.active == 1 && !o.complete, "first waypoint active");
    CHECK_NEAR(o.distance, hypot(80.0, 5.0), 1e-12, "distance to the waypoint");

    /* near the end the LOS point is clamped at the waypoint (pure pursuit) */
    ap_los_update(&w, &p, &s, 95.0, 3.0 + 0.5, &o);
    CHECK_NEAR(o.psi_cmd, atan2(-3.5, 5.0), 1e-12, "clamped LOS point = waypoint");

    /* oblique leg (0,0) -> (100,100), course 45 deg; vehicle at (50,40) is port of it:
       e = (ry tx - rx ty) = (40 - 50)/sqrt2, along = 90/sqrt2, LOS at along + 10 */
    w.x[0] = 100.0;
    w.y[0] = 100.0;
    ap_los_reset(&s);
    ap_los_update(&w, &p, &s, 0.0, 0.0, &o);
    CHECK_NEAR(o.psi_cmd, 45.0 * DEG, 1e-12, "oblique leg course");
    ap_los_update(&w, &p, &s, 50.0, 40.0, &o);
    const double e = (40.0 - 50.0) / sqrt(2.0);
    CHECK_NEAR(o.cross_track, e, 1e-12, "oblique cross-track (port: negative)");
    CHECK_NEAR(o.psi_cmd, 45.0 * DEG + atan(-e / 10.0), 1e-12, "oblique LOS heading");
    const double a = 90.0 / sqrt(2.0) + 10.0;
    CHECK_NEAR(o.psi_cmd, atan2(a / sqrt(2.0) - 40.0, a / sqrt(2.0) - 50.0), 1e-12,
               "oblique LOS heading from the LOS point");

    /* westward leg: command near +-180 deg stays in [-pi, pi] and on the right side */
    w.x[0] = 0.0;
    w.y[0] = -100.0;
    ap_los_reset(&s);
    ap_los_update(&w, &p, &s, 0.0, 0.0, &o);
    CHECK_NEAR(o.psi_cmd, -90.0 * DEG, 1e-12, "west leg course -90 deg");
    w.x[0] = -100.0;
    w.y[0] = 0.0;
    ap_los_reset(&s);
    ap_los_update(&w, &p, &s, 0.0, 0.0, &o);
    ap_los_update(&w, &p, &s, -20.0, -1.0, &o);   /* 1 m starboard of a southbound leg */
    CHECK(fabs(o.psi_cmd) <= AP_PI, "in range");
    CHECK_NEAR(ap_wrap_pi(o.psi_cmd - AP_PI), -atan(0.1), 1e-12, "south leg correction");
}

static void test_switching(void)
{
    ap_waypoints w = {0};
    ap_los_params p = {8.0, 5.0};
    ap_los_state s;
    ap_los_output o;
    w.count = 3;
    w.x[0] = 50.0; w.y[0] = 0.0;  w.z[0] = 5.0;
    w.x[1] = 50.0; w.y[1] = 50.0; w.z[1] = 10.0;
    w.x[2] = 0.0;  w.y[2] = 50.0; w.z[2] = 3.0;
    ap_los_reset(&s);
    ap_los_update(&w, &p, &s, 0.0, 0.0, &o);
    CHECK(o.active == 1, "starts on waypoint 1");
    ap_los_update(&w, &p, &s, 44.9, 0.0, &o);          /* 5.1 m short */
    CHECK(o.active == 1, "outside the radius: no switch");
    ap_los_update(&w, &p, &s, 46.0, 3.0, &o);          /* 5.0 m: on the circle */
    CHECK(o.active == 2, "inside the radius: switch to waypoint 2 (%d)", o.active);
    CHECK_NEAR(o.z_cmd, 10.0, 0, "depth of waypoint 2");
    /* the new leg starts at waypoint 1, not at the vehicle: course east; the vehicle is
       4 m south of it, i.e. to starboard of an eastward leg */
    CHECK_NEAR(o.cross_track, 4.0, 1e-12, "cross-track on leg 2 (4 m to starboard)");
    CHECK_NEAR(o.psi_cmd, atan2(11.0 - 3.0, 4.0), 1e-12, "LOS heading on leg 2");
    ap_los_update(&w, &p, &s, 50.0, 50.0, &o);
    CHECK(o.active == 3 && !o.complete, "waypoint 3 active");
    ap_los_update(&w, &p, &s, 2.0, 49.0, &o);
    CHECK(o.complete, "mission complete at the last waypoint");
    CHECK(o.active == 3, "active index stays at the last (%d)", o.active);
    CHECK_NEAR(o.psi_cmd, 180.0 * DEG, 1e-12, "holds the last leg's course");
    CHECK_NEAR(o.z_cmd, 3.0, 0, "holds the last depth");
    ap_los_update(&w, &p, &s, 100.0, 100.0, &o);
    CHECK(o.complete && o.active == 3, "completion is permanent");

    /* several waypoints inside the radius at once are all passed */
    ap_los_reset(&s);
    w.x[0] = 1.0; w.y[0] = 0.0;
    w.x[1] = 2.0; w.y[1] = 0.0;
    w.x[2] = 40.0; w.y[2] = 0.0;
    ap_los_update(&w, &p, &s, 0.0, 0.0, &o);
    CHECK(o.active == 3, "skips the waypoints already reached (%d)", o.active);

    char err[160];
    ap_los_params bad = {0.0, 5.0};
    CHECK(ap_los_check(&w, &bad, err, sizeof err) != 0, "lookahead 0 rejected");
    w.count = 0;
    CHECK(ap_los_check(&w, &p, err, sizeof err) != 0, "no waypoints rejected");
    w.count = 17;
    CHECK(ap_los_check(&w, &p, err, sizeof err) != 0, "17 waypoints rejected");
}

/* Kinematic vehicle: constant speed, heading rate limited and first order towards the
 * command (like a turning AUV), must fly a lawn-mower pattern through every circle. */
static void test_mission_kinematic(void)
{
    ap_waypoints w = {0};
    ap_los_params p = {10.0, 5.0};
    const double xs[] = {100, 100, 0, 0, 100, 100, 0};
    const double ys[] = {0, 20, 20, 40, 40, 60, 60};
    w.count = 7;
    for (int i = 0; i < w.count; i++) {
        w.x[i] = xs[i];
        w.y[i] = ys[i];
        w.z[i] = 5.0;
    }
    double mind[7];
    for (int i = 0; i < 7; i++) mind[i] = 1e9;
    ap_los_state s;
    ap_los_output o;
    ap_los_reset(&s);
    double x = 0, y = -10, psi = 0.0, t = 0;
    const double U = 1.5, dt = 0.05, rmax = 12.0 * DEG;
    int done_at = -1, order_ok = 1, prev = 1;
    double max_e_mid = 0.0;
    while (t < 1200.0) {
        ap_los_update(&w, &p, &s, x, y, &o);
        if (o.active < prev) order_ok = 0;
        prev = o.active;
        for (int i = 0; i < 7; i++) mind[i] = fmin(mind[i], hypot(xs[i] - x, ys[i] - y));
        if (o.complete) { done_at = (int)t; break; }
        /* half-way along a long north-south leg the cross-track error has died out */
        if (o.active >= 2 && fabs(x - 50.0) < 1.0 && (o.active % 2) == 1)
            max_e_mid = fmax(max_e_mid, fabs(o.cross_track));
        double rate = ap_clamp(ap_wrap_pi(o.psi_cmd - psi) / 1.0, -rmax, rmax);
        psi = ap_wrap_pi(psi + rate * dt);
        x += U * cos(psi) * dt;
        y += U * sin(psi) * dt;
        t += dt;
    }
    printf("kinematic lawn-mower: complete after %d s; closest approach", done_at);
    for (int i = 0; i < 7; i++) printf(" %.2f", mind[i]);
    printf(" m; mid-leg |e| <= %.3f m\n", max_e_mid);
    CHECK(done_at > 0, "mission completes");
    CHECK(order_ok, "waypoints visited in order");
    for (int i = 0; i < 7; i++)
        CHECK(mind[i] <= p.acceptance_radius, "waypoint %d passed within the radius (%g)",
              i + 1, mind[i]);
    CHECK(max_e_mid < 0.5, "converged to the leg mid-way (%g)", max_e_mid);
}

static void test_csv(void)
{
    char path[256];
    snprintf(path, sizeof path, "/tmp/test_autopilot_wp_%ld.csv", (long)getpid());
    ap_waypoints w;
    char err[256];

    FILE *f = fopen(path, "w");
    CHECK(f != NULL, "temp file");
    if (!f) return;
    fputs("x,y,z\n# survey\n100, 0, 5\n\n100,20,5.5\r\n-3.5e1,2e1,6\n", f);
    fclose(f);
    CHECK(ap_waypoints_read_csv(path, &w, err, sizeof err) == 0, "reads: %s", err);
    CHECK(w.count == 3, "3 rows (%d)", w.count);
    CHECK_NEAR(w.x[2], -35.0, 0, "x of row 3");
    CHECK_NEAR(w.y[1], 20.0, 0, "y of row 2");
    CHECK_NEAR(w.z[1], 5.5, 0, "z of row 2 (CRLF)");

    f = fopen(path, "w");
    fputs("1,2,3\n4,5\n", f);
    fclose(f);
    CHECK(ap_waypoints_read_csv(path, &w, err, sizeof err) != 0, "missing column rejected");
    CHECK(strstr(err, ":2:") != NULL, "error names line 2: %s", err);

    f = fopen(path, "w");
    for (int i = 0; i < 17; i++) fprintf(f, "%d,0,1\n", i);
    fclose(f);
    CHECK(ap_waypoints_read_csv(path, &w, err, sizeof err) != 0, "17 rows rejected");
    CHECK(strstr(err, ":17:") != NULL, "error names line 17: %s", err);

    f = fopen(path, "w");
    fputs("1,2,3,4\n", f);
    fclose(f);
    CHECK(ap_waypoints_read_csv(path, &w, err, sizeof err) != 0, "4 columns rejected");
    f = fopen(path, "w");
    fputs("1,2,nan\n", f);
    fclose(f);
    CHECK(ap_waypoints_read_csv(path, &w, err, sizeof err) != 0, "NaN rejected");
    f = fopen(path, "w");
    fputs("x,y,z\n", f);
    fclose(f);
    CHECK(ap_waypoints_read_csv(path, &w, err, sizeof err) != 0, "header only rejected");
    remove(path);
    CHECK(ap_waypoints_read_csv("/nonexistent/wp.csv", &w, err, sizeof err) != 0,
          "missing file rejected");
}

int main(void)
{
    test_geometry();
    test_switching();
    test_mission_kinematic();
    test_csv();
    return tu_finish("test_autopilot_guidance");
}
