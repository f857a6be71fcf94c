/* NPS AUV II coefficient set (resources/npsauv2.xml): loads, builds and prepares; the
 * prime-system scaling gives MSS's M_A = r3 Tinv (-C) Tinv and r_k-scaled terms; the damping,
 * fin and propulsion families reproduce MSS npsauv.m's hydrodynamic expressions (written out
 * again below from the MSS source, coefficients read from the data CSV) at a general state;
 * Healey's thrust law maps onto T_nn/X_uu; every CSV coefficient is in the set (or
 * deliberately left out) with the CSV's value and scale k. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/coeffset.h"
#include "test_coeffset_csv.h"

static const double PI = 3.14159265358979323846;
static vehicle_params P;
static csvt_table T;

static double c(const char *name)
{
    const csvt_row *r = csvt_find(&T, name);
    CHECK(r != NULL, "CSV row %s missing", name);
    return r ? atof(r->value) : NAN;
}

static void family_force(const vehicle_params *p, int family, const double nu[6], const double d[3],
                         double n, double out[6])
{
    double x[VEH_NSTATE];
    const double deep[3] = {0.0, 0.0, 10.0}; /* the submerged forces: far from the surface */
    vehicle_state_from_euler(x, deep, 0.0, 0.0, 0.0, nu);
    for (int k = 0; k < 3; k++) x[S_DR + k] = d[k]; /* actuators have a lag: set the states */
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    for (int k = 0; k < 3; k++) in.delta_cmd[k] = d[k];
    in.n = n;
    vehicle_forces f;
    vehicle_forces_eval(p, x, &in, &f);
    for (int k = 0; k < 6; k++) out[k] = f.tau[family][k];
}

static void check6(const double got[6], const double want[6], double rtol, const char *what)
{
    double scale = 0.0;
    for (int k = 0; k < 6; k++) scale = fmax(scale, fabs(want[k]));
    for (int k = 0; k < 6; k++) {
        char msg[96];
        snprintf(msg, sizeof msg, "%s, dof %d", what, k);
        CHECK_NEAR(got[k], want[k], rtol * scale, msg);
    }
}

