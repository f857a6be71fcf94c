/* The CVODE wrapper against analytic solutions: decay and a harmonic oscillator (exact
 * solutions), tolerance scaling, determinism of restarts (the basis of FMU-state replay),
 * stepping past output points vs restarting at each, continuing through a jump of the
 * right-hand side at a stop point, and failure reporting. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "solver/integrator.h"
#include "testutil.h"

/* y0' = -k y0; y1' = y2, y2' = -w^2 y1 */
typedef struct { double k, w; int fail_after; int calls; double u; } sys;

static int rhs(double t, const double *x, double *dx, void *user)
{
    (void)t;
    sys *s = user;
    s->calls++;
    if (s->fail_after > 0 && t > s->fail_after)
        return -1;
    dx[0] = -s->k * x[0] + s->u;
    dx[1] = x[2];
    dx[2] = -s->w * s->w * x[1];
    return 0;
}

static void exact(const sys *s, double t, double y[3])
{
    y[0] = exp(-s->k * t);
    y[1] = cos(s->w * t);
    y[2] = -s->w * sin(s->w * t);
}

/* y' = -K (y - cos t): stiff for large K, with the smooth solution
 * y = (K^2 cos t + K sin t) / (K^2 + 1) from y(0) = K^2 / (K^2 + 1). */
static int stiff_rhs(double t, const double *x, double *dx, void *user)
{
    const double K = *(const double *)user;
    dx[0] = -K * (x[0] - cos(t));
    return 0;
}

static double stiff_exact(double K, double t) { return (K * K * cos(t) + K * sin(t)) / (K * K + 1); }

static int nmsg;
static void msg(void *user, int code, const char *m, const char *f, const char *txt)
{
    (void)user; (void)code; (void)m; (void)f; (void)txt;
    nmsg++;
}

/* Max error over outputs every dt up to T. */
static double run_error(double rtol, double dt, double T)
{
    sys s = {0.7, 2.0, 0, 0, 0.0};
    char err[256];
    integrator *it = integ_create(3, rhs, &s, msg, NULL, err, sizeof err);
    CHECK(it != NULL, "%s", err);
    if (!it)
        return INFINITY;
    CHECK(integ_set_tolerances(it, rtol, rtol * 1e-2) == 0, "tolerances");
    double x[3] = {1, 1, 0}, e = 0;
    CHECK(integ_restart(it, 0.0, x) == 0, "restart");
    for (int k = 1; k * dt <= T + 1e-12; k++) {
        CHECK(integ_advance(it, k * dt, x) == 0, "advance: %s", integ_error(it));
        double y[3];
        exact(&s, k * dt, y);
        for (int i = 0; i < 3; i++)
            e = fmax(e, fabs(x[i] - y[i]));
    }
    integ_free(it);
    return e;
}

