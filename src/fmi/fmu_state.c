/* Vehicle FMU: FMU states. An fmi2FMUstate is the serialized byte image itself, so get,
 * set, serialize and deserialize share one format and one checker.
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

#define STATE_MAGIC "AUVFMUST"
#define STATE_VERSION 3u /* 2: Integer parameters (wave_*) in the value table; 3: interface
                            type (Model Exchange / co-simulation) */
#define BLOB_TAG 0x424f4c4253554d46ULL

typedef struct state_blob {
    uint64_t tag;                    /* first: fmi2FreeFMUstate tells a blob by it */
    struct state_blob *prev, *next;  /* the owner's live states: fmi2FreeInstance frees the
                                        ones the host never freed (libcosim leaves them) */
    fmu_instance *owner;
    size_t len;
    unsigned char data[];
} state_blob;

/* Makes b one of I's live states. */
static void blob_link(fmu_instance *I, state_blob *b)
{
    b->owner = I;
    b->prev = NULL;
    b->next = I->states;
    if (b->next)
        b->next->prev = b;
    I->states = b;
}

/* Unlinks b from its owner's live states and frees it. */
static void blob_free(state_blob *b)
{
    if (b->prev)
        b->prev->next = b->next;
    else if (b->owner)
        b->owner->states = b->next;
    if (b->next)
        b->next->prev = b->prev;
    b->tag = 0;
    free(b);
}

void fmu_states_free(fmu_instance *I)
{
    while (I->states)
        blob_free(I->states);
}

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

static void write_state(const fmu_instance *I, fmic_writer *w)
{
    fmic_seal_begin(w, STATE_MAGIC, STATE_VERSION);
    fmic_w_str(w, fmu_guid);
    fmic_w_u32(w, (uint32_t)I->ncoef);
    fmic_w_u32(w, (uint32_t)I->nthr);
    fmic_w_u32(w, (uint32_t)I->base.state);
    fmic_w_u32(w, (uint32_t)I->is_me);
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
    fmic_w_f64(w, I->t);
    fmic_w_u32(w, VEH_NSTATE);
    for (int i = 0; i < VEH_NSTATE; i++)
        fmic_w_f64(w, I->x[i]);
    fmic_w_f64(w, I->last_successful_time);
    fmic_w_u32(w, (uint32_t)I->init_dirty);
    fmic_w_bytes(w, I->clamped, CL_COUNT);
    fmic_seal_finish(w);
}

static state_blob *make_blob(const fmu_instance *I)
{
    fmic_writer m = {0};
    write_state(I, &m);
    state_blob *b = malloc(sizeof *b + m.len);
    if (!b)
        return NULL;
    fmic_writer w = {b->data, m.len, 0, 0};
    write_state(I, &w);
    if (w.overflow || w.len != m.len) {
        free(b);
        return NULL;
    }
    b->tag = BLOB_TAG;
    b->len = m.len;
    return b;
}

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
    if (fmic_open(buf, len, STATE_MAGIC, STATE_VERSION, &r, err, errlen) != 0)
        return -1;
    char guid[64];
    fmic_r_str(&r, guid, sizeof guid - 1);
    if (!r.bad && strcmp(guid, fmu_guid) != 0) {
        snprintf(err, errlen, "state of another FMU (GUID %s, this is %s)", guid, fmu_guid);
        return -1;
    }
    uint32_t ncoef = fmic_r_u32(&r), nthr = fmic_r_u32(&r), mode = fmic_r_u32(&r);
    uint32_t is_me = fmic_r_u32(&r);
    if (!r.bad && is_me != (uint32_t)I->is_me) {
        snprintf(err, errlen, "state of a %s instance, this instance is %s",
                 is_me == 1 ? "Model Exchange" : is_me == 0 ? "co-simulation" : "unknown kind of",
                 I->is_me ? "Model Exchange" : "co-simulation");
        return -1;
    }
    if (r.bad || ncoef != I->ncoef || nthr != I->nthr || !is_mode(mode, I->is_me)) {
        snprintf(err, errlen, "state does not fit this FMU (coefficients %u, thrusters %u, mode %u)",
                 (unsigned)ncoef, (unsigned)nthr, (unsigned)mode);
        return -1;
    }
    s->mode = (int)mode;
    s->is_me = (int)is_me;
#define FMU_R_REAL(field) s->vals.field = fmic_r_f64(&r);
#define FMU_R_INTEGER(field) s->vals.field = int_of_u32(fmic_r_u32(&r));
#define FMU_R_BOOLEAN(field) s->vals.field = fmic_r_u32(&r) != 0;
#define FMU_R_STRING(field) fmic_r_str(&r, s->vals.field.s, FMU_STRING_MAX - 1);
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_R_##type(field)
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
    I->t = s->t;
    memcpy(I->x, s->x, sizeof I->x);
    I->last_successful_time = s->last_successful_time;
    memcpy(I->clamped, s->clamped, sizeof I->clamped);
    I->init_dirty = s->init_dirty;
    I->restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    I->renorm_pending = 0;
    if (s->mode == FMIC_STEP_COMPLETE || s->mode == FMIC_STEP_FAILED ||
        s->mode == FMIC_EVENT_MODE || s->mode == FMIC_CT_MODE ||
        s->mode == FMIC_TERMINATED || s->mode == FMIC_ERROR) {
        if (fmu_build_params(I, err, errlen) != 0 || fmu_configure_solver(I, err, errlen) != 0)
            return -1;
        fmu_update_inputs(I);
        fmu_compute_outputs(I);
    } else {
        I->init_dirty = 1;
    }
    I->base.state = s->mode;
    return 0;
}

