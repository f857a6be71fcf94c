/* fmi2GetDirectionalDerivative against finite differences of the FMU's own results, and the
 * ModelStructure dependencies against the derivatives.
 *
 * At random states and inputs (waves on along the hull, a current, lagged fin actuators, a
 * slightly non-unit quaternion) this test takes every known of the ModelStructure (the 16
 * continuous states and the Real inputs) in turn and compares the FMU's column of partial
 * derivatives of every state derivative and every Real output with a 4-point
 * (Richardson-extrapolated) central difference that the test computes itself from
 * fmi2GetDerivatives / fmi2GetReal after fmi2SetContinuousStates / fmi2SetReal. Then:
 * every (unknown, known) pair the modelDescription declares independent has a derivative
 * of exactly 0 in both; a combined seed gives the linear combination of the columns; and
 * in co-simulation the outputs' derivatives w.r.t. the inputs at a communication point
 * match the differences of the outputs there, and those w.r.t. the states match the Model
 * Exchange differences at the same state. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

#define NX 16
#define MAXU 256
#define MAXK 64
static fmud_fmu F;
static fmud_log LOG;
static fmi2CallbackFunctions CB = FMUD_CALLBACKS(&LOG);

static size_t nu, nk, nin;            /* unknowns, knowns (states first, then inputs) */
static fmi2ValueReference uvr[MAXU], kvr[MAXK];
static int uidx[MAXU], kidx[MAXK];    /* 1-based variable indices */
static int is_der[MAXU];              /* unknown is a state derivative */
static unsigned char dep[MAXU][MAXK]; /* declared dependency */
static double worst_rel = 0.0;

static unsigned long long rng = 0x9e3779b97f4a7c15ULL;
static double urand(double a, double b)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return a + (b - a) * (double)(rng >> 11) / 9007199254740992.0;
}

static const fmud_unknown *unknown_of(int index)
{
    for (size_t k = 0; k < F.nderivatives; k++)
        if (F.derivatives[k].index == index) return &F.derivatives[k];
    for (size_t k = 0; k < F.noutputs; k++)
        if (F.outputs[k].index == index) return &F.outputs[k];
    return NULL;
}

/* Knowns and unknowns from the modelDescription, with the declared dependencies. */
static void collect(void)
{
    for (size_t k = 0; k < F.nderivatives; k++) {
        const fmud_var *d = &F.vars[F.derivatives[k].index - 1];
        const fmud_var *s = &F.vars[d->derivative - 1];
        kvr[nk] = s->vr;
        kidx[nk++] = s->index;
        uvr[nu] = d->vr;
        is_der[nu] = 1;
        uidx[nu++] = d->index;
    }
    for (size_t i = 0; i < F.nvars; i++) {
        const fmud_var *v = &F.vars[i];
        if (strcmp(v->type, "Real") != 0) continue;
        if (strcmp(v->causality, "input") == 0 && nk < MAXK) {
            kvr[nk] = v->vr;
            kidx[nk++] = v->index;
            nin++;
        }
        if (strcmp(v->causality, "output") == 0 && nu < MAXU) {
            uvr[nu] = v->vr;
            uidx[nu++] = v->index;
        }
    }
    for (size_t i = 0; i < nu; i++) {
        const fmud_unknown *u = unknown_of(uidx[i]);
        CHECK(u && u->has_dependencies, "unknown %d has dependencies", uidx[i]);
        if (!u) continue;
        char buf[1024];
        snprintf(buf, sizeof buf, "%s", u->dependencies);
        for (char *t = strtok(buf, " "); t; t = strtok(NULL, " "))
            for (size_t j = 0; j < nk; j++)
                if (kidx[j] == atoi(t)) dep[i][j] = 1;
    }
}

/* The unknowns' values: ME derivatives then outputs; in CS the derivative variables. */
static int eval(fmi2Component c, int me, double *val)
{
    size_t n0 = 0;
    if (me) {
        double dx[NX];
        if (F.GetDerivatives(c, dx, NX) != fmi2OK) return -1;
        for (size_t i = 0; i < nu; i++)
            if (is_der[i]) val[i] = dx[n0++];
    }
    for (size_t i = 0; i < nu; i++)
        if (!is_der[i] || !me)
            if (F.GetReal(c, &uvr[i], 1, &val[i]) != fmi2OK) return -1;
    return 0;
}

/* Sets known j to value (states: the whole vector x with x[j] replaced). */
static int set_known(fmi2Component c, size_t j, const double *x, double value)
{
    if (j < NX) {
        double y[NX];
        memcpy(y, x, sizeof y);
        y[j] = value;
        return F.SetContinuousStates(c, y, NX) == fmi2OK ? 0 : -1;
    }
    return F.SetReal(c, &kvr[j], 1, &value) == fmi2OK ? 0 : -1;
}

