/* libm_ulps: how far the C library's math functions of two platforms differ, in units in the
 * last place, over the functions the model calls and arguments of the ranges it uses.
 *
 *   libm_ulps write FILE     results of this platform's libm, raw doubles
 *   libm_ulps compare FILE   per function: arguments whose results differ, largest ULP gap
 *
 * The arguments come from a fixed linear congruential sequence, so both platforms evaluate
 * the same ones. Exit 0 unless a file cannot be read or written. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "port.h"

enum { N = 20000 };

typedef struct {
    const char *name;
    double lo, hi; /* argument range (both arguments of two-argument functions) */
    int nargs;
} fn_desc;

static const fn_desc fns[] = {
    {"sin", -40, 40, 1},   {"cos", -40, 40, 1},   {"tan", -1.5, 1.5, 1},
    {"exp", -30, 30, 1},   {"expm1", -2, 2, 1},   {"tanh", -5, 5, 1},
    {"sinh", -10, 10, 1},  {"cosh", -10, 10, 1},  {"sqrt", 0, 1e4, 1},
    {"atan2", -10, 10, 2}, {"hypot", -10, 10, 2}, {"pow", 0.01, 4, 2},
};
enum { NFN = sizeof fns / sizeof fns[0] };

static double eval(int f, double a, double b)
{
    switch (f) {
    case 0: return sin(a);
    case 1: return cos(a);
    case 2: return tan(a);
    case 3: return exp(a);
    case 4: return expm1(a);
    case 5: return tanh(a);
    case 6: return sinh(a);
    case 7: return cosh(a);
    case 8: return sqrt(a);
    case 9: return atan2(a, b);
    case 10: return hypot(a, b);
    default: return pow(a, b);
    }
}

/* Uniform in [lo, hi) from the sequence state. */
static double next(uint64_t *s, double lo, double hi)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

/* Distance in ULPs between two finite doubles of the same sign (else a large number). */
static uint64_t ulps(double x, double y)
{
    int64_t a, b;
    memcpy(&a, &x, sizeof a);
    memcpy(&b, &y, sizeof b);
    if ((a < 0) != (b < 0))
        return x == y ? 0 : UINT64_MAX;
    return a > b ? (uint64_t)(a - b) : (uint64_t)(b - a);
}

int main(int argc, char **argv)
{
    if (port_utf8_args(&argc, &argv) != 0 || argc != 3 ||
        (strcmp(argv[1], "write") != 0 && strcmp(argv[1], "compare") != 0)) {
        fprintf(stderr, "usage: libm_ulps write|compare FILE\n");
        return 2;
    }
    int writing = strcmp(argv[1], "write") == 0;
    FILE *f = port_fopen(argv[2], writing ? "wb" : "rb");
    if (!f) {
        fprintf(stderr, "libm_ulps: cannot open %s\n", argv[2]);
        return 1;
    }
    uint64_t s = 12345;
    int rc = 0;
    for (int k = 0; k < NFN && rc == 0; k++) {
        uint64_t worst = 0;
        long differ = 0;
        for (int i = 0; i < N; i++) {
            double a = next(&s, fns[k].lo, fns[k].hi);
            double b = fns[k].nargs == 2 ? next(&s, fns[k].lo, fns[k].hi) : 0.0;
            double y = eval(k, a, b), other;
            if (writing) {
                if (fwrite(&y, sizeof y, 1, f) != 1)
                    rc = 1;
                continue;
            }
            if (fread(&other, sizeof other, 1, f) != 1) {
                rc = 1;
                break;
            }
            uint64_t u = ulps(y, other);
            differ += u != 0;
            if (u > worst)
                worst = u;
        }
        if (!writing && rc == 0)
            printf("%-6s %5ld of %d arguments differ, largest %llu ulp\n", fns[k].name, differ, N,
                   (unsigned long long)worst);
    }
    if (fclose(f) != 0)
        rc = 1;
    if (rc)
        fprintf(stderr, "libm_ulps: cannot %s %s\n", writing ? "write" : "read", argv[2]);
    return rc;
}
