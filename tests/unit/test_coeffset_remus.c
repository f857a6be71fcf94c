/* REMUS 100 coefficient sets (resources/remus100.xml, remus100_liftdrag.xml): they load,
 * build and prepare; SI conversions and derived values match hand calculations from the
 * thesis numbers; every entry is traceable to the data CSV; the Kirchhoff added-mass terms
 * built from the set's M_A reproduce Prestero's printed added-mass cross coefficients (read
 * from the CSV); fin and propeller forces have the documented signs and sizes; overrides
 * propagate through references and are range-checked. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/coeffset.h"
#include "test_coeffset_csv.h"

static const double PI = 3.14159265358979323846;
static vehicle_params P;
static csvt_table T;

static double csv(const char *name)
{
    const csvt_row *r = csvt_find(&T, name);
    CHECK(r != NULL, "CSV row %s missing", name);
    return r ? atof(r->value) : NAN;
}

static double entry(const coeffset *cs, const char *name)
{
    long i = coeffset_find(cs, name);
    CHECK(i >= 0, "entry %s missing", name);
    return i >= 0 ? coeffset_value(cs, (size_t)i) : NAN;
}

static const veh_term *find_term(const vehicle_params *p, int dof, int family, int nf,
                                 const int *factors, int skip)
{
    for (int i = 0; i < p->nterms; i++) {
        const veh_term *t = &p->terms[i];
        if (t->dof != dof || t->family != family || t->nfactors != nf) continue;
        int same = 1;
        for (int k = 0; k < nf; k++) same &= t->factor[k] == factors[k];
        if (same && skip-- == 0) return t;
    }
    return NULL;
}

/* Generalized force of one family at body velocity nu with fin commands and propeller n. */
static void family_force(const vehicle_params *p, int family, const double nu[6], double dr,
                         double ds, double n, double out[6])
{
    double x[VEH_NSTATE];
    const double deep[3] = {0.0, 0.0, 10.0}; /* the submerged forces: far from the surface */
    vehicle_state_from_euler(x, deep, 0.0, 0.0, 0.0, nu);
    vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.delta_cmd[FIN_RUDDER] = dr;
    in.delta_cmd[FIN_STERN] = ds;
    in.n = n;
    vehicle_forces f;
    vehicle_forces_eval(p, x, &in, &f);
    for (int k = 0; k < 6; k++) out[k] = f.tau[family][k];
}

