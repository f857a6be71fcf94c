/* Surface waves through the FMU (issue 8):
 *  (1) calm-water identity: enable_waves false (with odd wave parameters), waves on with
 *      wave_Hs = 0 and the untouched defaults give bit-identical results; Hs = 1 differs;
 *  (2) a REMUS 100 holding 2 m depth (stern-plane loop closed by the test) in Hs = 1 m for
 *      600 s: wave_elevation has the standard deviation Hs/4 (within 15 %) and mean ~0, the
 *      depth oscillates (and is steady in calm water); the same seed reproduces every bit,
 *      another seed gives another sea;
 *  (3) wave_elevation against the wave module evaluated by the test at the CB (parameter
 *      mapping: spectrum, Tp, gamma, direction, spreading, components, seed, depth);
 *  (4) a bad wave spec fails fmi2ExitInitializationMode with a message naming it;
 *  (5) FMU states with waves on replay bit-identically, also in a fresh instance;
 *  (6) the new variables: types, starts, Integer get/set, ModelStructure dependencies,
 *      n_actual limited as the set says, output derivatives against differences. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "fmu_driver.h"
#include "model/vehicle.h"
#include "model/waves.h"
#include "testutil.h"

static fmud_fmu F; /* REMUS100 */

/* A parameter setting: type 'R' Real, 'I' Integer, 'B' Boolean. */
typedef struct {
    const char *name;
    char type;
    double value;
} pset;

static fmi2Status set_one(const fmud_fmu *f, fmi2Component c, const pset *p)
{
    fmi2ValueReference vr = fmud_vr(f, p->name);
    if (p->type == 'I') {
        const fmi2Integer v = (fmi2Integer)p->value;
        return f->SetInteger(c, &vr, 1, &v);
    }
    if (p->type == 'B') {
        const fmi2Boolean v = p->value != 0.0;
        return f->SetBoolean(c, &vr, 1, &v);
    }
    return f->SetReal(c, &vr, 1, &p->value);
}

/* Instantiates, sets the common start (trim at 1.5 m/s, 2 m deep) and ps, and initializes.
 * *exit_st receives fmi2ExitInitializationMode's status; NULL when anything before failed
 * or the exit failed (the instance is then freed). */
static fmi2Component start(const fmud_fmu *f, fmi2CallbackFunctions *cb, const pset *ps,
                           size_t n, fmi2Status *exit_st)
{
    fmi2Component c = fmud_instantiate(f, "waves", cb, 0);
    if (!c)
        return NULL;
    int ok = f->SetupExperiment(c, fmi2True, 1e-7, 0.0, fmi2False, 0.0) == fmi2OK;
    ok &= fmud_set(f, c, "trim_speed", 1.5) == fmi2OK;
    ok &= fmud_set(f, c, "z0", 2.0) == fmi2OK;
    for (size_t i = 0; i < n && ok; i++)
        ok &= set_one(f, c, &ps[i]) == fmi2OK;
    ok &= f->EnterInitializationMode(c) == fmi2OK;
    fmi2Status st = ok ? f->ExitInitializationMode(c) : fmi2Error;
    if (exit_st)
        *exit_st = st;
    if (st != fmi2OK) {
        f->FreeInstance(c);
        return NULL;
    }
    return c;
}

static fmi2ValueReference OUT[1024];
static size_t NOUT;

/* A manoeuvre with input changes (rudder at 2 s, stern plane at 4 s, current at 6 s),
 * every output recorded after each step of h from t0 to t1. */
static int run(fmi2Component c, double t0, double t1, double h, double *rec)
{
    int ok = 1;
    size_t k = 0;
    for (double t = t0; t < t1 - 1e-9; t += h, k++) {
        fmud_set(&F, c, "delta_r", t >= 2.0 ? 0.1 : 0.0);
        fmud_set(&F, c, "delta_s", t >= 4.0 ? -0.03 : 0.0);
        fmud_set(&F, c, "current_east", t >= 6.0 ? 0.2 : 0.0);
        ok &= F.DoStep(c, t, h, fmi2True) == fmi2OK;
        ok &= F.GetReal(c, OUT, NOUT, rec + k * NOUT) == fmi2OK;
    }
    return ok;
}

