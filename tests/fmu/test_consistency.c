/* The FMU against independent calculations: (1) its trajectory against a fixed-step RK4
 * integration of the model itself (tests CVODE, the state layout, inputs and outputs);
 * (2) communication-step independence, 0.01 s vs 0.2 s; (3) output derivatives against
 * central differences of the trajectory; (4) the force breakdown sums to the total;
 * (5) U recomputed from the Euler angles, body velocities and the current. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "fmu_driver.h"
#include "model/vehicle.h"
#include "testutil.h"

static fmud_fmu F;

static const char *PN[] = {"z0", "u0", "psi0", "fin_time_constant", "fin_rate_limit", "fin_max",
                           "rtol", "atol"};
static const double PV[] = {20.0, 1.2, 0.3, 0.1, 0.3, 0.35, 1e-9, 1e-11};
#define NP (sizeof PN / sizeof PN[0])

static fmi2Component start(fmi2CallbackFunctions *cb, double tol)
{
    fmi2Component c = fmud_instantiate(&F, "cons", cb, 0);
    if (!c) return NULL;
    int ok = F.SetupExperiment(c, tol > 0, tol, 0, fmi2False, 0) == fmi2OK;
    for (size_t i = 0; i < NP; i++)
        ok &= fmud_set(&F, c, PN[i], PV[i]) == fmi2OK;
    ok &= fmud_set(&F, c, "n", 24.0) == fmi2OK;
    ok &= fmud_set(&F, c, "delta_r", 0.12) == fmi2OK;
    ok &= fmud_set(&F, c, "current_north", 0.2) == fmi2OK;
    ok &= F.EnterInitializationMode(c) == fmi2OK && F.ExitInitializationMode(c) == fmi2OK;
    if (!ok) { F.FreeInstance(c); return NULL; }
    return c;
}

static void rk4_reference(double T, double out[6])
{
    char err[512];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml", AUV_RESOURCES_DIR "/coeffset.xsd",
                                 err, sizeof err);
    CHECK(cs != NULL, "%s", err);
    vehicle_params p;
    CHECK(coeffset_to_params(cs, &p, err, sizeof err) == 0, "%s", err);
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        p.act[ch].time_constant = PV[3];
        p.act[ch].rate_limit = PV[4];
        p.act[ch].max = PV[5];
    }
    CHECK(vehicle_prepare(&p, err, sizeof err) == 0, "%s", err);
    double x[VEH_NSTATE] = {0};
    const double pos[3] = {0, 0, PV[0]}, nu[6] = {PV[1], 0, 0, 0, 0, 0};
    vehicle_state_from_euler(x, pos, 0, 0, PV[2], nu);
    /* actuators at rest at the initial command (the FMU's documented start) */
    x[S_DR] = 0.12;
    x[S_DS] = x[S_DB] = 0;
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.n = 24.0;
    in.delta_cmd[FIN_RUDDER] = 0.12;
    in.current_ned[0] = 0.2;
    tu_rk4(&p, x, &in, T, 0.001, NULL, NULL);
    double phi, theta, psi;
    vehicle_state_euler(x, &phi, &theta, &psi);
    out[0] = x[S_X]; out[1] = x[S_Y]; out[2] = x[S_Z];
    out[3] = psi; out[4] = x[S_U]; out[5] = x[S_R];
    coeffset_free(cs);
}