static void test_coefficient_form(void)
{
    char err[1024];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100.xml", NULL, err, sizeof err);
    CHECK(cs != NULL, "load remus100.xml: %s", err);
    if (!cs) return;
    CHECK(strcmp(coeffset_vehicle(cs), "REMUS100") == 0, "vehicle %s", coeffset_vehicle(cs));
    CHECK(strstr(coeffset_source(cs), "Prestero") != NULL, "source %s", coeffset_source(cs));
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "to_params: %s", err);
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);

    /* rigid body and hydrostatics: m = W/g, Vol = B/(rho g) */
    CHECK_REL(P.m, 299.0 / 9.81, 1e-15, "m = W/g");
    CHECK_REL(P.m, csv("m"), 2e-4, "m vs the CSV's rounded m");
    CHECK_NEAR(P.rG[2], 0.0196, 0.0, "zG");
    CHECK_NEAR(P.Ixx, 0.177, 0.0, "Ixx");
    CHECK(P.rho.n == 1 && P.rho.value[0] == 1030.0, "rho profile n=%d %g", P.rho.n, P.rho.value[0]);
    CHECK(P.volume.n == 1, "volume rows %d", P.volume.n);
    CHECK_REL(P.volume.value[0], 306.0 / (1030.0 * 9.81), 1e-15, "Vol = B/(rho g)");

    /* SI conversions */
    CHECK_REL(entry(cs, "delta_max"), 13.6 * PI / 180.0, 1e-15, "13.6 deg in rad");
    long idm = coeffset_find(cs, "delta_max");
    if (idm >= 0) {
        CHECK(strcmp(coeffset_unit(cs, (size_t)idm), "rad") == 0, "unit %s", coeffset_unit(cs, (size_t)idm));
        CHECK(strcmp(coeffset_display_unit(cs, (size_t)idm), "deg") == 0, "display unit");
        CHECK_REL(coeffset_display_factor(cs, (size_t)idm), 180.0 / PI, 1e-15, "deg factor");
        int ex[8];
        coeffset_unit_exponents(cs, (size_t)idm, ex);
        CHECK(ex[7] == 1 && ex[0] == 0 && ex[1] == 0 && ex[2] == 0, "rad exponents");
    }
    CHECK_REL(entry(cs, "n_nominal"), 25.0, 1e-15, "1500 rpm = 25 rev/s");
    long inn = coeffset_find(cs, "n_nominal");
    if (inn >= 0) {
        CHECK(strcmp(coeffset_unit(cs, (size_t)inn), "1/s") == 0, "n unit %s", coeffset_unit(cs, (size_t)inn));
        CHECK(strcmp(coeffset_display_unit(cs, (size_t)inn), "rpm") == 0, "rpm display");
        CHECK_REL(coeffset_display_factor(cs, (size_t)inn), 60.0, 1e-15, "rpm factor");
    }
    long iy = coeffset_find(cs, "Yuudr"), ix = coeffset_find(cs, "Xprop");
    if (iy >= 0 && ix >= 0) {
        CHECK(strcmp(coeffset_unit(cs, (size_t)iy), "kg/(m*rad)") == 0, "Yuudr unit %s", coeffset_unit(cs, (size_t)iy));
        CHECK(strcmp(coeffset_unit(cs, (size_t)ix), "kg*m/s^2") == 0, "Xprop unit %s", coeffset_unit(cs, (size_t)ix));
        CHECK(strcmp(coeffset_display_unit(cs, (size_t)ix), "") == 0, "N needs no display unit");
        int ex[8];
        coeffset_unit_exponents(cs, (size_t)iy, ex);
        CHECK(ex[0] == 1 && ex[1] == -1 && ex[2] == 0 && ex[7] == -1, "Yuudr exponents");
    }

    /* actuators: one delta_max for both channels (ref), ideal, no bow planes */
    CHECK_REL(P.act[FIN_RUDDER].max, 13.6 * PI / 180.0, 1e-15, "rudder max");
    CHECK_REL(P.act[FIN_STERN].max, 13.6 * PI / 180.0, 1e-15, "stern max");
    CHECK(P.act[FIN_RUDDER].time_constant == 0.0 && P.act[FIN_RUDDER].rate_limit == 0.0, "ideal");
    CHECK(P.fin_channel_present[FIN_RUDDER] && P.fin_channel_present[FIN_STERN] &&
          !P.fin_channel_present[FIN_BOW], "channels present");

    /* propeller derived from Xprop, Kprop at 1500 rpm */
    CHECK(P.has_propeller, "has propeller");
    CHECK_REL(P.prop.T_nn * 25.0 * 25.0, 3.86, 1e-14, "T_nn n0^2 = Xprop");
    CHECK_REL(P.prop.Q_nn * 25.0 * 25.0, 0.543, 1e-14, "Q_nn n0^2 = |Kprop|");
    CHECK(P.prop.hand == -1.0, "hand %g", P.prop.hand);
    CHECK_NEAR(P.prop.X_uu, -1.62, 0.0, "X_uu");
    CHECK(P.prop.race_model == 0, "no race model");
    /* steady speed at 1500 rpm: Xprop = -Xuu u^2 -> 1.544 m/s, the thesis' u_nominal 1.54 */
    CHECK_NEAR(sqrt(P.prop.T_nn / -P.prop.X_uu) * 25.0, csv("u_nominal"), 0.005, "steady speed");

    /* added mass: M_A = -coefficient, symmetric fill */
    CHECK_NEAR(P.MA[0][0], 0.93, 1e-15, "MA11");
    CHECK_NEAR(P.MA[1][1], 35.5, 1e-15, "MA22");
    CHECK_NEAR(P.MA[1][5], -1.93, 1e-15, "MA26 = -Yrdot");
    CHECK_NEAR(P.MA[5][1], -1.93, 1e-15, "MA62 = -Nvdot");
    CHECK_NEAR(P.MA[2][4], 1.93, 1e-15, "MA35 = -Zqdot");
    CHECK_NEAR(P.MA[4][2], 1.93, 1e-15, "MA53 = -Mwdot");
    CHECK_NEAR(P.MA[3][3], 0.0704, 1e-15, "MA44 = -Kpdot (adjusted)");
    CHECK_NEAR(P.MA[4][4], 4.88, 1e-15, "MA55");
    CHECK_NEAR(P.MA[0][1], 0.0, 0.0, "MA12");
    CHECK(P.added_mass_coriolis_in_terms == 0, "Kirchhoff on");

    /* the Kirchhoff F_I2 from this M_A is Prestero's printed added-mass cross terms */
    {
        const double u = 1.3, w = 0.21, q = 0.17;
        double nu[6] = {u, 0.0, w, 0.0, q, 0.0}, f[6];
        family_force(&P, VF_ADDED_MASS, nu, 0, 0, 0, f);
        CHECK_REL(f[0], csv("Xwq") * w * q + csv("Xqq") * q * q, 1e-12, "X = Xwq w q + Xqq q^2");
        CHECK_REL(f[2], csv("Zuqa") * u * q, 1e-12, "Z = Zuqa u q");
        CHECK_REL(f[4], csv("Muwa") * u * w + csv("Muqa") * u * q, 2e-3, "M = Muwa u w + Muqa u q");
        const double v = -0.18, r = 0.11;
        double nu2[6] = {u, v, 0.0, 0.0, 0.0, r};
        family_force(&P, VF_ADDED_MASS, nu2, 0, 0, 0, f);
        CHECK_REL(f[0], csv("Xvr") * v * r + csv("Xrr") * r * r, 1e-12, "X = Xvr v r + Xrr r^2");
        CHECK_REL(f[1], csv("Yura") * u * r, 1e-12, "Y = Yura u r");
        CHECK_REL(f[5], csv("Nuva") * u * v + csv("Nura") * u * r, 2e-3, "N = Nuva u v + Nura u r");
    }

    /* terms: 9 drag + 10 lift + 4 fins, and none of the added-mass parts */
    CHECK(P.nterms == 23, "nterms %d", P.nterms);
    static const char *const excluded[] = {"Xwq", "Xqq", "Xvr", "Xrr", "Ywp", "Ypq", "Zvp", "Zrp",
        "Mvp", "Mrp", "Nwp", "Npq", "Yur", "Zuq", "Muw", "Muq", "Nuv", "Nur", "Yura", "Zuqa",
        "Muwa", "Muqa", "Nuva", "Nura", NULL};
    for (const char *const *e = excluded; *e; e++)
        CHECK(coeffset_find(cs, *e) < 0, "%s must not be in the set (it comes from M_A)", *e);
    {
        const int vabsv[2] = {TF_V, TF_ABS_V}, uw[2] = {TF_U, TF_W}, uudr[3] = {TF_U, TF_U, TF_DR};
        const veh_term *t = find_term(&P, 1, VF_DAMPING, 2, vabsv, 0);
        CHECK(t && t->coeff == -1310.0, "Yvv v|v| = -1310 (adjusted)");
        double muw = 0.0;
        for (int k = 0; k < 2; k++) {
            t = find_term(&P, 4, VF_DAMPING, 2, uw, k);
            CHECK(t != NULL, "M u w term %d", k);
            if (t) muw += t->coeff;
        }
        CHECK_NEAR(muw + csv("Muwa"), csv("Muw"), 0.03, "Muwl + Muwf + Muwa = printed Muw (3 digits)");
        t = find_term(&P, 1, VF_FINS, 3, uudr, 0);
        CHECK(t && t->coeff == 9.64, "Yuudr u u delta_r in family fins");
    }

    /* end to end: fin and propulsion forces */
    {
        const double u = 1.5, d = 0.1;
        double nu[6] = {u, 0, 0, 0, 0, 0}, f[6];
        family_force(&P, VF_FINS, nu, d, 0.0, 0.0, f);
        CHECK_REL(f[1], 9.64 * u * u * d, 1e-14, "Y fins = Yuudr u^2 dr (> 0)");
        CHECK_REL(f[5], -6.15 * u * u * d, 1e-14, "N fins = Nuudr u^2 dr (< 0: to port)");
        family_force(&P, VF_FINS, nu, 0.0, d, 0.0, f);
        CHECK_REL(f[2], -9.64 * u * u * d, 1e-14, "Z fins (< 0)");
        CHECK_REL(f[4], -6.15 * u * u * d, 1e-14, "M fins (< 0: dives)");
        family_force(&P, VF_PROPULSION, nu, 0.0, 0.0, 25.0, f);
        CHECK_REL(f[0], 3.86 - 1.62 * u * u, 1e-13, "X propulsion at 1500 rpm");
        CHECK_REL(f[3], -0.543, 1e-13, "K propulsion = Kprop");
    }

    /* cross-flow: Myring hull, off by default, and it prepares when switched on */
    CHECK(P.crossflow.kind == CF_MYRING && P.crossflow.law == CF_SINGLE_CD, "Myring single");
    CHECK(P.enable[VF_CROSSFLOW] == 0, "cross-flow disabled by default");
    CHECK_NEAR(P.crossflow.cd, 1.1, 0.0, "cd");
    CHECK_NEAR(P.crossflow.x_nose, 0.61, 0.0, "x_nose = x_b2");
    CHECK_NEAR(P.crossflow.my_theta, 0.436, 0.0, "theta");
    P.enable[VF_CROSSFLOW] = 1;
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare with cross-flow: %s", err);

    /* traceability */
    static const char *const unit_exempt[] = {NULL};
    int traced = csvt_trace(cs, &T, NULL, unit_exempt);
    CHECK(traced == (int)coeffset_count(cs), "traced %d of %zu", traced, coeffset_count(cs));
    static const char *const required[] = {"W", "g", "zg", "Ixx", "Iyy", "Izz", "B", "rho",
        "Xudot", "Yvdot", "Yrdot", "Zwdot", "Zqdot", "Kpdot", "Mwdot", "Mqdot", "Nvdot", "Nrdot",
        "Yvv", "Yrr", "Zww", "Zqq", "Kpp", "Mww", "Mqq", "Nvv", "Nrr", "Yuv", "Yurf", "Zuw",
        "Zuqf", "Muwl", "Muwf", "Muqf", "Nuvl", "Nuvf", "Nurf", "Yuudr", "Zuuds", "Muuds",
        "Nuudr", "Xprop", "Kprop", "n_nominal", "Xuu", "delta_max", "cdc_cylinder_crossflow",
        "myring_a", "myring_b", "myring_c", "myring_d", "x_b2", NULL};
    for (const char *const *r = required; *r; r++) CHECK(coeffset_find(cs, *r) >= 0, "missing %s", *r);

    /* overrides: SI in, range-checked, propagate through ref and derivations */
    coeffset *c2 = coeffset_clone(cs);
    CHECK(c2 != NULL, "clone");
    if (c2) {
        long i = coeffset_find(c2, "delta_max");
        CHECK(coeffset_set(c2, (size_t)i, 0.3, err, sizeof err) == 0, "set delta_max: %s", err);
        CHECK(coeffset_set(c2, (size_t)i, 1.6, err, sizeof err) == -1 && strstr(err, "delta_max"),
              "92 deg refused: %s", err);
        CHECK(coeffset_set(c2, (size_t)i, NAN, err, sizeof err) == -1, "NaN refused");
        i = coeffset_find(c2, "Xuu");
        CHECK(coeffset_set(c2, (size_t)i, 1.0, err, sizeof err) == -1 && strstr(err, "<= 0"),
              "positive Xuu refused: %s", err);
        i = coeffset_find(c2, "W");
        CHECK(coeffset_set(c2, (size_t)i, 300.0, err, sizeof err) == 0, "set W");
        i = coeffset_find(c2, "n_nominal");
        CHECK(coeffset_set(c2, (size_t)i, 20.0, err, sizeof err) == 0, "set n_nominal");
        vehicle_params *p2 = malloc(sizeof *p2);
        CHECK(p2 && coeffset_to_params(c2, p2, err, sizeof err) == 0, "to_params after set: %s", err);
        if (p2) {
            CHECK(p2->act[FIN_RUDDER].max == 0.3 && p2->act[FIN_STERN].max == 0.3, "ref propagates");
            CHECK_REL(p2->m, 300.0 / 9.81, 1e-15, "m follows W");
            CHECK_REL(p2->prop.T_nn * 400.0, 3.86, 1e-14, "T_nn follows n_nominal");
        }
        free(p2);
        CHECK(coeffset_value(cs, (size_t)coeffset_find(cs, "W")) == 299.0, "original untouched");
        coeffset_free(c2);
    }
    coeffset_free(cs);
}