static size_t out_index(const char *name)
{
    const unsigned vr = fmud_vr(&F, name);
    for (size_t i = 0; i < NOUT; i++)
        if (OUT[i] == vr)
            return i;
    fprintf(stderr, "%s is not an output\n", name);
    abort();
}

/* (1) calm-water identity */
static void test_calm_identity(void)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const int nst = 100;
    const size_t bytes = (size_t)nst * NOUT * sizeof(double);
    double *rec[4];
    const pset off[] = {{"enable_waves", 'B', 0}, {"wave_Hs", 'R', 2.5}, {"wave_Tp", 'R', 4.0},
                        {"wave_seed", 'I', 77}, {"wave_spectrum", 'I', 2},
                        {"wave_components", 'I', 256}, {"wave_mode", 'I', 1}};
    const pset zero[] = {{"enable_waves", 'B', 1}, {"wave_Hs", 'R', 0.0}};
    const pset wavy[] = {{"enable_waves", 'B', 1}, {"wave_Hs", 'R', 1.0}};
    const pset *cfg[4] = {NULL, off, zero, wavy};
    const size_t ncfg[4] = {0, sizeof off / sizeof off[0], 2, 2};
    for (int m = 0; m < 4; m++) {
        rec[m] = calloc(1, bytes);
        fmi2Component c = start(&F, &cb, cfg[m], ncfg[m], NULL);
        CHECK(c != NULL, "start %d: %s", m, log.text);
        if (!c)
            continue;
        CHECK(run(c, 0.0, 10.0, 0.1, rec[m]), "run %d", m);
        F.FreeInstance(c);
    }
    CHECK(memcmp(rec[0], rec[1], bytes) == 0, "enable_waves false == defaults, bit for bit");
    CHECK(memcmp(rec[0], rec[2], bytes) == 0, "waves on with wave_Hs = 0 == calm, bit for bit");
    const size_t iz = out_index("z"), ie = out_index("wave_elevation");
    double dz = 0, ez = 0, zeta_calm = 0, fw = 0;
    const char *wf[] = {"FX_waves", "FY_waves", "FZ_waves", "FK_waves", "FM_waves", "FN_waves"};
    for (int k = 0; k < nst; k++) {
        dz = fmax(dz, fabs(rec[3][k * NOUT + iz] - rec[0][k * NOUT + iz]));
        ez = fmax(ez, fabs(rec[3][k * NOUT + ie]));
        zeta_calm = fmax(zeta_calm, fabs(rec[0][k * NOUT + ie]) + fabs(rec[2][k * NOUT + ie]));
        for (int d = 0; d < 6; d++)
            fw = fmax(fw, fabs(rec[0][k * NOUT + out_index(wf[d])]));
    }
    printf("calm identity: Hs = 1 m moves z by up to %.3g m, elevation up to %.3g m\n", dz, ez);
    CHECK(zeta_calm == 0.0 && fw == 0.0, "calm: wave_elevation and F*_waves exactly 0");
    CHECK(dz > 0.01 && ez > 0.2, "with Hs = 1 m the run differs (z %g, zeta %g)", dz, ez);
    for (int m = 0; m < 4; m++)
        free(rec[m]);
}

/* (2) sea statistics along a run holding 2 m depth; same seed, other seed.
 * An open-loop REMUS 100 at trim is not depth-stable (a 1 s stern-plane pulse of 0.02 rad
 * in calm water already sends it drifting), so the test, as a host would, closes a simple
 * depth-through-pitch loop on the stern plane around the trim: the vehicle then holds its
 * depth in calm water and oscillates about it in waves. */