int main(void)
{
    char err[1024];
    CHECK(csvt_load(AUV_TEST_DATA_DIR "/npsauv2_healey.csv", &T) == 0 && T.n > 100, "CSV copy");
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/npsauv2.xml", NULL, err, sizeof err);
    CHECK(cs != NULL, "load npsauv2.xml: %s", err);
    if (!cs) return tu_finish("test_coeffset_nps");
    CHECK(strcmp(coeffset_vehicle(cs), "NPSAUV2") == 0, "vehicle");
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "to_params: %s", err);
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);

    const double rho = 1025.0, L = 5.3;
    const double r2 = 0.5 * rho * L * L, r3 = r2 * L, r4 = r3 * L, r5 = r4 * L;

    /* rigid body as MSS: mass = W/g, products of inertia with MSS's sign */
    CHECK_REL(P.m, 53400.0 / 9.81, 1e-15, "mass = W/g");
    CHECK_REL(P.m, c("mass"), 1e-5, "vs the CSV's 5443.4");
    CHECK(P.Ixy == -13.58 && P.Ixz == -13.58 && P.Iyz == -13.58, "products of inertia");
    CHECK_NEAR(P.rG[2], 0.061, 0.0, "zG");
    CHECK_REL(P.volume.value[0], 53400.0 / (rho * 9.81), 1e-15, "Vol = B/(rho g)");

    /* M_A = r3 Tinv (-C) Tinv (MSS), C from the CSV */
    {
        static const char *const C[6][6] = {
            {"Xudot", 0, 0, 0, 0, 0},
            {0, "Yvdot", 0, "Ypdot", 0, "Yrdot"},
            {0, 0, "Zwdot", 0, "Zqdot", 0},
            {0, "Kvdot", 0, "Kpdot", 0, "Krdot"},
            {0, 0, "Mwdot", 0, "Mqdot", 0},
            {0, "Nvdot", 0, "Npdot", 0, "Nrdot"}};
        const double tinv[6] = {1, 1, 1, L, L, L};
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                double want = C[i][j] ? -r3 * tinv[i] * c(C[i][j]) * tinv[j] : 0.0;
                char msg[48];
                snprintf(msg, sizeof msg, "M_A[%d][%d]", i + 1, j + 1);
                CHECK_NEAR(P.MA[i][j], want, 1e-12 * fabs(want), msg);
            }
    }
    CHECK(P.added_mass_coriolis_in_terms == 1, "Healey's whole coefficients: no Kirchhoff F_I2");

    /* the term families against MSS's expressions (n = 0, so eps = -1 in Healey's law) */
    {
        const double u = 1.7, v = -0.21, w = 0.13, p = 0.05, q = -0.07, r = 0.09;
        const double dr = 0.12, ds = -0.08, db = 0.05, eps = -1.0;
        const double nu[6] = {u, v, w, p, q, r}, d[3] = {dr, ds, db};
        double got[6], want[6];
        family_force(&P, VF_DAMPING, nu, d, 0.0, got);
        want[0] = r2 * (c("Xvv") * v * v + c("Xww") * w * w) +
                  r3 * (c("Xvr") * v * r + c("Xwq") * w * q + c("Xvp") * v * p) +
                  r4 * (c("Xqq") * q * q + c("Xrr") * r * r + c("Xpr") * p * r + c("Xpp") * p * p);
        want[1] = r2 * (c("Yv") * u * v + c("Yvw") * v * w) +
                  r3 * (c("Yp") * u * p + c("Yr") * u * r + c("Yvq") * v * q + c("Ywp") * w * p +
                        c("Ywr") * w * r) +
                  r4 * (c("Ypq") * p * q + c("Yqr") * q * r);
        want[2] = r2 * (c("Zw") * w * u + c("Zvv") * v * v) +
                  r3 * (c("Zq") * u * q + c("Zvp") * v * p + c("Zvr") * v * r) +
                  r4 * (c("Zpp") * p * p + c("Zpr") * p * r + c("Zrr") * r * r);
        want[3] = r3 * (c("Kv") * u * v + c("Kvw") * v * w) +
                  r4 * (c("Kp") * u * p + c("Kr") * u * r + c("Kvq") * v * q + c("Kwp") * w * p +
                        c("Kwr") * w * r) +
                  r5 * (c("Kpq") * p * q + c("Kqr") * q * r);
        want[4] = r3 * (c("Muw") * u * w + c("Mvv") * v * v) +
                  r4 * (c("Muq") * u * q + c("Mvp") * v * p + c("Mvr") * v * r) +
                  r5 * (c("Mpp") * p * p + c("Mpr") * p * r + c("Mrr") * r * r);
        want[5] = r3 * (c("Nv") * u * v + c("Nvw") * v * w) +
                  r4 * (c("Np") * u * p + c("Nr") * u * r + c("Nvq") * v * q + c("Nwp") * w * p +
                        c("Nwr") * w * r) +
                  r5 * (c("Npq") * p * q + c("Nqr") * q * r);
        check6(got, want, 1e-12, "damping = MSS X_h..N_h without rigid-body parts");

        /* MSS tau_control with delta_bp = delta_bs = delta_b */
        family_force(&P, VF_FINS, nu, d, 0.0, got);
        want[0] = r3 * (c("Xrdr") * u * r * dr + (c("Xqds") * ds + 2.0 * c("Xqdb2") * db) * u * q) +
                  r2 * (c("Xvdr") * u * v * dr + (c("Xwds") * ds + 2.0 * c("Xwdb2") * db) * u * w +
                        (c("Xdsds") * ds * ds + c("Xdrdr") * dr * dr) * u * u) +
                  r3 * c("Xqdsn") * u * q * ds * eps +
                  r2 * (c("Xwdsn") * u * w * ds + c("Xdsdsn") * u * u * ds * ds) * eps;
        want[1] = r2 * c("Ydr") * u * u * dr;
        want[2] = r2 * u * u * (c("Zds") * ds + 2.0 * c("Zdb2") * db) + r2 * c("Zdsn") * u * u * ds * eps;
        want[3] = r3 * u * u * 2.0 * c("Kdb2") * db;
        want[4] = r3 * c("Mdsn") * u * u * ds * eps + r3 * u * u * (c("Mds") * ds + 2.0 * c("Mdb2") * db);
        want[5] = r3 * u * u * c("Ndr") * dr;
        check6(got, want, 1e-12, "fins = MSS tau_control fin part");

        family_force(&P, VF_PROPULSION, nu, d, 0.0, got);
        want[0] = r2 * u * u * c("Cd0") * (0.0 - 1.0); /* MSS Xprop at n = 0 */
        want[1] = 0.0;
        want[2] = r3 * c("Zqn") * u * q * eps + r2 * c("Zwn") * u * w * eps;
        want[3] = r4 * c("Kpn") * u * p * eps;
        want[4] = r4 * c("Mqn") * u * q * eps + r3 * c("Mwn") * w * u * eps;
        want[5] = r3 * u * u * c("Nprop");
        check6(got, want, 1e-12, "propulsion = MSS tau_control race and thrust part at n = 0");
    }

    /* Healey's thrust law: T_nn = r2 Cd0 eta_gain^2 (2 pi)^2, X_uu = -r2 Cd0 */
    CHECK(P.has_propeller && P.prop.race_model == 1, "race model on");
    CHECK_REL(P.prop.T_nn * 25.0 * 25.0, r2 * 0.00385 * pow(0.012 * 2.0 * PI * 25.0, 2), 1e-14,
              "T at 1500 rpm");
    CHECK_REL(P.prop.X_uu, -r2 * 0.00385, 1e-15, "X_uu");
    CHECK_REL(P.prop.eta_gain, 0.012, 1e-15, "eta_gain");
    CHECK_REL(P.prop.ct_gain, 0.008, 1e-15, "ct_gain");
    CHECK_REL(P.prop.race_L, 5.3, 1e-15, "race_L");
    CHECK_REL(P.prop.n_max, 25.0, 1e-15, "n_max 1500 rpm");
    CHECK_REL(sqrt(P.prop.T_nn / -P.prop.X_uu) * 25.0, c("u_steady_1500rpm_derived"), 2e-4,
              "steady speed at 1500 rpm");

    /* fins, actuators, cross-flow */
    for (int ch = 0; ch < FIN_NCHAN; ch++) {
        CHECK(P.fin_channel_present[ch], "channel %d present", ch);
        CHECK_REL(P.act[ch].max, 20.0 * PI / 180.0, 1e-15, "20 deg");
        CHECK_REL(P.act[ch].time_constant, 0.1, 1e-15, "0.1 s lag on every channel (ref)");
    }
    CHECK(P.crossflow.kind == CF_TABLE && P.crossflow.law == CF_TWO_CD && P.crossflow.nstations == 11,
          "table, two-Cd law, 11 stations");
    CHECK(P.enable[VF_CROSSFLOW] == 1, "cross-flow on");
    CHECK(P.crossflow.cdy == 0.5 && P.crossflow.cdz == 0.6, "Cdy Cdz");
    CHECK(P.crossflow.st_x[0] == -2.65 && P.crossflow.st_x[10] == 2.65 && P.crossflow.st_h[5] == 0.53,
          "stations");
    CHECK(P.nterms == 78, "terms %d", P.nterms);

    /* units of nondim entries */
    long iy = coeffset_find(cs, "Yr");
    CHECK(iy >= 0 && coeffset_nondim_scale(cs, (size_t)iy) == 3, "Yr k = 3");
    CHECK(iy >= 0 && strcmp(coeffset_unit(cs, (size_t)iy), "") == 0, "nondim has no SI unit");
    CHECK(iy >= 0 && strstr(coeffset_description(cs, (size_t)iy), "rho/2 L^3"), "description names k");

    /* traceability and coverage: every numeric CSV row is in the set unless left out on purpose */
    static const char *const unit_exempt[] = {"eta_gain", NULL}; /* CSV "s*m/rad" is dimensionally wrong */
    int traced = csvt_trace(cs, &T, NULL, unit_exempt);
    CHECK(traced == (int)coeffset_count(cs), "traced %d of %zu", traced, coeffset_count(cs));
    static const char *const left_out[] = {"mass", "Kprop", "Xdbdb2", "u_steady_1500rpm_derived",
                                           "delta_bs_max", "crossflow_dx", NULL};
    for (int i = 0; i < T.n; i++) {
        char *end;
        strtod(T.row[i].value, &end);
        if (end == T.row[i].value || *end) continue; /* text rows */
        int out = 0;
        for (const char *const *l = left_out; *l; l++) out |= strcmp(*l, T.row[i].name) == 0;
        CHECK(out || coeffset_find(cs, T.row[i].name) >= 0, "CSV row %s not in the set", T.row[i].name);
    }

    /* override in the source's terms: doubling Yr doubles its term */
    double before = 0.0, after = 0.0;
    for (int i = 0; i < P.nterms; i++)
        if (P.terms[i].dof == 1 && P.terms[i].nfactors == 2 && P.terms[i].factor[0] == TF_U &&
            P.terms[i].factor[1] == TF_R) before = P.terms[i].coeff;
    CHECK_REL(before, 0.03 * r3, 1e-14, "Yr u r = r3 Yr");
    CHECK(coeffset_set(cs, (size_t)iy, 0.06, err, sizeof err) == 0, "set Yr");
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "rebuild");
    for (int i = 0; i < P.nterms; i++)
        if (P.terms[i].dof == 1 && P.terms[i].nfactors == 2 && P.terms[i].factor[0] == TF_U &&
            P.terms[i].factor[1] == TF_R) after = P.terms[i].coeff;
    CHECK_REL(after, 2.0 * before, 1e-14, "override scales by r3");
    long il = coeffset_find(cs, "L");
    CHECK(coeffset_set(cs, (size_t)il, 0.0, err, sizeof err) == -1, "L = 0 refused");
    coeffset_free(cs);
    return tu_finish("test_coeffset_nps");
}
