/* Helpers of the benchmark programs (see bench_common.h). */
#include "bench_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "model/trim.h"

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void bench_row(const char *label, double value, const char *unit, double target,
               int lower_is_better)
{
    const double ratio = lower_is_better ? value / target : target / value;
    printf("  %-44s %12.4g %-9s %10.4g %9.3f  %s\n", label, value, unit, target, ratio,
           ratio <= 1.0 ? "meets" : "MISSES");
}

void bench_row_info(const char *label, double value, const char *unit, const char *note)
{
    printf("  %-44s %12.4g %-9s %10s %9s  %s\n", label, value, unit, "-", "-", note);
}

int bench_optimised_build(void)
{
#ifdef NDEBUG
    return 1;
#else
    return 0;
#endif
}

int bench_trim_like_state(const vehicle_params *p, double speed, double x[VEH_NSTATE],
                          vehicle_inputs *in)
{
    memset(in, 0, sizeof *in);
    veh_trim tr;
    char err[256];
    int ok = vehicle_trim(p, speed, in, &tr, err, sizeof err) == 0;
    if (ok) {
        memcpy(x, tr.x, sizeof tr.x);
        in->n = tr.n;
        for (int ch = 0; ch < FIN_NCHAN; ch++)
            in->delta_cmd[ch] = tr.delta[ch];
    } else {
        const double pos[3] = {0.0, 0.0, 10.0}, nu[6] = {speed, 0, 0, 0, 0, 0};
        vehicle_state_from_euler(x, pos, 0.0, 0.0, 0.0, nu);
        in->n = p->has_propeller && p->prop.n_max > 0.0 ? 0.8 * p->prop.n_max : 20.0;
    }
    x[S_Z] = 10.0; /* well below any surface effect */
    x[S_V] += 0.05;
    x[S_W] += 0.02;
    x[S_P] += 0.01;
    x[S_Q] += 0.02;
    x[S_R] += 0.05;
    return ok;
}
