/* A long realisation reproduces its spectrum: Hs = 4 sqrt(m0) from the sample variance, the
 * peak of a Welch periodogram (own FFT) at Tp, band energies against an independent
 * JONSWAP written here; the spectrum formula and its normalisation; the directional
 * spreading moments against the cos-2s closed forms. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "model/waves.h"

#define PI 3.14159265358979323846
static const double G = 9.81;

static veh_sea S;
/* a 3 h record resolves a band of width dw only to ~1/sqrt(T dw / 2 pi): 5-7 % here */
#define BAND_TOL 0.15

/* ---- independent reference spectrum (DNV-RP-C205 form), normalised here by Simpson ---- */
static double ref_shape(double w, double Hs, double Tp, double gamma)
{
    const double wp = 2 * PI / Tp;
    if (w <= 0) return 0;
    const double spm = 5.0 / 16.0 * Hs * Hs * pow(wp, 4) * pow(w, -5) * exp(-1.25 * pow(w / wp, -4));
    const double sig = w <= wp ? 0.07 : 0.09;
    return spm * pow(gamma, exp(-(w - wp) * (w - wp) / (2 * sig * sig * wp * wp)));
}

static double simpson(double (*f)(double, double, double, double), double a, double b, int n,
                      double Hs, double Tp, double gamma)
{
    double h = (b - a) / n, s = f(a, Hs, Tp, gamma) + f(b, Hs, Tp, gamma);
    for (int i = 1; i < n; i++) s += (i % 2 ? 4 : 2) * f(a + i * h, Hs, Tp, gamma);
    return s * h / 3;
}

static double ref_m1_integrand(double w, double Hs, double Tp, double gamma)
{
    return w * ref_shape(w, Hs, Tp, gamma);
}

/* m0 of the unnormalised shape over (0, inf): numeric on [0.05, 40] wp plus the w^-5 tail */
static double ref_m0_shape(double Hs, double Tp, double gamma)
{
    const double wp = 2 * PI / Tp, b = 40 * wp;
    double m = simpson(ref_shape, 0.05 * wp, b, 400000, Hs, Tp, gamma);
    return m + 5.0 / 64.0 * Hs * Hs * pow(wp / b, 4); /* int_b^inf 5/16 Hs^2 wp^4 w^-5 */
}

/* ---- radix-2 FFT (in place, n a power of two) ---- */
static void fft(double *re, double *im, int n)
{
    for (int i = 1, j = 0; i < n; i++) {
        int bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) {
            double t = re[i]; re[i] = re[j]; re[j] = t;
            t = im[i]; im[i] = im[j]; im[j] = t;
        }
    }
    for (int len = 2; len <= n; len <<= 1) {
        const double ang = -2 * PI / len;
        for (int i = 0; i < n; i += len)
            for (int k = 0; k < len / 2; k++) {
                const double c = cos(ang * k), s = sin(ang * k);
                double *ur = re + i + k, *ui = im + i + k, *vr = re + i + k + len / 2,
                       *vi = im + i + k + len / 2;
                const double tr = *vr * c - *vi * s, ti = *vr * s + *vi * c;
                *vr = *ur - tr; *vi = *ui - ti;
                *ur += tr; *ui += ti;
            }
    }
}

#define NSAMP 43200 /* 3 h at 0.25 s */
#define SEG 2048
static double series[NSAMP];
static double psd[SEG / 2 + 1];

/* Welch estimate, Hann window, 50 % overlap; one-sided PSD in m^2 s (per rad/s) */
static int welch(const double *x, int n, double dt)
{
    static double re[SEG], im[SEG];
    double wsum2 = 0;
    for (int i = 0; i < SEG; i++) {
        double w = 0.5 - 0.5 * cos(2 * PI * i / SEG);
        wsum2 += w * w;
    }
    memset(psd, 0, sizeof psd);
    int nseg = 0;
    for (int s0 = 0; s0 + SEG <= n; s0 += SEG / 2, nseg++) {
        for (int i = 0; i < SEG; i++) {
            re[i] = x[s0 + i] * (0.5 - 0.5 * cos(2 * PI * i / SEG));
            im[i] = 0;
        }
        fft(re, im, SEG);
        for (int k = 0; k <= SEG / 2; k++) {
            double p = (re[k] * re[k] + im[k] * im[k]) * dt / wsum2 / (2 * PI);
            psd[k] += (k == 0 || k == SEG / 2) ? p : 2 * p;
        }
    }
    for (int k = 0; k <= SEG / 2; k++) psd[k] /= nseg;
    return nseg;
}