static void test_liftdrag_form(void)
{
    char err[1024];
    coeffset *cs = coeffset_load(AUV_RESOURCES_DIR "/remus100_liftdrag.xml", NULL, err, sizeof err);
    CHECK(cs != NULL, "load remus100_liftdrag.xml: %s", err);
    if (!cs) return;
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "to_params: %s", err);
    CHECK(vehicle_prepare(&P, err, sizeof err) == 0, "prepare: %s", err);
    CHECK(P.nfins == 4, "four fins, got %d", P.nfins);
    CHECK(P.nterms == 13, "9 drag + 4 body-lift terms, got %d", P.nterms);
    static const char *const gone[] = {"Yuudr", "Zuuds", "Muuds", "Nuudr", "Yurf", "Zuqf", "Muwf",
                                       "Nuvf", "Muqf", "Nurf", NULL};
    for (const char *const *g = gone; *g; g++) CHECK(coeffset_find(cs, *g) < 0, "%s present", *g);
    int nr = 0, ns = 0;
    for (int i = 0; i < P.nfins; i++) {
        const veh_fin *f = &P.fins[i];
        CHECK_NEAR(f->r[0], -0.638, 0.0, "fin at x_finpost");
        CHECK_NEAR(f->area, 0.00665, 0.0, "S_fin");
        CHECK_NEAR(f->cl_alpha, 3.12, 0.0, "CL_alpha");
        CHECK(f->alpha_stall == 0.0 && f->cd0 == 0.0 && f->cd_k == 0.0, "no stall, no drag data");
        double span = fabs(f->r[1]) + fabs(f->r[2]);
        CHECK_NEAR(span, 0.1172, 1e-15, "span position a_fin_roll_mean");
        if (f->channel == FIN_RUDDER) {
            nr++;
            CHECK(f->axis[2] == 1.0 && f->r[1] == 0.0, "rudder axis +z");
        }
        if (f->channel == FIN_STERN) {
            ns++;
            CHECK(f->axis[1] == 1.0 && f->r[2] == 0.0, "stern axis +y");
        }
    }
    CHECK(nr == 2 && ns == 2, "two rudder and two stern fins");

    /* same signs as the coefficient form; size rho/2 CL_alpha S u^2 delta per fin */
    const double u = 1.5, d = 0.1, pair = 2.0 * 0.5 * 1030.0 * 3.12 * 0.00665 * u * u * d;
    double nu[6] = {u, 0, 0, 0, 0, 0}, f[6];
    family_force(&P, VF_FINS, nu, d, 0.0, 0.0, f);
    CHECK_REL(f[1], pair, 1e-12, "Y of the rudder pair (> 0 like Yuudr)");
    CHECK_REL(f[5], -0.638 * pair, 1e-12, "N = x_finpost Y (< 0: to port)");
    CHECK_NEAR(f[3], 0.0, 1e-12, "no roll from the symmetric pair");
    CHECK_NEAR(f[0], 0.0, 1e-12, "no drag data: X = 0");
    family_force(&P, VF_FINS, nu, 0.0, d, 0.0, f);
    CHECK_REL(f[2], -pair, 1e-12, "Z of the stern planes (< 0 like Zuuds)");
    CHECK_REL(f[4], -0.638 * pair, 1e-12, "M (< 0: dives)");
    CHECK_REL(pair / (9.64 * u * u * d), 2.217, 1e-3, "the documented factor 2.2 vs Yuudr");

    static const char *const extra[] = {"upper_rudder_y", "lower_rudder_y", "port_stern_plane_z",
                                        "starboard_stern_plane_z", NULL};
    int traced = csvt_trace(cs, &T, extra, NULL);
    CHECK(traced == (int)coeffset_count(cs) - 4, "traced %d of %zu", traced, coeffset_count(cs));

    /* one S_fin for four fins */
    long i = coeffset_find(cs, "S_fin");
    CHECK(coeffset_set(cs, (size_t)i, 0.01, err, sizeof err) == 0, "set S_fin");
    CHECK(coeffset_set(cs, (size_t)i, -0.01, err, sizeof err) == -1, "negative area refused");
    CHECK(coeffset_to_params(cs, &P, err, sizeof err) == 0, "rebuild: %s", err);
    for (int k = 0; k < P.nfins; k++) CHECK(P.fins[k].area == 0.01, "fin %d area follows S_fin", k);
    coeffset_free(cs);
}

int main(void)
{
    CHECK(csvt_load(AUV_TEST_DATA_DIR "/remus100_prestero.csv", &T) == 0 && T.n > 100,
          "read the CSV copy (%d rows)", T.n);
    test_coefficient_form();
    test_liftdrag_form();
    return tu_finish("test_coeffset_remus");
}
