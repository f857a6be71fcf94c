/* The failure-counting checks of every test program and test checker (unit, fmu,
 * reliability, harness, scenario, manoeuvre and fuzz tests): one counter, one message
 * format, one summary line. Kept apart from testutil.h (which brings the vehicle model with
 * its RK4) so that the programs that know FMI from the host side only, or only CSV files,
 * report a failed check exactly as the model tests do. */
#ifndef AUV_TESTCHECK_H
#define AUV_TESTCHECK_H

#include <math.h>
#include <stdio.h>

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

#endif
