/* Vehicle FMU: FMU states (the blob handling is fmi_states.c, shared with the autopilot).
 *
 * Replay bit-identity: the state holds the values and the state vector at the last
 * communication point, never CVODE's history. Restoring a state always re-initialises
 * CVODE there, and capturing one (fmi2GetFMUstate) also makes the instance re-initialise at
 * that point before its next step, so the original run and any replay from the state
 * continue from the same restart point with the same calls: bit-identical results. The sea
 * state is not stored: it is rebuilt from the wave parameters of the state, and building it
 * is deterministic. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_identity.h"
#include "fmu_instance.h"
#include "fmi_states.h"

#define STATE_MAGIC "AUVFMUST"
#define STATE_VERSION 3u /* 2: Integer parameters (wave_*) in the value table; 3: interface
                            type (Model Exchange / co-simulation) */
#define BLOB_TAG 0x424f4c4253554d46ULL

/* Everything a state restores, parsed and checked before anything is applied. */
typedef struct {
    int mode;
    int is_me;
    fmu_values vals;
    unsigned char host_set[FMU_NTABLE];
    int enable[VF_COUNT];
    double thr_n[VEH_MAX_THRUSTERS];
    unsigned char *coef_set;
    double *coef_val;
    double t_start, t_stop, tolerance;
    int stop_defined, tolerance_defined;
    double t, x[VEH_NSTATE], last_successful_time;
    int init_dirty;
    unsigned char clamped[CL_COUNT];
} saved;

static void write_state(const fmic_base *b, fmic_writer *w)
{
    const fmu_instance *I = (const fmu_instance *)b;
    fmic_w_u32(w, (uint32_t)I->ncoef);
    fmic_w_u32(w, (uint32_t)I->nthr);
    fmic_w_u32(w, (uint32_t)I->base.state);
    fmic_w_u32(w, (uint32_t)I->base.is_me);
#define FMU_W_REAL(field) fmic_w_f64(w, I->vals.field);
#define FMU_W_INTEGER(field) fmic_w_u32(w, (uint32_t)I->vals.field);
#define FMU_W_BOOLEAN(field) fmic_w_u32(w, (uint32_t)I->vals.field);
#define FMU_W_STRING(field) fmic_w_str(w, I->vals.field.s);
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_W_##type(field)
#include "variables.def"
#undef FMU_VAR
    fmic_w_bytes(w, I->host_set, FMU_NTABLE);
    fmic_w_u32(w, VF_COUNT);
    for (int f = 0; f < VF_COUNT; f++)
        fmic_w_u32(w, (uint32_t)I->enable[f]);
    for (size_t t = 0; t < I->nthr; t++)
        fmic_w_f64(w, I->thr_n[t]);
    fmic_w_bytes(w, I->coef_set, I->ncoef);
    for (size_t i = 0; i < I->ncoef; i++)
        fmic_w_f64(w, I->coef_val[i]);
    fmic_w_f64(w, I->t_start);
    fmic_w_f64(w, I->t_stop);
    fmic_w_u32(w, (uint32_t)I->stop_defined);
    fmic_w_f64(w, I->tolerance);
    fmic_w_u32(w, (uint32_t)I->tolerance_defined);
    fmic_w_f64(w, I->sim.t);
    fmic_w_u32(w, VEH_NSTATE);
    for (int i = 0; i < VEH_NSTATE; i++)
        fmic_w_f64(w, I->sim.x[i]);
    fmic_w_f64(w, I->sim.last_successful_time);
    fmic_w_u32(w, (uint32_t)I->init_dirty);
    fmic_w_bytes(w, I->sim.clamped, CL_COUNT);
}

static int check_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen);

const fmic_state_codec fmu_state_codec = {STATE_MAGIC, STATE_VERSION, fmu_guid, BLOB_TAG,
                                       write_state, check_state};

/* A state an instance of this kind can be in (Model Exchange or co-simulation). */
static int is_mode(uint32_t m, int is_me)
{
    if (m == FMIC_INSTANTIATED || m == FMIC_INIT_MODE || m == FMIC_TERMINATED || m == FMIC_ERROR)
        return 1;
    return is_me ? (m == FMIC_EVENT_MODE || m == FMIC_CT_MODE)
                 : (m == FMIC_STEP_COMPLETE || m == FMIC_STEP_FAILED);
}