static double DIR = 0.0; /* mean direction used by build() */

static void build(int kind, double Hs, double Tp, double gamma, double spread, int n, uint64_t seed)
{
    sea_spec sp;
    sea_spec_init(&sp);
    sp.kind = kind; sp.Hs = Hs; sp.Tp = Tp; sp.gamma = gamma; sp.spreading = spread;
    sp.ncomponents = n; sp.seed = seed; sp.g = G; sp.direction = DIR;
    char err[160];
    CHECK(sea_build(&S, &sp, err, sizeof err) == 0, "sea_build: %s", err);
}

/* (1) the realisation: Hs, peak, band energies */
static void check_realisation(int kind, double Hs, double Tp, double gamma, uint64_t seed,
                              double x, double y, int verbose)
{
    build(kind, Hs, Tp, gamma, 0.0, 200, seed);
    const double dt = 0.25;
    double mean = 0;
    for (int i = 0; i < NSAMP; i++) mean += (series[i] = sea_elevation(&S, x, y, dt * i));
    mean /= NSAMP;
    double var = 0;
    for (int i = 0; i < NSAMP; i++) var += (series[i] - mean) * (series[i] - mean);
    var /= NSAMP - 1;
    const double hs = 4 * sqrt(var);
    const double hs_err = hs / Hs - 1;
    CHECK(fabs(hs_err) < 0.03, "Hs from the sample variance %.4f vs %.4f", hs, Hs);

    welch(series, NSAMP, dt);
    const double dw = 2 * PI / (SEG * dt); /* resolution of the periodogram */
    /* peak of the periodogram smoothed over 5 bins (0.06 rad/s, inside the JONSWAP peak) */
    int kmax = 2;
    double best = -1;
    for (int k = 2; k < SEG / 2 - 2; k++) {
        double s = (psd[k - 2] + psd[k - 1] + psd[k] + psd[k + 1] + psd[k + 2]) / 5;
        if (s > best) { best = s; kmax = k; }
    }
    const double wp = 2 * PI / Tp, w_peak = kmax * dw;
    const double tp_est = 2 * PI / w_peak;
    /* a PM peak is too flat for a 3 h record to locate it within a few bins (S drops 5 %
       at +-8 % of wp): there the mean period below is the check */
    if (kind == SEA_JONSWAP)
        CHECK(fabs(w_peak - wp) <= 2.0 * dw, "periodogram peak %.4f rad/s vs wp %.4f (dw %.4f)",
          w_peak, wp, dw);

    /* band energies against the independent reference: int S dw over bands around the peak */
    const double m0_ref = ref_m0_shape(Hs, Tp, kind == SEA_PM ? 1.0 : gamma);
    const double nrm = Hs * Hs / 16 / m0_ref;
    const double edges[] = {0.6, 0.85, 1.0, 1.15, 1.4, 1.8, 2.5};
    double worst_band = 0;
    for (int b = 0; b < 6; b++) {
        const double w0 = edges[b] * wp, w1 = edges[b + 1] * wp;
        const double ref = nrm * simpson(ref_shape, w0, w1, 2000, Hs, Tp, kind == SEA_PM ? 1.0 : gamma);
        double est = 0;
        for (int k = 0; k <= SEG / 2; k++) {
            const double w = k * dw;
            if (w >= w0 && w < w1) est += psd[k] * dw;
        }
        const double e = est / ref - 1;
        if (fabs(e) > fabs(worst_band)) worst_band = e;
        CHECK(fabs(e) < BAND_TOL, "band [%.2f, %.2f] wp: %.5f vs %.5f m^2", edges[b], edges[b + 1], est, ref);
    }
    /* mean period Tm01 = 2 pi m0/m1 (robust where the peak is flat, e.g. PM), against the
       reference over the discretised range [0.5, 5] wp */
    double e0 = 0, e1 = 0;
    for (int k = 1; k <= SEG / 2; k++) {
        e0 += psd[k] * dw;
        e1 += k * dw * psd[k] * dw;
    }
    const double gref = kind == SEA_PM ? 1.0 : gamma;
    const double r0 = simpson(ref_shape, 0.5 * wp, 5 * wp, 20000, Hs, Tp, gref);
    const double r1 = simpson(ref_m1_integrand, 0.5 * wp, 5 * wp, 20000, Hs, Tp, gref);
    const double tm_err = (e0 / e1) / (r0 / r1) - 1;
    CHECK(fabs(tm_err) < 0.02, "Tm01 %.4f s vs %.4f s", 2 * PI * e0 / e1, 2 * PI * r0 / r1);
    if (verbose)
        printf("%s Hs=%.2f Tp=%.1f seed %llu: Hs %.4f (err %+.2f %%), realised-discretisation Hs "
               "%.4f; peak %.4f rad/s = Tp %.3f s (err %+.2f %%, dw = %.4f rad/s = %.1f %% of wp);"
               " worst band energy err %+.1f %%; Tm01 err %+.2f %%\n",
               kind == SEA_PM ? "PM" : "JONSWAP", Hs, Tp, (unsigned long long)seed, hs,
               100 * hs_err, S.hs_realised, w_peak, tp_est, 100 * (tp_est / Tp - 1), dw,
               100 * dw / wp, 100 * worst_band, 100 * tm_err);
}

