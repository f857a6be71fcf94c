/* Internal representation of a loaded coefficient set, shared by the loader (cs_load.c),
 * the parameter builder (cs_params.c), the role table (cs_roles.c) and the accessors
 * (coeffset.c). Not part of the public API.
 *
 * A set is a list of named entries (the FMU parameters) plus a structure that says which
 * entry feeds which model quantity. The structure refers to entries through "uses": a use
 * is either the entry of the element itself or a reference (ref="name") to an entry
 * defined elsewhere, optionally negated. coeffset_to_params() reads the current entry
 * values through the uses, so an override of one entry changes every place that uses it. */
#ifndef AUV_CS_INTERNAL_H
#define AUV_CS_INTERNAL_H

#include <stddef.h>
#include "coeffset.h"
#include "units.h"

/* ---- roles: what a numeric element means, its SI dimension and its range ------------- */
enum cs_role_id {
    /* <rigidBody> */
    RB_MASS, RB_WEIGHT, RB_GRAVITY, RB_XG, RB_YG, RB_ZG,
    RB_IXX, RB_IYY, RB_IZZ, RB_IXY, RB_IXZ, RB_IYZ,
    /* <hydrostatics> */
    HY_BUOYANCY, HY_VOLUME, HY_XB, HY_YB, HY_ZB, HY_DENSITY, HY_COMPRESSIBILITY,
    /* <densityProfile><row> */
    ROW_DEPTH, ROW_DENSITY,
    /* <scaling> */
    SC_LENGTH,
    /* <crossflow> */
    CF_CD, CF_CDY, CF_CDZ, CF_NOSE_LENGTH, CF_NOSE_OFFSET, CF_MID_LENGTH, CF_TAIL_LENGTH,
    CF_TAIL_OFFSET, CF_NOSE_EXPONENT, CF_TAIL_ANGLE, CF_DIAMETER, CF_NOSE_X,
    /* <crossflow><station> */
    ST_X, ST_H, ST_B,
    /* <propeller> */
    PR_DIAMETER, PR_A1, PR_A2, PR_B1, PR_B2, PR_TNN, PR_TNU, PR_QNN, PR_QNU,
    PR_THRUST, PR_TORQUE, PR_NOMINAL_SPEED, PR_CD0, PR_ETA_GAIN, PR_CT_GAIN,
    PR_WAKE, PR_THRUST_DEDUCTION, PR_HULL_RESISTANCE, PR_NMAX,
    /* <thruster> */
    TH_X, TH_Y, TH_Z, TH_DIAMETER, TH_A1, TH_A2, TH_TNN, TH_TNU, TH_NMAX,
    /* <fin> */
    FN_X, FN_Y, FN_Z, FN_AREA, FN_LIFT_SLOPE, FN_DRAG_ZERO, FN_DRAG_INDUCED, FN_STALL,
    /* <actuator> */
    AC_MAX, AC_RATE_LIMIT, AC_TIME_CONSTANT,
    /* entries whose dimension comes from their own attributes */
    R_CONSTANT, R_TERM, R_ADDED_MASS, R_ADDED_MASS_DIAG,
    CS_ROLE_COUNT
};

/* Sections: the contiguous role ranges that a section's child tags are looked up in. */
enum cs_section {
    SEC_RIGID, SEC_HYDRO, SEC_ROW, SEC_SCALING, SEC_CROSSFLOW, SEC_STATION,
    SEC_PROPELLER, SEC_THRUSTER, SEC_FIN, SEC_ACTUATOR, SEC_COUNT
};

enum cs_range {
    RG_ANY,        /* finite */
    RG_POS,        /* > 0 */
    RG_NONNEG,     /* >= 0 */
    RG_NONPOS,     /* <= 0 */
    RG_GRAVITY,    /* (9, 10.5) m/s^2 */
    RG_DENSITY,    /* [900, 1100] kg/m^3 */
    RG_FIN_MAX,    /* (0, 90 deg) */
    RG_FRACTION,   /* [0, 1) */
    RG_STALL,      /* (0, 90 deg) */
    RG_TAIL_ANGLE, /* [0, 90 deg) */
    RG_COMPRESS,   /* [0, 1e-8] 1/Pa */
    RG_DRAG_COEFF, /* [0, 10] */
    RG_LIFT_SLOPE  /* (0, 20] 1/rad */
};

typedef struct {
    const char *tag;      /* XML element name inside its section */
    int e[UD_COUNT];      /* required SI exponents (unused for R_* roles) */
    int range;            /* enum cs_range */
} cs_role;

