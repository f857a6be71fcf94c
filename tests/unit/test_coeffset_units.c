/* Unit strings of coefficient files: parsing to SI exponents and scale, canonical spelling
 * (round trip over every exponent combination), refusals; and the entry-name rules. */
#include <math.h>
#include <string.h>
#include "testutil.h"
#include "coeffs/units.h"
#include "coeffs/cs_internal.h"

static const double PI = 3.14159265358979323846;

static void expect(const char *s, int kg, int m, int sec, int rad, double scale)
{
    unit_dim u;
    char err[128];
    int rc = unit_parse(s, &u, err, sizeof err);
    CHECK(rc == 0, "\"%s\" refused: %s", s, err);
    if (rc) return;
    CHECK(u.e[UD_KG] == kg && u.e[UD_M] == m && u.e[UD_S] == sec && u.e[UD_RAD] == rad,
          "\"%s\" -> kg^%d m^%d s^%d rad^%d", s, u.e[0], u.e[1], u.e[2], u.e[3]);
    CHECK_REL(u.scale, scale, 1e-15, s);
}

static void refuse(const char *s, const char *why)
{
    unit_dim u;
    char err[128] = "";
    CHECK(unit_parse(s, &u, err, sizeof err) == -1, "\"%s\" accepted", s);
    CHECK(strstr(err, why) != NULL, "\"%s\": message \"%s\" lacks \"%s\"", s, err, why);
}

int main(void)
{
    expect("kg", 1, 0, 0, 0, 1.0);
    expect("N", 1, 1, -2, 0, 1.0);
    expect("N*m", 1, 2, -2, 0, 1.0);
    expect("kg*m^2/rad^2", 1, 2, 0, -2, 1.0);
    expect("kg/(m*rad)", 1, -1, 0, -1, 1.0);
    expect("kg/m*rad", 1, -1, 0, 1, 1.0); /* left-associative, as in arithmetic */
    expect("1/s", 0, 0, -1, 0, 1.0);
    expect("s^-1", 0, 0, -1, 0, 1.0);
    expect("(m/s)^2", 0, 2, -2, 0, 1.0);
    expect("m/s^2", 0, 1, -2, 0, 1.0);
    expect("rpm", 0, 0, -1, 0, 1.0 / 60.0);
    expect("rev/s", 0, 0, -1, 0, 1.0);
    expect("deg", 0, 0, 0, 1, PI / 180.0);
    expect("deg/s", 0, 0, -1, 1, PI / 180.0);
    expect("N/rpm^2", 1, 1, 0, 0, 3600.0);
    expect("Pa", 1, -1, -2, 0, 1.0);
    expect("1/Pa", -1, 1, 2, 0, 1.0);
    expect("kg/m^3", 1, -3, 0, 0, 1.0);
    expect(" kg * m ^ 2 ", 1, 2, 0, 0, 1.0);
    expect("1", 0, 0, 0, 0, 1.0);
    expect("-", 0, 0, 0, 0, 1.0);
    expect("m/rad", 0, 1, 0, -1, 1.0);

    refuse("", "empty");
    refuse("ft", "unknown unit symbol");
    refuse("kgm", "unknown unit symbol");
    refuse("kg/", "expected a unit symbol");
    refuse("kg^", "integer exponent");
    refuse("kg^x", "integer exponent");
    refuse("kg)", "unexpected character");
    refuse("(kg", "expected ')'");
    refuse("m^99", "too large");
    refuse("m^2^2", "unexpected character");
    refuse("2", "expected a unit symbol");
    refuse("- m", "unexpected text");
    refuse("((((((((((m))))))))))", "nested too deeply");
    refuse("nondim", "unknown unit symbol"); /* only the loader knows nondim (it needs scale) */

    /* canonical spelling */
    const struct { int e[4]; const char *s; } canon[] = {
        {{1, 1, -2, 0}, "kg*m/s^2"}, {{1, -1, 0, -1}, "kg/(m*rad)"}, {{0, 0, -1, 0}, "1/s"},
        {{0, 0, 0, 0}, ""}, {{0, 0, 0, 1}, "rad"}, {{1, 2, 0, -2}, "kg*m^2/rad^2"},
        {{0, 1, 0, -1}, "m/rad"}, {{-1, 1, 2, 0}, "m*s^2/kg"}};
    for (size_t i = 0; i < sizeof canon / sizeof canon[0]; i++) {
        char buf[64];
        unit_format(canon[i].e, buf, sizeof buf);
        CHECK(strcmp(buf, canon[i].s) == 0, "format -> \"%s\", want \"%s\"", buf, canon[i].s);
    }
    /* round trip over every combination of exponents -3..3 */
    int bad = 0;
    for (int a = -3; a <= 3; a++)
        for (int b = -3; b <= 3; b++)
            for (int c = -3; c <= 3; c++)
                for (int d = -3; d <= 3; d++) {
                    int e[4] = {a, b, c, d};
                    char buf[64], err[128];
                    unit_format(e, buf, sizeof buf);
                    unit_dim u;
                    if (!buf[0]) { bad += !(a == 0 && b == 0 && c == 0 && d == 0); continue; }
                    if (unit_parse(buf, &u, err, sizeof err) || !unit_same_dim(u.e, e) || u.scale != 1.0)
                        bad++;
                }
    CHECK(bad == 0, "%d exponent sets do not round-trip", bad);

    /* entry names */
    const char *const good[] = {"Yvv", "Cd0", "station_01_x", "x_b2", "delta_max", "n_max", "_a",
                                "eta_gain", "phi_offset", "u_nominal", "rho", NULL};
    for (const char *const *g = good; *g; g++)
        CHECK(cs_name_problem(*g) == NULL, "%s refused: %s", *g, cs_name_problem(*g));
    const char *const badn[] = {"x", "theta", "U", "n", "delta_b", "rtol", "coefficient_file",
                                "x0", "r0", "U0", "n0", "delta_r0", "enable_fins", "Fx_damping",
                                "F", "1abc", "a-b", "", "double", "while",
                                /* fixed FMU variables a hand list once missed */
                                "wave_Hs", "water_depth", "wave_seed", "trim_residual",
                                "n_actual", "wave_elevation", "quat0", "delta_b_state",
                                "a234567890123456789012345678901234567890123456789012345678901234x",
                                NULL};
    for (const char *const *b = badn; *b; b++) CHECK(cs_name_problem(*b) != NULL, "%s accepted", *b);
    return tu_finish("test_coeffset_units");
}
