/* The role table: for every numeric element of a coefficient file, its XML tag, the SI
 * dimension its unit must have and the range its value must lie in. One table, so the
 * schema, the loader and the override check (coeffset_set) cannot disagree. */
#include <math.h>
#include <string.h>
#include "cs_internal.h"

#define D0     {0, 0, 0, 0}
#define KG     {1, 0, 0, 0}
#define LEN    {0, 1, 0, 0}
#define FORCE  {1, 1, -2, 0}
#define TORQUE {1, 2, -2, 0}
#define ACCEL  {0, 1, -2, 0}
#define INERT  {1, 2, 0, 0}
#define VOL    {0, 3, 0, 0}
#define DENS   {1, -3, 0, 0}
#define INVPA  {-1, 1, 2, 0}
#define ANGLE  {0, 0, 0, 1}
#define AREA   {0, 2, 0, 0}
#define PERRAD {0, 0, 0, -1}
#define RATE   {0, 0, -1, 1}
#define TIME   {0, 0, 1, 0}
#define KGM    {1, 1, 0, 0}
#define FREQ   {0, 0, -1, 0}
#define KGPM   {1, -1, 0, 0}
#define MPRAD  {0, 1, 0, -1}

static const cs_role roles[CS_ROLE_COUNT] = {
    [RB_MASS] = {"mass", KG, RG_POS},
    [RB_WEIGHT] = {"weight", FORCE, RG_POS},
    [RB_GRAVITY] = {"gravity", ACCEL, RG_GRAVITY},
    [RB_XG] = {"xG", LEN, RG_ANY},
    [RB_YG] = {"yG", LEN, RG_ANY},
    [RB_ZG] = {"zG", LEN, RG_ANY},
    [RB_IXX] = {"Ixx", INERT, RG_POS},
    [RB_IYY] = {"Iyy", INERT, RG_POS},
    [RB_IZZ] = {"Izz", INERT, RG_POS},
    [RB_IXY] = {"Ixy", INERT, RG_ANY},
    [RB_IXZ] = {"Ixz", INERT, RG_ANY},
    [RB_IYZ] = {"Iyz", INERT, RG_ANY},

    [HY_BUOYANCY] = {"buoyancy", FORCE, RG_POS},
    [HY_VOLUME] = {"volume", VOL, RG_POS},
    [HY_XB] = {"xB", LEN, RG_ANY},
    [HY_YB] = {"yB", LEN, RG_ANY},
    [HY_ZB] = {"zB", LEN, RG_ANY},
    [HY_DENSITY] = {"density", DENS, RG_DENSITY},
    [HY_COMPRESSIBILITY] = {"compressibility", INVPA, RG_COMPRESS},

    [ROW_DEPTH] = {"depth", LEN, RG_ANY},
    [ROW_DENSITY] = {"density", DENS, RG_DENSITY},

    [SC_LENGTH] = {"length", LEN, RG_POS},

    [CF_CD] = {"cd", D0, RG_DRAG_COEFF},
    [CF_CDY] = {"cdy", D0, RG_DRAG_COEFF},
    [CF_CDZ] = {"cdz", D0, RG_DRAG_COEFF},
    [CF_NOSE_LENGTH] = {"noseLength", LEN, RG_POS},
    [CF_NOSE_OFFSET] = {"noseOffset", LEN, RG_NONNEG},
    [CF_MID_LENGTH] = {"midLength", LEN, RG_NONNEG},
    [CF_TAIL_LENGTH] = {"tailLength", LEN, RG_POS},
    [CF_TAIL_OFFSET] = {"tailOffset", LEN, RG_NONNEG},
    [CF_NOSE_EXPONENT] = {"noseExponent", D0, RG_POS},
    [CF_TAIL_ANGLE] = {"tailAngle", ANGLE, RG_TAIL_ANGLE},
    [CF_DIAMETER] = {"diameter", LEN, RG_POS},
    [CF_NOSE_X] = {"noseX", LEN, RG_ANY},

    [ST_X] = {"x", LEN, RG_ANY},
    [ST_H] = {"h", LEN, RG_NONNEG},
    [ST_B] = {"b", LEN, RG_NONNEG},

    [PR_DIAMETER] = {"diameter", LEN, RG_POS},
    [PR_A1] = {"a1", D0, RG_ANY},
    [PR_A2] = {"a2", D0, RG_ANY},
    [PR_B1] = {"b1", D0, RG_ANY},
    [PR_B2] = {"b2", D0, RG_ANY},
    [PR_TNN] = {"Tnn", KGM, RG_ANY},
    [PR_TNU] = {"TnU", KG, RG_ANY},
    [PR_QNN] = {"Qnn", INERT, RG_ANY},
    [PR_QNU] = {"QnU", KGM, RG_ANY},
    [PR_THRUST] = {"thrust", FORCE, RG_POS},
    [PR_TORQUE] = {"torque", TORQUE, RG_ANY},
    [PR_NOMINAL_SPEED] = {"nominalSpeed", FREQ, RG_POS},
    [PR_CD0] = {"Cd0", D0, RG_POS},
    [PR_ETA_GAIN] = {"etaGain", MPRAD, RG_POS},
    [PR_CT_GAIN] = {"ctGain", D0, RG_POS},
    [PR_WAKE] = {"wake", D0, RG_FRACTION},
    [PR_THRUST_DEDUCTION] = {"thrustDeduction", D0, RG_FRACTION},
    [PR_HULL_RESISTANCE] = {"hullResistance", KGPM, RG_NONPOS},
    [PR_NMAX] = {"nMax", FREQ, RG_NONNEG},

    [TH_X] = {"x", LEN, RG_ANY},
    [TH_Y] = {"y", LEN, RG_ANY},
    [TH_Z] = {"z", LEN, RG_ANY},
    [TH_DIAMETER] = {"diameter", LEN, RG_POS},
    [TH_A1] = {"a1", D0, RG_ANY},
    [TH_A2] = {"a2", D0, RG_ANY},
    [TH_TNN] = {"Tnn", KGM, RG_ANY},
    [TH_TNU] = {"TnU", KG, RG_ANY},
    [TH_NMAX] = {"nMax", FREQ, RG_NONNEG},

    [FN_X] = {"x", LEN, RG_ANY},
    [FN_Y] = {"y", LEN, RG_ANY},
    [FN_Z] = {"z", LEN, RG_ANY},
    [FN_AREA] = {"area", AREA, RG_POS},
    [FN_LIFT_SLOPE] = {"liftSlope", PERRAD, RG_LIFT_SLOPE},
    [FN_DRAG_ZERO] = {"dragZero", D0, RG_DRAG_COEFF},
    [FN_DRAG_INDUCED] = {"dragInduced", D0, RG_DRAG_COEFF},
    [FN_STALL] = {"stallAngle", ANGLE, RG_STALL},

    [AC_MAX] = {"max", ANGLE, RG_FIN_MAX},
    [AC_RATE_LIMIT] = {"rateLimit", RATE, RG_NONNEG},
    [AC_TIME_CONSTANT] = {"timeConstant", TIME, RG_NONNEG},

    [R_CONSTANT] = {"constant", D0, RG_ANY},
    [R_TERM] = {"term", D0, RG_ANY},
    [R_ADDED_MASS] = {"entry", D0, RG_ANY},
    [R_ADDED_MASS_DIAG] = {"entry", D0, RG_NONPOS},
};