int main(void)
{
    /* accuracy against the exact solutions, and it improves with the tolerance */
    double e6 = run_error(1e-6, 0.1, 10.0), e9 = run_error(1e-9, 0.1, 10.0);
    printf("max error: rtol 1e-6 %.3g, rtol 1e-9 %.3g\n", e6, e9);
    CHECK(e6 < 1e-4, "rtol 1e-6 error %g", e6);
    CHECK(e9 < 1e-7, "rtol 1e-9 error %g", e9);
    CHECK(e9 < e6 / 50, "tolerance scaling %g vs %g", e9, e6);

    /* output spacing does not change the internal steps (step past and interpolate):
       outputs at 0.01 s or 1 s agree at the common points to far below the tolerance */
    {
        sys s1 = {0.7, 2.0, 0, 0, 0.0}, s2 = s1;
        char err[256];
        integrator *a = integ_create(3, rhs, &s1, msg, NULL, err, sizeof err);
        integrator *b = integ_create(3, rhs, &s2, msg, NULL, err, sizeof err);
        double xa[3] = {1, 1, 0}, xb[3] = {1, 1, 0};
        integ_set_tolerances(a, 1e-8, 1e-10);
        integ_set_tolerances(b, 1e-8, 1e-10);
        integ_restart(a, 0, xa);
        integ_restart(b, 0, xb);
        /* same first output time (it sets CVODE's first step), then different spacing */
        integ_advance(a, 0.01, xa);
        integ_advance(b, 0.01, xb);
        double dmax = 0;
        for (int k = 2; k <= 1000; k++) {
            integ_advance(a, k * 0.01, xa);
            if (k % 100 == 0) {
                integ_advance(b, k * 0.01, xb);
                for (int i = 0; i < 3; i++)
                    dmax = fmax(dmax, fabs(xa[i] - xb[i]));
            }
        }
        integ_stats sa, sb;
        integ_get_stats(a, &sa);
        integ_get_stats(b, &sb);
        printf("dense vs sparse outputs: max diff %.3g, steps %ld vs %ld\n", dmax, sa.nsteps, sb.nsteps);
        CHECK(dmax < 1e-12, "interpolation only: %g", dmax);
        CHECK(sa.nsteps == sb.nsteps, "same internal steps %ld %ld", sa.nsteps, sb.nsteps);
        integ_free(a);
        integ_free(b);
    }

    /* determinism: a restart at (t, x) followed by the same calls gives identical bits,
       whatever the integrator did before */
    {
        sys s = {0.7, 2.0, 0, 0, 0.0};
        char err[256];
        integrator *a = integ_create(3, rhs, &s, msg, NULL, err, sizeof err);
        integrator *b = integ_create(3, rhs, &s, msg, NULL, err, sizeof err);
        double x0[3] = {0.3, -0.2, 0.5}, xa[3], xb[3];
        double junk[3] = {5, 5, 5};
        integ_restart(a, 0, junk);
        for (int k = 1; k <= 37; k++)
            integ_advance(a, 0.13 * k, junk);
        integ_restart(a, 2.0, x0);
        integ_restart(b, 2.0, x0);
        int same = 1;
        for (int k = 1; k <= 50; k++) {
            integ_advance(a, 2.0 + 0.1 * k, xa);
            integ_advance(b, 2.0 + 0.1 * k, xb);
            same &= memcmp(xa, xb, sizeof xa) == 0;
        }
        CHECK(same, "restart replay is bit-identical");
        integ_free(a);
        integ_free(b);
    }

    /* a jump of the right-hand side (u: 0 -> JUMP at t = 1) without a restart, of the size
       the FMU still continues through: h |df| = 0.05 JUMP is just below 100 in the error
       norm (VSIM_JUMP_RESTART, src/sim/vehicle_sim.c). Continuing costs accuracy in proportion to
       the jump: Adams' corrector weighs the new f only at the step's end, and its error
       estimate, small at high order, accepts the step, so the error stays below the jump
       measured in tolerances; which is why the FMU restarts at larger jumps. Stepping past
       t = 1 misses more of it. */
    {
        const double JUMP = 1e-3;
        double jump_norm = 0.0;
        double emax[2] = {0, 0};
        long restarts[2] = {0, 0};
        for (int stop = 0; stop < 2; stop++) {
            sys s = {0.7, 2.0, 0, 0, 0.0};
            char err[256];
            integrator *a = integ_create(3, rhs, &s, msg, NULL, err, sizeof err);
            double x[3] = {1, 1, 0};
            integ_set_tolerances(a, 1e-6, 1e-8);
            CHECK(integ_restart(a, 0, x) == 0, "restart");
            CHECK(integ_at_output(a), "at the restart point");
            integ_set_stop_at_output(a, stop);
            for (int k = 1; k <= 60; k++) {
                const double t = 0.05 * k;
                CHECK(integ_advance(a, t, x) == 0, "advance: %s", integ_error(a));
                if (stop)
                    CHECK(integ_at_output(a), "stopped at t = %g", t);
                else if (k == 1)
                    CHECK(!integ_at_output(a), "stepped past t = %g", t);
                if (k == 20) {
                    s.u = JUMP;
                    double dfx[3] = {0.05 * JUMP, 0, 0};
                    /* the norm of a vector with one nonzero component, not their RMS */
                    jump_norm = integ_error_norm(a, x, dfx) * sqrt(3.0);
                    CHECK(jump_norm > 50 && jump_norm < 100, "the jump is just below the FMU's "
                          "restart limit (%g)", jump_norm);
                }
                /* y0 = e^{-kt} up to 1, then u/k + (e^{-k} - u/k) e^{-k(t-1)} */
                const double y0 = t <= 1.0 ? exp(-s.k * t)
                                 : JUMP / s.k + (exp(-s.k) - JUMP / s.k) * exp(-s.k * (t - 1));
                double y[3];
                exact(&s, t, y);
                emax[stop] = fmax(emax[stop], fmax(fabs(x[0] - y0) / fabs(y0), fabs(x[1] - y[1])));
            }
            integ_stats st;
            integ_get_stats(a, &st);
            restarts[stop] = st.nrestarts;
            integ_free(a);
        }
        printf("jump of %.3g tolerances without restart: relative error %.3g stopped at t = 1, "
               "%.3g stepped past it\n", jump_norm, emax[1], emax[0]);
        CHECK(restarts[0] == 1 && restarts[1] == 1, "no restart at the jump");
        CHECK(emax[1] > 0 && emax[1] < jump_norm * 1e-6, "stopped: the error of continuing "
              "(%g) is below the jump's size in tolerances", emax[1]);
        CHECK(emax[0] > 1.5 * emax[1], "stepped past: more of the jump is missed (%g), which "
              "is why the FMU restarts then", emax[0]);
    }

    /* stiffness: Adams with fixed-point iteration would need h < ~1/K; the integrator finds
       that out from its convergence failures and goes on with BDF, accurately; after
       integ_reset_method a non-stiff problem runs with Adams again (no Jacobian) */
    {
        double K = 1e4;
        char err[256];
        integrator *a = integ_create(1, stiff_rhs, &K, msg, NULL, err, sizeof err);
        CHECK(a != NULL, "%s", err);
        double x[1] = {stiff_exact(K, 0)}, e = 0;
        integ_set_tolerances(a, 1e-6, 1e-10);
        CHECK(integ_restart(a, 0, x) == 0, "restart");
        for (int k = 1; k <= 200; k++) {
            CHECK(integ_advance(a, 0.05 * k, x) == 0, "advance: %s", integ_error(a));
            e = fmax(e, fabs(x[0] - stiff_exact(K, 0.05 * k)));
        }
        integ_stats st;
        integ_get_stats(a, &st);
        printf("stiff (K = 1e4, 10 s): %ld steps, %ld Jacobians, %ld switches to BDF, max error %.3g\n",
               st.nsteps, st.njac, st.nswitches, e);
        CHECK(st.nswitches == 1 && st.njac > 0, "switched to BDF once (%ld)", st.nswitches);
        CHECK(st.nsteps < 3000, "BDF's steps follow the solution, not 1/K (%ld steps)", st.nsteps);
        CHECK(e < 1e-5, "accurate (%g)", e);
        K = 0.5;
        integ_reset_method(a);
        x[0] = stiff_exact(K, 10.0);
        CHECK(integ_restart(a, 10.0, x) == 0, "restart");
        for (int k = 1; k <= 100; k++)
            CHECK(integ_advance(a, 10.0 + 0.05 * k, x) == 0, "advance: %s", integ_error(a));
        integ_stats st2;
        integ_get_stats(a, &st2);
        CHECK(st2.njac == st.njac && st2.nswitches == st.nswitches,
              "after integ_reset_method: Adams, no Jacobian (%ld -> %ld)", st.njac, st2.njac);
        CHECK(fabs(x[0] - stiff_exact(K, 15.0)) < 1e-5, "non-stiff run accurate");
        integ_free(a);
    }

    /* dimension: only the leading components are integrated; the others stay as they are */
    {
        double K = 0.5;
        char err[256];
        integrator *a = integ_create(3, stiff_rhs, &K, msg, NULL, err, sizeof err);
        CHECK(a != NULL, "%s", err);
        CHECK(integ_set_dimension(a, 0) != 0 && integ_set_dimension(a, 4) != 0,
              "dimensions outside 1..3 refused");
        CHECK(integ_set_dimension(a, 1) == 0, "dimension 1: %s", integ_error(a));
        double x[3] = {stiff_exact(K, 0), 7.0, -3.0};
        CHECK(integ_restart(a, 0, x) == 0, "restart");
        for (int k = 1; k <= 40; k++)
            CHECK(integ_advance(a, 0.05 * k, x) == 0, "advance: %s", integ_error(a));
        CHECK(fabs(x[0] - stiff_exact(K, 2.0)) < 1e-5 && x[1] == 7.0 && x[2] == -3.0,
              "x0 integrated (%g vs %g), x1 and x2 untouched", x[0], stiff_exact(K, 2.0));
        integ_free(a);
    }

    /* failure: a right-hand side that refuses beyond t = 1 makes advance fail, with a message */
    {
        sys s = {0.7, 2.0, 1, 0, 0.0};
        char err[256];
        nmsg = 0;
        integrator *a = integ_create(3, rhs, &s, msg, NULL, err, sizeof err);
        double x[3] = {1, 1, 0};
        integ_restart(a, 0, x);
        CHECK(integ_advance(a, 0.5, x) == 0, "before the failure");
        int rc = integ_advance(a, 2.0, x);
        CHECK(rc < 0, "failure reported (%d)", rc);
        CHECK(strlen(integ_error(a)) > 0, "message: %s", integ_error(a));
        CHECK(nmsg > 0, "CVODE's own message routed to the handler");
        CHECK(integ_advance(a, 0.4, x) != 0, "output time before the last one is rejected");
        /* the caller restarts from its last good point */
        CHECK(integ_restart(a, 0.5, x) == 0, "restart after failure");
        integ_free(a);
    }

    /* input checks */
    {
        sys s = {1, 1, 0, 0, 0.0};
        char err[256];
        integrator *a = integ_create(3, rhs, &s, msg, NULL, err, sizeof err);
        double x[3] = {NAN, 0, 0};
        CHECK(integ_set_tolerances(a, -1, 1) != 0, "negative rtol rejected");
        CHECK(integ_set_max_step(a, NAN) != 0, "NaN max step rejected");
        CHECK(integ_restart(a, 0, x) != 0, "NaN state rejected");
        CHECK(integ_advance(a, 1, x) != 0, "advance before restart rejected");
        integ_free(a);
        CHECK(integ_create(0, rhs, &s, msg, NULL, err, sizeof err) == NULL, "n = 0 rejected");
    }
    return tu_finish("fmu.integrator");
}