/* Column j by a 4-point central difference (error O(h^4)), h = 1e-3 max(|value|, 1). */
static int fd_column(fmi2Component c, int me, size_t j, const double *x, double *col)
{
    double v0;
    if (j < NX) v0 = x[j];
    else if (F.GetReal(c, &kvr[j], 1, &v0) != fmi2OK) return -1;
    const double h = 1e-3 * fmax(fabs(v0), 1.0);
    static double f[4][MAXU];
    const double off[4] = {h, -h, 2 * h, -2 * h};
    for (int s = 0; s < 4; s++)
        if (set_known(c, j, x, v0 + off[s]) || eval(c, me, f[s])) return -1;
    if (set_known(c, j, x, v0)) return -1;
    for (size_t i = 0; i < nu; i++)
        col[i] = (8.0 * (f[0][i] - f[1][i]) - (f[2][i] - f[3][i])) / (12.0 * h);
    return 0;
}

/* Compares the FMU's columns with the differences; checks the declared zeros. */
static void compare(fmi2Component c_dd, fmi2Component c_fd, int fd_me, size_t j0, size_t j1,
                    const double *x, const char *where)
{
    static double fd[MAXK][MAXU], dd[MAXK][MAXU];
    double kscale[MAXK];
    for (size_t j = j0; j < j1; j++) {
        double v0 = j < NX ? x[j] : 0.0;
        if (j >= NX)
            F.GetReal(c_fd, &kvr[j], 1, &v0);
        kscale[j] = fmax(fabs(v0), 1.0);
        const double one = 1.0;
        CHECK(F.GetDirectionalDerivative(c_dd, uvr, nu, &kvr[j], 1, &one, dd[j]) == fmi2OK,
              "%s: directional derivative w.r.t. %s: %s", where, F.vars[kidx[j] - 1].name, LOG.text);
        CHECK(fd_column(c_fd, fd_me, j, x, fd[j]) == 0, "%s: differences: %s", where, LOG.text);
    }
    for (size_t i = 0; i < nu; i++) {
        /* the row's size: how much the unknown moves when a known changes by its own size;
           entries far below it (cancelling terms) are compared to it, the others relatively */
        double rowscale = 0.0;
        for (size_t j = j0; j < j1; j++)
            rowscale = fmax(rowscale, fabs(fd[j][i]) * kscale[j]);
        for (size_t j = j0; j < j1; j++) {
            const char *un = F.vars[uidx[i] - 1].name, *kn = F.vars[kidx[j] - 1].name;
            if (!dep[i][j]) {
                CHECK(dd[j][i] == 0.0 && fd[j][i] == 0.0,
                      "%s: %s is declared independent of %s, but d/d = %.3g (differences %.3g)",
                      where, un, kn, dd[j][i], fd[j][i]);
                continue;
            }
            const double err = fabs(dd[j][i] - fd[j][i]);
            const double tol = 1e-6 * fabs(fd[j][i]) + (1e-9 * rowscale + 1e-9) / kscale[j];
            if (fabs(fd[j][i]) * kscale[j] > 1e-3 * rowscale && fabs(fd[j][i]) * kscale[j] > 1e-6)
                worst_rel = fmax(worst_rel, err / fabs(fd[j][i]));
            CHECK(err <= tol, "%s: d %s / d %s = %.12g, differences %.12g (|diff| %.2g > %.2g)",
                  where, un, kn, dd[j][i], fd[j][i], err, tol);
        }
    }
    /* linearity: a combined seed is the combination of the columns */
    double seed[MAXK], comb[MAXU];
    for (size_t j = j0; j < j1; j++)
        seed[j] = urand(-1, 1);
    CHECK(F.GetDirectionalDerivative(c_dd, uvr, nu, &kvr[j0], j1 - j0, &seed[j0], comb) == fmi2OK,
          "%s: combined seed", where);
    for (size_t i = 0; i < nu; i++) {
        double sum = 0.0, mag = 0.0;
        for (size_t j = j0; j < j1; j++) {
            sum += dd[j][i] * seed[j];
            mag += fabs(dd[j][i] * seed[j]);
        }
        CHECK(fabs(comb[i] - sum) <= 1e-6 * mag + 1e-9, "%s: combined seed of %s: %.12g vs %.12g",
              where, F.vars[uidx[i] - 1].name, comb[i], sum);
    }
}

static const char *const P_NAMES[] = {"trim_speed", "fin_time_constant", "wave_Hs", "current_north",
                                      "current_east"};
static const double P_VALUES[] = {1.54, 0.1, 1.0, 0.15, -0.1};

