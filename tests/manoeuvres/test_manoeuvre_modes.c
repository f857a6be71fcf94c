/* The autopilot's manoeuvre modes (2 horizontal zig-zag, 3 vertical zig-zag, 4 turning
 * circle) against a plant whose answer is known in closed form: a heading (pitch) that
 * integrates the fin deflection from its trim, angle_{k+1} = angle_k - K (fin_k - trim) dt
 * (positive fins drive heading and pitch down). With K (fin - trim) dt = 0.225 deg per
 * sample, a 10 deg deflection reaches -10 deg after ceil(10/0.225) = 45 samples (-10.125
 * deg), and the way back to +10 deg takes ceil(20.125/0.225) = 90 samples: the reversals
 * fall on samples 45, 135, 225 after execute, the overshoot is 0.125 deg, exactly. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "autopilot.h"
#include "testcheck.h"

#define DEG (AP_PI / 180.0)
#define DT 0.05

/* Zig-zag on the integrating plant; records the fin reversals (sample index after the
 * execute) and the extreme deviations. */
typedef struct {
    int rev[8], nrev;
    double peak_neg, peak_pos;     /* most negative and most positive angle after execute */
    int exec_sample;               /* first sample whose fin differs from the loop's */
    double fin_first, fin_second;  /* fin commands of the first and second side */
    int phase_end;
    double n_min, n_max;           /* propeller command over the run */
} zz_run;

static void run_zigzag(int mode, double deflection, double trim, double fin_max, zz_run *R)
{
    ap_params p;
    ap_params_default(&p);
    p.mode = mode;
    p.mnv.execute_time = 10.0;
    p.mnv.zigzag_angle = 10.0 * DEG;
    p.mnv.zigzag_deflection = deflection;
    p.delta_r_trim = mode == AP_MODE_ZIGZAG_H ? trim : 0.0;
    p.delta_s_trim = mode == AP_MODE_ZIGZAG_V ? trim : 0.0;
    p.gains.delta_r_max = p.gains.delta_s_max = fin_max;
    p.depth_cmd = 5.0;
    char err[256];
    CHECK(ap_params_check(&p, err, sizeof err) == 0, "params: %s", err);
    ap_state s;
    ap_reset(&p, &s);
    memset(R, 0, sizeof *R);
    R->exec_sample = -1;
    R->n_min = 1e9;
    R->n_max = -1e9;
    /* K |fin - trim| dt = 0.225 deg per sample at a 10 deg deflection */
    const double K_dt = 0.0225;
    double angle = 0.0;
    double prev_side = 0.0;
    for (int k = 0; k < 700; k++) {
        ap_inputs in = {0};
        in.z = 5.0;
        in.U = 1.0; /* far from speed_cmd: a speed loop would move n */
        if (mode == AP_MODE_ZIGZAG_H)
            in.psi = angle;
        else
            in.theta = angle;
        ap_step(&p, &s, &in, DT);
        const double fin = mode == AP_MODE_ZIGZAG_H ? s.out.delta_r : s.out.delta_s;
        R->n_min = fmin(R->n_min, s.out.n);
        R->n_max = fmax(R->n_max, s.out.n);
        if (k < 200) {
            CHECK(s.out.manoeuvre_phase == 0, "approach phase at sample %d", k);
            CHECK(fabs(fin - trim) < 1e-12, "fin at trim on the approach (sample %d: %g)", k, fin);
        } else {
            if (R->exec_sample < 0) {
                R->exec_sample = k;
                R->fin_first = fin;
                prev_side = fin > trim ? 1.0 : -1.0;
            }
            const double side = fin > trim ? 1.0 : -1.0;
            if (side != prev_side && R->nrev < 8) {
                if (R->nrev == 0)
                    R->fin_second = fin;
                R->rev[R->nrev++] = k - R->exec_sample;
            }
            prev_side = side;
            R->peak_neg = fmin(R->peak_neg, angle);
            R->peak_pos = fmax(R->peak_pos, angle);
        }
        /* the plant integrates the fin from its trim; the fins are clamped by the autopilot */
        angle -= K_dt * (fin - trim);
    }
    R->phase_end = s.out.manoeuvre_phase;
}

