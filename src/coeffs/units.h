/* Unit strings of coefficient files: parsing into SI base exponents with a scale factor,
 * canonical formatting, dimension comparison. Pure functions, no allocation. */
#ifndef AUV_UNITS_H
#define AUV_UNITS_H

#include <stddef.h>

/* Base dimensions of the model's quantities. rad is a base unit as in FMI; a propeller
 * revolution is dimensionless (n in rev/s has the dimension 1/s). */
enum { UD_KG, UD_M, UD_S, UD_RAD, UD_COUNT };

typedef struct {
    int e[UD_COUNT];   /* exponents of kg, m, s, rad */
    double scale;      /* SI value = written value * scale (deg: pi/180, rpm: 1/60) */
} unit_dim;

/* Parses products, quotients and integer powers of kg m s N Pa rad deg rpm rev and "1"
 * (e.g. "kg*m^2/rad^2", "kg/(m*rad)", "1/s", "N/rpm^2"); "1" and "-" alone are
 * dimensionless. Returns 0, or -1 with a reason in err. */
int unit_parse(const char *s, unit_dim *out, char *err, size_t errlen);

/* 1 if the exponents are equal (scale ignored). */
int unit_same_dim(const int a[UD_COUNT], const int b[UD_COUNT]);

/* Canonical SI spelling of the exponents, e.g. "kg*m/s^2", "kg/(m*rad)", "1/s"; "" when
 * dimensionless. The result parses back to the same exponents with scale 1. */
void unit_format(const int e[UD_COUNT], char *buf, size_t buflen);

#endif