static void saved_free(saved *s)
{
    free(s->coef_set);
    free(s->coef_val);
}

/* Inverse of the (uint32_t) cast the writer applies to an int (two's complement). */
static int int_of_u32(uint32_t u)
{
    return u <= (uint32_t)INT_MAX ? (int)u : -(int)(UINT32_MAX - u) - 1;
}

/* Parses and checks a serialized state; 0, or -1 with err (s is then freed). */
static int parse_state(const fmu_instance *I, const void *buf, size_t len, saved *s, char *err,
                       size_t errlen)
{
    memset(s, 0, sizeof *s);
    fmic_reader r;
    if (fmic_state_open(&fmu_state_codec, buf, len, &r, err, errlen) != 0)
        return -1;
    uint32_t ncoef = fmic_r_u32(&r), nthr = fmic_r_u32(&r), mode = fmic_r_u32(&r);
    uint32_t is_me = fmic_r_u32(&r);
    if (!r.bad && is_me != (uint32_t)I->base.is_me) {
        snprintf(err, errlen, "state of a %s instance, this instance is %s",
                 is_me == 1 ? "Model Exchange" : is_me == 0 ? "co-simulation" : "unknown kind of",
                 I->base.is_me ? "Model Exchange" : "co-simulation");
        return -1;
    }
    if (r.bad || ncoef != I->ncoef || nthr != I->nthr || !is_mode(mode, I->base.is_me)) {
        snprintf(err, errlen, "state does not fit this FMU (coefficients %u, thrusters %u, mode %u)",
                 (unsigned)ncoef, (unsigned)nthr, (unsigned)mode);
        return -1;
    }
    s->mode = (int)mode;
    s->is_me = (int)is_me;
    /* what fmi2SetReal refuses (NaN/Inf on an input or parameter) a state must not bring in;
     * outputs and calculated parameters may legitimately hold NaN (no trim yet) */
    enum { FIN_INPUT = 1, FIN_PARAMETER = 1, FIN_OUTPUT = 0, FIN_CALCULATED_PARAMETER = 0 };
    int finite_vals = 1;
#define FMU_R_REAL(field, caus)                                                                   \
    s->vals.field = fmic_r_f64(&r);                                                               \
    if (FIN_##caus && !isfinite(s->vals.field))                                                   \
        finite_vals = 0;
#define FMU_R_INTEGER(field, caus) s->vals.field = int_of_u32(fmic_r_u32(&r));
#define FMU_R_BOOLEAN(field, caus) s->vals.field = fmic_r_u32(&r) != 0;
#define FMU_R_STRING(field, caus) fmic_r_str(&r, s->vals.field.s, FMU_STRING_MAX - 1);
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_R_##type(field, caus)
#include "variables.def"
#undef FMU_VAR
    fmic_r_bytes(&r, s->host_set, FMU_NTABLE);
    if (fmic_r_u32(&r) != VF_COUNT)
        r.bad = 1;
    for (int f = 0; f < VF_COUNT; f++)
        s->enable[f] = fmic_r_u32(&r) != 0;
    for (size_t t = 0; t < I->nthr; t++)
        s->thr_n[t] = fmic_r_f64(&r);
    s->coef_set = calloc(I->ncoef ? I->ncoef : 1, 1);
    s->coef_val = calloc(I->ncoef ? I->ncoef : 1, sizeof *s->coef_val);
    if (!s->coef_set || !s->coef_val) {
        saved_free(s);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    fmic_r_bytes(&r, s->coef_set, I->ncoef);
    for (size_t i = 0; i < I->ncoef; i++)
        s->coef_val[i] = fmic_r_f64(&r);
    s->t_start = fmic_r_f64(&r);
    s->t_stop = fmic_r_f64(&r);
    s->stop_defined = fmic_r_u32(&r) != 0;
    s->tolerance = fmic_r_f64(&r);
    s->tolerance_defined = fmic_r_u32(&r) != 0;
    s->t = fmic_r_f64(&r);
    if (fmic_r_u32(&r) != VEH_NSTATE)
        r.bad = 1;
    for (int i = 0; i < VEH_NSTATE; i++)
        s->x[i] = fmic_r_f64(&r);
    s->last_successful_time = fmic_r_f64(&r);
    s->init_dirty = fmic_r_u32(&r) != 0;
    fmic_r_bytes(&r, s->clamped, CL_COUNT);
    if (r.bad || r.pos != r.len) {
        saved_free(s);
        snprintf(err, errlen, "serialized state is malformed");
        return -1;
    }
    /* values a corrupted-but-checksummed buffer must not smuggle in */
    int finite = isfinite(s->t) && isfinite(s->t_start) && isfinite(s->last_successful_time);
    for (int i = 0; i < VEH_NSTATE; i++)
        finite &= isfinite(s->x[i]) != 0;
    if (!finite) {
        saved_free(s);
        snprintf(err, errlen, "serialized state holds non-finite time or state");
        return -1;
    }
    for (size_t i = 0; i < I->ncoef; i++)
        finite_vals &= isfinite(s->coef_val[i]) != 0;
    for (size_t t = 0; t < I->nthr; t++)
        finite_vals &= isfinite(s->thr_n[t]) != 0;
    if (!finite_vals) {
        saved_free(s);
        snprintf(err, errlen, "serialized state holds a non-finite input, parameter or coefficient");
        return -1;
    }
    return 0;
}

/* Applies a parsed state. On failure the instance goes to the error state. */
static int apply_state(fmu_instance *I, saved *s, char *err, size_t errlen)
{
    const int file_changed = strcmp(s->vals.coefficient_file.s, I->vals.coefficient_file.s) != 0;
    unsigned char *old_set = I->coef_set;
    double *old_val = I->coef_val;
    I->coef_set = s->coef_set;
    I->coef_val = s->coef_val;
    coeffset *base = file_changed ? fmu_load_coeffset(I, s->vals.coefficient_file.s, err, errlen)
                                  : I->cs_base;
    if (!base || fmu_adopt_coeffset(I, base, err, errlen) != 0) {
        I->coef_set = old_set;
        I->coef_val = old_val;
        return -1;
    }
    s->coef_set = old_set;  /* freed with s */
    s->coef_val = old_val;
    I->vals = s->vals;
    memcpy(I->host_set, s->host_set, sizeof I->host_set);
    memcpy(I->enable, s->enable, sizeof I->enable);
    memcpy(I->thr_n, s->thr_n, sizeof I->thr_n);
    I->t_start = s->t_start;
    I->t_stop = s->t_stop;
    I->stop_defined = s->stop_defined;
    I->tolerance = s->tolerance;
    I->tolerance_defined = s->tolerance_defined;
    I->sim.t = s->t;
    memcpy(I->sim.x, s->x, sizeof I->sim.x);
    I->sim.last_successful_time = s->last_successful_time;
    memcpy(I->sim.clamped, s->clamped, sizeof I->sim.clamped);
    I->init_dirty = s->init_dirty;
    I->sim.restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    I->renorm_pending = 0;
    if (s->mode == FMIC_STEP_COMPLETE || s->mode == FMIC_STEP_FAILED ||
        s->mode == FMIC_EVENT_MODE || s->mode == FMIC_CT_MODE ||
        s->mode == FMIC_TERMINATED || s->mode == FMIC_ERROR) {
        if (fmu_build_params(I, err, errlen) != 0 || fmu_configure_solver(I, err, errlen) != 0)
            return -1;
        fmu_update_inputs(I);
        (void)fmu_compute_outputs(I);
    } else {
        I->init_dirty = 1;
    }
    I->base.state = s->mode;
    return 0;
}

static int check_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen)
{
    saved s;
    if (parse_state((const fmu_instance *)b, buf, len, &s, err, errlen) != 0)
        return -1;
    saved_free(&s);
    return 0;
}

void fmu_state_captured(fmic_base *b)
{
    /* the original continues from this point exactly as a replay from the state will */
    ((fmu_instance *)b)->sim.restart_pending = 1;
}

int fmu_set_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen)
{
    fmu_instance *I = (fmu_instance *)b;
    saved s;
    if (parse_state(I, buf, len, &s, err, errlen) != 0)
        return -1;
    int rc = apply_state(I, &s, err, errlen);
    saved_free(&s);
    return rc;
}
