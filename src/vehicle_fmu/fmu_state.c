/* Vehicle FMU: FMU states (the blob handling is fmi_states.c, shared with the autopilot).
 *
 * Replay bit-identity: a co-simulation state holds, besides the values and the state vector
 * at the last communication point, the integrator's exact snapshot (CVODE's whole history,
 * src/solver/integ_snapshot.c) and the stepping state of the sim (vsim_step) and of cosim.c. Taking a state changes
 * nothing, and a replay from it, in this instance, another one or another process,
 * continues exactly as the original did. A build without exact snapshots (system SUNDIALS)
 * holds none: restoring a state then re-initialises CVODE there, and capturing one also
 * makes the instance re-initialise at that point before its next step, so the original and
 * any replay still continue from the same restart point (bit-identical to each other, not
 * to a run that takes no state). The sea state is not stored: it is rebuilt from the wave
 * parameters of the state, and building it is deterministic. */
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_identity.h"
#include "fmu_instance.h"
#include "fmi_states.h"

#define STATE_MAGIC "AUVFMUST"
#define STATE_VERSION 4u /* 2: Integer parameters (wave_*) in the value table; 3: interface
                            type (Model Exchange / co-simulation); 4: stepping state and the
                            integrator's exact snapshot */
#define BLOB_TAG 0x424f4c4253554d46ULL

/* Everything a state restores, parsed and checked before anything is applied. */
typedef struct {
    int mode;
    int is_me;
    fmu_values vals;
    unsigned char host_set[FMU_NTABLE];
    int enable[VF_COUNT];
    double thr_n[VEH_MAX_THRUSTERS];
    unsigned char *coef_set; /* the coefficient overrides; NULL (a raw state only): the */
    double *coef_val;        /* instance's own, which are the same */
    double t_start, t_stop, tolerance;
    int stop_defined, tolerance_defined;
    double t, x[VEH_NSTATE], last_successful_time;
    int init_dirty;
    unsigned char clamped[CL_COUNT];
    /* co-simulation stepping (cosim.c) and the integrator's snapshot (NULL: none), which
       points into the image being parsed */
    int restart_pending, inputs_dirty, steps_since_input, stop_steps;
    vehicle_inputs in_step;
    double clock_offset;
    const unsigned char *snap;
    size_t snap_len;
    const void *snap_raw; /* or its raw form (a raw state, fmic_state_raw_ops) */
    size_t snap_raw_len;
} saved;

static void saved_free(saved *s);

/* What a state holds of the instance's run, copied between instance and parsed form as
 * FMU_RUN_FIELDS(FMU_COPY, to, from); the stepping state (cosim.c) applies only with an
 * integrator snapshot. */