static const struct { int first, last; } sections[SEC_COUNT] = {
    [SEC_RIGID] = {RB_MASS, RB_IYZ},
    [SEC_HYDRO] = {HY_BUOYANCY, HY_COMPRESSIBILITY},
    [SEC_ROW] = {ROW_DEPTH, ROW_DENSITY},
    [SEC_SCALING] = {SC_LENGTH, SC_LENGTH},
    [SEC_CROSSFLOW] = {CF_CD, CF_NOSE_X},
    [SEC_STATION] = {ST_X, ST_B},
    [SEC_PROPELLER] = {PR_DIAMETER, PR_NMAX},
    [SEC_THRUSTER] = {TH_X, TH_NMAX},
    [SEC_FIN] = {FN_X, FN_STALL},
    [SEC_ACTUATOR] = {AC_MAX, AC_TIME_CONSTANT},
};

/* Role descriptor; role must be valid. */
const cs_role *cs_role_get(int role) { return &roles[role]; }

/* First role of a section. */
int cs_section_first(int section) { return sections[section].first; }

/* Number of roles of a section. */

/* Role of a child tag in a section, or -1. */
int cs_role_lookup(int section, const char *tag)
{
    if (section < 0 || section >= SEC_COUNT || !tag) return -1;
    for (int r = sections[section].first; r <= sections[section].last; r++)
        if (strcmp(roles[r].tag, tag) == 0) return r;
    return -1;
}

/* Range check of a value in SI; NULL when acceptable. */
const char *cs_range_check(int range, double v)
{
    const double deg = 3.14159265358979323846 / 180.0;
    if (!isfinite(v)) return "must be a finite number";
    switch (range) {
    case RG_ANY: return NULL;
    case RG_POS: return v > 0.0 ? NULL : "must be > 0";
    case RG_NONNEG: return v >= 0.0 ? NULL : "must be >= 0";
    case RG_NONPOS: return v <= 0.0 ? NULL : "must be <= 0";
    case RG_GRAVITY: return (v > 9.0 && v < 10.5) ? NULL : "must lie in (9, 10.5) m/s^2";
    case RG_DENSITY: return (v >= 900.0 && v <= 1100.0) ? NULL : "must lie in [900, 1100] kg/m^3";
    case RG_FIN_MAX: return (v > 0.0 && v < 90.0 * deg) ? NULL : "must lie in (0, 90) deg";
    case RG_FRACTION: return (v >= 0.0 && v < 1.0) ? NULL : "must lie in [0, 1)";
    case RG_STALL: return (v > 0.0 && v < 90.0 * deg) ? NULL : "must lie in (0, 90) deg";
    case RG_TAIL_ANGLE: return (v >= 0.0 && v < 90.0 * deg) ? NULL : "must lie in [0, 90) deg";
    case RG_COMPRESS: return (v >= 0.0 && v <= 1e-8) ? NULL : "must lie in [0, 1e-8] 1/Pa";
    case RG_DRAG_COEFF: return (v >= 0.0 && v <= 10.0) ? NULL : "must lie in [0, 10]";
    case RG_LIFT_SLOPE: return (v > 0.0 && v <= 20.0) ? NULL : "must lie in (0, 20] 1/rad";
    default: return "has an unknown range";
    }
}
