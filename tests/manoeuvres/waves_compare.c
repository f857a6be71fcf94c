/* waves_compare: checks of the surface-wave manoeuvres (scenarios/remus_waves_*.scn) against
 * linear (Airy) deep-water wave theory written out here, independent of src/model/waves.c.
 *
 *   waves_compare sea CALM.csv WAVES.scn WAVES.csv [--from T] [--radius R] [--out FIG.tsv]
 *     The calm run holds its depth within 1 mm and its pitch within 0.01 deg. In the wave run:
 *     4 std(wave_elevation) is the scenario's Hs within 3 standard errors of a record of that
 *     length; the depth and pitch standard deviations are of the size linear theory gives
 *     (vertical particle excursion at the vehicle's depth, seen at the encounter frequency;
 *     wave-induced angle of attack = vertical orbital velocity / speed); the hull stays
 *     under the instantaneous surface (z + zeta > R, default 0.1 m: REMUS 100's radius).
 *   waves_compare decay SHALLOW.scn SHALLOW.csv DEEP.csv [--from T] [--tol REL] [--out FIG.tsv]
 *     Regular wave (wave_spectrum=0) at two depths: the first-harmonic amplitudes of depth
 *     and pitch (regression on the elevation and its quadrature) scale by e^(-k dz),
 *     k = w^2/g, within REL (default 0.03).
 * Sea parameters come from the scenario's `vehicle wave_*=` lines (deep water, long-crested,
 * head to beam seas only). Statistics over t >= T (default 60 s). Exit 0 pass, 1 a check
 * failed, 2 usage or input error. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mf_csv.h"
#include "testcheck.h"

#define PI 3.14159265358979323846
#define DEG (180.0 / PI)
static const double G = 9.81; /* the vehicle sets' gravity */

typedef struct {
    int kind; /* 0 regular, 1 JONSWAP, 2 Pierson-Moskowitz */
    double Hs, Tp, gamma, dir;
    double norm; /* JONSWAP normalisation: int S = Hs^2/16 */
} sea;

static int usage(void)
{
    fputs("usage: waves_compare sea CALM.csv WAVES.scn WAVES.csv [--from T] [--radius R] "
          "[--out FIG.tsv]\n"
          "       waves_compare decay SHALLOW.scn SHALLOW.csv DEEP.csv [--from T] [--tol REL] "
          "[--out FIG.tsv]\n",
          stderr);
    return 2;
}

/* ---- the scenario's wave parameters --------------------------------------------------- */

/* Number with an optional "deg" suffix (converted to rad). */
static int value(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || errno)
        return -1;
    if (!strcmp(end, "deg"))
        *v /= DEG;
    else if (*end)
        return -1;
    return isfinite(*v) ? 0 : -1;
}

/* Reads `vehicle wave_X=V` and `vehicle water_depth=V` lines; needs spectrum, Hs, Tp and
 * direction (gamma for JONSWAP); refuses what the estimates here do not cover. */
static int read_sea(const char *path, sea *s)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "waves_compare: cannot open %s: %s\n", path, strerror(errno));
        return -1;
    }
    double kind = NAN, depth = 0.0, spread = 0.0;
    s->Hs = s->Tp = s->gamma = s->dir = NAN;
    char line[512];
    int rc = 0;
    while (fgets(line, sizeof line, f)) {
        char name[64], val[64];
        if (sscanf(line, " vehicle %63[^= ] = %63s", name, val) != 2)
            continue;
        double v;
        if (strncmp(name, "wave_", 5) && strcmp(name, "water_depth"))
            continue;
        if (value(val, &v) != 0) {
            if (strcmp(val, "true") && strcmp(val, "false"))
                fprintf(stderr, "waves_compare: %s: bad value %s=%s\n", path, name, val), rc = -1;
            continue;
        }
        if (!strcmp(name, "wave_spectrum")) kind = v;
        else if (!strcmp(name, "wave_Hs")) s->Hs = v;
        else if (!strcmp(name, "wave_Tp")) s->Tp = v;
        else if (!strcmp(name, "wave_gamma")) s->gamma = v;
        else if (!strcmp(name, "wave_direction")) s->dir = v;
        else if (!strcmp(name, "wave_spreading")) spread = v;
        else if (!strcmp(name, "water_depth")) depth = v;
    }
    fclose(f);
    s->kind = (int)kind;
    if (rc || isnan(kind) || isnan(s->Hs) || isnan(s->Tp) || isnan(s->dir) ||
        (s->kind == 1 && isnan(s->gamma)) || s->kind < 0 || s->kind > 2 || s->Tp <= 0.0) {
        fprintf(stderr, "waves_compare: %s must set wave_spectrum, wave_Hs, wave_Tp, "
                        "wave_direction (and wave_gamma for JONSWAP)\n", path);
        return -1;
    }
    if (depth != 0.0 || spread != 0.0) {
        fprintf(stderr, "waves_compare: %s: the estimates are for deep water (water_depth=0) "
                        "and long-crested seas (wave_spreading=0)\n", path);
        return -1;
    }
    if (s->kind == 2)
        s->gamma = 1.0;
    return 0;
}

