/* Autopilot.fmu and REMUS100.fmu as a host sees them (the harness library: unzip, strict
 * modelDescription check, dlopen), closed into a loop by a small fixed-step Gauss-Seidel
 * master written here (autopilot first, 0.05 s). The REMUS 100 starts trimmed at 1.54 m/s
 * and the autopilot's integrals start at the vehicle's trim values. Checked: the signs
 * work on the full 6-DOF model (depth step, heading change, the short way round), and the
 * documented promise of the default gains holds: a 5 m depth step inside +-0.1 m within
 * 20 s with < 0.1 m overshoot, a 90 deg heading change inside +-1 deg within 12 s with
 * < 2 deg overshoot. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "fr_instance.h"
#include "fr_model.h"

#define AP_FMU AUV_BINARY_DIR "/fmu/Autopilot.fmu"
#define VEH_FMU AUV_BINARY_DIR "/fmu/REMUS100.fmu"
static const double DEG = 3.14159265358979323846 / 180.0;

static fmi2ValueReference vr_of(const fr_model *m, const char *name)
{
    const fr_variable *v = fr_md_find(&m->md, name);
    CHECK(v != NULL, "%s in %s", name, m->md.model_name);
    return v ? v->vr : 0;
}

/* Signals, in the order of the vehicle outputs the autopilot reads. */
static const char *const SIG[8] = {"x", "y", "z", "theta", "psi", "U", "q", "r"};
static const char *const CMD[3] = {"delta_r", "delta_s", "n"};

typedef struct {
    double t_end;
    double z_cmd, psi_cmd, psi0;
    int jacobi;
    /* results */
    double z_settle, z_over, psi_settle, psi_over, psi_min, z_final, psi_final, U_final;
    double trim_ds, trim_theta;
    int ok;
} loop_run;

static void run_loop(fr_model *ap, fr_model *veh, loop_run *R)
{
    fr_error err;
    fr_instance_options oa = {"autopilot", false, false, false, NULL, false};
    fr_instance_options ov = {"vehicle", false, false, false, NULL, false};
    fr_instance *A = fr_instance_new(&ap->fmu, &ap->md, &oa, &err);
    fr_instance *V = fr_instance_new(&veh->fmu, &veh->md, &ov, &err);
    CHECK(A && V, "instantiate: %s", err.msg);
    R->ok = 0;
    if (!A || !V) { fr_instance_free(A); fr_instance_free(V); return; }
    fmi2ValueReference vo[8], ai[8], ac[3], vi[3];
    for (int i = 0; i < 8; i++) { vo[i] = vr_of(veh, SIG[i]); ai[i] = vr_of(ap, SIG[i]); }
    for (int i = 0; i < 3; i++) { ac[i] = vr_of(ap, CMD[i]); vi[i] = vr_of(veh, CMD[i]); }
    const fmi2ValueReference v_trim = vr_of(veh, "trim_speed"), v_psi0 = vr_of(veh, "psi0");
    const double trim_speed = 1.54;
    int ok = fr_set_real(V, &v_trim, 1, &trim_speed) == fmi2OK;
    ok &= fr_set_real(V, &v_psi0, 1, &R->psi0) == fmi2OK;
    ok &= fr_setup_experiment(V, fmi2True, 1e-6, 0.0, fmi2True, R->t_end) == fmi2OK;
    ok &= fr_enter_initialization_mode(V) == fmi2OK;
    const fmi2ValueReference v_tr[3] = {vr_of(veh, "trim_delta_r"), vr_of(veh, "trim_delta_s"),
                                        vr_of(veh, "trim_theta")};
    double trim[3] = {0, 0, 0};
    ok &= fr_get_real(V, v_tr, 3, trim) == fmi2OK;
    ok &= fr_exit_initialization_mode(V) == fmi2OK;
    R->trim_ds = trim[1];
    R->trim_theta = trim[2];
    const fmi2ValueReference a_par[6] = {vr_of(ap, "depth_cmd"), vr_of(ap, "heading_cmd"),
                                         vr_of(ap, "speed_cmd"), vr_of(ap, "delta_r_trim"),
                                         vr_of(ap, "delta_s_trim"), vr_of(ap, "theta_trim")};
    const double a_val[6] = {R->z_cmd, R->psi_cmd, trim_speed, trim[0], trim[1], trim[2]};
    ok &= fr_set_real(A, a_par, 6, a_val) == fmi2OK;
    ok &= fr_setup_experiment(A, fmi2False, 0.0, 0.0, fmi2True, R->t_end) == fmi2OK;
    ok &= fr_enter_initialization_mode(A) == fmi2OK;
    ok &= fr_exit_initialization_mode(A) == fmi2OK;
    CHECK(ok, "initialization of both FMUs");
    double y[8], u[3];
    ok &= fr_get_real(V, vo, 8, y) == fmi2OK;
    ok &= fr_get_real(A, ac, 3, u) == fmi2OK;
    const double h = 0.05;
    const long N = lround(R->t_end / h);
    R->z_settle = R->psi_settle = 0.0;
    R->z_over = R->psi_over = -1e9;
    R->psi_min = 1e9;
    const double zs = R->z_cmd > 0 ? 1.0 : -1.0;
    const double dpsi = remainder(R->psi_cmd - R->psi0, 2 * 3.14159265358979323846);
    const double ps = dpsi >= 0 ? 1.0 : -1.0;
    for (long k = 0; k < N && ok; k++) {
        const double t = k * h;
        ok &= fr_set_real(A, ai, 8, y) == fmi2OK;
        ok &= fr_do_step(A, t, h, fmi2True) == fmi2OK;
        if (!R->jacobi) ok &= fr_get_real(A, ac, 3, u) == fmi2OK;
        ok &= fr_set_real(V, vi, 3, u) == fmi2OK;
        ok &= fr_do_step(V, t, h, fmi2True) == fmi2OK;
        ok &= fr_get_real(V, vo, 8, y) == fmi2OK;
        if (R->jacobi) ok &= fr_get_real(A, ac, 3, u) == fmi2OK;
        const double te = t + h;
        if (fabs(y[2] - R->z_cmd) > 0.1) R->z_settle = te;
        R->z_over = fmax(R->z_over, zs * (y[2] - R->z_cmd));
        const double e = remainder(y[4] - R->psi_cmd, 2 * 3.14159265358979323846);
        if (fabs(e) > 1.0 * DEG) R->psi_settle = te;
        R->psi_over = fmax(R->psi_over, ps * e);
        /* progress along the intended turn: never goes the long way */
        R->psi_min = fmin(R->psi_min, ps * remainder(y[4] - R->psi0, 2 * 3.14159265358979323846));
    }
    CHECK(ok, "closed loop ran to the end");
    R->z_final = y[2];
    R->psi_final = y[4];
    R->U_final = y[5];
    R->ok = ok;
    fr_terminate(A);
    fr_terminate(V);
    fr_instance_free(A);
    fr_instance_free(V);
}