/* the spectrum formula: normalisation, peak, shape against the reference */
static void test_spectrum_formula(void)
{
    const double gammas[] = {1.0, 2.0, 3.3, 7.0};
    for (int i = 0; i < 4; i++) {
        const double gm = gammas[i], Hs = 2.0, Tp = 9.0, wp = 2 * PI / Tp;
        build(SEA_JONSWAP, Hs, Tp, gm, 0, 100, 1);
        const double nrm = Hs * Hs / 16 / ref_m0_shape(Hs, Tp, gm);
        CHECK_REL(S.norm, nrm, 1e-6, "normalisation vs independent integral");
        CHECK_REL(S.norm, 1 - 0.287 * log(gm), 0.02, "normalisation ~ 1 - 0.287 ln gamma");
        for (double w = 0.3 * wp; w < 6 * wp; w *= 1.05)
            CHECK_REL(sea_spectrum(&S, w), nrm * ref_shape(w, Hs, Tp, gm), 1e-6, "S(w)");
        /* peak at wp: S(wp) > S(wp(1 +- 0.01)) */
        CHECK(sea_spectrum(&S, wp) > sea_spectrum(&S, 0.99 * wp) &&
              sea_spectrum(&S, wp) > sea_spectrum(&S, 1.01 * wp), "peak at wp");
        /* the equal-energy amplitudes carry the range's m0: hs_realised */
        const double m0_range = simpson(ref_shape, 0.5 * wp, 5 * wp, 20000, Hs, Tp, gm) * nrm;
        CHECK_REL(S.hs_realised, 4 * sqrt(m0_range), 1e-4, "hs_realised = 4 sqrt(m0 of range)");
        CHECK(S.hs_realised < Hs && S.hs_realised > 0.995 * Hs, "range keeps > 99 %% of Hs");
    }
    /* PM: m0 = Hs^2/16 in closed form (norm 1), S(wp) = 5/16 Hs^2/wp e^-5/4 */
    build(SEA_PM, 3.0, 11.0, 3.3, 0, 100, 1);
    const double wp = 2 * PI / 11.0;
    CHECK(S.norm == 1.0, "PM needs no normalisation");
    CHECK_REL(sea_spectrum(&S, wp), 5.0 / 16.0 * 9.0 / wp * exp(-1.25), 1e-14, "S_PM(wp)");
    CHECK_REL(ref_m0_shape(3.0, 11.0, 1.0), 9.0 / 16.0, 1e-8, "reference integrator: PM m0");
}