/* ---- spectrum (DNV-RP-C205 form, rad/s) and its integrals ------------------------------ */

static double shape(const sea *s, double w)
{
    const double wp = 2.0 * PI / s->Tp;
    if (w <= 0.0)
        return 0.0;
    const double spm = 5.0 / 16.0 * s->Hs * s->Hs * pow(wp, 4) * pow(w, -5) *
                       exp(-1.25 * pow(wp / w, 4));
    if (s->kind == 2)
        return spm;
    const double sig = w <= wp ? 0.07 : 0.09;
    return spm * pow(s->gamma, exp(-(w - wp) * (w - wp) / (2.0 * sig * sig * wp * wp)));
}

static double spectrum(const sea *s, double w) { return s->norm * shape(s, w); }

/* Simpson over [a, b] of f(w) S(w), n even */
static double integrate(const sea *s, double (*f)(const sea *, double, const double *),
                        const double *par, double a, double b, int n)
{
    const double h = (b - a) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
        const double w = a + i * h, c = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += c * f(s, w, par);
    }
    return sum * h / 3.0;
}

static double f_shape(const sea *s, double w, const double *par)
{
    (void)par;
    return shape(s, w);
}

/* Normalises the JONSWAP shape so that m0 = Hs^2/16 (PM is normalised by construction). */
static void normalise(sea *s)
{
    s->norm = 1.0;
    if (s->kind != 1 || s->Hs == 0.0)
        return;
    const double wp = 2.0 * PI / s->Tp, b = 40.0 * wp;
    const double m0 = integrate(s, f_shape, NULL, 0.05 * wp, b, 400000) +
                      5.0 / 64.0 * s->Hs * s->Hs * pow(wp / b, 4); /* the w^-5 tail */
    s->norm = s->Hs * s->Hs / 16.0 / m0;
}

/* par: [0] depth z, [1] V_beta = ground velocity along the wave direction (<= 0: head to
 * beam seas), [2] which: 0 excursion seen at encounter, 1 vertical velocity, 2 sampling */
static double f_est(const sea *s, double w, const double *par)
{
    const double k = w * w / G, we = w - k * par[1], S = spectrum(s, w);
    const double decay = exp(-2.0 * k * par[0]);
    if (par[2] == 0.0)
        return S * (w / we) * (w / we) * decay;
    if (par[2] == 1.0)
        return S * w * w * decay;
    /* S_e(we)^2 dwe = S^2 / (dwe/dw) dw */
    return S * S / (1.0 - 2.0 * w * par[1] / G);
}

static double estimate(const sea *s, double z, double vbeta, int which)
{
    const double wp = 2.0 * PI / s->Tp, par[3] = {z, vbeta, which};
    return integrate(s, f_est, par, 0.2 * wp, 10.0 * wp, 20000);
}

/* ---- run statistics ---------------------------------------------------------------------- */

typedef struct {
    size_t i0, n;
    double *t, *x, *y, *z, *theta, *psi, *zeta;
} run;

