/* The vehicle at the surface through the FMU, as a host that sets nothing sees it:
 *  (1) the defaults: z0 = 2 m, outputs submerged_fraction (start 1) and draft;
 *  (2) REMUS 100 with no settings rises from 2 m (7 N positively buoyant), never leaves the
 *      water, and floats: averaged over the last 20 s of 120 s the submerged fraction is
 *      W/B = 299/306 (static equilibrium), the draft at the CB is its depth plus the hull
 *      radius;
 *  (3) NPS AUV II with no settings (neutrally buoyant) stays at 2 m, fully submerged. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_driver.h"
#include "testutil.h"

/* Runs the FMU opened in F with no settings for t_end s in 0.05 s steps; averages over the
 * last 20 s. */
typedef struct {
    double zmin, zmean, thmean, wetmean, draftmean, wetmin, wetmax;
} run_result;

static int run_defaults(const fmud_fmu *F, double t_end, run_result *r)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_start(F, "surface", &cb, 0.0, NULL, NULL, 0);
    CHECK(c != NULL, "start with no settings: %s", log.text);
    if (!c) return -1;
    CHECK_NEAR(fmud_get(F, c, "z"), 2.0, 0.0, "default start depth");
    CHECK_NEAR(fmud_get(F, c, "submerged_fraction"), 1.0, 0.0, "submerged at the start");
    memset(r, 0, sizeof *r);
    r->zmin = INFINITY;
    r->wetmin = INFINITY;
    r->wetmax = -INFINITY;
    const double h = 0.05;
    long nlast = 0;
    int ok = 1;
    for (int k = 0; k < (int)(t_end / h + 0.5) && ok; k++) {
        ok = F->DoStep(c, k * h, h, fmi2True) == fmi2OK;
        const double z = fmud_get(F, c, "z");
        r->zmin = fmin(r->zmin, z);
        if ((k + 1) * h > t_end - 20.0) {
            const double wet = fmud_get(F, c, "submerged_fraction");
            r->zmean += z;
            r->thmean += fmud_get(F, c, "theta");
            r->wetmean += wet;
            r->draftmean += fmud_get(F, c, "draft");
            r->wetmin = fmin(r->wetmin, wet);
            r->wetmax = fmax(r->wetmax, wet);
            nlast++;
        }
    }
    CHECK(ok, "every step succeeds: %s", log.text);
    r->zmean /= nlast;
    r->thmean /= nlast;
    r->wetmean /= nlast;
    r->draftmean /= nlast;
    F->FreeInstance(c);
    return ok ? 0 : -1;
}

int main(void)
{
    char dir[1024], err[512];
    fmud_fmu F, G;
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.surface");
    }
    const fmud_var *z0 = fmud_var_by_name(&F, "z0");
    CHECK(z0 && z0->has_start && z0->start == 2.0, "z0 starts at 2 m");
    const char *outs[2] = {"submerged_fraction", "draft"};
    for (int i = 0; i < 2; i++) {
        const fmud_var *v = fmud_var_by_name(&F, outs[i]);
        CHECK(v && strcmp(v->causality, "output") == 0 && strcmp(v->type, "Real") == 0,
              "%s is a Real output", outs[i]);
    }

    run_result r;
    if (run_defaults(&F, 120.0, &r) == 0) {
        const double W = 299.0, B = 306.0, radius = 0.5 * 0.191; /* remus100.xml */
        printf("REMUS 100, no settings, last 20 s of 120 s: z %.5f m (highest %.5f), submerged "
               "fraction %.6f (%.5f..%.5f; W/B %.6f), draft %.5f m\n", r.zmean, r.zmin,
               r.wetmean, r.wetmin, r.wetmax, W / B, r.draftmean);
        /* the mean of a bob a few mm high about the equilibrium: the buoyancy's mean is the
           weight to the curvature of the waterline breadth over that bob (~1e-4) */
        CHECK_NEAR(r.wetmean, W / B, 1e-3, "floats with the wet volume carrying the weight");
        CHECK(r.zmin > 0.0, "never flies out of the water: highest CB depth %.4f m", r.zmin);
        CHECK(r.zmean > 0.0 && r.zmean < radius, "floats with the CB awash: %.4f", r.zmean);
        /* the CB lies in the parallel midbody: its keel is the radius below it (times
           cos(theta), 1 - 1.5e-5 at the trim) */
        CHECK_NEAR(r.draftmean, r.zmean + radius, 1e-4, "draft at the CB = CB depth + radius");
    }
    fmud_close(&F);

    snprintf(dir, sizeof dir, "%s/NPSAUV2", AUV_FMU_ROOT);
    if (fmud_open(&G, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.surface");
    }
    if (run_defaults(&G, 30.0, &r) == 0) {
        printf("NPS AUV II, no settings: z %.6f m, submerged fraction %.6f\n", r.zmean,
               r.wetmean);
        CHECK_NEAR(r.zmean, 2.0, 1e-6, "neutrally buoyant: stays at 2 m");
        CHECK(r.wetmin == 1.0, "fully submerged");
    }
    fmud_close(&G);
    return tu_finish("fmu.surface");
}