int main(void)
{
    fr_model ap, veh;
    fr_error err;
    int rc_a = fr_model_open(&ap, AP_FMU, NULL, &err);
    CHECK(rc_a == 0, "harness accepts Autopilot.fmu: %s", err.msg);
    int rc_v = fr_model_open(&veh, VEH_FMU, NULL, &err);
    CHECK(rc_v == 0, "harness opens REMUS100.fmu: %s", err.msg);
    if (rc_a || rc_v) {
        if (!rc_a) fr_model_close(&ap);
        if (!rc_v) fr_model_close(&veh);
        return tu_finish("test_autopilot_host");
    }
    CHECK(ap.md.cs.can_get_and_set_fmu_state && ap.md.cs.can_serialize_fmu_state, "state capabilities");
    CHECK(ap.md.n_vars == 101, "101 variables (%zu)", ap.md.n_vars);

    /* depth step 0 -> 5 m, heading held at 0 */
    loop_run d = {60.0, 5.0, 0.0, 0.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    run_loop(&ap, &veh, &d);
    printf("REMUS100 + Autopilot, Gauss-Seidel 0.05 s: trim delta_s %.3f deg, theta %.3f deg\n",
           d.trim_ds / DEG, d.trim_theta / DEG);
    printf("  depth 0 -> 5 m: inside +-0.1 m after %.2f s, overshoot %.3f m, final %.4f m, "
           "heading within +-1 deg after %.2f s, U %.4f m/s\n", d.z_settle, d.z_over, d.z_final,
           d.psi_settle, d.U_final);
    CHECK(d.ok && d.z_settle < 20.0, "depth step settles within 20 s (%g)", d.z_settle);
    CHECK(d.z_over < 0.1, "depth overshoot < 0.1 m (%g)", d.z_over);
    CHECK_NEAR(d.z_final, 5.0, 0.05, "final depth (the depth integral unwinds over about a minute)");
    CHECK(d.psi_settle == 0.0, "heading within +-1 deg throughout the dive (out until %g s)", d.psi_settle);
    CHECK_NEAR(d.U_final, 1.54, 0.01, "speed held");

    /* the same with a Jacobi master (one step more delay): still inside the band */
    loop_run dj = d;
    dj.jacobi = 1;
    run_loop(&ap, &veh, &dj);
    printf("  Jacobi: depth inside +-0.1 m after %.2f s, overshoot %.3f m\n", dj.z_settle, dj.z_over);
    CHECK(dj.ok && dj.z_settle < 20.0 && dj.z_over < 0.1, "Jacobi depth step (%g s, %g m)",
          dj.z_settle, dj.z_over);

    /* heading change 0 -> 90 deg at constant depth */
    loop_run hd = {60.0, 0.0, 90.0 * DEG, 0.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    run_loop(&ap, &veh, &hd);
    printf("  heading 0 -> 90 deg: inside +-1 deg after %.2f s, overshoot %.2f deg, final %.3f deg, "
           "depth kept within +-0.1 m after %.2f s\n", hd.psi_settle, hd.psi_over / DEG,
           hd.psi_final / DEG, hd.z_settle);
    CHECK(hd.ok && hd.psi_settle < 12.0, "heading settles within 12 s (%g)", hd.psi_settle);
    CHECK(hd.psi_over < 2.0 * DEG, "heading overshoot < 2 deg (%g deg)", hd.psi_over / DEG);

    /* 350 deg -> 10 deg: the short way, through north */
    loop_run sw = {40.0, 0.0, 10.0 * DEG, 350.0 * DEG, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    run_loop(&ap, &veh, &sw);
    printf("  heading 350 -> 10 deg: least progress %.2f deg (must stay > -0.5), inside +-1 deg "
           "after %.2f s\n", sw.psi_min / DEG, sw.psi_settle);
    CHECK(sw.ok && sw.psi_min > -0.5 * DEG, "turns the short way (%g deg)", sw.psi_min / DEG);
    CHECK(sw.psi_settle < 12.0, "reaches 10 deg (%g s)", sw.psi_settle);

    fr_model_close(&ap);
    fr_model_close(&veh);
    return tu_finish("test_autopilot_host");
}