static void run_free(run *r)
{
    free(r->t); free(r->x); free(r->y); free(r->z); free(r->theta); free(r->psi); free(r->zeta);
}

static int run_load(const char *path, double from, run *r)
{
    memset(r, 0, sizeof *r);
    mf_csv c;
    if (mf_csv_read(path, &c) != 0)
        return -1;
    r->t = mf_csv_need(&c, "time");
    r->x = mf_csv_need(&c, "x");
    r->y = mf_csv_need(&c, "y");
    r->z = mf_csv_need(&c, "z");
    r->theta = mf_csv_need(&c, "theta");
    r->psi = mf_csv_need(&c, "psi");
    r->zeta = mf_csv_need(&c, "wave_elevation");
    r->n = c.nrows;
    mf_csv_free(&c);
    if (!r->t || !r->x || !r->y || !r->z || !r->theta || !r->psi || !r->zeta) {
        fprintf(stderr, "waves_compare: %s lacks a column (needs time x y z theta psi "
                        "wave_elevation; the scenario's 'output wave_elevation')\n", path);
        run_free(r);
        return -1;
    }
    while (r->i0 < r->n && r->t[r->i0] < from)
        r->i0++;
    if (r->n - r->i0 < 100) {
        fprintf(stderr, "waves_compare: %s: fewer than 100 rows after t = %g s\n", path, from);
        run_free(r);
        return -1;
    }
    return 0;
}

static void mean_std(const run *r, const double *v, double *mean, double *sd)
{
    double s = 0.0, s2 = 0.0;
    for (size_t i = r->i0; i < r->n; i++)
        s += v[i];
    const double m = s / (double)(r->n - r->i0);
    for (size_t i = r->i0; i < r->n; i++)
        s2 += (v[i] - m) * (v[i] - m);
    *mean = m;
    *sd = sqrt(s2 / (double)(r->n - r->i0 - 1));
}

/* Mean ground velocity over the window, NED. */
static void ground_velocity(const run *r, double v[2])
{
    const double dt = r->t[r->n - 1] - r->t[r->i0];
    v[0] = (r->x[r->n - 1] - r->x[r->i0]) / dt;
    v[1] = (r->y[r->n - 1] - r->y[r->i0]) / dt;
}

/* ---- figures and checks ------------------------------------------------------------------ */

typedef struct {
    FILE *tsv;
    int checks;
} report;

static void fig(report *R, const char *name, double v, const char *unit, const char *desc)
{
    printf("%-24s %12.6g %-6s %s\n", name, v, unit, desc);
    if (R->tsv)
        fprintf(R->tsv, "%s\t%.6g\t%s\t%s\n", name, v, unit, desc);
}

static void check(report *R, int ok, const char *what, double v, double lo, double hi)
{
    R->checks++;
    if (!ok)
        tu_failures++;
    printf("check %-48s %12.6g in [%g, %g]: %s\n", what, v, lo, hi, ok ? "ok" : "FAILED");
}

static void check_range(report *R, const char *what, double v, double lo, double hi)
{
    check(R, v >= lo && v <= hi, what, v, lo, hi);
}

