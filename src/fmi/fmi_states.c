/* FMU states as tagged byte images: see fmi_states.h. */
#include "fmi_states.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct state_blob {
    uint64_t tag;                    /* first: fmi2FreeFMUstate tells a blob by it */
    struct state_blob *prev, *next;  /* the owner's live states */
    fmic_base *owner;
    size_t len;
    /* raw blobs (fmic_get_fmu_state_raw): data is the FMU's raw form (cap bytes of room);
       the image is made from it when a host first asks for it */
    const fmic_state_raw_ops *raw;
    size_t cap;
    unsigned char *image;
    size_t image_len;
    unsigned char data[];
} state_blob;

/* Makes s one of b's live states. */
static void blob_link(fmic_base *b, state_blob *s)
{
    s->owner = b;
    s->prev = NULL;
    s->next = b->states;
    if (s->next)
        s->next->prev = s;
    b->states = s;
}

/* Unlinks s from its owner's live states and frees it. */
static void blob_free(state_blob *s)
{
    if (s->prev)
        s->prev->next = s->next;
    else if (s->owner)
        s->owner->states = s->next;
    if (s->next)
        s->next->prev = s->prev;
    s->tag = 0;
    free(s->image);
    free(s);
}

void fmic_states_free_all(fmic_base *b)
{
    while (b->states)
        blob_free(b->states);
}

/* The whole image: envelope, GUID, the FMU's payload. */
static void write_image(const fmic_base *b, const fmic_state_codec *k, fmic_writer *w)
{
    fmic_seal_begin(w, k->magic, k->version);
    fmic_w_str(w, k->guid);
    k->write(b, w);
    fmic_seal_finish(w);
}

static state_blob *make_blob(const fmic_base *b, const fmic_state_codec *k)
{
    fmic_writer m = {0};
    write_image(b, k, &m);
    state_blob *s = malloc(sizeof *s + m.len);
    if (!s)
        return NULL;
    fmic_writer w = {s->data, m.len, 0, 0};
    write_image(b, k, &w);
    if (w.overflow || w.len != m.len) {
        free(s);
        return NULL;
    }
    s->tag = k->tag;
    s->len = m.len;
    s->raw = NULL;
    s->image = NULL;
    return s;
}

/* The image of a raw blob: envelope, GUID, the FMU's payload from the raw form. */
static void write_raw_image(const state_blob *s, const fmic_state_codec *k, fmic_writer *w)
{
    fmic_seal_begin(w, k->magic, k->version);
    fmic_w_str(w, k->guid);
    s->raw->write(s->owner, s->data, s->len, w);
    fmic_seal_finish(w);
}

/* The image of s (made and kept for a raw blob); NULL when out of memory. */
static const unsigned char *image_of(state_blob *s, const fmic_state_codec *k, size_t *len)
{
    if (!s->raw) {
        *len = s->len;
        return s->data;
    }
    if (!s->image) {
        fmic_writer m = {0};
        write_raw_image(s, k, &m);
        unsigned char *img = malloc(m.len ? m.len : 1);
        if (!img)
            return NULL;
        fmic_writer w = {img, m.len, 0, 0};
        write_raw_image(s, k, &w);
        if (w.overflow || w.len != m.len) {
            free(img);
            return NULL;
        }
        s->image = img;
        s->image_len = m.len;
    }
    *len = s->image_len;
    return s->image;
}

int fmic_state_open(const fmic_state_codec *k, const void *buf, size_t len, fmic_reader *r,
                    char *err, size_t errlen)
{
    if (fmic_open(buf, len, k->magic, k->version, r, err, errlen) != 0)
        return -1;
    char guid[64];
    fmic_r_str(r, guid, sizeof guid - 1);
    if (!r->bad && strcmp(guid, k->guid) != 0) {
        snprintf(err, errlen, "state of another FMU (GUID %s, this is %s)", guid, k->guid);
        return -1;
    }
    return 0;
}

static const state_blob *blob_of(fmic_base *b, const fmic_state_codec *k, fmi2FMUstate st,
                                 const char *fn)
{
    const state_blob *s = st;
    if (!s || s->tag != k->tag) {
        fmic_error(b, "%s: not an FMU state of this FMU", fn);
        return NULL;
    }
    return s;
}

/* Hands s to the host in *st, freeing the state of ours it overwrites (the standard lets a
 * host pass a previous state to be reused). */
static void hand_over(fmic_base *b, const fmic_state_codec *k, state_blob *s, fmi2FMUstate *st)
{
    blob_link(b, s);
    if (*st) {
        state_blob *old = *st;
        if (old->tag == k->tag)
            blob_free(old);
    }
    *st = s;
}

const void *fmic_state_image(fmic_base *b, const fmic_state_codec *k, fmi2FMUstate st,
                             const char *fn, size_t *len)
{
    state_blob *s = (state_blob *)(uintptr_t)blob_of(b, k, st, fn);
    if (!s)
        return NULL;
    const unsigned char *img = image_of(s, k, len);
    if (!img)
        fmic_error(b, "%s: out of memory", fn);
    return img;
}