static void test_zigzag(int mode, const char *what)
{
    const double trim = 1.0 * DEG;
    zz_run R;
    run_zigzag(mode, 10.0 * DEG, trim, 30.0 * DEG, &R);
    CHECK(R.exec_sample == 200, "%s: execute at sample 200 = 10.0 s (%d)", what, R.exec_sample);
    CHECK(fabs(R.fin_first - (trim + 10.0 * DEG)) < 1e-12, "%s: first fin trim + 10 deg (%g deg)",
          what, R.fin_first / DEG);
    CHECK(fabs(R.fin_second - (trim - 10.0 * DEG)) < 1e-12, "%s: second fin trim - 10 deg (%g deg)",
          what, R.fin_second / DEG);
    CHECK(R.nrev >= 5, "%s: reversals (%d)", what, R.nrev);
    const int want[5] = {45, 135, 225, 315, 405};
    for (int j = 0; j < 5 && j < R.nrev; j++)
        CHECK(R.rev[j] == want[j], "%s: reversal %d at sample %d after execute (%d)", what, j + 1,
              want[j], R.rev[j]);
    CHECK(fabs(R.peak_neg / DEG + 10.125) < 1e-9, "%s: first peak -10.125 deg (%.12g)", what,
          R.peak_neg / DEG);
    CHECK(fabs(R.peak_pos / DEG - 10.125) < 1e-9, "%s: second peak +10.125 deg (%.12g)", what,
          R.peak_pos / DEG);
    CHECK(R.phase_end == 1 + R.nrev, "%s: phase = 1 + reversals (%d, %d)", what, R.phase_end, R.nrev);
    /* constant propeller: the feed-forward 1.54 * 25 / 1.54 = 25 rev/s although U = 1 m/s */
    CHECK(fabs(R.n_min - 25.0) < 1e-12 && fabs(R.n_max - 25.0) < 1e-12, "%s: propeller held at 25 rev/s (%g..%g)", what,
          R.n_min, R.n_max);

    /* the mirror manoeuvre: negative deflection, same sample pattern, other side */
    zz_run M;
    run_zigzag(mode, -10.0 * DEG, trim, 30.0 * DEG, &M);
    CHECK(fabs(M.fin_first - (trim - 10.0 * DEG)) < 1e-12, "%s mirror: first fin (%g deg)", what,
          M.fin_first / DEG);
    for (int j = 0; j < 5 && j < M.nrev; j++)
        CHECK(M.rev[j] == want[j], "%s mirror: reversal %d at %d (%d)", what, j + 1, want[j], M.rev[j]);
    CHECK(fabs(M.peak_pos / DEG - 10.125) < 1e-9 && fabs(M.peak_neg / DEG + 10.125) < 1e-9,
          "%s mirror: peaks (%g, %g)", what, M.peak_pos / DEG, M.peak_neg / DEG);

    /* clamping: trim -8.7 deg, deflection 10 deg, limit 13.6 deg: the second side is -13.6 */
    zz_run C;
    run_zigzag(mode, 10.0 * DEG, -8.7 * DEG, 13.6 * DEG, &C);
    CHECK(fabs(C.fin_first - 1.3 * DEG) < 1e-12, "%s clamp: first fin +1.3 deg (%g)", what,
          C.fin_first / DEG);
    CHECK(fabs(C.fin_second + 13.6 * DEG) < 1e-12, "%s clamp: second fin -13.6 deg (%g)", what,
          C.fin_second / DEG);
}

/* Mode 4: the rudder is fixed after execute (clamped); the depth loop keeps working and
 * gives the same stern plane as mode 0 does from the same measurements. */