static int sea_cmd(const char *calm_csv, const char *scn, const char *waves_csv, double from,
                   double radius, report *R)
{
    sea s;
    if (read_sea(scn, &s) != 0)
        return 2;
    if (s.kind == 0) {
        fprintf(stderr, "waves_compare sea: %s is a regular wave; use an irregular sea\n", scn);
        return 2;
    }
    normalise(&s);
    run c, w;
    if (run_load(calm_csv, from, &c) != 0)
        return 2;
    if (run_load(waves_csv, from, &w) != 0) {
        run_free(&c);
        return 2;
    }
    double czm, czs, cthm, cths, zm, zs, thm, ths, em, es;
    mean_std(&c, c.z, &czm, &czs);
    mean_std(&c, c.theta, &cthm, &cths);
    mean_std(&w, w.z, &zm, &zs);
    mean_std(&w, w.theta, &thm, &ths);
    mean_std(&w, w.zeta, &em, &es);
    double cband = 0.0, czeta = 0.0, sub = INFINITY;
    for (size_t i = c.i0; i < c.n; i++) {
        cband = fmax(cband, fabs(c.z[i] - czm));
        czeta = fmax(czeta, fabs(c.zeta[i]));
    }
    for (size_t i = 0; i < w.n; i++)
        sub = fmin(sub, w.z[i] + w.zeta[i]);
    double vg[2];
    ground_velocity(&w, vg);
    const double U = hypot(vg[0], vg[1]);
    const double vbeta = vg[0] * cos(s.dir) + vg[1] * sin(s.dir);
    /* the encounter frequency must grow with w over the integration range (up to 10 wp):
       head to beam seas, a small drift along the waves allowed */
    if (1.0 - 2.0 * 10.0 * (2.0 * PI / s.Tp) * vbeta / G < 0.5) {
        fprintf(stderr, "waves_compare: following seas (V.e_beta = %g m/s): the encounter "
                        "mapping here covers head to beam seas only\n", vbeta);
        run_free(&c);
        run_free(&w);
        return 2;
    }
    const double T = w.t[w.n - 1] - w.t[w.i0], m0 = s.Hs * s.Hs / 16.0;
    /* a Gaussian record of length T: var(sample variance) = 2 pi/T int S_e^2 dw_e */
    const double se_hs = 0.5 * sqrt(2.0 * PI / T * estimate(&s, 0.0, vbeta, 2)) / m0;
    const double sig_h = sqrt(estimate(&s, zm, vbeta, 0));
    const double sig_w = sqrt(estimate(&s, zm, vbeta, 1));
    const double alpha = atan(sig_w / U);
    const double hs = 4.0 * es;

    printf("sea: %s Hs %g m, Tp %g s, gamma %g, travelling towards %g deg; vehicle %.3f m/s "
           "towards %.1f deg; window %g s\n", s.kind == 1 ? "JONSWAP" : "PM", s.Hs, s.Tp,
           s.gamma, s.dir * DEG, U, atan2(vg[1], vg[0]) * DEG, T);
    fig(R, "calm_z_mean", czm, "m", "calm: mean depth");
    fig(R, "calm_z_band", cband, "m", "calm: largest |z - mean|");
    fig(R, "calm_theta_std", cths * DEG, "deg", "calm: std of pitch");
    fig(R, "waves_Hs_measured", hs, "m", "4 std(wave_elevation) over the window");
    fig(R, "waves_Hs_stderr", se_hs * s.Hs, "m", "standard error of that estimate (Gaussian sea, record length)");
    fig(R, "waves_z_mean", zm, "m", "waves: mean depth");
    fig(R, "waves_z_std", zs, "m", "waves: std of depth");
    fig(R, "waves_theta_mean", thm * DEG, "deg", "waves: mean pitch");
    fig(R, "waves_theta_std", ths * DEG, "deg", "waves: std of pitch");
    fig(R, "waves_submergence_min", sub, "m", "waves: smallest depth of the origin below the instantaneous surface (z + zeta)");
    fig(R, "theory_excursion_std", sig_h, "m", "linear theory: std of the vertical water-particle excursion at the mean depth, at encounter frequency");
    fig(R, "theory_wave_w_std", sig_w, "m/s", "linear theory: std of the vertical orbital velocity at the mean depth");
    fig(R, "theory_alpha_std", alpha * DEG, "deg", "wave-induced angle of attack atan(std w / U)");
    fig(R, "ratio_z_std_excursion", zs / sig_h, "", "waves: std depth / std particle excursion");
    fig(R, "ratio_theta_std_alpha", ths / alpha, "", "waves: std pitch / wave angle of attack");

    check_range(R, "calm: depth held within 1 mm", cband, 0.0, 1e-3);
    check_range(R, "calm: pitch std below 0.01 deg", cths * DEG, 0.0, 0.01);
    check_range(R, "calm: wave_elevation exactly 0", czeta, 0.0, 0.0);
    check_range(R, "waves: 4 std(zeta) = Hs within 3 std errors", hs, s.Hs * (1.0 - 3.0 * se_hs),
                s.Hs * (1.0 + 3.0 * se_hs));
    /* The vehicle is 1/40 of the peak wave length: it is carried by the water (a free
       neutrally buoyant body follows it exactly) and the depth loop is far slower than the
       encounter period, so the depth motion is of the particle excursion's size; its own
       pitching in the wave's angle of attack adds to it. */
    check_range(R, "waves: std depth / particle excursion", zs / sig_h, 0.5, 4.0);
    check_range(R, "waves: std pitch / wave angle of attack", ths / alpha, 0.25, 2.0);
    check_range(R, "waves: hull stays under the surface", sub, radius, INFINITY);
    run_free(&c);
    run_free(&w);
    return 0;
}