/* Role table and section ranges (cs_roles.c). */
const cs_role *cs_role_get(int role);
int cs_section_first(int section);
/* Role of child `tag` in `section`, or -1. */
int cs_role_lookup(int section, const char *tag);
/* NULL if v satisfies `range`, else a phrase such as "must be > 0". */
const char *cs_range_check(int range, double v);

/* ---- names (cs_names.c) -------------------------------------------------------------- */
/* NULL if `name` may be an entry/thruster name, else the reason. */
const char *cs_name_problem(const char *name);

/* ---- the set -------------------------------------------------------------------------- */
typedef struct {
    size_t name, unit, desc;  /* pool offsets: name, unit as written, "source; note" */
    size_t si_unit;           /* pool offset: canonical SI unit ("" if dimensionless) */
    double value;             /* SI value; the value as written when nondimensional */
    double scale;             /* SI = written * scale (1 when nondimensional) */
    int e[UD_COUNT];          /* SI exponents (0 when nondimensional) */
    int k;                    /* nondimensional: value * rho/2 * L^k; -1 = dimensional */
    int line;
    int role;                 /* role of the defining element */
    int referenced;           /* some ref="" names it */
    int display;              /* 1 if the written unit is not coherent SI (deg, rpm, ...) */
} cs_entry;

typedef struct {
    int entry;                /* index into entries; -1 while a ref is unresolved */
    int negate;               /* ref with negate="true" */
    int role;
    int line;
    size_t ref;               /* pool offset of the referenced name (0 = own entry) */
} cs_use;

typedef struct {
    int entry;
    unsigned char dof, family, nfactors;
    unsigned char factor[VEH_MAX_TERM_FACTORS];
    int multiplicity;         /* identical physical surfaces driven by the same channel */
} cs_term;

typedef struct {
    int entry, row, col;      /* M_A[row][col] = M_A[col][row] = -value */
} cs_added_mass;

enum cs_prop_form { PF_KTKQ, PF_DIRECT, PF_CONSTANT, PF_HEALEY };
enum cs_thr_form { TF_FORM_KTKQ, TF_FORM_DIRECT };

#define CS_RB_N (RB_IYZ - RB_MASS + 1)
#define CS_HY_N (HY_COMPRESSIBILITY - HY_BUOYANCY + 1)
#define CS_CF_N (CF_NOSE_X - CF_CD + 1)
#define CS_PR_N (PR_NMAX - PR_DIAMETER + 1)
#define CS_TH_N (TH_NMAX - TH_X + 1)
#define CS_FN_N (FN_STALL - FN_X + 1)
#define CS_AC_N (AC_TIME_CONSTANT - AC_MAX + 1)
#define CS_MAX_ADDED_MASS 36

struct coeffset {
    char *pool;               /* all strings, NUL-terminated, addressed by offset */
    size_t pool_len, pool_cap;
    size_t file, vehicle, source;
    cs_entry *e;
    size_t ne, cap_e;
    cs_use *u;
    size_t nu, cap_u;

    int rb[CS_RB_N];          /* use index per role, -1 = absent */
    int hy[CS_HY_N];
    int nrho;                 /* <densityProfile> rows: use indices of depth and density */
    int rho_row[VEH_MAX_PROFILE][2];
    int scaling_length;       /* use index, -1 = no <scaling> */
    int ma_coriolis_in_terms; /* <addedMass coriolis="inTerms"> */
    int nma;
    cs_added_mass ma[CS_MAX_ADDED_MASS];
    int nterms;
    cs_term term[VEH_MAX_TERMS];
    struct {
        int present, kind, law, enabled, ngauss;
        int slot[CS_CF_N];
        int nst;
        int st[VEH_MAX_STATIONS][3]; /* x, h, b */
    } cf;
    struct {
        int present, form, derived, hand; /* hand: -1 right, +1 left, 0 unspecified */
        int slot[CS_PR_N];
    } prop;
    int nthr;
    struct {
        size_t name;
        int form, line;
        double axis[3];
        int slot[CS_TH_N];
    } thr[VEH_MAX_THRUSTERS];
    int nfins;
    struct {
        int channel, line;
        double gain, axis[3];
        int slot[CS_FN_N];
    } fin[VEH_MAX_FINS];
    struct {
        int present, line;
        int slot[CS_AC_N];
    } act[FIN_NCHAN];
};

/* String of a pool offset. */
static inline const char *cs_str(const coeffset *cs, size_t off) { return cs->pool + off; }

/* Current SI value seen through use u (negated if the use says so). */
double cs_use_value(const coeffset *cs, int u);

#endif
