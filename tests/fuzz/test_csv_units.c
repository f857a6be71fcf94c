/* Regression checks for the input-CSV reader's unit conversion (findings of fuzz_csv):
 * a column in a display unit converts exactly as (x - offset) / factor, also when the
 * offset is huge next to 1/factor; a finite cell that overflows once converted is refused
 * with its line. Expected values are computed by hand from the display-unit definitions
 * in fuzz_csv_model.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fr_input.h"
#include "fr_md.h"
#include "fuzz_common.h"
#include "fuzz_csv_model.h"
#include "testcheck.h"

static fr_input *load(const fr_model_description *md, const char *text, fr_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/units.csv", fuzz_scratch_dir());
    fuzz_write_file(path, (const uint8_t *)text, strlen(text));
    return fr_input_load(path, md, err);
}

static double at(const fr_input *in, size_t col, double t)
{
    fr_value v;
    fr_input_value(in, col, t, &v, NULL);
    return v.real;
}

int main(void)
{
    fr_model_description md;
    fr_error err;
    if (fr_md_load_memory(model_xml, sizeof model_xml - 1, "fuzzcsv.xml", &md, &err) != 0) {
        fprintf(stderr, "model refused: %s\n", err.msg);
        return 1;
    }
    /* huge: factor 1e300, offset 1e300 -> K = (x - 1e300) / 1e300: 2e300 -> 1, 3e300 -> 2 */
    fr_input *in = load(&md, "time,temp [huge]\n0,2e300\n1,3e300\n", &err);
    CHECK(in != NULL, "huge display unit refused: %s", err.msg);
    if (in) {
        CHECK(at(in, 0, 0.0) == 1.0, "2e300 huge = %.17g K, expected 1", at(in, 0, 0.0));
        CHECK(at(in, 0, 1.0) == 2.0, "3e300 huge = %.17g K, expected 2", at(in, 0, 1.0));
        fr_input_free(in);
    }
    /* degC: offset -273.15 -> K = x + 273.15; deg: factor 180/pi */
    in = load(&md, "time,temp [degC],delta [deg],len [mm]\n0,20,90,2500\n", &err);
    CHECK(in != NULL, "degC/deg/mm refused: %s", err.msg);
    if (in) {
        CHECK(fabs(at(in, 0, 0.0) - 293.15) < 1e-12, "20 degC = %.17g K", at(in, 0, 0.0));
        CHECK(fabs(at(in, 1, 0.0) - 1.5707963267948966) < 1e-15, "90 deg = %.17g rad", at(in, 1, 0.0));
        CHECK(fabs(at(in, 2, 0.0) - 2.5) < 1e-15, "2500 mm = %.17g m", at(in, 2, 0.0));
        fr_input_free(in);
    }
    /* tiny: factor 1e-300 -> 1e10 tiny = 1e310 K: beyond a double, refused on line 3 */
    in = load(&md, "time,temp [tiny]\n0,1\n1,1e10\n", &err);
    CHECK(in == NULL, "an overflowing conversion was accepted");
    if (in) fr_input_free(in);
    else CHECK(strstr(err.msg, ":3:") && strstr(err.msg, "out of range"), "message: %s", err.msg);
    fr_md_free(&md);
    return tu_finish("fuzz.csv_units");
}
