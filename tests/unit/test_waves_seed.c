/* Reproducibility: the generators against published reference outputs (so the same seed
 * gives the same sea on every machine), same seed -> bit-identical series, different
 * seed -> a different sea with the same statistics. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/waves.h"

static veh_sea A, B;

/* splitmix64 from state 0: the first outputs published with Vigna's splitmix64.c */
static void test_splitmix(void)
{
    const uint64_t ref[4] = {UINT64_C(0xE220A8397B1DCDAF), UINT64_C(0x6E789E6AA1B965F4),
                             UINT64_C(0x06C45D188009454F), UINT64_C(0xF88BB8A8724C81EC)};
    uint64_t st = 0;
    for (int i = 0; i < 4; i++) {
        uint64_t v = sea_splitmix64(&st);
        CHECK(v == ref[i], "splitmix64 output %d: %016llx", i, (unsigned long long)v);
    }
    sea_rng r;
    sea_rng_seed(&r, 0);
    for (int i = 0; i < 4; i++) CHECK(r.s[i] == ref[i], "xoshiro state from splitmix64(0)");
}

/* xoshiro256** from state {0, 0, 0, 1}: reference outputs of the authors' C code as
 * tabulated by DSCF-1224/xoshiro-fortran (test/xoshiro256star2) */
static void test_xoshiro(void)
{
    const uint64_t ref[10] = {
        UINT64_C(0x0000000000000000), UINT64_C(0x0000000000000000), UINT64_C(0x0000000000001680),
        UINT64_C(0x02D0000000001680), UINT64_C(0x02D0005A2D001680), UINT64_C(0x0000005A2D0B4120),
        UINT64_C(0x68B45A5A2D0B57A0), UINT64_C(0x68B48716AD000120), UINT64_C(0x1CB48716B2A00288),
        UINT64_C(0x11B10070BDEB59BC)};
    sea_rng r = {{0, 0, 0, 1}};
    for (int i = 0; i < 10; i++) {
        uint64_t v = sea_rng_next(&r);
        CHECK(v == ref[i], "xoshiro256** output %d: %016llx", i, (unsigned long long)v);
    }
    /* uniform doubles: in [0, 1), mean 1/2, variance 1/12 */
    sea_rng_seed(&r, 123);
    double m = 0, m2 = 0;
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        double u = sea_rng_uniform(&r);
        CHECK(u >= 0.0 && u < 1.0, "range");
        m += u;
        m2 += u * u;
    }
    m /= n;
    m2 = m2 / n - m * m;
    CHECK_NEAR(m, 0.5, 0.003, "uniform mean");
    CHECK_NEAR(m2, 1.0 / 12.0, 0.001, "uniform variance");
}

static void build(veh_sea *s, uint64_t seed, double spread)
{
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = SEA_JONSWAP;
    sp.Hs = 1.0;
    sp.Tp = 6.0;
    sp.gamma = 3.3;
    sp.spreading = spread;
    sp.direction = 0.4;
    sp.ncomponents = 200;
    sp.seed = seed;
    sp.water_depth = 40.0;
    char err[160];
    CHECK(sea_build(s, &sp, err, sizeof err) == 0, "sea_build: %s", err);
}

#define NS 4000
static double sa[NS], sb[NS], va[NS][3], vb[NS][3];

static void series(const veh_sea *s, double (*z)[3], double *e)
{
    for (int i = 0; i < NS; i++) {
        double acc[3];
        e[i] = sea_elevation(s, 12.0, -7.0, 0.25 * i);
        sea_kinematics(s, 12.0, -7.0, 1.5, 0.25 * i, z[i], acc);
    }
}

static void test_same_and_different(void)
{
    const double spreads[2] = {0.0, 8.0};
    for (int k = 0; k < 2; k++) {
        build(&A, 987654321, spreads[k]);
        build(&B, 987654321, spreads[k]);
        CHECK(memcmp(&A, &B, sizeof A) == 0, "same seed: identical sea (struct bytes)");
        series(&A, va, sa);
        series(&B, vb, sb);
        CHECK(memcmp(sa, sb, sizeof sa) == 0 && memcmp(va, vb, sizeof va) == 0,
              "same seed: bit-identical series");

        const uint64_t others[3] = {987654322, 0, UINT64_C(0xFFFFFFFFFFFFFFFF)};
        for (int o = 0; o < 3; o++) {
            build(&B, others[o], spreads[k]);
            int same_phase = 0;
            for (int i = 0; i < A.n; i++) same_phase += (A.eps[i] == B.eps[i]);
            CHECK(same_phase == 0, "different seed: all phases differ (%d equal)", same_phase);
            int same_w = 0;
            for (int i = 0; i < A.n; i++) same_w += (A.omega[i] == B.omega[i]);
            CHECK(same_w == 0, "different seed: jittered frequencies differ (%d equal)", same_w);
            if (spreads[k] > 0.0) {
                int same_b = 0;
                for (int i = 0; i < A.n; i++) same_b += (A.beta[i] == B.beta[i]);
                CHECK(same_b == 0, "different seed: directions differ (%d equal)", same_b);
            }
            series(&B, vb, sb);
            /* different realisation of the same sea state: similar variance, low correlation */
            double vara = 0, varb = 0, cov = 0;
            for (int i = 0; i < NS; i++) {
                vara += sa[i] * sa[i];
                varb += sb[i] * sb[i];
                cov += sa[i] * sb[i];
            }
            const double corr = cov / sqrt(vara * varb);
            CHECK(fabs(corr) < 0.15, "different seeds are uncorrelated: %g", corr);
            CHECK(fabs(sqrt(varb / vara) - 1.0) < 0.2, "same sea state: rms ratio %g",
                  sqrt(varb / vara));
            double maxd = 0;
            for (int i = 0; i < NS; i++) maxd = fmax(maxd, fabs(sa[i] - sb[i]));
            CHECK(maxd > 0.5, "different series (max diff %g m)", maxd);
        }
    }
}

int main(void)
{
    test_splitmix();
    test_xoshiro();
    test_same_and_different();
    return tu_finish("test_waves_seed");
}