const void *fmic_state_raw(const fmic_state_codec *k, fmi2FMUstate st, size_t *len)
{
    const state_blob *s = st;
    if (!s || s->tag != k->tag || !s->raw)
        return NULL;
    *len = s->len;
    return s->data;
}

fmi2Status fmic_get_fmu_state_raw(fmi2Component c, const char *fn, const fmic_state_codec *k,
                                  const fmic_state_raw_ops *ops, fmi2FMUstate *st)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    if (!st)
        return fmic_error(b, "%s: FMUstate is NULL", fn);
    const size_t need = ops->size(b);
    state_blob *s = *st;
    if (s && s->tag == k->tag && s->owner == b && s->raw == ops && s->cap >= need) {
        /* the standard's reuse form: the state is overwritten in place, nothing allocated */
        if (s->image) { /* an image made for its serialization */
            free(s->image);
            s->image = NULL;
        }
        s->len = need;
        if (ops->take(b, s->data, need, 1) != 0)
            return fmic_error(b, "%s: the state could not be taken", fn);
        return fmi2OK;
    }
    s = malloc(sizeof *s + (need ? need : 1));
    if (!s)
        return fmic_error(b, "%s: out of memory", fn);
    s->tag = k->tag;
    s->raw = ops;
    s->cap = s->len = need;
    s->image = NULL;
    s->owner = b;
    if (ops->take(b, s->data, need, 0) != 0) {
        free(s);
        return fmic_error(b, "%s: the state could not be taken", fn);
    }
    hand_over(b, k, s, st);
    return fmi2OK;
}

fmi2Status fmic_get_fmu_state(fmi2Component c, const char *fn,
                                    const fmic_state_codec *k, fmi2FMUstate *st)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    if (!st)
        return fmic_error(b, "%s: FMUstate is NULL", fn);
    state_blob *s = make_blob(b, k);
    if (!s)
        return fmic_error(b, "%s: out of memory", fn);
    hand_over(b, k, s, st);
    return fmi2OK;
}

fmi2Status fmic_free_fmu_state(fmi2Component c, const char *fn,
                                    const fmic_state_codec *k, fmi2FMUstate *st)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    if (!st)
        return fmi2OK;
    if (((const state_blob *)(const void *)st)->tag == k->tag) {
        /* the host passed the state itself instead of its address (fmusim 0.0.39 does):
           st then points at our blob, whose first word is the tag, never a valid pointer
           value */
        blob_free((state_blob *)(void *)st);
        fmic_log(b, fmi2OK, FMIC_LOG_EVENTS,
                 "%s: got the state instead of its address; freed it", fn);
        return fmi2OK;
    }
    if (!*st)
        return fmi2OK;
    state_blob *s = *st;
    if (s->tag != k->tag)
        return fmic_error(b, "%s: not an FMU state of this FMU", fn);
    blob_free(s);
    *st = NULL;
    return fmi2OK;
}

fmi2Status fmic_serialized_fmu_state_size(fmi2Component c, const char *fn,
                                    const fmic_state_codec *k,
                                          fmi2FMUstate st, size_t *size)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    if (!size)
        return fmic_error(b, "%s: size is NULL", fn);
    return fmic_state_image(b, k, st, fn, size) ? fmi2OK : fmi2Error;
}

fmi2Status fmic_serialize_fmu_state(fmi2Component c, const char *fn,
                                    const fmic_state_codec *k, fmi2FMUstate st,
                                    fmi2Byte buf[], size_t size)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    size_t len;
    const void *img = fmic_state_image(b, k, st, fn, &len);
    if (!img)
        return fmi2Error;
    if (!buf || size < len)
        return fmic_error(b, "%s: buffer of %zu bytes, %zu needed", fn, buf ? size : 0, len);
    memcpy(buf, img, len);
    return fmi2OK;
}

fmi2Status fmic_deserialize_fmu_state(fmi2Component c, const char *fn,
                                    const fmic_state_codec *k,
                                      const fmi2Byte buf[], size_t size, fmi2FMUstate *st)
{
    fmic_base *b = fmic_enter(c, FMIC_MASK_FMUstate, fn);
    if (!b)
        return fmi2Error;
    if (!st)
        return fmic_error(b, "%s: FMUstate is NULL", fn);
    char err[1024];
    if (k->check(b, buf, size, err, sizeof err) != 0)
        return fmic_error(b, "%s: %s", fn, err);
    /* keep the image only: a host may hand over a larger buffer than the state */
    fmic_reader r;
    if (fmic_open(buf, size, k->magic, k->version, &r, err, sizeof err) != 0)
        return fmic_error(b, "%s: %s", fn, err);
    const size_t len = r.len + FMIC_ENVELOPE_HEAD + FMIC_ENVELOPE_TAIL;
    state_blob *s = malloc(sizeof *s + len);
    if (!s)
        return fmic_error(b, "%s: out of memory", fn);
    memcpy(s->data, buf, len);
    s->tag = k->tag;
    s->len = len;
    s->raw = NULL;
    s->image = NULL;
    hand_over(b, k, s, st);
    return fmi2OK;
}
