/* FMU states for any FMU of the project: an fmi2FMUstate is the serialized byte image
 * itself (a tagged blob), so get, set, serialize and deserialize share one format and one
 * checker. The image is the checked envelope of fmi_common.h (magic, version, size,
 * checksum) whose payload starts with the FMU's GUID. The FMU supplies only how to write
 * its image and how to check one (fmic_state_codec); the blobs an instance hands out are
 * kept on its fmic_base and freed with it if the host never frees them (libcosim). */
#ifndef AUV_FMI_STATES_H
#define AUV_FMI_STATES_H

#include "fmi_common.h"

typedef struct {
    const char *magic;      /* 8 bytes, no NUL needed */
    uint32_t version;
    const char *guid;       /* the FMU's GUID: states of other builds are refused */
    uint64_t tag;           /* first word of this FMU's blobs */
    /* Writes the payload after the GUID. Called twice, to measure and to write: it must
     * write the same bytes both times. */
    void (*write)(const fmic_base *inst, fmic_writer *w);
    /* Parses and checks an image (fmic_state_open ...) without applying it; 0, or -1 with
     * err. */
    int (*check)(fmic_base *inst, const void *buf, size_t len, char *err, size_t errlen);
} fmic_state_codec;

/* A state kept in the FMU's own raw form, for hosts that take a state at every step: taking
 * one is a copy, into the previous state when the host passes it back (no allocation); the
 * image (the same as the codec's) is written from the raw form only when a host serializes
 * it. */
typedef struct {
    /* Bytes of the raw form of the instance as it is now. */
    size_t (*size)(const fmic_base *inst);
    /* Copies the instance into raw (len = size(), 8-byte aligned); reused: raw holds this
     * instance's previous take (the reuse form), whose unchanged parts may stay. 0 or -1. */
    int (*take)(const fmic_base *inst, void *raw, size_t len, int reused);
    /* Writes the image payload after the GUID from a raw form; called twice like
     * fmic_state_codec.write. */
    void (*write)(const fmic_base *inst, const void *raw, size_t len, fmic_writer *w);
} fmic_state_raw_ops;

/* fmi2GetFMUstate with states in raw form (instead of fmic_get_fmu_state). */
fmi2Status fmic_get_fmu_state_raw(fmi2Component c, const char *fn, const fmic_state_codec *k,
                                  const fmic_state_raw_ops *ops, fmi2FMUstate *st);

/* The raw form of st (NULL: st is an image, or not a state of this codec). */
const void *fmic_state_raw(const fmic_state_codec *k, fmi2FMUstate st, size_t *len);

/* Opens an image of this codec: envelope and GUID checked; r then reads the payload after
 * the GUID. 0, or -1 with err. */
int fmic_state_open(const fmic_state_codec *k, const void *buf, size_t len, fmic_reader *r,
                    char *err, size_t errlen);

/* The bytes of a state for fmi2SetFMUstate, or NULL (logged as "<fn>: not an FMU state of
 * this FMU", error state). */
const void *fmic_state_image(fmic_base *b, const fmic_state_codec *k, fmi2FMUstate st,
                             const char *fn, size_t *len);

/* The FMU-state functions of the standard, complete but for setting a state (which applies
 * the image and is the FMU's own). Handle and state are checked here; fn names the entry
 * point (fmi2GetFMUstate, fmi3GetFMUState ...) in messages. */
fmi2Status fmic_get_fmu_state(fmi2Component c, const char *fn, const fmic_state_codec *k,
                              fmi2FMUstate *st);
fmi2Status fmic_free_fmu_state(fmi2Component c, const char *fn, const fmic_state_codec *k,
                               fmi2FMUstate *st);
fmi2Status fmic_serialized_fmu_state_size(fmi2Component c, const char *fn,
                                          const fmic_state_codec *k, fmi2FMUstate st,
                                          size_t *size);
fmi2Status fmic_serialize_fmu_state(fmi2Component c, const char *fn, const fmic_state_codec *k,
                                    fmi2FMUstate st, fmi2Byte buf[], size_t size);
fmi2Status fmic_deserialize_fmu_state(fmi2Component c, const char *fn,
                                      const fmic_state_codec *k, const fmi2Byte buf[],
                                      size_t size, fmi2FMUstate *st);

/* Frees the states of b the host did not free (fmic_base_free calls it). */
void fmic_states_free_all(fmic_base *b);

#endif
