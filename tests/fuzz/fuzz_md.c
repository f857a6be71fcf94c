/* Fuzz target: the harness's modelDescription.xml reader (fr_md_load_memory). A description
 * that passes must be internally consistent: names unique and found, units resolved. */
#include <math.h>
#include <string.h>

#include "fr_md.h"
#include "fuzz_common.h"

static void check_md(const fr_model_description *md)
{
    FUZZ_CHECK(md->fmi_version && md->model_name && md->guid && md->model_identifier);
    for (size_t u = 0; u < md->n_units; u++) {
        FUZZ_CHECK(md->units[u].name != NULL);
        for (size_t d = 0; d < md->units[u].n_display; d++)
            FUZZ_CHECK(md->units[u].display[d].name != NULL);
    }
    for (size_t i = 0; i < md->n_vars; i++) {
        const fr_variable *v = &md->vars[i];
        FUZZ_CHECK(v->name != NULL);
        FUZZ_CHECK(fr_md_find(md, v->name) == v);
        FUZZ_CHECK(fr_type_name(v->type) && fr_causality_name(v->causality));
        FUZZ_CHECK(fr_variability_name(v->variability) && fr_initial_name(v->initial));
        if (v->type == FR_STRING) FUZZ_CHECK(!v->has_start || v->start_string != NULL);
        if (v->unit_def) {
            FUZZ_CHECK(v->unit && strcmp(v->unit_def->name, v->unit) == 0);
            for (size_t d = 0; d < v->unit_def->n_display; d++)
                FUZZ_CHECK(fr_md_find_display_unit(v, v->unit_def->display[d].name) != NULL);
        }
        if (v->display_unit) FUZZ_CHECK(v->unit_def != NULL);
        FUZZ_CHECK(fr_md_find_display_unit(v, "no such unit \x01") == NULL);
    }
    FUZZ_CHECK(fr_md_find(md, "no such variable \x01") == NULL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fr_model_description md;
    fr_error err;
    memset(&err, 'x', sizeof err);
    if (fr_md_load_memory((const char *)data, size, "modelDescription.xml", &md, &err) != 0) {
        FUZZ_CHECK(memchr(err.msg, '\0', sizeof err.msg) != NULL && err.msg[0] != '\0');
        return 0;
    }
    check_md(&md);
    fr_md_free(&md);
    return 0;
}