static void series(fmi2Component c, int nst, double h, double *zeta, double *z)
{
    const fmi2ValueReference vr[4] = {fmud_vr(&F, "wave_elevation"), fmud_vr(&F, "z"),
                                      fmud_vr(&F, "theta"), fmud_vr(&F, "q")};
    const double ds0 = fmud_get(&F, c, "trim_delta_s"), th0 = fmud_get(&F, c, "trim_theta");
    double v[4] = {NAN, NAN, NAN, NAN};
    F.GetReal(c, vr, 4, v);
    for (int k = 0; k < nst; k++) {
        /* deeper than 2 m: nose up (theta up), i.e. a negative stern plane */
        const double th_cmd = th0 + fmax(-0.3, fmin(0.3, 0.2 * (v[1] - 2.0)));
        fmud_set(&F, c, "delta_s", ds0 + 1.0 * (v[2] - th_cmd) + 1.0 * v[3]);
        if (F.DoStep(c, k * h, h, fmi2True) != fmi2OK || F.GetReal(c, vr, 4, v) != fmi2OK) {
            CHECK(0, "step %d failed", k);
            return;
        }
        zeta[k] = v[0];
        z[k] = v[1];
    }
}

static void mean_std(const double *a, int n, double *mean, double *sd)
{
    double s = 0, s2 = 0;
    for (int i = 0; i < n; i++)
        s += a[i];
    *mean = s / n;
    for (int i = 0; i < n; i++)
        s2 += (a[i] - *mean) * (a[i] - *mean);
    *sd = sqrt(s2 / (n - 1));
}

static void test_statistics(void)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const double h = 0.1, Hs = 1.0;
    enum { N = 6000, NS = 600 }; /* 600 s; the seed comparisons over 60 s */
    double *zeta = malloc(N * sizeof *zeta), *z = malloc(N * sizeof *z);
    double *zetac = malloc(N * sizeof *zetac), *zc = malloc(N * sizeof *zc);
    static double zeta2[NS], z2[NS], zeta3[NS], z3[NS];
    const pset sea[] = {{"enable_waves", 'B', 1}, {"wave_Hs", 'R', Hs}, {"wave_Tp", 'R', 6.0},
                        {"wave_seed", 'I', 1}};
    const pset sea2[] = {{"enable_waves", 'B', 1}, {"wave_Hs", 'R', Hs}, {"wave_Tp", 'R', 6.0},
                         {"wave_seed", 'I', 2}};
    fmi2Component c = start(&F, &cb, sea, 4, NULL);
    CHECK(c != NULL, "start: %s", log.text);
    if (!c)
        return;
    series(c, N, h, zeta, z);
    F.FreeInstance(c);
    c = start(&F, &cb, NULL, 0, NULL);
    CHECK(c != NULL, "calm start");
    if (!c)
        return;
    series(c, N, h, zetac, zc);
    F.FreeInstance(c);
    double m, sd, zm, zsd, cm, csd;
    mean_std(zeta, N, &m, &sd);
    mean_std(z + N / 2, N / 2, &zm, &zsd);   /* the last 300 s: after the start transient */
    mean_std(zc + N / 2, N / 2, &cm, &csd);
    double zmin = 1e9, zmax = -1e9, cmax = 0;
    int turns = 0;
    for (int k = 0; k < N; k++) {
        zmin = fmin(zmin, z[k]);
        zmax = fmax(zmax, z[k]);
        cmax = fmax(cmax, fabs(zetac[k]));
        turns += k >= 2 && (z[k] - z[k - 1]) * (z[k - 1] - z[k - 2]) < 0;
    }
    printf("600 s holding 2 m, Hs = 1 m: std(wave_elevation) %.4f m (Hs/4 = %.4f), mean %.4f m;"
           " depth %.3f..%.3f m, std %.4f m, %d turning points; calm depth std %.3g m\n", sd,
           Hs / 4, m, zmin, zmax, zsd, turns, csd);
    CHECK(fabs(sd - Hs / 4) <= 0.15 * Hs / 4, "std(wave_elevation) %g within 15 %% of Hs/4", sd);
    CHECK(fabs(m) < 0.05, "mean elevation %g ~ 0", m);
    CHECK(cmax == 0.0, "calm: wave_elevation 0");
    CHECK(csd < 1e-3 && fabs(cm - 2.0) < 0.1, "calm: the depth is held (%g +- %g m)", cm, csd);
    CHECK(zsd > 0.05 && zsd > 50 * csd, "the depth oscillates in waves (std %g m)", zsd);
    CHECK(turns >= 100, "depth turning points: %d (waves of Tp 6 s for 600 s)", turns);
    CHECK(zmin > 0.5 && zmax < 3.5, "the vehicle stays near 2 m (%g..%g)", zmin, zmax);

    /* same seed: the same bits; another seed: another sea */
    c = start(&F, &cb, sea, 4, NULL);
    CHECK(c != NULL, "start again");
    if (c) {
        series(c, NS, h, zeta2, z2);
        F.FreeInstance(c);
        CHECK(memcmp(zeta, zeta2, sizeof zeta2) == 0 && memcmp(z, z2, sizeof z2) == 0,
              "same seed: bit-identical elevation and depth");
    }
    c = start(&F, &cb, sea2, 4, NULL);
    CHECK(c != NULL, "start seed 2");
    if (c) {
        series(c, NS, h, zeta3, z3);
        F.FreeInstance(c);
        double d = 0, m3, sd3;
        for (int k = 0; k < NS; k++)
            d = fmax(d, fabs(zeta3[k] - zeta[k]));
        mean_std(zeta3, NS, &m3, &sd3);
        printf("seed 2: max elevation difference to seed 1 %.3f m, std over 60 s %.4f m\n", d,
               sd3);
        CHECK(d > 0.3, "another seed gives another sea (max diff %g m)", d);
        CHECK(fabs(sd3 - Hs / 4) < 0.3 * Hs / 4, "seed 2 std %g ~ Hs/4 over 60 s", sd3);
    }
    free(zeta);
    free(z);
    free(zetac);
    free(zc);
}

