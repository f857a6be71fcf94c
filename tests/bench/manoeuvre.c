/* The benchmark manoeuvre and its fixed-step RK4 twin (see manoeuvre.h). */
#include "manoeuvre.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "model/trim.h"
#include "sim/vehicle_sim.h"

/* Turns in alternating directions, a diving and a climbing turn. The rudder is never left
 * at its trim value: REMUS 100's straight run is directionally unstable in this model
 * (sway-yaw eigenvalue about +0.9 1/s), so a straight open-loop leg would amplify round-off
 * into an arbitrary turn and no end-point comparison could mean anything. */
static const man_event schedule[] = {
    {0.0, 0.10, 0.0},    {60.0, -0.10, 0.0},  {120.0, 0.15, 0.02}, {200.0, -0.15, -0.02},
    {280.0, 0.06, 0.0},  {360.0, -0.20, 0.02}, {450.0, 0.10, -0.02}, {540.0, -0.06, 0.0},
};

const char *const man_output_names[MAN_NOUT] = {"x", "y", "z", "phi", "theta", "psi",
                                                "u", "v", "w", "p",   "q",     "r"};

size_t man_schedule(const man_event **ev)
{
    *ev = schedule;
    return sizeof schedule / sizeof schedule[0];
}

int man_model_init(man_model *m, const char *set_path, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    coeffset *cs = coeffset_load(set_path, NULL, err, errlen);
    if (!cs)
        return -1;
    vehicle_params set;
    int rc = -1;
    m->sim = malloc(sizeof *m->sim);
    if (!m->sim) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    if (vsim_init(m->sim, NULL, NULL, err, errlen) != 0) {
        free(m->sim);
        m->sim = NULL;
        goto done;
    }
    /* the parameters the FMU runs: the set completed by the sim's defaults */
    vsim_settings st;
    if (coeffset_to_params(cs, &set, err, errlen) != 0)
        goto done;
    vsim_settings_defaults(&set, &st);
    if (vsim_build(m->sim, &set, &st, err, errlen) != 0)
        goto done;
    m->p = &m->sim->params;
    vehicle_inputs zero;
    memset(&zero, 0, sizeof zero);
    veh_trim tr;
    if (vehicle_trim(m->p, MAN_SPEED, &zero, &tr, err, errlen) != 0)
        goto done;
    m->trim_dr = tr.delta[FIN_RUDDER];
    m->trim_ds = tr.delta[FIN_STERN];
    vehicle_inputs cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.n = tr.n;
    for (int c = 0; c < FIN_NCHAN; c++)
        cmd.delta_cmd[c] = tr.delta[c];
    vsim_limit_inputs(m->sim, &cmd, NULL, 0, &m->in0);
    double phi, theta, psi;
    vehicle_state_euler(tr.x, &phi, &theta, &psi);
    const double pos[3] = {0.0, 0.0, MAN_Z0};
    vehicle_state_from_euler(m->x0, pos, phi, theta, psi, tr.x + S_U);
    for (int c = 0; c < FIN_NCHAN; c++)
        m->x0[S_DR + c] = tr.x[S_DR + c];
    rc = 0;
done:
    coeffset_free(cs);
    if (rc != 0)
        man_model_free(m);
    return rc;
}

void man_model_free(man_model *m)
{
    if (m->sim) {
        vsim_free(m->sim);
        free(m->sim);
    }
    m->sim = NULL;
    m->p = NULL;
}

void man_inputs(const man_model *m, double dr, double ds, vehicle_inputs *in)
{
    vehicle_inputs cmd = m->in0;
    cmd.delta_cmd[FIN_RUDDER] = m->trim_dr + dr;
    cmd.delta_cmd[FIN_STERN] = m->trim_ds + ds;
    vsim_limit_inputs(m->sim, &cmd, NULL, 0, in);
}

/* One classical RK4 step of size h at time t. */
static void rk4_step(const vehicle_params *p, vehicle_inputs *in, double t, double h,
                     double x[VEH_NSTATE])
{
    double k1[VEH_NSTATE], k2[VEH_NSTATE], k3[VEH_NSTATE], k4[VEH_NSTATE], y[VEH_NSTATE];
    in->t = t;
    vehicle_derivatives(p, x, in, k1);
    for (int i = 0; i < VEH_NSTATE; i++) y[i] = x[i] + 0.5 * h * k1[i];
    in->t = t + 0.5 * h;
    vehicle_derivatives(p, y, in, k2);
    for (int i = 0; i < VEH_NSTATE; i++) y[i] = x[i] + 0.5 * h * k2[i];
    vehicle_derivatives(p, y, in, k3);
    for (int i = 0; i < VEH_NSTATE; i++) y[i] = x[i] + h * k3[i];
    in->t = t + h;
    vehicle_derivatives(p, y, in, k4);
    for (int i = 0; i < VEH_NSTATE; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

void man_rk4(const man_model *m, double t_end, double h, double x_end[VEH_NSTATE], long *nrhs)
{
    const man_event *ev;
    const size_t nev = man_schedule(&ev);
    double x[VEH_NSTATE];
    memcpy(x, m->x0, sizeof x);
    vehicle_inputs in;
    man_inputs(m, 0.0, 0.0, &in);
    long calls = 0;
    double t = 0.0;
    size_t k = 0;
    while (t < t_end) {
        const double t_next = k < nev && ev[k].t < t_end ? ev[k].t : t_end;
        const long n = (long)ceil((t_next - t) / h - 1e-9);
        if (n > 0) {
            const double hh = (t_next - t) / (double)n;
            for (long i = 0; i < n; i++)
                rk4_step(m->p, &in, t + (double)i * hh, hh, x);
            calls += 4 * n;
        }
        t = t_next;
        if (k < nev && ev[k].t <= t) {
            man_inputs(m, ev[k].dr, ev[k].ds, &in);
            k++;
        }
    }
    memcpy(x_end, x, sizeof x);
    *nrhs = calls;
}

void man_outputs(const double x[VEH_NSTATE], double out[MAN_NOUT])
{
    out[0] = x[S_X];
    out[1] = x[S_Y];
    out[2] = x[S_Z];
    vehicle_state_euler(x, &out[3], &out[4], &out[5]);
    for (int i = 0; i < 6; i++)
        out[6 + i] = x[S_U + i];
}

double man_position_error(const double a[MAN_NOUT], const double b[MAN_NOUT], double *att,
                          double *vel)
{
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    double ea = 0.0, ev = 0.0;
    for (int i = 3; i < 6; i++) {
        const double d = remainder(a[i] - b[i], 2.0 * 3.14159265358979323846);
        ea = fmax(ea, fabs(d));
    }
    for (int i = 6; i < 12; i++)
        ev = fmax(ev, fabs(a[i] - b[i]));
    if (att) *att = ea;
    if (vel) *vel = ev;
    return sqrt(dx * dx + dy * dy + dz * dz);
}
