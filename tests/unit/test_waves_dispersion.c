/* Dispersion relation w^2 = g k tanh(k h): residual everywhere, deep- and shallow-water
 * limits (with the next term of the shallow-water expansion), and the built sea's k_i. */
#include <math.h>
#include "testutil.h"
#include "model/waves.h"

static const double G = 9.81;

static void test_residual(void)
{
    const double hs[] = {1e-3, 0.05, 0.5, 2.0, 10.0, 50.0, 300.0, 4000.0, 1e5};
    double worst = 0.0;
    for (size_t a = 0; a < sizeof hs / sizeof hs[0]; a++) {
        for (double w = 1e-3; w < 60.0; w *= 1.137) {
            const double h = hs[a];
            const double k = sea_wavenumber(w, h, G);
            CHECK(k > 0.0 && isfinite(k), "k(%g, %g) = %g", w, h, k);
            const double res = fabs(w * w - G * k * tanh(k * h)) / (w * w);
            if (res > worst) worst = res;
            CHECK(res < 1e-12, "residual %.3g at w=%g h=%g (kh=%g)", res, w, h, k * h);
        }
    }
    printf("dispersion: worst relative residual %.3g\n", worst);
}

static void test_deep_limit(void)
{
    /* kh >> 1: k = w^2/g (tanh(kh) = 1 to double precision beyond kh ~ 19) */
    const double ws[] = {0.5, 1.0, 2.0, 5.0};
    for (int i = 0; i < 4; i++) {
        const double w = ws[i], k0 = w * w / G;
        CHECK_REL(sea_wavenumber(w, 2000.0 / k0 * 0.05, G), k0, 1e-15, "deep kh = 100");
        CHECK_REL(sea_wavenumber(w, 0.0, G), k0, 1e-15, "h = 0 means deep");
        CHECK_REL(sea_wavenumber(w, -3.0, G), k0, 1e-15, "h < 0 means deep");
        CHECK_REL(sea_wavenumber(w, INFINITY, G), k0, 1e-15, "h = inf means deep");
        /* kh = 5: tanh = 1 - 9.1e-5, k slightly above the deep value */
        const double h = 5.0 / k0;
        const double k = sea_wavenumber(w, h, G);
        CHECK(k > k0, "finite depth makes waves shorter");
        CHECK_REL(k, k0 / tanh(k * h), 1e-14, "fixed point k = k0 / tanh(kh)");
        CHECK_REL(k, k0, 2e-4, "kh = 5 is nearly deep");
    }
}

static void test_shallow_limit(void)
{
    /* kh << 1: w = k sqrt(g h) (1 - (kh)^2/6 + 19 (kh)^4/360 ...) */
    const double h = 0.2;
    const double ws[] = {1e-4, 3e-4, 1e-3, 3e-3};
    for (int i = 0; i < 4; i++) {
        const double w = ws[i];
        const double k = sea_wavenumber(w, h, G);
        const double kh = k * h;
        CHECK(kh < 3e-3, "shallow: kh = %g", kh);
        const double c = w / (k * sqrt(G * h));
        CHECK_NEAR(c, 1.0, 2e-6, "w = k sqrt(g h)");
        CHECK_NEAR(c, 1.0 - kh * kh / 6.0, 1e-12, "with the (kh)^2/6 correction");
    }
    /* intermediate: kh = 1 has tanh(1) = 0.76159..., an exact construction */
    const double k1 = 0.3, h1 = 1.0 / k1, w1 = sqrt(G * k1 * tanh(1.0));
    CHECK_REL(sea_wavenumber(w1, h1, G), k1, 1e-14, "kh = 1 round trip");
}

static void test_degenerate(void)
{
    CHECK(sea_wavenumber(0.0, 10.0, G) == 0.0, "w = 0");
    CHECK(sea_wavenumber(-1.0, 10.0, G) == 0.0, "w < 0");
    /* monotone in w for a fixed depth */
    double prev = 0.0;
    for (double w = 0.01; w < 20.0; w += 0.01) {
        double k = sea_wavenumber(w, 7.0, G);
        CHECK(k > prev, "k increases with w (w = %g)", w);
        prev = k;
    }
}

static void test_built_sea(void)
{
    sea_spec sp;
    sea_spec_init(&sp);
    sp.Hs = 1.0;
    sp.Tp = 9.0;
    sp.water_depth = 8.0;
    sp.ncomponents = 64;
    sp.g = G;
    veh_sea s;
    char err[128];
    CHECK(sea_build(&s, &sp, err, sizeof err) == 0, "%s", err);
    CHECK(!s.deep && s.h == 8.0, "finite depth kept");
    for (int i = 0; i < s.n; i++) {
        const double w = s.omega[i], k = s.k[i];
        CHECK(fabs(w * w - G * k * tanh(k * 8.0)) < 1e-12 * w * w, "component %d", i);
        CHECK(i == 0 || s.omega[i] > s.omega[i - 1], "ascending frequency");
        CHECK_REL(s.e2h[i], exp(-2.0 * k * 8.0), 1e-14, "e^-2kh");
        CHECK_REL(s.fd[i], 1.0 / (1.0 - exp(-2.0 * k * 8.0)), 1e-12, "1/(1-e^-2kh)");
    }
}

int main(void)
{
    test_residual();
    test_deep_limit();
    test_shallow_limit();
    test_degenerate();
    test_built_sea();
    return tu_finish("test_waves_dispersion");
}
