/* vehicle_derivatives_pair(): the derivatives at one state for the old and the new inputs,
 * which the co-simulation uses to decide whether CVODE can continue through an input
 * change. Whichever path it takes, both must be vehicle_derivatives' own, bit for bit:
 * commands of fins with actuator dynamics only, an ideal fin's command (the fins' row
 * evaluated again), at the surface too, the propeller, a thruster, the current, a term
 * outside the fins with a deflection factor, a non-finite derivative, and an unprepared
 * parameter set. */
#include <math.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "model/vehicle.h"
#include "testutil.h"

/* 1 when vehicle_derivatives_pair(x, a, b) gives vehicle_derivatives(x, a) and (x, b)
 * exactly. */
static int same_as_direct(const vehicle_params *p, const double x[VEH_NSTATE],
                          const vehicle_inputs *a, const vehicle_inputs *b)
{
    double fa[VEH_NSTATE], fb[VEH_NSTATE], da[VEH_NSTATE], db[VEH_NSTATE];
    vehicle_derivatives_pair(p, x, a, b, fa, fb);
    vehicle_derivatives(p, x, a, da);
    vehicle_derivatives(p, x, b, db);
    return memcmp(fa, da, sizeof fa) == 0 && memcmp(fb, db, sizeof fb) == 0;
}

int main(void)
{
    char err[512];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml",
                                 AUV_RESOURCES_DIR "/coeffset.xsd", err, sizeof err);
    CHECK(cs != NULL, "%s", err);
    if (!cs)
        return tu_finish("derivatives_pair");
    vehicle_params p;
    CHECK(coeffset_to_params(cs, &p, err, sizeof err) == 0, "%s", err);
    coeffset_free(cs);
    /* rudder ideal; stern planes with a lag; bow planes rate-limited only */
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p.act[ch].max = 0.3;
        p.act[ch].time_constant = ch == FIN_STERN ? 0.2 : 0.0;
        p.act[ch].rate_limit = ch == FIN_BOW ? 0.5 : 0.0;
    }
    vehicle_params unprepared = p;
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "%s", err);

    const double nu[6] = {1.4, 0.1, -0.05, 0.02, 0.03, -0.04}, pos[3] = {3.0, -4.0, 6.0};
    double x[VEH_NSTATE];
    vehicle_state_from_euler(x, pos, 0.1, -0.2, 2.0, nu);
    x[S_DR] = 0.05;
    x[S_DS] = -0.1;
    x[S_DB] = 0.02;
    vehicle_inputs a;
    memset(&a, 0, sizeof a);
    a.delta_cmd[FIN_RUDDER] = 0.05;
    a.delta_cmd[FIN_STERN] = 0.1;
    a.delta_cmd[FIN_BOW] = -0.1;
    a.n = 20.0;
    a.current_ned[0] = 0.2;
    a.t = 3.0;

    vehicle_inputs b = a;
    b.delta_cmd[FIN_STERN] = -0.2;
    b.delta_cmd[FIN_BOW] = 0.25;
    CHECK(same_as_direct(&p, x, &a, &b), "actuated fin commands only");
    double fa[VEH_NSTATE], fb[VEH_NSTATE];
    vehicle_derivatives_pair(&p, x, &a, &b, fa, fb);
    CHECK(fb[S_DS] != fa[S_DS] && fb[S_DB] != fa[S_DB], "the new commands move the fin rates");
    CHECK(memcmp(fa, fb, S_DS * sizeof *fa) == 0,
          "and nothing else: the forces read the fins' states, not their commands");

    b = a;
    b.delta_cmd[FIN_RUDDER] = -0.05;
    CHECK(same_as_direct(&p, x, &a, &b), "an ideal fin's command (the forces read it)");
    b.delta_cmd[FIN_STERN] = 0.3;
    CHECK(same_as_direct(&p, x, &a, &b), "all fin commands");
    double xs[VEH_NSTATE];
    vehicle_state_from_euler(xs, (const double[3]){0.0, 0.0, 0.02}, 0.1, -0.2, 2.0, nu);
    CHECK(same_as_direct(&p, xs, &a, &b), "at the surface (the fins' dry parts)");
    vehicle_params p_off = p;
    p_off.enable[VF_FINS] = 0;
    CHECK(vehicle_prepare(&p_off, err, sizeof err) == 0 && same_as_direct(&p_off, x, &a, &b),
          "fins switched off");
    vehicle_params p_other = p;
    int moved_term = 0;
    for (int i = 0; i < p_other.nterms && !moved_term; i++)
        for (int k = 0; k < p_other.terms[i].nfactors; k++)
            if (p_other.terms[i].family == VF_FINS && p_other.terms[i].factor[k] == TF_DR) {
                p_other.terms[i].family = VF_DAMPING; /* a deflection term outside the fins */
                moved_term = 1;
                break;
            }
    CHECK(moved_term && vehicle_prepare(&p_other, err, sizeof err) == 0 &&
              !p_other.fin_factors_in_fins_only && same_as_direct(&p_other, x, &a, &b),
          "a deflection factor outside the fins' row: evaluated anew");
    b = a;
    b.n = 18.0;
    CHECK(same_as_direct(&p, x, &a, &b), "the propeller");
    b = a;
    b.thr_n[0] = 3.0;
    CHECK(same_as_direct(&p, x, &a, &b), "a thruster");
    b = a;
    b.current_ned[1] = -0.1;
    CHECK(same_as_direct(&p, x, &a, &b), "the current");
    b = a;
    b.delta_cmd[FIN_STERN] = -0.0 * a.delta_cmd[FIN_STERN];
    CHECK(same_as_direct(&p, x, &a, &b), "-0 and +0");

    /* a state where the forces overflow: the shortcut keeps their NaN/inf as they are */
    double xbig[VEH_NSTATE];
    memcpy(xbig, x, sizeof xbig);
    xbig[S_U] = 1e200;
    b = a;
    b.delta_cmd[FIN_STERN] = 0.0;
    vehicle_derivatives_pair(&p, xbig, &a, &b, fa, fb);
    double direct[VEH_NSTATE];
    vehicle_derivatives(&p, xbig, &b, direct);
    int same_class = 1;
    for (int i = 0; i < VEH_NSTATE; i++)
        same_class &= isnan(fb[i]) ? isnan(direct[i]) != 0 : memcmp(&fb[i], &direct[i], sizeof fb[i]) == 0;
    CHECK(same_class, "non-finite derivatives stay what vehicle_derivatives gives");

    b = a;
    b.delta_cmd[FIN_STERN] = -0.2;
    vehicle_derivatives_pair(&unprepared, x, &a, &b, fa, fb);
    int all_nan = 1;
    for (int i = 0; i < VEH_NSTATE; i++)
        all_nan &= isnan(fb[i]) != 0;
    CHECK(all_nan, "unprepared: NaN everywhere, as vehicle_derivatives gives");
    return tu_finish("derivatives_pair");
}
