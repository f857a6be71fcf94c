/* Restoring force of weight and buoyancy, seed eq. (8), written as vectors so that no sign
 * is left to guess: with k_b = R^T e3 (the NED down axis in body axes),
 *   weight   W k_b at rG,   buoyancy -B k_b at rB,
 *   F = (W - B) k_b,   M = (W rG - B rB) x k_b.
 * Since k_b = [-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi)] this is eq. (8)
 * component by component, e.g. K = (yG W - yB B) cos(theta) cos(phi)
 * - (zG W - zB B) cos(theta) sin(phi). Using R (not Euler angles) keeps it valid at
 * theta = +-90 deg.
 *
 * At the free surface the buoyancy is the pressure of the water below the local surface,
 * integrated strip by strip: the hull is cut into sections normal to its axis (the
 * cross-flow profile), each section's wet part is the part of its ellipse below the
 * waterline (the straight line where the locally horizontal surface, calm or at the wave
 * elevation above that section, cuts the section plane), and B = rho g Vol sum wv_k phi_k
 * acts at the centre of the wet volume. Slicing normal to the axis makes this exact for
 * any pitch and roll (up to the quadrature) in calm water; in waves it takes the surface as
 * flat across a section (hull diameter << wave length). Fully submerged, the constant
 * B = rho g Vol at rB of the set is used unchanged. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "forces.h"
#include "waves.h"

#define PI 3.14159265358979323846

/* Linear interpolation in a depth table, held constant beyond its ends. */
static double profile_at(const veh_profile *t, double z)
{
    if (t->n <= 0) return 0.0;
    if (t->n == 1 || z <= t->z[0]) return t->value[0];
    if (z >= t->z[t->n - 1]) return t->value[t->n - 1];
    int lo = 0, hi = t->n - 1; /* invariant: z[lo] <= z < z[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (z < t->z[mid]) hi = mid;
        else lo = mid;
    }
    double s = (z - t->z[lo]) / (t->z[hi] - t->z[lo]);
    return t->value[lo] + s * (t->value[hi] - t->value[lo]);
}

/* Water density at depth z, from the rho profile. */
double vehicle_rho_at(const vehicle_params *p, double z) { return profile_at(&p->rho, z); }

/* Displaced volume at depth z (hull compressibility), from the volume profile. */
double vehicle_volume_at(const vehicle_params *p, double z) { return profile_at(&p->volume, z); }

/* Wet fraction of the unit disc with its centre t radii below the waterline: the circular
 * segment below a chord at distance t, area alpha - sin(alpha) cos(alpha) with
 * alpha = acos(-t) its half angle, over pi. */
double surface_disc_wet(double t)
{
    if (t >= 1.0) return 1.0;
    if (t <= -1.0) return 0.0;
    const double al = acos(-t);
    return (al - sin(al) * cos(al)) / PI;
}

/* First moment of that wet segment about the centre along the downward normal, over pi:
 * the full disc has none, so it is minus the dry cap's, (2/3)(1 - t^2)^(3/2). */
double surface_disc_moment(double t)
{
    if (t >= 1.0 || t <= -1.0) return 0.0;
    const double s2 = 1.0 - t * t;
    return 2.0 / 3.0 * s2 * sqrt(s2) / PI;
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* Radius of the disc standing in for lift/drag fin j: the disc of the fin's area. */
static double fin_radius(const veh_fin *f) { return sqrt(fmax(f->area, 0.0) / PI); }

/* Semi-axes of the section through x = xb, linear between the nearest sections on either
 * side (the nearest one when xb lies beyond them all). */
static void section_at(veh_hull *H, int n, double xb)
{
    int lo = -1, hi = -1;
    for (int k = 0; k < n; k++) {
        if (H->x[k] <= xb && (lo < 0 || H->x[k] > H->x[lo])) lo = k;
        if (H->x[k] >= xb && (hi < 0 || H->x[k] < H->x[hi])) hi = k;
    }
    if (lo < 0) lo = hi;
    if (hi < 0) hi = lo;
    const double s = H->x[hi] > H->x[lo] ? (xb - H->x[lo]) / (H->x[hi] - H->x[lo]) : 0.0;
    H->ay_cb = H->ay[lo] + s * (H->ay[hi] - H->ay[lo]);
    H->az_cb = H->az[lo] + s * (H->az[hi] - H->az[lo]);
}

/* Sections of the free-surface hull from the cross-flow profile (VEH_HULL_SECTIONS nodes),
 * normalised to the set's volume and shifted onto its centre of buoyancy; the bounding
 * radius also holds the fins and the propeller disc. No profile: n = 0. */
int hydrostatics_prepare(vehicle_params *p, char *err, size_t errlen)
{
    veh_hull *H = &p->hull;
    memset(H, 0, sizeof *H);
    const veh_crossflow *cf = &p->crossflow;
    if (cf->kind == CF_NONE) return 0;
    double w[VEH_HULL_SECTIONS], h[VEH_HULL_SECTIONS], b[VEH_HULL_SECTIONS];
    const int n = crossflow_sections(cf, VEH_HULL_SECTIONS, H->x, w, h, b);
    if (n < 1) {
        snprintf(err, errlen, "hydrostatics: no hull sections from the cross-flow profile");
        return -1;
    }
    double vol = 0.0, mx = 0.0;
    H->x_fwd = -INFINITY;
    H->x_aft = INFINITY;
    for (int k = 0; k < n; k++) {
        H->ay[k] = 0.5 * b[k];
        H->az[k] = 0.5 * h[k];
        H->wv[k] = w[k] * PI * H->ay[k] * H->az[k];
        vol += H->wv[k];
        mx += H->wv[k] * H->x[k];
        H->r_max = fmax(H->r_max, fmax(H->ay[k], H->az[k]));
    }
    if (!(vol > 0.0) || !isfinite(vol)) {
        snprintf(err, errlen, "hydrostatics: the cross-flow profile encloses no volume");
        return -1;
    }
    /* the hull's ends: the profile's, not the outermost nodes */
    if (cf->kind == CF_TABLE) {
        H->x_aft = cf->st_x[0];
        H->x_fwd = cf->st_x[cf->nstations - 1];
    } else {
        H->x_fwd = cf->x_nose;
        H->x_aft = cf->x_nose - (cf->my_a - cf->my_a_offset + cf->my_b + cf->my_c - cf->my_c_offset);
    }
    const double shift = p->rB[0] - mx / vol;
    for (int k = 0; k < n; k++) {
        H->x[k] += shift;
        H->wv[k] /= vol;
    }
    H->x_fwd += shift;
    H->x_aft += shift;
    H->yc = p->rB[1];
    H->zc = p->rB[2];
    section_at(H, n, p->rB[0]);
    double rb = 0.0;
    for (int k = 0; k < n; k++) {
        const double P[3] = {H->x[k], H->yc, H->zc};
        rb = fmax(rb, dist3(P, p->rB) + fmax(H->ay[k], H->az[k]));
    }
    const double ends[2][3] = {{H->x_fwd, H->yc, H->zc}, {H->x_aft, H->yc, H->zc}};
    for (int e = 0; e < 2; e++) rb = fmax(rb, dist3(ends[e], p->rB) + H->r_max);
    for (int j = 0; j < p->nfins; j++)
        rb = fmax(rb, dist3(p->fins[j].r, p->rB) + fin_radius(&p->fins[j]));
    H->r_bound = rb;
    H->n = n;
    return 0;
}

/* Depth of body point P below the local surface (calm: z = 0; waves: the elevation above
 * P's horizontal position, the waves module's sea_elevation). With waves, `slope` (the
 * sea's slope bound) first gives a lower bound from the elevation above the CB, zeta plus
 * at most slope |P - rB|: when that is already at least `need`, the point is known to be
 * that deep and the sea is not evaluated (the bound is returned). */
static double depth_below_surface(const vehicle_params *p, const double x[VEH_NSTATE],
                                  const veh_ctx *c, const double P[3], int waves, double slope,
                                  double need)
{
    const double (*R)[3] = (const double (*)[3])c->R;
    const double zn = x[S_Z] + R[2][0] * P[0] + R[2][1] * P[1] + R[2][2] * P[2];
    if (!waves) return zn;
    const double low = zn + c->zeta - slope * dist3(P, p->rB);
    if (low >= need) return low;
    const double xn = x[S_X] + R[0][0] * P[0] + R[0][1] * P[1] + R[0][2] * P[2];
    const double yn = x[S_Y] + R[1][0] * P[0] + R[1][1] * P[1] + R[1][2] * P[2];
    return zn + sea_elevation(p->sea, xn, yn, c->t);
}

/* Wet fraction of a disc of radius r normal to the body x axis, centred at body point P. */
static double disc_immersion(const vehicle_params *p, const double x[VEH_NSTATE],
                             const veh_ctx *c, const double P[3], double r, int waves,
                             double slope)
{
    /* half extent along the depth (sqrt: |k| <= 1, no overflow to guard against) */
    const double rho = r * sqrt(c->R[2][1] * c->R[2][1] + c->R[2][2] * c->R[2][2]);
    const double d = depth_below_surface(p, x, c, P, waves, slope, rho);
    if (d >= rho) return 1.0;
    if (d <= -rho) return 0.0;
    return surface_disc_wet(d / rho);
}

/* 1 when the waves act on the vehicle, so that the surface is the wave elevation. */
static int surface_waves(const vehicle_params *p)
{
    return p->enable[VF_WAVES] && sea_active(p->sea);
}

/* Immersion of hull, fins and propeller for one RHS call. A sphere test first: when the
 * whole vehicle lies deeper than the highest the surface can reach over it, surfaced = 0,
 * wet = 1 and nothing else is computed (submerged runs are bit-identical to the constant
 * buoyancy model). */
void surface_context(const vehicle_params *p, const double x[VEH_NSTATE], veh_ctx *c)
{
    c->surfaced = 0;
    c->wet = 1.0;
    const veh_hull *H = &p->hull;
    if (H->n == 0) return;
    const int waves = surface_waves(p);
    const double (*R)[3] = (const double (*)[3])c->R;
    const double *rB = p->rB;
    const double zcb = x[S_Z] + R[2][0] * rB[0] + R[2][1] * rB[1] + R[2][2] * rB[2];
    const double slope = waves ? sea_slope_bound(p->sea) : 0.0;
    const double crest = waves ? c->zeta + H->r_bound * slope : 0.0;
    if (zcb + crest - H->r_bound >= 0.0) return; /* the forces read nothing else then */
    c->surfaced = 1;
    for (int i = 0; i < 3; i++) c->wet_c[i] = p->rB[i];
    for (int j = 0; j < VEH_MAX_FINS; j++) c->fin_wet[j] = 1.0;

    const double k1 = R[2][1], k2 = R[2][2]; /* the down direction in the section plane */
    double S = 0.0, Q[3] = {0.0, 0.0, 0.0};
    int all_wet = 1;
    for (int k = 0; k < H->n; k++) {
        const double P[3] = {H->x[k], H->yc, H->zc};
        const double ey = H->ay[k] * k1, ez = H->az[k] * k2;
        const double rho = sqrt(ey * ey + ez * ez);
        const double d = depth_below_surface(p, x, c, P, waves, slope, rho);
        double phi = 1.0, m = 0.0;
        if (d < rho) {
            all_wet = 0;
            if (d > -rho) {
                phi = surface_disc_wet(d / rho);
                m = surface_disc_moment(d / rho) / rho; /* times (ay ey, az ez): the offset */
            } else {
                phi = 0.0;
            }
        }
        const double wv = H->wv[k];
        S += wv * phi;
        Q[0] += wv * phi * P[0];
        Q[1] += wv * (phi * P[1] + m * H->ay[k] * ey);
        Q[2] += wv * (phi * P[2] + m * H->az[k] * ez);
    }
    if (!all_wet) {
        c->wet = S;
        if (S > 0.0)
            for (int i = 0; i < 3; i++) c->wet_c[i] = Q[i] / S;
    }
    const double aft[3] = {H->x_aft, H->yc, H->zc}, fwd[3] = {H->x_fwd, H->yc, H->zc};
    const double tail = disc_immersion(p, x, c, aft, H->r_max, waves, slope);
    c->prop_wet = tail;
    c->chan_wet[FIN_RUDDER] = c->chan_wet[FIN_STERN] = tail;
    c->chan_wet[FIN_BOW] = disc_immersion(p, x, c, fwd, H->r_max, waves, slope);
    for (int j = 0; j < p->nfins && j < VEH_MAX_FINS; j++)
        c->fin_wet[j] = disc_immersion(p, x, c, p->fins[j].r, fin_radius(&p->fins[j]), waves,
                                       slope);
}

/* Draft at the CB: the depth below the surface above the CB of the bottom of the hull's
 * section there (its half extent along the vertical). A smooth function of the state,
 * unlike the lowest point of the whole hull, which jumps between stations with the trim.
 * Without a hull profile, the depth of the CB. */
double surface_draft(const vehicle_params *p, const double x[VEH_NSTATE], const veh_ctx *c)
{
    const veh_hull *H = &p->hull;
    const double (*R)[3] = (const double (*)[3])c->R;
    const double *rB = p->rB;
    const double zeta = surface_waves(p) ? c->zeta : 0.0;
    const double zcb = x[S_Z] + R[2][0] * rB[0] + R[2][1] * rB[1] + R[2][2] * rB[2] + zeta;
    if (H->n == 0) return zcb;
    const double ey = H->ay_cb * R[2][1], ez = H->az_cb * R[2][2];
    return zcb + sqrt(ey * ey + ez * ez);
}

/* Adds the restoring force; buoyancy uses rho and volume at the depth of the body origin,
 * times the submerged fraction at the centre of the wet volume near the surface. */
void hydrostatics_forces(const vehicle_params *p, const veh_ctx *c, double tau[6])
{
    const double W = p->m * p->g;
    double B = c->rho * p->g * vehicle_volume_at(p, c->z);
    const double *rB = p->rB;
    if (c->surfaced && c->wet != 1.0) {
        B *= c->wet;
        rB = c->wet_c;
    }
    const double k[3] = {c->R[2][0], c->R[2][1], c->R[2][2]}; /* R^T e3 = third row of R */
    double a[3];
    for (int i = 0; i < 3; i++) a[i] = W * p->rG[i] - B * rB[i];
    for (int i = 0; i < 3; i++) tau[i] += (W - B) * k[i];
    tau[3] += a[1] * k[2] - a[2] * k[1];
    tau[4] += a[2] * k[0] - a[0] * k[2];
    tau[5] += a[0] * k[1] - a[1] * k[0];
}
