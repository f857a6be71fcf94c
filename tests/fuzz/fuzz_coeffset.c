/* Fuzz target: the coefficient-set loader (XML -> schema -> semantic build -> params) on
 * an in-memory document, validated against the real resources/coeffset.xsd. A set that
 * loads must also answer every accessor consistently, survive setting each entry to its
 * own value, clone, and rebuild its parameters. */
#include <math.h>
#include <string.h>

#include "coeffs/coeffset.h"
#include "fuzz_common.h"
#include "model/vehicle.h"

#ifndef AUV_RESOURCES_DIR
#error "AUV_RESOURCES_DIR must name the resources/ folder"
#endif
#define XSD_PATH AUV_RESOURCES_DIR "/coeffset.xsd"
#define DOC_NAME "fuzz.xml"

static void check_set(coeffset *cs)
{
    FUZZ_CHECK(coeffset_vehicle(cs) != NULL && coeffset_source(cs) != NULL);
    size_t n = coeffset_count(cs);
    char err[512];
    for (size_t i = 0; i < n; i++) {
        const char *name = coeffset_name(cs, i);
        FUZZ_CHECK(name != NULL && name[0] != '\0');
        FUZZ_CHECK(coeffset_find(cs, name) == (long)i);
        double v = coeffset_value(cs, i);
        FUZZ_CHECK(isfinite(v));
        FUZZ_CHECK(coeffset_unit(cs, i) != NULL && coeffset_unit_written(cs, i) != NULL);
        FUZZ_CHECK(coeffset_display_unit(cs, i) != NULL && coeffset_description(cs, i) != NULL);
        FUZZ_CHECK(isfinite(coeffset_display_factor(cs, i)));
        int e[8];
        coeffset_unit_exponents(cs, i, e);
        FUZZ_CHECK(coeffset_nondim_scale(cs, i) >= -1);
        /* the loaded value passed every range check, so setting it again must pass too */
        if (coeffset_set(cs, i, v, err, sizeof err) != 0) {
            fprintf(stderr, "coeffset_set(%s, %.17g) refused its own value: %s\n", name, v, err);
            abort();
        }
        FUZZ_CHECK(coeffset_set(cs, i, NAN, err, sizeof err) != 0);
        FUZZ_CHECK(coeffset_value(cs, i) == v);
    }
    FUZZ_CHECK(coeffset_find(cs, "no such entry \x01") == -1);
    size_t nt = coeffset_thruster_count(cs);
    for (size_t i = 0; i < nt; i++)
        FUZZ_CHECK(coeffset_thruster_name(cs, i) != NULL);
    coeffset *copy = coeffset_clone(cs);
    FUZZ_CHECK(copy != NULL);
    FUZZ_CHECK(coeffset_count(copy) == n);
    vehicle_params p;
    memset(&p, 0, sizeof p);
    if (coeffset_to_params(copy, &p, err, sizeof err) != 0 || vehicle_prepare(&p, err, sizeof err) != 0) {
        fprintf(stderr, "a loaded set no longer builds: %s\n", err);
        abort();
    }
    coeffset_free(copy);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    memset(err, 'x', sizeof err);
    coeffset *cs = coeffset_load_memory((const char *)data, size, DOC_NAME, XSD_PATH, err, sizeof err);
    FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL);
    if (!cs) {
        /* every refusal names the document, as "fuzz.xml:LINE: ..." */
        FUZZ_CHECK(strncmp(err, DOC_NAME ":", sizeof DOC_NAME) == 0);
        return 0;
    }
    check_set(cs);
    coeffset_free(cs);
    return 0;
}
