/* Entry names become FMU parameter names (and may end up in generated C), so they must be
 * C identifiers that cannot collide with the FMU's own variables.
 *
 * Reserved: the vehicle FMU's fixed variables (its table, variables.def); every name starting
 * with "enable_" (family switches) or "F" (force-breakdown outputs F<dof>_<family>); and a
 * reserved name followed by "0" (initial values x0 ... r0, and the same pattern for the
 * others). A plain trailing 0 is allowed: source names such as Healey's Cd0 must stay
 * traceable, and "Cd" is not an FMU variable. */
#include <string.h>
#include "cs_internal.h"

static const char *const reserved[] = {
#define FMU_VAR(nm, ...) #nm,
#define FMU_STATE(nm, ...) #nm,
#include "vehicle_fmu/variables.def"
#undef FMU_VAR
#undef FMU_STATE
};

static const char *const c_keywords[] = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch",
    "typedef", "union", "unsigned", "void", "volatile", "while", "_Alignas", "_Alignof",
    "_Atomic", "_Bool", "_Complex", "_Generic", "_Imaginary", "_Noreturn", "_Static_assert",
    "_Thread_local",
};

#define CS_NAME_MAX 64

static int is_alpha_(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* NULL if the name is acceptable, else a phrase explaining why not. */
const char *cs_name_problem(const char *name)
{
    if (!name || !name[0]) return "is empty";
    size_t len = strlen(name);
    if (len > CS_NAME_MAX) return "is longer than 64 characters";
    if (!is_alpha_(name[0])) return "is not a C identifier (must start with a letter or _)";
    for (size_t i = 1; i < len; i++)
        if (!is_alpha_(name[i]) && !is_digit(name[i]))
            return "is not a C identifier (letters, digits and _ only)";
    for (size_t i = 0; i < sizeof c_keywords / sizeof c_keywords[0]; i++)
        if (strcmp(name, c_keywords[i]) == 0) return "is a C keyword";
    /* the initial-value pattern first: x0 is a variable too, but this says why */
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++) {
        size_t rl = strlen(reserved[i]);
        if (len == rl + 1 && strncmp(name, reserved[i], rl) == 0 && name[rl] == '0')
            return "is reserved for an FMU initial value (<variable>0)";
    }
    for (size_t i = 0; i < sizeof reserved / sizeof reserved[0]; i++)
        if (strcmp(name, reserved[i]) == 0) return "is reserved for an FMU variable";
    if (strncmp(name, "enable_", 7) == 0) return "is reserved (enable_* are FMU family switches)";
    if (name[0] == 'F') return "is reserved (F* are FMU force outputs)";
    return NULL;
}