/* equal-energy discretisation: one component per 1/N of the cumulative spectrum */
static void test_equal_energy(void)
{
    const double Hs = 1.0, Tp = 6.0, gm = 3.3, wp = 2 * PI / Tp;
    const int n = 50;
    build(SEA_JONSWAP, Hs, Tp, gm, 0, n, 5);
    const double nrm = Hs * Hs / 16 / ref_m0_shape(Hs, Tp, gm);
    const double m0 = nrm * simpson(ref_shape, 0.5 * wp, 5 * wp, 20000, Hs, Tp, gm);
    for (int i = 0; i < n; i++) {
        CHECK_REL(S.A[i], sqrt(2 * m0 / n), 1e-4, "equal amplitudes");
        /* F(w_i) / m0 lies in [i/n, (i+1)/n] */
        const double F = nrm * simpson(ref_shape, 0.5 * wp, S.omega[i], 4000, Hs, Tp, gm) / m0;
        CHECK(F > (double)i / n - 1e-5 && F < (double)(i + 1) / n + 1e-5,
              "component %d in its energy bin (F = %.5f)", i, F);
    }
}

/* cos-2s spreading: E[cos(b-b0)] = s/(s+1), E[cos 2(b-b0)] = s(s-1)/((s+1)(s+2)) */
static void test_spreading(void)
{
    const double ss[] = {1.0, 4.0, 15.0, 80.0};
    for (int j = 0; j < 4; j++) {
        const double s = ss[j], b0 = 0.9;
        DIR = b0;
        build(SEA_JONSWAP, 1.0, 7.0, 3.3, s, 256, 77);
        double c1 = 0, c2 = 0, s1 = 0;
        for (int i = 0; i < S.n; i++) {
            c1 += cos(S.beta[i] - b0);
            s1 += sin(S.beta[i] - b0);
            c2 += cos(2 * (S.beta[i] - b0));
        }
        c1 /= S.n; c2 /= S.n; s1 /= S.n;
        CHECK(fabs(c1 - s / (s + 1)) < 0.01, "E cos %g, s = %g", c1, s);
        CHECK(fabs(c2 - s * (s - 1) / ((s + 1) * (s + 2))) < 0.01, "E cos 2 %g, s = %g", c2, s);
        CHECK(fabs(s1) < 0.01, "symmetric about b0: E sin %g, s = %g", s1, s);
        printf("spreading s=%g: E cos %.4f (exact %.4f), E cos2 %.4f (exact %.4f)\n", s, c1,
               s / (s + 1), c2, s * (s - 1) / ((s + 1) * (s + 2)));
    }
    /* switching spreading on keeps frequencies and phases (documented draw order) */
    static veh_sea L;
    build(SEA_JONSWAP, 1.0, 7.0, 3.3, 0.0, 256, 77);
    L = S;
    build(SEA_JONSWAP, 1.0, 7.0, 3.3, 10.0, 256, 77);
    CHECK(memcmp(L.omega, S.omega, sizeof L.omega) == 0 && memcmp(L.eps, S.eps, sizeof L.eps) == 0,
          "spreading changes directions only");
    for (int i = 0; i < L.n; i++) CHECK(L.beta[i] == 0.9, "long-crested: all along b0");
    DIR = 0.0;
}

int main(void)
{
    test_spectrum_formula();
    test_equal_energy();
    test_spreading();
    check_realisation(SEA_JONSWAP, 1.0, 6.0, 3.3, 2024, 0.0, 0.0, 1);
    check_realisation(SEA_PM, 2.0, 9.0, 1.0, 99, 150.0, -40.0, 1);
    return tu_finish("test_waves_spectrum");
}