#define FMU_COPY(to, from, f)                                                                    \
    do {                                                                                          \
        _Static_assert(sizeof (to)->f == sizeof (from)->f, "same field in both: " #f);          \
        memcpy(&(to)->f, &(from)->f, sizeof (to)->f);                                             \
    } while (0)
#define FMU_RUN_FIELDS(X, to, from)                                                             \
    do {                                                                                          \
        X(to, from, host_set); X(to, from, enable); X(to, from, thr_n);                          \
        X(to, from, t_start); X(to, from, t_stop); X(to, from, stop_defined);                    \
        X(to, from, tolerance); X(to, from, tolerance_defined); X(to, from, init_dirty);         \
    } while (0)
/* ... and of the sim's (vehicle_sim), copied as FMU_SIM_RUN_FIELDS(FMU_COPY, to, &I->sim) */
#define FMU_SIM_RUN_FIELDS(X, to, from)                                                         \
    do {                                                                                          \
        X(to, from, t); X(to, from, x); X(to, from, last_successful_time);                       \
        X(to, from, clamped);                                                                     \
    } while (0)
#define FMU_STEP_FIELDS(X, to, from)                                                            \
    do {                                                                                          \
        X(to, from, inputs_dirty); X(to, from, clock_offset);                                    \
    } while (0)
#define FMU_SIM_STEP_FIELDS(X, to, from)                                                        \
    do {                                                                                          \
        X(to, from, restart_pending); X(to, from, steps_since_input);                            \
        X(to, from, stop_steps); X(to, from, in_step);                                           \
    } while (0)

/* The inputs of a step, written and read in one order. */
#define FMU_STEP_INPUTS(X, in)                                                                   \
    do {                                                                                          \
        for (int k_ = 0; k_ < FIN_NCHAN; k_++)                                                    \
            X((in).delta_cmd[k_]);                                                                \
        X((in).n);                                                                                \
        for (int k_ = 0; k_ < VEH_MAX_THRUSTERS; k_++)                                            \
            X((in).thr_n[k_]);                                                                    \
        for (int k_ = 0; k_ < 3; k_++)                                                            \
            X((in).current_ned[k_]);                                                              \
        X((in).t);                                                                                \
    } while (0)

/* 1 when the instance's state carries an integrator snapshot: a co-simulation run that
 * continues without a restart. */
static int has_snapshot(const fmu_instance *I)
{
    return !I->base.is_me && !I->sim.restart_pending && integ_snapshot_size(I->sim.integ) > 0;
}

/* The sim's fields a state holds (FMU_SIM_RUN_FIELDS, FMU_SIM_STEP_FIELDS) lie in one run
 * of vehicle_sim, which a raw state copies whole (what else lies there is not read back). */
#define SIM_RUN_BEGIN offsetof(vehicle_sim, in_step)
#define SIM_RUN_END (offsetof(vehicle_sim, clamped) + sizeof(((vehicle_sim *)0)->clamped))
#define SIM_RUN_LEN (SIM_RUN_END - SIM_RUN_BEGIN)
#define FMU_IN_SIM_RUN(to, from, f)                                                              \
    _Static_assert(offsetof(vehicle_sim, f) >= SIM_RUN_BEGIN &&                                  \
                       offsetof(vehicle_sim, f) + sizeof(((vehicle_sim *)0)->f) <= SIM_RUN_END &&\
                       sizeof (to)->f == sizeof(((vehicle_sim *)0)->f),                          \
                   "in the sim's run, as in the state: " #f)
/* (to)->f from the copy of the sim's run at run */
#define FMU_FROM_SIM_RUN(to, run, f)                                                             \
    memcpy(&(to)->f, (run) + (offsetof(vehicle_sim, f) - SIM_RUN_BEGIN), sizeof (to)->f)

/* The outputs, which a step changes, are the value table's x .. draft. */
#define OUTPUTS_BEGIN offsetof(fmu_values, x)
#define OUTPUTS_LEN (offsetof(fmu_values, draft) + sizeof(double) - OUTPUTS_BEGIN)
#define FMU_OUTRANGE_PARAMETER(field)
#define FMU_OUTRANGE_CALCULATED_PARAMETER(field)
#define FMU_OUTRANGE_INPUT(field)
#define FMU_OUTRANGE_OUTPUT(field)                                                               \
    _Static_assert(offsetof(fmu_values, field) >= OUTPUTS_BEGIN &&                               \
                       offsetof(fmu_values, field) < OUTPUTS_BEGIN + OUTPUTS_LEN,                \
                   "an output outside x .. draft: " #field);
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_OUTRANGE_##caus(field)
#include "variables.def"
#undef FMU_VAR

/* The raw form of a state (fmic_state_raw_ops): the parsed form's fields (its pointers
 * unused; the sim's fields are in sim_run instead), then the coefficient overrides and the
 * integrator's raw snapshot. Taking it is a few memcpy, so a host may take a state before
 * every step: taken again into the same state, the values and run fields that did not change
 * since (host_gen) and the overrides (coef_gen) are not copied again. */
typedef struct {
    saved s;
    const fmu_instance *coef_owner; /* whose coefficient overrides, at which coef_gen */
    unsigned long coef_gen;
    const fmu_instance *host_owner; /* whose values and run fields, at which host_gen */
    unsigned long host_gen;
    /* what every take writes, one after the other (kept here, not in s) */
    size_t ncoef, nthr, integ_len;
    int mode, is_me, inputs_dirty;
    double clock_offset;
    double outputs[OUTPUTS_LEN / sizeof(double)];
    _Alignas(8) unsigned char sim_run[SIM_RUN_LEN];
} raw_head;

static size_t pad8(size_t n) { return (n + 7u) & ~(size_t)7u; }
static unsigned char *raw_coef_set(const raw_head *h) { return (unsigned char *)(uintptr_t)(h + 1); }
static double *raw_coef_val(const raw_head *h)
{
    return (double *)(void *)(raw_coef_set(h) + pad8(h->ncoef));
}
static void *raw_integ(const raw_head *h) { return raw_coef_val(h) + h->ncoef; }

/* The image payload of a state in parsed form (coefficient overrides and integrator raw
 * snapshot given apart). */
static void write_saved(const saved *s, size_t ncoef, size_t nthr, const unsigned char *coef_set,
                        const double *coef_val, const void *integ, size_t integ_len,
                        fmic_writer *w)
{
    fmic_w_u32(w, (uint32_t)ncoef);
    fmic_w_u32(w, (uint32_t)nthr);
    fmic_w_u32(w, (uint32_t)s->mode);
    fmic_w_u32(w, (uint32_t)s->is_me);
#define FMU_W_REAL(field) fmic_w_f64(w, s->vals.field);
#define FMU_W_INTEGER(field) fmic_w_u32(w, (uint32_t)s->vals.field);
#define FMU_W_BOOLEAN(field) fmic_w_u32(w, (uint32_t)s->vals.field);
#define FMU_W_STRING(field) fmic_w_str(w, s->vals.field.s);
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_W_##type(field)
#include "variables.def"
#undef FMU_VAR
    fmic_w_bytes(w, s->host_set, FMU_NTABLE);
    fmic_w_u32(w, VF_COUNT);
    for (int f = 0; f < VF_COUNT; f++)
        fmic_w_u32(w, (uint32_t)s->enable[f]);
    for (size_t t = 0; t < nthr; t++)
        fmic_w_f64(w, s->thr_n[t]);
    fmic_w_bytes(w, coef_set, ncoef);
    for (size_t i = 0; i < ncoef; i++)
        fmic_w_f64(w, coef_val[i]);
    fmic_w_f64(w, s->t_start);
    fmic_w_f64(w, s->t_stop);
    fmic_w_u32(w, (uint32_t)s->stop_defined);
    fmic_w_f64(w, s->tolerance);
    fmic_w_u32(w, (uint32_t)s->tolerance_defined);
    fmic_w_f64(w, s->t);
    fmic_w_u32(w, VEH_NSTATE);
    for (int i = 0; i < VEH_NSTATE; i++)
        fmic_w_f64(w, s->x[i]);
    fmic_w_f64(w, s->last_successful_time);
    fmic_w_u32(w, (uint32_t)s->init_dirty);
    fmic_w_bytes(w, s->clamped, CL_COUNT);
    fmic_w_u32(w, (uint32_t)s->restart_pending);
    fmic_w_u32(w, (uint32_t)s->inputs_dirty);
    fmic_w_u32(w, (uint32_t)s->steps_since_input);
    fmic_w_u32(w, (uint32_t)s->stop_steps);
#define FMU_W_IN(v) fmic_w_f64(w, v)
    FMU_STEP_INPUTS(FMU_W_IN, s->in_step);
#undef FMU_W_IN
    fmic_w_f64(w, s->clock_offset);
    const size_t n = integ ? integ_snapshot_raw_bytes(integ, integ_len) : 0;
    fmic_w_u64(w, n);
    unsigned char *p = fmic_w_space(w, n);
    if (n > 0 && p && integ_snapshot_raw_serialize(integ, integ_len, p, n) != 0)
        w->overflow = 1; /* cannot happen for a raw snapshot the integrator took */
}

static size_t raw_size(const fmic_base *b)
{
    const fmu_instance *I = (const fmu_instance *)b;
    return sizeof(raw_head) + pad8(I->ncoef) + I->ncoef * sizeof(double) +
           (has_snapshot(I) ? integ_snapshot_raw_size(I->sim.integ) : 0);
}

/* Where the value table's strings are, in table (= offset) order. */
static const size_t STRING_AT[] = {
#define FMU_SAT_REAL(field)
#define FMU_SAT_INTEGER(field)
#define FMU_SAT_BOOLEAN(field)
#define FMU_SAT_STRING(field) offsetof(fmu_values, field),
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_SAT_##type(field)
#include "variables.def"
#undef FMU_VAR
};

/* The value table without the unused tails of its strings (most of its bytes): the runs
 * between the strings in one copy each, a string up to its end. */
static void values_copy(fmu_values *to, const fmu_values *from)
{
    unsigned char *d = (unsigned char *)to;
    const unsigned char *s = (const unsigned char *)from;
    size_t pos = 0;
    for (size_t i = 0; i < sizeof STRING_AT / sizeof STRING_AT[0]; i++) {
        memcpy(d + pos, s + pos, STRING_AT[i] - pos);
        const char *str = (const char *)(s + STRING_AT[i]);
        memcpy(d + STRING_AT[i], str, strnlen(str, FMU_STRING_MAX - 1) + 1);
        pos = STRING_AT[i] + sizeof(fmu_string);
    }
    memcpy(d + pos, s + pos, sizeof *to - pos);
}

/* *to = *from, the value table as values_copy does. */
static void saved_copy(saved *to, const saved *from)
{
    const size_t v0 = offsetof(saved, vals), v1 = v0 + sizeof to->vals;
    memcpy(to, from, v0);
    memcpy((unsigned char *)to + v1, (const unsigned char *)from + v1, sizeof *to - v1);
    values_copy(&to->vals, &from->vals);
}

/* The parsed form's fields that a raw state holds apart (raw_head). */
static void saved_take_fields(saved *s, const raw_head *h)
{
    s->mode = h->mode;
    s->is_me = h->is_me;
    memcpy((unsigned char *)&s->vals + OUTPUTS_BEGIN, h->outputs, OUTPUTS_LEN);
    FMU_STEP_FIELDS(FMU_COPY, s, h);
    FMU_SIM_RUN_FIELDS(FMU_IN_SIM_RUN, s, h);
    FMU_SIM_STEP_FIELDS(FMU_IN_SIM_RUN, s, h);
    FMU_SIM_RUN_FIELDS(FMU_FROM_SIM_RUN, s, h->sim_run);
    FMU_SIM_STEP_FIELDS(FMU_FROM_SIM_RUN, s, h->sim_run);
}

static int raw_take(const fmic_base *b, void *raw, size_t len, int reused)
{
    const fmu_instance *I = (const fmu_instance *)b;
    raw_head *h = raw;
    saved *s = &h->s;
    h->mode = I->base.state;
    h->is_me = I->base.is_me;
    if (!reused || h->host_owner != I || h->host_gen != I->host_gen) {
        values_copy(&s->vals, &I->vals);
        FMU_RUN_FIELDS(FMU_COPY, s, I);
        s->coef_set = NULL;
        s->coef_val = NULL;
        s->snap = NULL;
        s->snap_len = 0;
        s->snap_raw = NULL;
        s->snap_raw_len = 0;
        h->host_owner = I;
        h->host_gen = I->host_gen;
    }
    memcpy(h->outputs, (const unsigned char *)&I->vals + OUTPUTS_BEGIN, OUTPUTS_LEN);
    memcpy(h->sim_run, (const unsigned char *)&I->sim + SIM_RUN_BEGIN, SIM_RUN_LEN);
    FMU_STEP_FIELDS(FMU_COPY, h, I);
    /* the overrides change only before initialization: a host that takes a state at every
       step into the same state copies them once */
    if (!reused || h->coef_owner != I || h->coef_gen != I->coef_gen || h->ncoef != I->ncoef) {
        h->ncoef = I->ncoef;
        memcpy(raw_coef_set(h), I->coef_set, I->ncoef);
        memcpy(raw_coef_val(h), I->coef_val, I->ncoef * sizeof *I->coef_val);
        h->coef_owner = I;
        h->coef_gen = I->coef_gen;
    }
    h->nthr = I->nthr;
    h->integ_len = len - (size_t)((unsigned char *)raw_integ(h) - (unsigned char *)raw);
    return h->integ_len > 0 ? integ_snapshot_take(I->sim.integ, raw_integ(h), h->integ_len, reused)
                             : 0;
}

static void raw_write(const fmic_base *b, const void *raw, size_t len, fmic_writer *w)
{
    (void)b;
    (void)len;
    const raw_head *h = raw;
    saved s;
    saved_copy(&s, &h->s);
    saved_take_fields(&s, h);
    write_saved(&s, h->ncoef, h->nthr, raw_coef_set(h), raw_coef_val(h),
                h->integ_len ? raw_integ(h) : NULL, h->integ_len, w);
}

const fmic_state_raw_ops fmu_state_raw_ops = {raw_size, raw_take, raw_write};

/* Room for the coefficient overrides in s; 0, or -1 with err (s then freed). */
static int saved_alloc_coefs(const fmu_instance *I, saved *s, char *err, size_t errlen)
{
    s->coef_set = calloc(I->ncoef ? I->ncoef : 1, 1);
    s->coef_val = calloc(I->ncoef ? I->ncoef : 1, sizeof *s->coef_val);
    if (!s->coef_set || !s->coef_val) {
        saved_free(s);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    return 0;
}

/* The parsed form of a raw state of this instance's FMU; 0, or -1 with err. */
static int saved_of_raw(const fmu_instance *I, const raw_head *h, saved *s, char *err,
                        size_t errlen)
{
    if (h->ncoef != I->ncoef || h->nthr != I->nthr || h->is_me != I->base.is_me) {
        snprintf(err, errlen, "state of another kind of instance");
        return -1;
    }
    saved_copy(s, &h->s);
    saved_take_fields(s, h);
    s->coef_set = NULL; /* the instance's own, when the state has the same overrides */
    s->coef_val = NULL;
    if (memcmp(raw_coef_set(h), I->coef_set, I->ncoef) == 0 &&
        memcmp(raw_coef_val(h), I->coef_val, I->ncoef * sizeof *I->coef_val) == 0) {
        s->snap_raw = h->integ_len ? raw_integ(h) : NULL;
        s->snap_raw_len = h->integ_len;
        return 0;
    }
    if (saved_alloc_coefs(I, s, err, errlen) != 0)
        return -1;
    memcpy(s->coef_set, raw_coef_set(h), I->ncoef);
    memcpy(s->coef_val, raw_coef_val(h), I->ncoef * sizeof *s->coef_val);
    s->snap_raw = h->integ_len ? raw_integ(h) : NULL;
    s->snap_raw_len = h->integ_len;
    return 0;
}

static int check_state(fmic_base *b, const void *buf, size_t len, char *err, size_t errlen);

/* (no writer from the instance: every state is taken in raw form, fmu_state_raw_ops) */
const fmic_state_codec fmu_state_codec = {STATE_MAGIC, STATE_VERSION, fmu_guid, BLOB_TAG, NULL,
                                          check_state};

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
    if (saved_alloc_coefs(I, s, err, errlen) != 0)
        return -1;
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
    s->restart_pending = fmic_r_u32(&r) != 0;
    s->inputs_dirty = fmic_r_u32(&r) != 0;
    const uint32_t since = fmic_r_u32(&r), stop = fmic_r_u32(&r);
    s->steps_since_input = since <= (uint32_t)INT_MAX ? (int)since : INT_MAX;
    s->stop_steps = stop <= (uint32_t)INT_MAX ? (int)stop : INT_MAX;
#define FMU_R_IN(v) (v) = fmic_r_f64(&r)
    FMU_STEP_INPUTS(FMU_R_IN, s->in_step);
#undef FMU_R_IN
    s->clock_offset = fmic_r_f64(&r);
    const uint64_t snap_len = fmic_r_u64(&r);
    s->snap_len = snap_len <= r.len ? (size_t)snap_len : 0;
    s->snap = snap_len > r.len ? NULL : s->snap_len ? fmic_r_span(&r, s->snap_len) : NULL;
    if (snap_len > r.len)
        r.bad = 1;
    if (r.bad || r.pos != r.len) {
        saved_free(s);
        snprintf(err, errlen, "serialized state is malformed");
        return -1;
    }
    /* values a corrupted-but-checksummed buffer must not smuggle in */
    int finite = isfinite(s->t) && isfinite(s->t_start) && isfinite(s->last_successful_time);
    for (int i = 0; i < VEH_NSTATE; i++)
        finite &= isfinite(s->x[i]) != 0;
#define FMU_FIN_IN(v) finite &= isfinite(v) != 0
    FMU_STEP_INPUTS(FMU_FIN_IN, s->in_step);
#undef FMU_FIN_IN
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
    if (s->snap && (s->is_me || s->restart_pending ||
                    integ_snapshot_check(I->sim.integ, s->snap, s->snap_len, err, errlen) != 0)) {
        if (s->is_me || s->restart_pending)
            snprintf(err, errlen, "serialized state holds an integrator snapshot it cannot use");
        saved_free(s);
        return -1;
    }
    return 0;
}

/* Applies a parsed state. On failure the instance goes to the error state. */
/* A mode in which the instance's prepared parameters are built from its values. */
static int is_built_mode(int m)
{
    return m == FMIC_STEP_COMPLETE || m == FMIC_STEP_FAILED || m == FMIC_EVENT_MODE ||
           m == FMIC_CT_MODE || m == FMIC_TERMINATED || m == FMIC_ERROR;
}

/* 1 when s has the parameters the instance runs with (coefficient overrides, switches, every
 * parameter value; none can change after initialization): its working coefficient set and
 * prepared parameters then stay, and restoring costs about what a step does. */
static int same_parameters(const fmu_instance *I, const saved *s)
{
    if (!is_built_mode(s->mode) || !is_built_mode(I->base.state) || I->init_dirty ||
        s->init_dirty ||
        (s->coef_set && (memcmp(I->coef_set, s->coef_set, I->ncoef) != 0 ||
                         memcmp(I->coef_val, s->coef_val, I->ncoef * sizeof *I->coef_val) != 0)) ||
        memcmp(I->enable, s->enable, sizeof I->enable) != 0 ||
        memcmp(I->host_set, s->host_set, sizeof I->host_set) != 0)
        return 0;
    int same = 1;
#define FMU_EQ_REAL(f) same &= memcmp(&I->vals.f, &s->vals.f, sizeof I->vals.f) == 0;
#define FMU_EQ_INTEGER(f) same &= I->vals.f == s->vals.f;
#define FMU_EQ_BOOLEAN(f) same &= I->vals.f == s->vals.f;
#define FMU_EQ_STRING(f) same &= strcmp(I->vals.f.s, s->vals.f.s) == 0;
#define FMU_EQ_PARAMETER(type, f) FMU_EQ_##type(f)
#define FMU_EQ_CALCULATED_PARAMETER(type, f)
#define FMU_EQ_INPUT(type, f)
#define FMU_EQ_OUTPUT(type, f)
#define FMU_VAR(nm, vr, type, caus, var, init, start, unit, disp, descr, deps, field) \
    FMU_EQ_##caus(type, field)
#include "variables.def"
#undef FMU_VAR
    return same;
}

static int apply_state(fmu_instance *I, saved *s, char *err, size_t errlen)
{
    I->host_gen++;
    const int file_changed = strcmp(s->vals.coefficient_file.s, I->vals.coefficient_file.s) != 0;
    const int same = same_parameters(I, s);
    unsigned char *old_set = I->coef_set;
    double *old_val = I->coef_val;
    if (s->coef_set) { /* else the state has the instance's own overrides */
        I->coef_set = s->coef_set;
        I->coef_val = s->coef_val;
    }
    coeffset *base = file_changed ? fmu_load_coeffset(I, s->vals.coefficient_file.s, err, errlen)
                                  : I->cs_base;
    if (!same && (!base || fmu_adopt_coeffset(I, base, err, errlen) != 0)) {
        I->coef_set = old_set;
        I->coef_val = old_val;
        return -1;
    }
    if (s->coef_set) {
        s->coef_set = old_set; /* freed with s */
        s->coef_val = old_val;
        I->coef_gen++;
    }
    values_copy(&I->vals, &s->vals);
    FMU_RUN_FIELDS(FMU_COPY, I, s);
    FMU_SIM_RUN_FIELDS(FMU_COPY, &I->sim, s);
    I->sim.restart_pending = 1;
    I->inputs_dirty = 0;
    I->outputs_stale = 0;
    I->renorm_pending = 0;
    if (is_built_mode(s->mode)) {
        if ((!same && fmu_build_params(I, err, errlen) != 0) ||
            fmu_configure_solver(I, err, errlen) != 0)
            return -1;
        fmu_update_inputs(I);
        /* the outputs follow from what was restored; computed when first read (fmi2GetReal)
           or by the next step, so that a rollback's restore and step compute them once */
        I->outputs_stale = 1;
        if (s->snap || s->snap_raw) {
            /* the run continues exactly where the state was taken */
            const int rc = s->snap_raw
                               ? integ_snapshot_restore_raw(I->sim.integ, s->snap_raw, s->snap_raw_len)
                               : integ_snapshot_restore(I->sim.integ, s->snap, s->snap_len);
            if (rc != 0) {
                snprintf(err, errlen, "%s", integ_error(I->sim.integ));
                return -1;
            }
            /* the states CVODE carries are those of the snapshot (vsim_rhs) */
            I->sim.n_active = (int)integ_dimension(I->sim.integ);
            FMU_STEP_FIELDS(FMU_COPY, I, s);
            FMU_SIM_STEP_FIELDS(FMU_COPY, &I->sim, s); /* restart_pending is 0 with a snapshot */
        }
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
    /* without a snapshot, the original continues from this point exactly as a replay from
       the state will: with a restart (taking the state changed nothing, so has_snapshot
       says what the state holds) */
    fmu_instance *I = (fmu_instance *)b;
    if (!has_snapshot(I))
        I->sim.restart_pending = 1;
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

int fmu_set_state_raw(fmic_base *b, const void *raw, size_t len, char *err, size_t errlen)
{
    (void)len;
    fmu_instance *I = (fmu_instance *)b;
    saved s;
    if (saved_of_raw(I, raw, &s, err, errlen) != 0)
        return -1;
    int rc = apply_state(I, &s, err, errlen);
    saved_free(&s);
    return rc;
}
