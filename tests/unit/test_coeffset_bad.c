/* Malformed coefficient files are refused with a message that names file, line and element
 * (tests/unit/data/bad_*.xml, each one defect away from minimal_valid.xml), and loading
 * never crashes or leaks (ASan/valgrind builds check the latter): truncations of a real
 * set, garbage bytes, a missing schema and a missing file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/coeffset.h"

#define MAX_SUBS 4

typedef struct {
    const char *file;
    const char *expect[MAX_SUBS];
} bad_case;

/* Expected messages: line numbers counted in the files themselves. */
static const bad_case cases[] = {
    {"bad_not_wellformed.xml", {"bad_not_wellformed.xml:19: element <", "not well-formed XML", "Iyy"}},
    {"bad_missing_element.xml", {"bad_missing_element.xml:10: element <rigidBody>: schema:", "gravity"}},
    {"bad_wrong_unit.xml", {"bad_wrong_unit.xml:38: element <term> \"Yvv\": unit \"kg\" has the wrong dimension: expected kg/m"}},
    {"bad_nan.xml", {"bad_nan.xml:16: element <Ixx> \"Ixx\": value \"NaN\" is not a finite number"}},
    {"bad_negative_mass.xml", {"bad_negative_mass.xml:11: element <mass> \"m\": value -30 kg must be > 0"}},
    {"bad_unknown_factor.xml", {"bad_unknown_factor.xml:39: element <term> \"Nrr\": unknown factor \"|x|\""}},
    {"bad_duplicate_name.xml", {"bad_duplicate_name.xml:39: element <term> \"Yvv\": duplicate name \"Yvv\" (first defined at line 38)"}},
    {"bad_reserved_name.xml", {"bad_reserved_name.xml:15: element <zG> \"theta\": name \"theta\" is reserved for an FMU variable"}},
    {"bad_reserved_initial.xml", {"bad_reserved_initial.xml:13: element <xG> \"x0\": name \"x0\" is reserved for an FMU initial value"}},
    {"bad_reserved_prefix.xml", {"bad_reserved_prefix.xml:14: element <yG> \"Fy_damping\": name \"Fy_damping\" is reserved"}},
    {"bad_rho_range.xml", {"bad_rho_range.xml:25: element <density> \"rho\": value 1300 kg/m^3 must lie in [900, 1100]"}},
    {"bad_gravity_range.xml", {"bad_gravity_range.xml:12: element <gravity> \"g\": value 12 m/s^2 must lie in (9, 10.5)"}},
    {"bad_empty.xml", {"bad_empty.xml:1: element <none>: empty file"}},
    {"bad_wrong_root.xml", {"bad_wrong_root.xml:3: element <vehicleSet>: schema:"}},
    {"bad_number_syntax.xml", {"bad_number_syntax.xml:17: element <Iyy> \"Iyy\": schema:", "'3.5.1' is not a valid value of the atomic type 'xs:double'"}},
    {"bad_unknown_dof.xml", {"bad_unknown_dof.xml:39: element <term> \"Nrr\": schema:", "'Q'"}},
    {"bad_unit_syntax.xml", {"bad_unit_syntax.xml:40: element <term> \"Yuudr\": unit \"kg/(m*rad\": expected ')'"}},
    {"bad_unknown_unit.xml", {"bad_unknown_unit.xml:22: element <xB> \"xb\": unit \"ft\": unknown unit symbol"}},
    {"bad_fin_max.xml", {"bad_fin_max.xml:49: element <max> \"delta_max\": value 1.65806 rad must lie in (0, 90) deg"}},
    {"bad_no_actuator.xml", {"bad_no_actuator.xml:3: element <coefficientSet>: channel delta_r has fins but no <actuator"}},
    {"bad_ref_missing.xml", {"bad_ref_missing.xml:22: element <xB> \"x_nowhere\": ref names no entry"}},
    {"bad_ref_dimension.xml", {"bad_ref_dimension.xml:22: element <xB> \"m\": ref to an entry of dimension kg, expected m"}},
    {"bad_asymmetric_added_mass.xml", {"bad_asymmetric_added_mass.xml:31: element <entry> \"Nvdot\": M_A must be symmetric", "\"Yrdot\" (1.9, line 30)"}},
    {"bad_added_mass_sign.xml", {"bad_added_mass_sign.xml:29: element <entry> \"Yvdot\": value 35 kg must be <= 0"}},
    {"bad_nondim_without_scaling.xml", {"bad_nondim_without_scaling.xml:39: element <coefficientSet>: non-dimensional entries need <scaling>"}},
    {"bad_nondim_scale.xml", {"bad_nondim_scale.xml:42: element <term> \"Nrr\": scale=\"4\" does not fit", "scale=\"5\""}},
    {"bad_dtd.xml", {"bad_dtd.xml:1: element <none>: a DOCTYPE/DTD is not allowed"}},
    {"bad_inertia_tensor.xml", {"bad_inertia_tensor.xml:3: element <coefficientSet>: inertia tensor", "not positive"}},
    {"bad_propeller_form.xml", {"bad_propeller_form.xml:42: element <propeller>: form \"direct\" needs <Qnn>"}},
    {"bad_eps_without_race.xml", {"bad_eps_without_race.xml:39: element <term>: factor eps needs the propeller-race model"}},
    {"bad_no_finsign.xml", {"bad_no_finsign.xml:3: element <coefficientSet>: channel delta_r has fins but <conventions> has no <finSign"}},
    {"bad_c_keyword.xml", {"bad_c_keyword.xml:14: element <yG> \"double\": name \"double\" is a C keyword"}},
    {"bad_overflow.xml", {"bad_overflow.xml:16: element <Ixx> \"Ixx\": value \"1e999\" is not a finite number"}},
};


