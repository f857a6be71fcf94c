/* Tiny test helpers: checks that count failures, and a fixed-step RK4 over the model RHS
 * (the physics tests integrate without CVODE so that they test the model alone). */
#ifndef AUV_TESTUTIL_H
#define AUV_TESTUTIL_H

#include <stdio.h>
#include "model/vehicle.h"

extern int tu_failures;

/* Records a failure with file:line and a message when cond is false. */
#define CHECK(cond, ...) do { if (!(cond)) { tu_failures++; \
    fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond); \
    fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); } } while (0)

/* |a-b| <= tol (absolute). */
#define CHECK_NEAR(a, b, tol, what) do { double a_ = (a), b_ = (b); \
    if (!(fabs(a_ - b_) <= (tol))) { tu_failures++; \
    fprintf(stderr, "%s:%d: %s: %.15g vs %.15g (|diff| %.3g > %.3g)\n", __FILE__, __LINE__, \
            what, a_, b_, fabs(a_ - b_), (double)(tol)); } } while (0)

/* |a-b| <= rtol*|b| (relative). */
#define CHECK_REL(a, b, rtol, what) CHECK_NEAR(a, b, (rtol) * fabs(b), what)

/* Prints the summary line and returns the process exit code. */
int tu_finish(const char *name);

/* Integrates the model from t=0 to t_end with fixed RK4 steps of dt (state renormalised
 * only through the RHS's own quaternion pull). Calls cb(t, x, user) after each step if cb. */
void tu_rk4(const vehicle_params *p, double x[VEH_NSTATE], const vehicle_inputs *in,
            double t_end, double dt,
            void (*cb)(double t, const double *x, void *user), void *user);

#endif