static void test_turn(void)
{
    ap_params p, p0;
    ap_params_default(&p);
    p.mode = AP_MODE_TURN;
    p.mnv.execute_time = 2.0;
    p.mnv.turn_rudder = 20.0 * DEG; /* beyond the 13.6 deg default limit */
    p.depth_cmd = 5.0;
    p0 = p;
    p0.mode = AP_MODE_SETPOINT;
    p0.gains.speed_kp = p0.gains.speed_ki = 0.0;
    ap_state s, s0;
    ap_reset(&p, &s);
    ap_reset(&p0, &s0);
    for (int k = 0; k < 100; k++) {
        ap_inputs in = {0};
        in.z = 4.0 + 0.01 * k;           /* a depth error the depth loop must answer */
        in.theta = 0.02 * sin(0.1 * k);
        in.q = 0.002 * cos(0.1 * k);
        in.U = 1.2;
        in.psi = 0.3;                    /* a heading error the heading loop would answer */
        ap_step(&p, &s, &in, DT);
        ap_step(&p0, &s0, &in, DT);
        CHECK(s.out.delta_s == s0.out.delta_s, "sample %d: stern plane as in mode 0 (%g vs %g)", k,
              s.out.delta_s, s0.out.delta_s);
        if (k < 40) {
            CHECK(s.out.delta_r == s0.out.delta_r, "sample %d: approach rudder from the heading loop", k);
            CHECK(s.out.manoeuvre_phase == 0, "approach phase");
        } else {
            CHECK(s.out.delta_r == 13.6 * DEG, "sample %d: rudder at the 13.6 deg limit (%g deg)", k,
                  s.out.delta_r / DEG);
            CHECK(s.out.manoeuvre_phase == 1, "turn phase");
        }
        CHECK(fabs(s.out.n - 25.0) < 1e-12, "propeller held (%g)", s.out.n);
    }
    p.mnv.turn_rudder = -5.0 * DEG;
    ap_reset(&p, &s);
    ap_inputs in = {0};
    for (int k = 0; k < 50; k++)
        ap_step(&p, &s, &in, DT);
    CHECK(s.out.delta_r == -5.0 * DEG, "starboard turn rudder -5 deg (%g)", s.out.delta_r / DEG);
}

static void test_checks(void)
{
    ap_params p;
    char err[256];
    ap_params_default(&p);
    for (int m = 0; m <= 4; m++) {
        p.mode = m;
        CHECK(ap_params_check(&p, err, sizeof err) == 0, "mode %d accepted: %s", m, err);
    }
    p.mode = 5;
    CHECK(ap_params_check(&p, err, sizeof err) != 0, "mode 5 refused");
    p.mode = -1;
    CHECK(ap_params_check(&p, err, sizeof err) != 0, "mode -1 refused");
    p.mode = AP_MODE_ZIGZAG_H;
    p.mnv.zigzag_angle = 0.0;
    CHECK(ap_params_check(&p, err, sizeof err) != 0, "zig-zag angle 0 refused");
    p.mode = AP_MODE_TURN;
    CHECK(ap_params_check(&p, err, sizeof err) == 0, "zig-zag angle irrelevant in mode 4: %s", err);
    ap_params_default(&p);
    p.mode = AP_MODE_ZIGZAG_V;
    p.mnv.zigzag_deflection = 0.0;
    CHECK(ap_params_check(&p, err, sizeof err) != 0, "zero deflection refused");
    ap_params_default(&p);
    p.mode = AP_MODE_TURN;
    p.mnv.execute_time = -1.0;
    CHECK(ap_params_check(&p, err, sizeof err) != 0, "negative execute time refused");
    p.mnv.execute_time = NAN;
    CHECK(ap_params_check(&p, err, sizeof err) != 0, "NaN execute time refused");
    ap_params_default(&p);
    p.mnv.turn_rudder = INFINITY; /* mode 0 ignores the manoeuvre parameters */
    CHECK(ap_params_check(&p, err, sizeof err) == 0, "mode 0 ignores turn_rudder");
}

int main(void)
{
    test_checks();
    test_zigzag(AP_MODE_ZIGZAG_H, "horizontal");
    test_zigzag(AP_MODE_ZIGZAG_V, "vertical");
    test_turn();
    return tu_finish("manoeuvre.autopilot_modes");
}