static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *buf = malloc(1 << 20);
    *len = buf ? fread(buf, 1, 1 << 20, f) : 0;
    fclose(f);
    return buf;
}

int main(void)
{
    char err[1024], path[512];
    const char *xsd = AUV_RESOURCES_DIR "/coeffset.xsd";

    coeffset *ok = coeffset_load(AUV_TEST_DATA_DIR "/minimal_valid.xml", xsd, err, sizeof err);
    CHECK(ok != NULL, "the base of the bad files loads: %s", err);
    coeffset_free(ok);

    int n = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++, n++) {
        snprintf(path, sizeof path, "%s/%s", AUV_TEST_DATA_DIR, cases[i].file);
        /* the file name in messages is what the caller passed; use the bare name */
        size_t len = 0;
        char *buf = read_all(path, &len);
        CHECK(buf != NULL, "read %s", path);
        if (!buf) continue;
        coeffset *cs = coeffset_load_memory(buf, len, cases[i].file, xsd, err, sizeof err);
        CHECK(cs == NULL, "%s must be refused", cases[i].file);
        coeffset_free(cs);
        for (int k = 0; k < MAX_SUBS && cases[i].expect[k]; k++)
            CHECK(strstr(err, cases[i].expect[k]) != NULL, "%s: message\n  %s\nlacks\n  %s",
                  cases[i].file, err, cases[i].expect[k]);
        /* the same through the file API: message starts with the path */
        cs = coeffset_load(path, xsd, err, sizeof err);
        CHECK(cs == NULL && strncmp(err, path, strlen(path)) == 0, "%s via path: %s", cases[i].file, err);
        coeffset_free(cs);
        free(buf);
    }
    CHECK(n >= 12, "at least 12 malformed files (%d)", n);

    /* a missing file, a missing schema, NULL arguments, a tiny error buffer */
    CHECK(coeffset_load(AUV_TEST_DATA_DIR "/no_such_file.xml", xsd, err, sizeof err) == NULL &&
          strstr(err, "no_such_file.xml") && strstr(err, "cannot open"), "missing file: %s", err);
    CHECK(coeffset_load(AUV_TEST_DATA_DIR "/minimal_valid.xml", AUV_TEST_DATA_DIR "/none.xsd", err,
                        sizeof err) == NULL && strstr(err, "none.xsd"), "missing schema: %s", err);
    CHECK(coeffset_load(AUV_TEST_DATA_DIR "/minimal_valid.xml", NULL, err, sizeof err) == NULL &&
          strstr(err, "coeffset.xsd"), "no schema beside the file: %s", err);
    CHECK(coeffset_load_memory(NULL, 10, "x.xml", xsd, err, sizeof err) == NULL, "NULL buffer");
    CHECK(coeffset_load(NULL, xsd, err, sizeof err) == NULL, "NULL path");
    char tiny[8];
    CHECK(coeffset_load(AUV_TEST_DATA_DIR "/bad_nan.xml", xsd, tiny, sizeof tiny) == NULL &&
          strlen(tiny) == sizeof tiny - 1, "message truncated safely");
    CHECK(coeffset_load(AUV_TEST_DATA_DIR "/bad_nan.xml", xsd, NULL, 0) == NULL, "no error buffer");

    /* truncations of a real set and garbage never crash and never load */
    size_t len = 0;
    char *remus = read_all(AUV_RESOURCES_DIR "/remus100.xml", &len);
    CHECK(remus != NULL && len > 1000, "read remus100.xml");
    if (remus) {
        const char *end = strstr(remus, "</coefficientSet>");
        size_t full = end ? (size_t)(end - remus) : len;
        int refused = 0, tried = 0;
        for (size_t cut = 0; cut < full; cut += 173, tried++) {
            coeffset *cs = coeffset_load_memory(remus, cut, "cut.xml", xsd, err, sizeof err);
            refused += cs == NULL && strncmp(err, "cut.xml:", 8) == 0;
            coeffset_free(cs);
        }
        CHECK(refused == tried, "all %d truncations refused with a message (%d)", tried, refused);
        unsigned s = 12345u;
        for (int t = 0; t < 40; t++) {
            char junk[600];
            memcpy(junk, remus, sizeof junk);
            for (int k = 0; k < 8; k++) {
                s = s * 1103515245u + 12345u;
                junk[(s >> 8) % sizeof junk] = (char)(s >> 20);
            }
            coeffset *cs = coeffset_load_memory(junk, sizeof junk, "junk.xml", xsd, err, sizeof err);
            CHECK(cs == NULL && err[0], "corrupted prefix %d refused", t);
            coeffset_free(cs);
        }
        free(remus);
    }

    /* override errors */
    coeffset *cs = coeffset_load(AUV_TEST_DATA_DIR "/minimal_valid.xml", xsd, err, sizeof err);
    if (cs) {
        CHECK(coeffset_set(cs, 9999, 1.0, err, sizeof err) == -1, "index out of range");
        long im = coeffset_find(cs, "m");
        CHECK(coeffset_set(cs, (size_t)im, -1.0, err, sizeof err) == -1 && strstr(err, "m = -1") &&
              strstr(err, "must be > 0") && strstr(err, "minimal_valid.xml:11"), "negative mass: %s", err);
        CHECK(coeffset_value(cs, (size_t)im) == 30.0, "value unchanged after a refused set");
        long iy = coeffset_find(cs, "Yrdot");
        CHECK(coeffset_set(cs, (size_t)iy, 2.5, err, sizeof err) == 0, "Yrdot alone is accepted");
        vehicle_params *p = malloc(sizeof *p);
        CHECK(p && coeffset_to_params(cs, p, err, sizeof err) == -1 && strstr(err, "symmetric"),
              "but M_A then is not symmetric: %s", err);
        free(p);
        coeffset_free(cs);
    }
    return tu_finish("test_coeffset_bad");
}