static const state_blob *blob_of(fmu_instance *I, fmi2FMUstate st, const char *fn)
{
    const state_blob *b = st;
    if (!b || b->tag != BLOB_TAG) {
        fmic_error(&I->base, "%s: not an FMU state of this FMU", fn);
        return NULL;
    }
    return b;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_FMUstate, "fmi2GetFMUstate"))
        return fmi2Error;
    if (!FMUstate)
        return fmic_error(&I->base, "fmi2GetFMUstate: FMUstate is NULL");
    state_blob *b = make_blob(I);
    if (!b)
        return fmic_error(&I->base, "fmi2GetFMUstate: out of memory");
    if (*FMUstate) {
        state_blob *old = *FMUstate;
        if (old->tag == BLOB_TAG)
            blob_free(old);
    }
    blob_link(I, b);
    *FMUstate = b;
    /* the original continues from this point exactly as a replay from the state will */
    I->restart_pending = 1;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_FMUstate, "fmi2SetFMUstate"))
        return fmi2Error;
    const state_blob *b = blob_of(I, FMUstate, "fmi2SetFMUstate");
    if (!b)
        return fmi2Error;
    saved s;
    char err[1024];
    if (parse_state(I, b->data, b->len, &s, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2SetFMUstate: %s", err);
    int rc = apply_state(I, &s, err, sizeof err);
    saved_free(&s);
    if (rc != 0)
        return fmic_error(&I->base, "fmi2SetFMUstate: %s", err);
    fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS, "FMU state restored at t = %.17g (%s)", I->t,
             fmic_state_name(I->base.state));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_FMUstate, "fmi2FreeFMUstate"))
        return fmi2Error;
    if (!FMUstate)
        return fmi2OK;
    if (((const state_blob *)(const void *)FMUstate)->tag == BLOB_TAG) {
        /* the host passed the state itself instead of its address (fmusim 0.0.39 does):
           FMUstate then points at our blob, whose first word is the tag, never a valid
           pointer value */
        blob_free((state_blob *)(void *)FMUstate);
        fmic_log(&I->base, fmi2OK, FMIC_LOG_EVENTS,
                 "fmi2FreeFMUstate: got the state instead of its address; freed it");
        return fmi2OK;
    }
    if (!*FMUstate)
        return fmi2OK;
    state_blob *b = *FMUstate;
    if (b->tag != BLOB_TAG)
        return fmic_error(&I->base, "fmi2FreeFMUstate: not an FMU state of this FMU");
    blob_free(b);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_FMUstate, "fmi2SerializedFMUstateSize"))
        return fmi2Error;
    const state_blob *b = blob_of(I, FMUstate, "fmi2SerializedFMUstateSize");
    if (!b)
        return fmi2Error;
    if (!size)
        return fmic_error(&I->base, "fmi2SerializedFMUstateSize: size is NULL");
    *size = b->len;
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_FMUstate, "fmi2SerializeFMUstate"))
        return fmi2Error;
    const state_blob *b = blob_of(I, FMUstate, "fmi2SerializeFMUstate");
    if (!b)
        return fmi2Error;
    if (!serializedState || size < b->len)
        return fmic_error(&I->base, "fmi2SerializeFMUstate: buffer of %zu bytes, %zu needed",
                          serializedState ? size : 0, b->len);
    memcpy(serializedState, b->data, b->len);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    fmu_instance *I = fmu_of(c);
    if (!I)
        return fmi2Error;
    if (!fmic_allowed(&I->base, FMIC_MASK_FMUstate, "fmi2DeSerializeFMUstate"))
        return fmi2Error;
    if (!FMUstate)
        return fmic_error(&I->base, "fmi2DeSerializeFMUstate: FMUstate is NULL");
    saved s;
    char err[1024];
    if (parse_state(I, serializedState, size, &s, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2DeSerializeFMUstate: %s", err);
    saved_free(&s);
    fmic_reader r;
    if (fmic_open(serializedState, size, STATE_MAGIC, STATE_VERSION, &r, err, sizeof err) != 0)
        return fmic_error(&I->base, "fmi2DeSerializeFMUstate: %s", err);
    const size_t len = r.len + FMIC_ENVELOPE_HEAD + FMIC_ENVELOPE_TAIL;
    state_blob *b = malloc(sizeof *b + len);
    if (!b)
        return fmic_error(&I->base, "fmi2DeSerializeFMUstate: out of memory");
    memcpy(b->data, serializedState, len);
    b->tag = BLOB_TAG;
    b->len = len;
    blob_link(I, b);
    if (*FMUstate) {
        state_blob *old = *FMUstate;
        if (old->tag == BLOB_TAG)
            blob_free(old);
    }
    *FMUstate = b;
    return fmi2OK;
}
