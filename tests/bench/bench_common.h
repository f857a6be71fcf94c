/* Small helpers shared by the benchmark programs: a monotonic clock, medians, the
 * "ratio to target" column and the state used to time the right-hand side. */
#ifndef AUV_BENCH_COMMON_H
#define AUV_BENCH_COMMON_H

#include <stddef.h>
#include "model/vehicle.h"

/* CPU time of the calling thread in seconds (CLOCK_THREAD_CPUTIME_ID). The machine is
 * shared, so wall-clock time would also count other processes' time slices; for a
 * single-threaded run on an idle machine the two agree. */
double bench_now(void);

/* Median of v[0..n-1]; sorts v in place. n > 0. */
double bench_median(double *v, size_t n);

/* Prints one table row "  label  value unit  target  ratio  verdict"; `lower_is_better`
 * chooses whether the ratio is value/target (< 1 meets) or target/value. */
void bench_row(const char *label, double value, const char *unit, double target,
               int lower_is_better);

/* The same row for a measurement without a target: the note stands in the target and
 * ratio columns. */
void bench_row_info(const char *label, double value, const char *unit, const char *note);

/* 1 for a build with optimisation (NDEBUG set by CMake's Release/RelWithDebInfo). */
int bench_optimised_build(void);

/* A representative manoeuvring state near the trim of p at `speed`: the trim state (falls
 * back to straight level flight if the trim fails) plus small sway, heave and rates so no
 * term sits on a zero special case. `in` receives the trim inputs. Returns 1 if the trim
 * converged, 0 if the fallback was used. */
int bench_trim_like_state(const vehicle_params *p, double speed, double x[VEH_NSTATE],
                          vehicle_inputs *in);

#endif
