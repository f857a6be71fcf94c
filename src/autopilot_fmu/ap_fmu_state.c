/* Autopilot FMU: FMU states (the blob handling is src/fmi/fmi_states.c). The image holds every
 * table variable (parameters, inputs, outputs) and the controller's internal state
 * (integrals, rate history, guidance leg), so a replay from a state is bit-identical. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ap_fmu.h"
#include "fmi_states.h"

#define STATE_MAGIC "AUVAPST1"
#define STATE_VERSION 2u
#define BLOB_TAG 0x5453504155414c42ULL

typedef struct {
    int mode;
    ap_fmu_data d;
    double t_start, t;
    int init_dirty, par_dirty;
} saved;

static void w_pid(fmic_writer *w, const ap_pid_state *p)
{
    fmic_w_f64(w, p->integ);
    fmic_w_f64(w, p->out);
    fmic_w_u32(w, (uint32_t)(int32_t)p->saturated);
}

static void r_pid(fmic_reader *r, ap_pid_state *p)
{
    p->integ = fmic_r_f64(r);
    p->out = fmic_r_f64(r);
    p->saturated = (int)(int32_t)fmic_r_u32(r);
}

#define W_REAL(x) fmic_w_f64(w, d->x);
#define W_INTEGER(x) fmic_w_u32(w, (uint32_t)(int32_t)d->x);
#define W_BOOLEAN(x) fmic_w_u32(w, (uint32_t)(d->x != 0));
#define W_STRING(x) fmic_w_str(w, d->x);

static void write_state(const fmic_base *b, fmic_writer *w)
{
    const ap_instance *I = (const ap_instance *)b;
    const ap_fmu_data *d = &I->d;
    fmic_w_u32(w, (uint32_t)I->base.state);
    fmic_w_u32(w, (uint32_t)AP_NVARS);
#define AP_VAR(NM, VR, TY, CA, VA, IN, UN, DU, DE, WH) W_##TY(WH)
#include "ap_variables.def"
#undef AP_VAR
    const ap_loops_state *L = &d->st.loops;
    w_pid(w, &L->depth);
    w_pid(w, &L->pitch);
    w_pid(w, &L->heading);
    w_pid(w, &L->speed);
    fmic_w_f64(w, L->depth_rate.prev);
    fmic_w_f64(w, L->depth_rate.rate);
    fmic_w_u32(w, (uint32_t)L->depth_rate.primed);
    fmic_w_f64(w, L->theta_cmd);
    const ap_los_state *S = &d->st.los;
    fmic_w_u32(w, (uint32_t)S->started);
    fmic_w_u32(w, (uint32_t)S->active);
    fmic_w_u32(w, (uint32_t)S->complete);
    fmic_w_f64(w, S->x0);
    fmic_w_f64(w, S->y0);
    fmic_w_f64(w, S->hold_heading);
    const ap_mnv_state *Z = &d->st.mnv;
    fmic_w_f64(w, Z->time);
    fmic_w_u32(w, (uint32_t)Z->executed);
    fmic_w_u32(w, (uint32_t)(int32_t)Z->side);
    fmic_w_u32(w, (uint32_t)Z->switches);
    fmic_w_f64(w, Z->ref);
    fmic_w_f64(w, Z->neutral);
    fmic_w_u64(w, (uint64_t)d->st.samples);
    fmic_w_f64(w, I->t_start);
    fmic_w_f64(w, I->t);
    fmic_w_u32(w, (uint32_t)I->init_dirty);
    fmic_w_u32(w, (uint32_t)I->par_dirty);
}

static int is_mode(uint32_t m)
{
    return m == FMIC_INSTANTIATED || m == FMIC_INIT_MODE || m == FMIC_STEP_COMPLETE ||
           m == FMIC_STEP_FAILED || m == FMIC_TERMINATED || m == FMIC_ERROR;
}

#define R_REAL(x) d->x = fmic_r_f64(&r); finite &= isfinite(d->x) != 0;
#define R_INTEGER(x) d->x = (int)(int32_t)fmic_r_u32(&r);
#define R_BOOLEAN(x) d->x = fmic_r_u32(&r) != 0;
#define R_STRING(x) fmic_r_str(&r, d->x, AP_FILE_MAX - 1);

static int check_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen);

const fmic_state_codec ap_state_codec = {STATE_MAGIC, STATE_VERSION, ap_fmu_guid, BLOB_TAG,
                                       write_state, check_state};

/* Parses and checks a serialized state into s; 0, or -1 with err. */
static int parse_state(const void *buf, size_t len, saved *s, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    fmic_reader r;
    if (fmic_state_open(&ap_state_codec, buf, len, &r, err, errlen) != 0)
        return -1;
    uint32_t mode = fmic_r_u32(&r), nvars = fmic_r_u32(&r);
    if (r.bad || !is_mode(mode) || nvars != AP_NVARS) {
        snprintf(err, errlen, "state does not fit this FMU (mode %u, %u variables)",
                 (unsigned)mode, (unsigned)nvars);
        return -1;
    }
    s->mode = (int)mode;
    ap_fmu_data *d = &s->d;
    int finite = 1;
#define AP_VAR(NM, VR, TY, CA, VA, IN, UN, DU, DE, WH) R_##TY(WH)
#include "ap_variables.def"
#undef AP_VAR
    ap_loops_state *L = &d->st.loops;
    r_pid(&r, &L->depth);
    r_pid(&r, &L->pitch);
    r_pid(&r, &L->heading);
    r_pid(&r, &L->speed);
    L->depth_rate.prev = fmic_r_f64(&r);
    L->depth_rate.rate = fmic_r_f64(&r);
    L->depth_rate.primed = fmic_r_u32(&r) != 0;
    L->theta_cmd = fmic_r_f64(&r);
    ap_los_state *S = &d->st.los;
    S->started = fmic_r_u32(&r) != 0;
    S->active = (int)fmic_r_u32(&r);
    S->complete = fmic_r_u32(&r) != 0;
    S->x0 = fmic_r_f64(&r);
    S->y0 = fmic_r_f64(&r);
    S->hold_heading = fmic_r_f64(&r);
    ap_mnv_state *Z = &d->st.mnv;
    Z->time = fmic_r_f64(&r);
    Z->executed = fmic_r_u32(&r) != 0;
    Z->side = (int)(int32_t)fmic_r_u32(&r);
    Z->switches = (int)fmic_r_u32(&r);
    Z->ref = fmic_r_f64(&r);
    Z->neutral = fmic_r_f64(&r);
    d->st.samples = (long long)fmic_r_u64(&r);
    s->t_start = fmic_r_f64(&r);
    s->t = fmic_r_f64(&r);
    s->init_dirty = fmic_r_u32(&r) != 0;
    s->par_dirty = fmic_r_u32(&r) != 0;
    if (r.bad || r.pos != r.len) {
        snprintf(err, errlen, "serialized state is malformed");
        return -1;
    }
    /* values a corrupted-but-checksummed buffer must not smuggle in */
    const double internal[] = {L->depth.integ, L->depth.out, L->pitch.integ, L->pitch.out,
                               L->heading.integ, L->heading.out, L->speed.integ, L->speed.out,
                               L->depth_rate.prev, L->depth_rate.rate, L->theta_cmd, S->x0,
                               S->y0, S->hold_heading, Z->time, Z->ref, Z->neutral,
                               s->t_start, s->t};
    for (size_t i = 0; i < sizeof internal / sizeof internal[0]; i++)
        finite &= isfinite(internal[i]) != 0;
    if (!finite) {
        snprintf(err, errlen, "serialized state holds non-finite values");
        return -1;
    }
    if (d->par.wp.count < 0 || d->par.wp.count > AP_MAX_WAYPOINTS || S->active < 0 ||
        S->active >= AP_MAX_WAYPOINTS || d->st.samples < 0 ||
        (S->started && d->par.mode == AP_MODE_WAYPOINT && S->active >= d->par.wp.count)) {
        snprintf(err, errlen, "serialized state holds out-of-range waypoint data");
        return -1;
    }
    if ((Z->side != 1 && Z->side != -1) || Z->switches < 0) {
        snprintf(err, errlen, "serialized state holds out-of-range manoeuvre data");
        return -1;
    }
    if ((s->mode == FMIC_STEP_COMPLETE || s->mode == FMIC_STEP_FAILED) && !s->par_dirty &&
        ap_params_check(&d->par, err, errlen) != 0)
        return -1;
    return 0;
}

static void apply_state(ap_instance *I, const saved *s)
{
    I->d = s->d;
    I->t_start = s->t_start;
    I->t = s->t;
    I->init_dirty = s->init_dirty;
    I->par_dirty = s->par_dirty;
    I->base.state = s->mode;
}

/* Parses s out of an image; 0, or -1 with err. */
static int parse_alloc(const void *buf, size_t len, saved **s, char *err, size_t errlen)
{
    *s = malloc(sizeof **s);
    if (!*s) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (parse_state(buf, len, *s, err, errlen) != 0) {
        free(*s);
        *s = NULL;
        return -1;
    }
    return 0;
}

static int check_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen)
{
    (void)b;
    saved *s;
    if (parse_alloc(buf, len, &s, err, errlen) != 0)
        return -1;
    free(s);
    return 0;
}

int ap_set_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen)
{
    saved *s;
    if (parse_alloc(buf, len, &s, err, errlen) != 0)
        return -1;
    apply_state((ap_instance *)b, s);
    free(s);
    return 0;
}
