/* Generic modelDescription.xml generator core, reusable by any FMU of the project: fills a
 * template's @PLACEHOLDERS@ from a variable list (fmic_var), a unit list and key/value
 * pairs, after checking the FMI 2.0 rules a validator would check. */
#ifndef AUV_FMI_MDGEN_H
#define AUV_FMI_MDGEN_H

#include <stdint.h>
#include <stdio.h>
#include "fmi_common.h"

/* SI base-unit exponents in <BaseUnit> order. */
enum { FMIC_KG, FMIC_M, FMIC_S, FMIC_A, FMIC_K, FMIC_MOL, FMIC_CD, FMIC_RAD, FMIC_NBASE };

typedef struct {
    const char *name;
    double factor, offset;    /* display = factor * value + offset */
} fmic_display_unit;

#define FMIC_MAX_DISPLAY 4
typedef struct {
    const char *name;
    int exp[FMIC_NBASE];
    double factor, offset;    /* of the unit relative to its base units (usually 1, 0) */
    fmic_display_unit display[FMIC_MAX_DISPLAY];
    int ndisplay;
} fmic_unit;

/* The project's one table of the units its FMUs' fixed variables use (a generator writes
 * only those its variables name, in this order). */
const fmic_unit *fmic_units(size_t *n);

typedef struct {
    const char *key;          /* without the @ signs, e.g. "MODEL_IDENTIFIER" */
    const char *value;        /* inserted verbatim (caller escapes XML if needed) */
} fmic_subst;

/* Writes the filled template to out, in the form of FMI fmi_version (2 or 3: the 3.0 form
 * has typed variable elements and names variables by value reference, which must then be
 * unique over all types). Built-in placeholders: @MODEL_VARIABLES@,
 * @MODEL_STRUCTURE@, @UNIT_DEFINITIONS@ (only units in use), @LOG_CATEGORIES@; every other
 * @KEY@ must be in subst. Checks: unique names, unique value references per type, legal
 * causality/variability/initial combinations, start values where required, units and
 * display units defined (and defined consistently), output dependencies naming inputs.
 * Returns 0, or -1 with a message in err (nothing useful is written then). */
int fmic_mdgen_write(FILE *out, int fmi_version, const char *template_text,
                     const fmic_subst *subst, size_t nsubst, const fmic_var *vars, size_t nvars,
                     const fmic_unit *units, size_t nunits, char *err, size_t errlen);

/* Escapes text for an XML attribute into a malloc'ed string (NULL when out of memory). */
char *fmic_xml_escape(const char *s);

/* Reads a whole file into a NUL-terminated malloc'ed buffer; NULL with err on failure. */
char *fmic_read_file(const char *path, size_t *len, char *err, size_t errlen);

/* Incremental 128-bit hash (two FNV-1a 64 lanes) for GUIDs built from file contents. */
typedef struct { uint64_t a, b; } fmic_hash;
void fmic_hash_init(fmic_hash *h);
void fmic_hash_add(fmic_hash *h, const void *data, size_t len);
/* Formats as a GUID "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}" (out: 39 bytes). */
void fmic_hash_guid(const fmic_hash *h, char out[39]);

/* ---- the generators' driver steps (mdgen, ap_mdgen) ----------------------------------- */

/* Value of "--name VALUE" on a command line, or NULL. */
const char *fmic_arg(int argc, char **argv, const char *name);
/* Starts a GUID hash: the model identifier and the compiler flags (NULL: none), each with its
 * NUL, then the template text. */
void fmic_hash_start(fmic_hash *h, const char *id, const char *flags, const char *tpl,
                     size_t tlen);
/* Adds every file named in the list file (one per line or ';'-separated): base name with its
 * NUL, then content. 0, or -1 with err. */
int fmic_hash_file_list(fmic_hash *h, const char *list, char *err, size_t errlen);
/* The co-simulation capability attributes of this project's FMUs, which differ only in the
 * identifier (already XML-escaped), maxOutputDerivativeOrder and
 * providesDirectionalDerivative. */
void fmic_cosim_capabilities(char *out, size_t outlen, const char *id_xml, int max_order,
                             int directional);
/* The same for FMI 3.0 (the capability attributes of both interfaces, for CoSimulation). */
void fmic_cosim_capabilities3(char *out, size_t outlen, const char *id_xml, int max_order,
                              int directional);
/* Sets the value of key in subst (the 3.0 capabilities in a copy of the 2.0 list). */
void fmic_subst_set(fmic_subst *subst, size_t nsubst, const char *key, const char *value);
/* fmic_mdgen_write into the file at path (removed again when generation fails). 0, or -1
 * with err. */
int fmic_mdgen_write_file(const char *path, int fmi_version, const char *template_text,
                          const fmic_subst *subst, size_t nsubst, const fmic_var *vars,
                          size_t nvars, const fmic_unit *units, size_t nunits, char *err,
                          size_t errlen);
/* Writes text to the file at path ("cannot write the <what>" / "write error on the <what>").
 * 0, or -1 with err. */
int fmic_write_text_file(const char *path, const char *text, const char *what, char *err,
                         size_t errlen);

#endif
