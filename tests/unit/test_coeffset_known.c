/* coeffset_load_known(): a file whose bytes are the ones a build validated loads without the
 * schema being applied again, and gives the set coeffset_load gives; a file that differs by
 * one byte is validated as usual (a missing schema, a schema defect are reported). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "testutil.h"

/* The bytes of path (malloc'd) and their count; NULL if unreadable. */
static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = malloc(1 << 20);
    *n = buf ? fread(buf, 1, 1 << 20, f) : 0;
    fclose(f);
    return buf;
}

/* 1 when both sets have the same entries with the same values. */
static int same_set(const coeffset *a, const coeffset *b)
{
    if (coeffset_count(a) != coeffset_count(b))
        return 0;
    for (size_t i = 0; i < coeffset_count(a); i++)
        if (strcmp(coeffset_name(a, i), coeffset_name(b, i)) != 0 ||
            memcmp(&(double){coeffset_value(a, i)}, &(double){coeffset_value(b, i)},
                   sizeof(double)) != 0)
            return 0;
    return 1;
}

int main(void)
{
    const char *set = AUV_RESOURCES_DIR "/remus100.xml", *xsd = AUV_RESOURCES_DIR "/coeffset.xsd";
    const char *no_xsd = AUV_RESOURCES_DIR "/no-such-schema.xsd";
    char err[1024];
    size_t n = 0;
    char *bytes = slurp(set, &n);
    CHECK(bytes && n > 1000, "read %s", set);
    if (!bytes)
        return tu_finish("coeffset_known");
    coeffset *plain = coeffset_load(set, xsd, err, sizeof err);
    CHECK(plain != NULL, "coeffset_load: %s", err);

    coeffset *known = coeffset_load_known(set, xsd, bytes, n, err, sizeof err);
    CHECK(known && plain && same_set(known, plain), "known bytes: the same set (%s)", err);
    coeffset_free(known);
    /* the schema is not even opened for the known bytes ... */
    known = coeffset_load_known(set, no_xsd, bytes, n, err, sizeof err);
    CHECK(known != NULL, "known bytes need no schema: %s", err);
    coeffset_free(known);
    /* ... but it is for any other bytes: one byte changed, or a prefix */
    bytes[n / 2] ^= 1;
    known = coeffset_load_known(set, no_xsd, bytes, n, err, sizeof err);
    CHECK(known == NULL && strstr(err, "remus100.xml"), "other bytes are validated: %s", err);
    coeffset_free(known);
    bytes[n / 2] ^= 1;
    known = coeffset_load_known(set, no_xsd, bytes, n - 1, err, sizeof err);
    CHECK(known == NULL, "a shorter known copy does not count");
    coeffset_free(known);
    known = coeffset_load_known(set, no_xsd, NULL, 0, err, sizeof err);
    CHECK(known == NULL, "no known copy: validated");
    coeffset_free(known);
    known = coeffset_load_known(AUV_TEST_DATA_DIR "/bad_wrong_root.xml", xsd, bytes, n, err,
                                sizeof err);
    CHECK(known == NULL && strstr(err, "bad_wrong_root.xml:3: element <vehicleSet>: schema:"),
          "a defective file is refused with its line: %s", err);
    coeffset_free(known);
    coeffset_free(plain);
    free(bytes);
    return tu_finish("coeffset_known");
}