/* zyx Euler -> rotation body to NED */
static void euler_R(double ph, double th, double ps, double R[3][3])
{
    const double cph = cos(ph), sph = sin(ph), cth = cos(th), sth = sin(th), cps = cos(ps),
                 sps = sin(ps);
    const double M[3][3] = {{cps * cth, cps * sth * sph - sps * cph, cps * sth * cph + sps * sph},
                            {sps * cth, sps * sth * sph + cps * cph, sps * sth * cph - cps * sph},
                            {-sth, cth * sph, cth * cph}};
    memcpy(R, M, sizeof M);
}

/* (3) wave_elevation against the wave module, for several specs */
static void test_mapping(void)
{
    char err[512];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml",
                                 AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
    CHECK(cs != NULL, "%s", err);
    if (!cs)
        return;
    vehicle_params p;
    CHECK(coeffset_to_params(cs, &p, err, sizeof err) == 0, "%s", err);
    coeffset_free(cs);
    struct {
        int kind, ncomp, seed;
        double Hs, Tp, gamma, dir, spread, depth;
    } specs[] = {
        {SEA_JONSWAP, 50, 12345, 0.8, 5.0, 2.0, 0.7, 4.0, 0.0},
        {SEA_PM, 256, -3, 1.5, 7.0, 3.3, -2.0, 0.0, 25.0},
        {SEA_REGULAR, 1, 1, 0.5, 4.0, 3.3, 2.5, 0.0, 8.0},
    };
    static veh_sea sea; /* ~30 kB */
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    for (size_t s = 0; s < sizeof specs / sizeof specs[0]; s++) {
        sea_spec sp;
        sea_spec_init(&sp);
        sp.kind = specs[s].kind;
        sp.Hs = specs[s].Hs;
        sp.Tp = specs[s].Tp;
        sp.gamma = specs[s].gamma;
        sp.direction = specs[s].dir;
        sp.spreading = specs[s].spread;
        sp.ncomponents = specs[s].ncomp;
        sp.seed = (uint64_t)(uint32_t)specs[s].seed; /* documented: the Integer's 32 bits */
        sp.water_depth = specs[s].depth;
        sp.g = p.g;
        CHECK(sea_build(&sea, &sp, err, sizeof err) == 0, "sea %zu: %s", s, err);
        const pset ps[] = {{"enable_waves", 'B', 1},        {"wave_spectrum", 'I', sp.kind},
                           {"wave_Hs", 'R', sp.Hs},          {"wave_Tp", 'R', sp.Tp},
                           {"wave_gamma", 'R', sp.gamma},    {"wave_direction", 'R', sp.direction},
                           {"wave_spreading", 'R', sp.spreading},
                           {"wave_components", 'I', sp.ncomponents},
                           {"wave_seed", 'I', specs[s].seed}, {"water_depth", 'R', sp.water_depth}};
        fmi2Component c = start(&F, &cb, ps, sizeof ps / sizeof ps[0], NULL);
        CHECK(c != NULL, "start spec %zu: %s", s, log.text);
        if (!c)
            continue;
        double worst = 0, biggest = 0;
        for (int k = 0; k < 50; k++) {
            const double t = 0.2 * (k + 1);
            F.DoStep(c, 0.2 * k, 0.2, fmi2True);
            double R[3][3];
            euler_R(fmud_get(&F, c, "phi"), fmud_get(&F, c, "theta"), fmud_get(&F, c, "psi"), R);
            const double px = fmud_get(&F, c, "x") + R[0][0] * p.rB[0] + R[0][1] * p.rB[1] +
                              R[0][2] * p.rB[2];
            const double py = fmud_get(&F, c, "y") + R[1][0] * p.rB[0] + R[1][1] * p.rB[1] +
                              R[1][2] * p.rB[2];
            const double ref = sea_elevation(&sea, px, py, t);
            worst = fmax(worst, fabs(fmud_get(&F, c, "wave_elevation") - ref));
            biggest = fmax(biggest, fabs(ref));
        }
        printf("spec %zu (kind %d): |wave_elevation - module at the CB| <= %.3g m (|zeta| up to "
               "%.3f m)\n", s, sp.kind, worst, biggest);
        CHECK(worst < 1e-9, "spec %zu: elevation matches the module (%g)", s, worst);
        CHECK(biggest > 0.1 * sp.Hs, "spec %zu: a real sea (%g)", s, biggest);
        F.FreeInstance(c);
    }
}