int main(void)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/REMUS100", AUV_FMU_ROOT);
    if (fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "%s", err);
        return tu_finish("fmu.consistency");
    }
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    const char *names[] = {"x", "y", "z", "psi", "u", "r"};
    fmi2ValueReference vr[6];
    for (int i = 0; i < 6; i++)
        vr[i] = fmud_vr(&F, names[i]);

    /* (1) against RK4 of the model, 20 s of a turn in a current */
    {
        const double T = 20.0;
        double ref[6], got[6];
        rk4_reference(T, ref);
        fmi2Component c = start(&cb, 0);
        CHECK(c != NULL, "start: %s", log.text);
        for (int k = 0; k < 200 && c; k++)
            CHECK(F.DoStep(c, k * 0.1, 0.1, fmi2True) == fmi2OK, "step %d", k);
        if (c) {
            F.GetReal(c, vr, 6, got);
            const double tol[6] = {1e-5, 1e-5, 1e-5, 1e-7, 1e-7, 1e-7};
            for (int i = 0; i < 6; i++)
                CHECK_NEAR(got[i], ref[i], tol[i], names[i]);
            printf("FMU vs RK4 at 20 s: x %.9f/%.9f y %.9f/%.9f psi %.9f/%.9f\n", got[0], ref[0],
                   got[1], ref[1], got[3], ref[3]);
            CHECK(fabs(got[3] - PV[2]) > 0.5, "the vehicle really turned (psi %g)", got[3]);
            F.FreeInstance(c);
        }
    }

    /* (2) communication step 0.01 s vs 0.2 s, with input changes on common points */
    {
        double res[2][31][6];
        const double hs[2] = {0.01, 0.2};
        for (int m = 0; m < 2; m++) {
            fmi2Component c = start(&cb, 1e-8);
            CHECK(c != NULL, "start");
            if (!c) continue;
            F.GetReal(c, vr, 6, res[m][0]);
            const int per = (int)lround(1.0 / hs[m]);
            for (int s = 1; s <= 30; s++) {
                for (int k = 0; k < per; k++) {
                    const double t = (s - 1) + k * hs[m];
                    fmud_set(&F, c, "delta_r", t >= 10.0 ? -0.1 : 0.12);
                    fmud_set(&F, c, "delta_s", t >= 20.0 ? 0.05 : 0.0);
                    CHECK(F.DoStep(c, t, hs[m], fmi2True) == fmi2OK, "step");
                }
                F.GetReal(c, vr, 6, res[m][s]);
            }
            F.FreeInstance(c);
        }
        double dpos = 0, dang = 0;
        for (int s = 0; s <= 30; s++) {
            for (int i = 0; i < 3; i++) dpos = fmax(dpos, fabs(res[0][s][i] - res[1][s][i]));
            for (int i = 3; i < 6; i++) dang = fmax(dang, fabs(res[0][s][i] - res[1][s][i]));
        }
        printf("step 0.01 vs 0.2: max position diff %.3g m, angle/velocity diff %.3g\n", dpos, dang);
        CHECK(dpos < 1e-4, "positions agree: %g m", dpos);
        CHECK(dang < 1e-5, "heading/velocities agree: %g", dang);
    }

    /* (3) output derivatives vs central differences; (4) breakdown; (5) U */
    {
        fmi2Component c = start(&cb, 1e-10);
        CHECK(c != NULL, "start");
        double t = 0;
        for (int k = 0; k < 50 && c; k++, t += 0.1)
            F.DoStep(c, t, 0.1, fmi2True);
        const char *dn[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
                            "U", "delta_r_actual", "FY_total", "FN_fins"};
        enum { ND = sizeof dn / sizeof dn[0] };
        fmi2ValueReference dv[ND];
        fmi2Integer ord[ND];
        double der[ND], yp[ND], ym[ND];
        for (int i = 0; i < ND; i++) { dv[i] = fmud_vr(&F, dn[i]); ord[i] = 1; }
        CHECK(F.GetRealOutputDerivatives(c, dv, ND, ord, der) == fmi2OK, "derivatives: %s", log.text);
        const double d = 1e-3;
        fmi2FMUstate s = NULL;
        F.GetFMUstate(c, &s);
        F.DoStep(c, t, d, fmi2True);
        F.GetReal(c, dv, ND, yp);
        F.SetFMUstate(c, s);
        /* backwards: restore a state 1 ms earlier by integrating there from t - 0.1 */
        fmi2Component c2 = start(&cb, 1e-10);
        double t2 = 0;
        for (int k = 0; k < 49; k++, t2 += 0.1)
            F.DoStep(c2, t2, 0.1, fmi2True);
        F.DoStep(c2, t2, 0.1 - d, fmi2True);
        F.GetReal(c2, dv, ND, ym);
        for (int i = 0; i < ND; i++) {
            const double fd = (yp[i] - ym[i]) / (2 * d);
            CHECK_NEAR(der[i], fd, 1e-4 * fabs(fd) + 2e-6 * (i >= 14 ? 100 : 1), dn[i]);
        }
        /* breakdown */
        const char *fam[] = {"rigid_body", "hydrostatics", "added_mass", "damping", "crossflow",
                             "propulsion", "thrusters", "fins", "waves"};
        const char dofs[] = "XYZKMN";
        for (int k = 0; k < 6; k++) {
            char nm[64];
            double sum = 0;
            for (int f = 0; f < 9; f++) {
                snprintf(nm, sizeof nm, "F%c_%s", dofs[k], fam[f]);
                sum += fmud_get(&F, c, nm);
            }
            snprintf(nm, sizeof nm, "F%c_total", dofs[k]);
            const double tot = fmud_get(&F, c, nm);
            CHECK_NEAR(sum, tot, 1e-9 * (fabs(tot) + 1), nm);
        }
        CHECK(fmud_get(&F, c, "FX_propulsion") > 0, "the propeller pushes forward");
        /* U = |v_body - R^T v_current| from the outputs (zyx Euler) */
        double ph = fmud_get(&F, c, "phi"), th = fmud_get(&F, c, "theta"), ps = fmud_get(&F, c, "psi");
        double u = fmud_get(&F, c, "u"), v = fmud_get(&F, c, "v"), w = fmud_get(&F, c, "w");
        double cph = cos(ph), sph = sin(ph), cth = cos(th), sth = sin(th), cps = cos(ps), sps = sin(ps);
        double R[3][3] = {{cps * cth, cps * sth * sph - sps * cph, cps * sth * cph + sps * sph},
                          {sps * cth, sps * sth * sph + cps * cph, sps * sth * cph - cps * sph},
                          {-sth, cth * sph, cth * cph}};
        const double vc[3] = {0.2, 0, 0};
        double vr_[3] = {u, v, w};
        for (int i = 0; i < 3; i++)
            vr_[i] -= R[0][i] * vc[0] + R[1][i] * vc[1] + R[2][i] * vc[2];
        CHECK_NEAR(fmud_get(&F, c, "U"), sqrt(vr_[0] * vr_[0] + vr_[1] * vr_[1] + vr_[2] * vr_[2]),
                   1e-12, "U relative to the water");
        /* direct feedthrough: a new current changes U at the same instant, before any step */
        fmud_set(&F, c, "current_north", 0.0);
        CHECK_NEAR(fmud_get(&F, c, "U"), sqrt(u * u + v * v + w * w), 1e-12, "U follows the current");
        F.FreeFMUstate(c, &s);
        F.FreeInstance(c);
        F.FreeInstance(c2);
    }
    /* (6) outputs of the force evaluation made only when asked for: a host that reads the
       motion alone for a while, then everything, reads what a host reading everything at
       every step reads, bit for bit, at every point and through a rudder step */
    {
        fmi2ValueReference all[1024];
        size_t nall = 0;
        for (size_t i = 0; i < F.nvars && nall < 1024; i++)
            if (strcmp(F.vars[i].type, "Real") == 0 && strcmp(F.vars[i].causality, "output") == 0)
                all[nall++] = F.vars[i].vr;
        const char *mn[] = {"x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"};
        fmi2ValueReference motion[12];
        size_t at[12] = {0}; /* where each motion output is in all[] */
        for (int i = 0; i < 12; i++) {
            motion[i] = fmud_vr(&F, mn[i]);
            for (size_t j = 0; j < nall; j++)
                if (all[j] == motion[i])
                    at[i] = j;
        }
        CHECK(nall > 40, "the FMU has its %zu Real outputs", nall);
        fmi2Component every = start(&cb, 1e-8), lazy = start(&cb, 1e-8);
        CHECK(every && lazy, "start");
        double *ya = malloc(nall * sizeof *ya), *yb = malloc(nall * sizeof *yb);
        const fmi2ValueReference rudder = fmud_vr(&F, "delta_r");
        int same = 1, read_all = 0;
        double t = 0.0;
        for (int k = 0; k < 200 && every && lazy; k++, t += 0.05) {
            if (k == 60) {
                const double dr = 0.1;
                F.SetReal(every, &rudder, 1, &dr);
                F.SetReal(lazy, &rudder, 1, &dr);
            }
            CHECK(F.DoStep(every, t, 0.05, fmi2True) == fmi2OK &&
                      F.DoStep(lazy, t, 0.05, fmi2True) == fmi2OK, "step at %g", t);
            F.GetReal(every, all, nall, ya);
            const int now_all = k == 25 || k >= 120; /* motion only before, in between */
            F.GetReal(lazy, now_all ? all : motion, now_all ? nall : 12, yb);
            if (now_all) {
                same &= memcmp(ya, yb, nall * sizeof *ya) == 0;
                read_all++;
            } else {
                for (int i = 0; i < 12; i++)
                    same &= memcmp(&ya[at[i]], &yb[i], sizeof *ya) == 0;
            }
        }
        CHECK(read_all == 81 && same, "all outputs bit-identical where both read them");
        free(ya);
        free(yb);
        F.FreeInstance(every);
        F.FreeInstance(lazy);
    }
    fmud_close(&F);
    return tu_finish("fmu.consistency");
}