static int setup(fmi2Component c)
{
    fmi2ValueReference ew = fmud_vr(&F, "enable_waves");
    fmi2ValueReference wm = fmud_vr(&F, "wave_mode");
    const fmi2Boolean on = fmi2True;
    const fmi2Integer along = 1;
    if (F.SetupExperiment(c, 0, 0, 0, 0, 0) != fmi2OK || F.SetBoolean(c, &ew, 1, &on) != fmi2OK ||
        F.SetInteger(c, &wm, 1, &along) != fmi2OK)
        return -1;
    for (size_t i = 0; i < sizeof P_NAMES / sizeof P_NAMES[0]; i++)
        if (fmud_set(&F, c, P_NAMES[i], P_VALUES[i]) != fmi2OK) return -1;
    return F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK ? 0 : -1;
}

/* A random state near the trimmed run, and random inputs. */
static void random_point(fmi2Component me, double *x)
{
    F.GetContinuousStates(me, x, NX);
    x[0] += urand(-50, 50);
    x[1] += urand(-50, 50);
    x[2] += urand(-1, 3);
    for (int i = 3; i < 7; i++) x[i] += urand(-0.2, 0.2);
    const double n = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]) * urand(0.998, 1.002);
    for (int i = 3; i < 7; i++) x[i] /= n;
    x[7] += urand(-0.3, 0.3);
    for (int i = 8; i < 13; i++) x[i] = urand(0.03, 0.3) * (urand(0, 1) < 0.5 ? -1 : 1);
    for (int i = 13; i < 16; i++) x[i] = urand(-0.15, 0.15);
    fmud_set(&F, me, "delta_r", urand(-0.15, 0.15));
    fmud_set(&F, me, "delta_s", urand(-0.15, 0.15));
    fmud_set(&F, me, "n", urand(20, 30));
    fmud_set(&F, me, "current_down", urand(-0.05, 0.05));
}

int main(void)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.dirder");
    }
    collect();
    CHECK(nk == NX + 7 && nu > NX + 60, "%zu knowns, %zu unknowns", nk, nu);
    /* Model Exchange at random points */
    fmi2Component me = F.Instantiate("me", fmi2ModelExchange, F.guid, F.resource_uri, &CB, 0, 0);
    CHECK(me && setup(me) == 0 && F.EnterContinuousTimeMode(me) == fmi2OK, "ME start: %s", LOG.text);
    if (!me) return tu_finish("fmu.dirder");
    double x[NX];
    for (int trial = 0; trial < 4; trial++) {
        char where[64];
        snprintf(where, sizeof where, "ME point %d", trial);
        random_point(me, x);
        CHECK(F.SetTime(me, 3.7 + trial) == fmi2OK && F.SetContinuousStates(me, x, NX) == fmi2OK,
              "set the point");
        compare(me, me, 1, 0, nk, x, where);
    }
    /* co-simulation at a communication point: inputs, then states via the ME instance */
    fmi2Component cs = F.Instantiate("cs", fmi2CoSimulation, F.guid, F.resource_uri, &CB, 0, 0);
    CHECK(cs && setup(cs) == 0, "CS start: %s", LOG.text);
    if (cs) {
        fmud_set(&F, cs, "delta_r", 0.1);
        for (int k = 0; k < 20; k++)
            CHECK(F.DoStep(cs, 0.1 * k, 0.1, fmi2True) == fmi2OK, "DoStep");
        fmud_set(&F, cs, "delta_s", -0.05); /* set after the step: outputs follow at once */
        for (size_t j = 0; j < NX; j++)
            CHECK(F.GetReal(cs, &kvr[j], 1, &x[j]) == fmi2OK, "CS state %zu", j);
        double in[MAXK];
        for (size_t j = NX; j < nk; j++) {
            F.GetReal(cs, &kvr[j], 1, &in[j]);
            F.SetReal(me, &kvr[j], 1, &in[j]);
        }
        CHECK(F.SetTime(me, 2.0) == fmi2OK && F.SetContinuousStates(me, x, NX) == fmi2OK, "ME at the CS point");
        /* outputs only in CS: the state derivatives are not unknowns of a communication
           point, but the FMU provides them too (ModelStructure Derivatives is present) */
        compare(cs, cs, 0, NX, nk, x, "CS inputs");
        compare(cs, me, 1, 0, NX, x, "CS states");
        CHECK(F.DoStep(cs, 2.0, 0.1, fmi2True) == fmi2OK, "stepping on after the derivatives");
        F.FreeInstance(cs);
    }
    F.FreeInstance(me);
    printf("directional derivatives vs 4-point differences: largest relative difference %.2e\n",
           worst_rel);
    fmud_close(&F);
    return tu_finish("fmu.dirder");
}