/* (4) bad specs */
static void test_bad_specs(void)
{
    struct {
        pset bad;
        const char *needle;
        int waves;
    } cases[] = {
        {{"wave_Hs", 'R', -1.0}, "wave_Hs", 1},
        {{"wave_Tp", 'R', 0.0}, "wave_Tp", 1},
        {{"wave_components", 'I', SEA_MAX_COMPONENTS + 1}, "wave_components", 1},
        {{"wave_components", 'I', 0}, "wave_components", 1},
        {{"wave_spectrum", 'I', 3}, "wave_spectrum", 1},
        {{"wave_mode", 'I', 2}, "wave_mode", 1},
        {{"wave_gamma", 'R', 0.5}, "wave_gamma", 1},
        {{"wave_spreading", 'R', -1.0}, "wave_spreading", 1},
        {{"water_depth", 'R', -5.0}, "water_depth", 1},
        /* checked with the switch off too: a bad value never waits for it */
        {{"wave_Hs", 'R', -1.0}, "wave_Hs", 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fmud_log log = {0};
        fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
        const pset ps[] = {{"enable_waves", 'B', cases[i].waves}, cases[i].bad};
        fmi2Status st = fmi2OK;
        fmi2Component c = start(&F, &cb, ps, 2, &st);
        CHECK(c == NULL && st == fmi2Error, "%s = %g: exit returns fmi2Error (%d)",
              cases[i].bad.name, cases[i].bad.value, (int)st);
        CHECK(fmud_log_has(&log, "fmi2ExitInitializationMode") &&
              fmud_log_has(&log, cases[i].needle), "%s: message names it: %s", cases[i].needle,
              log.text);
        if (i == 0)
            printf("bad spec message: %s", log.text);
    }
    /* the limits themselves are accepted */
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const pset ok[] = {{"enable_waves", 'B', 1}, {"wave_components", 'I', SEA_MAX_COMPONENTS},
                       {"wave_spectrum", 'I', 2}, {"wave_mode", 'I', 0}};
    fmi2Component c = start(&F, &cb, ok, 4, NULL);
    CHECK(c != NULL, "256 components, PM accepted: %s", log.text);
    if (c)
        F.FreeInstance(c);
}

/* (5) FMU states with waves on */
static void test_state(void)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const pset sea[] = {{"enable_waves", 'B', 1}, {"wave_Hs", 'R', 1.2}, {"wave_seed", 'I', 42},
                        {"wave_components", 'I', 80}, {"wave_spreading", 'R', 3.0},
                        {"wave_direction", 'R', 1.0}};
    fmi2Component c = start(&F, &cb, sea, sizeof sea / sizeof sea[0], NULL);
    CHECK(c != NULL, "start: %s", log.text);
    if (!c)
        return;
    const int nst = 50;
    const size_t bytes = (size_t)nst * NOUT * sizeof(double);
    double *pre = malloc(30 * NOUT * sizeof(double)), *a = malloc(bytes), *b = malloc(bytes),
           *d = malloc(bytes);
    CHECK(run(c, 0.0, 3.0, 0.1, pre), "0..3");
    fmi2FMUstate s = NULL;
    CHECK(F.GetFMUstate(c, &s) == fmi2OK && s, "get state");
    CHECK(run(c, 3.0, 8.0, 0.1, a), "original 3..8");
    CHECK(F.SetFMUstate(c, s) == fmi2OK, "set state: %s", log.text);
    CHECK(run(c, 3.0, 8.0, 0.1, b), "replay 3..8");
    CHECK(memcmp(a, b, bytes) == 0, "waves: replay bit-identical");
    size_t sz = 0;
    CHECK(F.SerializedFMUstateSize(c, s, &sz) == fmi2OK, "size");
    fmi2Byte *buf = malloc(sz);
    CHECK(F.SerializeFMUstate(c, s, buf, sz) == fmi2OK, "serialize");
    /* a fresh instance with the defaults (calm, other seed) gets the sea from the state */
    fmi2Component c2 = fmud_instantiate(&F, "fresh", &cb, 0);
    fmi2FMUstate s2 = NULL;
    CHECK(F.DeSerializeFMUstate(c2, buf, sz, &s2) == fmi2OK, "deserialize: %s", log.text);
    CHECK(F.SetFMUstate(c2, s2) == fmi2OK, "set in the fresh instance: %s", log.text);
    const fmi2ValueReference ivr[2] = {fmud_vr(&F, "wave_seed"), fmud_vr(&F, "wave_components")};
    fmi2Integer iv[2] = {0, 0};
    CHECK(F.GetInteger(c2, ivr, 2, iv) == fmi2OK && iv[0] == 42 && iv[1] == 80,
          "Integer parameters restored (%d, %d)", (int)iv[0], (int)iv[1]);
    CHECK(run(c2, 3.0, 8.0, 0.1, d), "replay in the fresh instance");
    CHECK(memcmp(a, d, bytes) == 0, "waves: replay in another instance bit-identical");
    const size_t ie = out_index("wave_elevation");
    CHECK(fabs(a[ie]) > 0.0, "the replayed run has waves (%g)", a[ie]);
    F.FreeFMUstate(c, &s);
    F.FreeFMUstate(c2, &s2);
    F.FreeInstance(c);
    F.FreeInstance(c2);
    free(buf);
    free(pre);
    free(a);
    free(b);
    free(d);
}