/* First-harmonic amplitude of v at the elevation's frequency, relative to the elevation's
 * amplitude: least squares v = c0 + c1 zeta + c2 zeta'/we. rel_res: residual rms / amplitude. */
static double harmonic(const run *r, const double *v, double *rel_res, double *we_out,
                       double *amp_zeta)
{
    const size_t i0 = r->i0 + 1, i1 = r->n - 1; /* central differences need neighbours */
    double me = 0.0, mv = 0.0;
    for (size_t i = i0; i < i1; i++) {
        me += r->zeta[i];
        mv += v[i];
    }
    const double m = (double)(i1 - i0);
    me /= m;
    mv /= m;
    double see = 0.0, sdd = 0.0;
    for (size_t i = i0; i < i1; i++) {
        const double d = (r->zeta[i + 1] - r->zeta[i - 1]) / (r->t[i + 1] - r->t[i - 1]);
        see += (r->zeta[i] - me) * (r->zeta[i] - me);
        sdd += d * d;
    }
    const double we = sqrt(sdd / see);
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (size_t i = i0; i < i1; i++) {
        const double e = r->zeta[i] - me;
        const double q = (r->zeta[i + 1] - r->zeta[i - 1]) / (r->t[i + 1] - r->t[i - 1]) / we;
        a11 += e * e; a12 += e * q; a22 += q * q;
        b1 += e * (v[i] - mv); b2 += q * (v[i] - mv);
    }
    const double det = a11 * a22 - a12 * a12;
    const double c1 = (b1 * a22 - b2 * a12) / det, c2 = (a11 * b2 - a12 * b1) / det;
    double res = 0.0;
    for (size_t i = i0; i < i1; i++) {
        const double e = r->zeta[i] - me;
        const double q = (r->zeta[i + 1] - r->zeta[i - 1]) / (r->t[i + 1] - r->t[i - 1]) / we;
        const double d = v[i] - mv - c1 * e - c2 * q;
        res += d * d;
    }
    const double A = sqrt(2.0 * see / m); /* amplitude of a sinusoid of that variance */
    const double amp = hypot(c1, c2);
    *rel_res = sqrt(res / m) / (amp * A);
    *we_out = we;
    *amp_zeta = A;
    return amp;
}