/* index (1-based) list of an output's dependencies as the names they point at */
static void deps_of(const fmud_fmu *f, const char *name, char *out, size_t len)
{
    const fmud_var *v = fmud_var_by_name(f, name);
    out[0] = '\0';
    for (size_t k = 0; v && k < f->noutputs; k++) {
        if (f->outputs[k].index != v->index)
            continue;
        char buf[1024];
        snprintf(buf, sizeof buf, "%s", f->outputs[k].dependencies);
        size_t n = 0;
        for (char *t = strtok(buf, " "); t; t = strtok(NULL, " ")) {
            const int i = atoi(t);
            if (i >= 1 && (size_t)i <= f->nvars)
                n += (size_t)snprintf(out + n, n < len ? len - n : 0, "%s%s", n ? " " : "",
                                      f->vars[i - 1].name);
        }
    }
}

/* (6) variables, structure, n_actual, derivatives */
static void test_variables(void)
{
    const struct { const char *name, *type, *causality; double start; } want[] = {
        {"enable_waves", "Boolean", "parameter", 0.0}, {"wave_Hs", "Real", "parameter", 1.0},
        {"wave_Tp", "Real", "parameter", 6.0},          {"wave_gamma", "Real", "parameter", 3.3},
        {"wave_direction", "Real", "parameter", 0.0},   {"wave_spreading", "Real", "parameter", 0.0},
        {"water_depth", "Real", "parameter", 0.0},      {"wave_components", "Integer", "parameter", 100},
        {"wave_seed", "Integer", "parameter", 1},       {"wave_spectrum", "Integer", "parameter", 1},
        {"wave_mode", "Integer", "parameter", 0},       {"wave_elevation", "Real", "output", NAN},
        {"n_actual", "Real", "output", NAN},            {"FZ_waves", "Real", "output", NAN},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const fmud_var *v = fmud_var_by_name(&F, want[i].name);
        CHECK(v != NULL, "%s declared", want[i].name);
        if (!v)
            continue;
        CHECK(strcmp(v->type, want[i].type) == 0 && strcmp(v->causality, want[i].causality) == 0,
              "%s: %s %s", v->name, v->type, v->causality);
        if (!isnan(want[i].start))
            CHECK(v->has_start && v->start == want[i].start, "%s start %g", v->name, v->start);
    }
    char d[1024];
    deps_of(&F, "n_actual", d, sizeof d);
    CHECK(strcmp(d, "n") == 0, "n_actual depends on n only: \"%s\"", d);
    deps_of(&F, "wave_elevation", d, sizeof d);
    CHECK(strcmp(d, "x y quat0 quat1 quat2 quat3") == 0,
          "wave_elevation depends on no input, only on where the CB is: \"%s\"", d);
    const char dofs[] = "XYZKMN";
    for (int k = 0; k < 6; k++) {
        char nm[32];
        snprintf(nm, sizeof nm, "F%c_waves", dofs[k]);
        deps_of(&F, nm, d, sizeof d);
        CHECK(strcmp(d, "x y z quat0 quat1 quat2 quat3") == 0,
              "%s depends on no input, only on where the vehicle is: \"%s\"", nm, d);
    }
    deps_of(&F, "FX_total", d, sizeof d);
    CHECK(strstr(d, "n") != NULL, "FX_total still depends on the inputs: \"%s\"", d);

    /* Integer access: defaults, set in instantiated mode, rejected in step mode */
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = start(&F, &cb, (const pset[]){{"wave_seed", 'I', -7}}, 1, NULL);
    CHECK(c != NULL, "start: %s", log.text);
    if (c) {
        const fmi2ValueReference vr[4] = {fmud_vr(&F, "wave_components"), fmud_vr(&F, "wave_seed"),
                                          fmud_vr(&F, "wave_spectrum"), fmud_vr(&F, "wave_mode")};
        fmi2Integer v[4] = {0};
        CHECK(F.GetInteger(c, vr, 4, v) == fmi2OK && v[0] == 100 && v[1] == -7 && v[2] == 1 &&
              v[3] == 0, "GetInteger: %d %d %d %d", (int)v[0], (int)v[1], (int)v[2], (int)v[3]);
        const fmi2Integer nine = 9;
        CHECK(F.SetInteger(c, vr, 1, &nine) == fmi2Error && fmud_log_has(&log, "cannot be set"),
              "fixed Integer parameter rejected in step mode");
        F.FreeInstance(c);
    }

    /* n_actual: the set's limit (NPS AUV II: n_max 1500 rpm); derivative 0 */
    fmud_fmu G;
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/NPSAUV2", AUV_FMU_ROOT);
    CHECK(fmud_open(&G, dir, err, sizeof err) == 0, "%s", err);
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/npsauv2.xml",
                                 AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
    vehicle_params p;
    CHECK(cs && coeffset_to_params(cs, &p, err, sizeof err) == 0, "%s", err);
    coeffset_free(cs);
    CHECK(fabs(p.prop.n_max - 25.0) < 1e-12, "NPS AUV II n_max %g rev/s", p.prop.n_max);
    fmud_log_clear(&log);
    c = fmud_instantiate(&G, "npsn", &cb, 0);
    CHECK(c && G.SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2OK, "npsauv2");
    fmud_set(&G, c, "u0", 1.5);
    fmud_set(&G, c, "n", 30.0);
    CHECK(G.EnterInitializationMode(c) == fmi2OK && G.ExitInitializationMode(c) == fmi2OK,
          "init: %s", log.text);
    CHECK(fmud_get(&G, c, "n_actual") == p.prop.n_max, "n_actual %g = n_max %g for n = 30",
          fmud_get(&G, c, "n_actual"), p.prop.n_max);
    G.DoStep(c, 0, 0.5, fmi2True);
    fmud_set(&G, c, "n", -12.5);
    CHECK(fmud_get(&G, c, "n_actual") == -12.5, "n_actual follows n within the limit at once");
    const fmi2ValueReference vn = fmud_vr(&G, "n_actual");
    double dn = NAN;
    CHECK(G.GetRealOutputDerivatives(c, &vn, 1, (const fmi2Integer[]){1}, &dn) == fmi2OK &&
          dn == 0.0, "d n_actual/dt = 0 (inputs held): %g", dn);
    G.FreeInstance(c);
    fmud_close(&G);

    /* output derivatives with waves on against central differences of the trajectory */
    const pset sea[] = {{"enable_waves", 'B', 1}, {"wave_Hs", 'R', 1.0}, {"wave_Tp", 'R', 5.0}};
    const char *dn_[] = {"wave_elevation", "U", "z", "FZ_waves", "FM_total"};
    enum { ND = sizeof dn_ / sizeof dn_[0] };
    fmi2ValueReference dv[ND];
    fmi2Integer ord[ND];
    for (int i = 0; i < ND; i++) {
        dv[i] = fmud_vr(&F, dn_[i]);
        ord[i] = 1;
    }
    double ym[ND], y0[ND], yp[ND], der[ND];
    const double dt = 1e-3;
    c = start(&F, &cb, sea, 3, NULL);
    CHECK(c != NULL, "start: %s", log.text);
    if (!c)
        return;
    for (int k = 0; k < 49; k++)
        F.DoStep(c, 0.1 * k, 0.1, fmi2True);
    F.DoStep(c, 4.9, 0.1 - dt, fmi2True);
    F.GetReal(c, dv, ND, ym);
    F.DoStep(c, 5.0 - dt, dt, fmi2True);
    F.GetReal(c, dv, ND, y0);
    CHECK(F.GetRealOutputDerivatives(c, dv, ND, ord, der) == fmi2OK, "derivatives: %s", log.text);
    F.DoStep(c, 5.0, dt, fmi2True);
    F.GetReal(c, dv, ND, yp);
    for (int i = 0; i < ND; i++) {
        const double fd = (yp[i] - ym[i]) / (2 * dt);
        printf("d %s/dt: FMU %.9g, central difference %.9g\n", dn_[i], der[i], fd);
        CHECK_NEAR(der[i], fd, 2e-3 * fabs(fd) + (i >= 3 ? 1e-2 : 1e-5), dn_[i]);
    }
    CHECK(fabs(der[0]) > 1e-3, "the elevation really changes (%g m/s)", der[0]);
    F.FreeInstance(c);
}

int main(void)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.waves");
    }
    for (size_t i = 0; i < F.nvars; i++)
        if (strcmp(F.vars[i].causality, "output") == 0)
            OUT[NOUT++] = F.vars[i].vr;
    test_variables();
    test_calm_identity();
    test_bad_specs();
    test_mapping();
    test_state();
    test_statistics();
    fmud_close(&F);
    return tu_finish("fmu.waves");
}