static int decay_cmd(const char *scn, const char *shallow_csv, const char *deep_csv,
                     double from, double tol, report *R)
{
    sea s;
    if (read_sea(scn, &s) != 0)
        return 2;
    if (s.kind != 0) {
        fprintf(stderr, "waves_compare decay: %s must be a regular wave (wave_spectrum=0)\n", scn);
        return 2;
    }
    run a, b;
    if (run_load(shallow_csv, from, &a) != 0)
        return 2;
    if (run_load(deep_csv, from, &b) != 0) {
        run_free(&a);
        return 2;
    }
    double za, zsa, zb, zsb;
    mean_std(&a, a.z, &za, &zsa);
    mean_std(&b, b.z, &zb, &zsb);
    const double w = 2.0 * PI / s.Tp, k = w * w / G, expect = exp(-k * (zb - za));
    double vg[2];
    ground_velocity(&a, vg);
    const double we_theory = w - k * (vg[0] * cos(s.dir) + vg[1] * sin(s.dir));
    double ra_z, ra_t, rb_z, rb_t, wea, web, Aa, Ab;
    const double amp_za = harmonic(&a, a.z, &ra_z, &wea, &Aa);
    const double amp_ta = harmonic(&a, a.theta, &ra_t, &wea, &Aa);
    const double amp_zb = harmonic(&b, b.z, &rb_z, &web, &Ab);
    const double amp_tb = harmonic(&b, b.theta, &rb_t, &web, &Ab);
    printf("decay: regular wave H %g m, T %g s (k %.5f rad/m, lambda %.1f m), depths %.3f and "
           "%.3f m\n", s.Hs, s.Tp, k, 2.0 * PI / k, za, zb);
    fig(R, "zeta_amplitude_shallow", Aa, "m", "elevation amplitude at the vehicle (H/2 expected)");
    fig(R, "encounter_frequency", wea, "rad/s", "from the elevation signal");
    fig(R, "encounter_theory", we_theory, "rad/s", "w - k V.e_beta from the ground velocity");
    fig(R, "z_amp_shallow", amp_za * Aa, "m", "first-harmonic depth amplitude, shallow run");
    fig(R, "z_amp_deep", amp_zb * Ab, "m", "first-harmonic depth amplitude, deep run");
    fig(R, "theta_amp_shallow", amp_ta * Aa * DEG, "deg", "first-harmonic pitch amplitude, shallow run");
    fig(R, "theta_amp_deep", amp_tb * Ab * DEG, "deg", "first-harmonic pitch amplitude, deep run");
    fig(R, "decay_expected", expect, "", "e^(-k dz)");
    fig(R, "decay_z", amp_zb / amp_za, "", "depth amplitude ratio deep/shallow");
    fig(R, "decay_theta", amp_tb / amp_ta, "", "pitch amplitude ratio deep/shallow");
    check_range(R, "elevation amplitude = H/2 (1 %)", Aa / (0.5 * s.Hs), 0.99, 1.01);
    check_range(R, "encounter frequency = w - k V.e_beta (1 %)", wea / we_theory, 0.99, 1.01);
    const double worst_res = fmax(fmax(ra_z, ra_t), fmax(rb_z, rb_t));
    check_range(R, "response at the wave frequency (residual/amp)", worst_res, 0.0, 0.1);
    check_range(R, "depth amplitude decays as e^(-k dz)", amp_zb / amp_za / expect, 1.0 - tol,
                1.0 + tol);
    check_range(R, "pitch amplitude decays as e^(-k dz)", amp_tb / amp_ta / expect, 1.0 - tol,
                1.0 + tol);
    run_free(&a);
    run_free(&b);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 5)
        return usage();
    const char *cmd = argv[1], *tsv = NULL;
    double from = 60.0, tol = 0.03, radius = 0.1;
    for (int i = 5; i < argc; i++) {
        if (i + 1 >= argc)
            return usage();
        const char *o = argv[i], *v = argv[++i];
        double d;
        if (!strcmp(o, "--out")) tsv = v;
        else if (value(v, &d) != 0) return usage();
        else if (!strcmp(o, "--from")) from = d;
        else if (!strcmp(o, "--tol")) tol = d;
        else if (!strcmp(o, "--radius")) radius = d;
        else return usage();
    }
    report R = {NULL, 0};
    if (tsv && !(R.tsv = fopen(tsv, "w"))) {
        fprintf(stderr, "waves_compare: cannot write %s: %s\n", tsv, strerror(errno));
        return 2;
    }
    int rc;
    if (!strcmp(cmd, "sea"))
        rc = sea_cmd(argv[2], argv[3], argv[4], from, radius, &R);
    else if (!strcmp(cmd, "decay"))
        rc = decay_cmd(argv[2], argv[3], argv[4], from, tol, &R);
    else
        rc = usage();
    if (R.tsv && (ferror(R.tsv) | (fclose(R.tsv) != 0))) {
        fprintf(stderr, "waves_compare: error writing %s\n", tsv);
        return 2;
    }
    if (rc)
        return rc;
    printf("%d checks\n", R.checks);
    return tu_finish("waves_compare");
}
