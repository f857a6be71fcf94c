/* Section parsers of a coefficient file and the whole-document checks (references, ranges,
 * channels, symmetry), ending with a trial coeffset_to_params + vehicle_prepare so that a
 * set that loads is a set that simulates. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/tree.h>

#include "cs_xml.h"

static const char *const channel_names[FIN_NCHAN] = {"delta_r", "delta_s", "delta_b"};

/* ---- sections ------------------------------------------------------------------------- */

static int text_of(builder *b, xmlNodePtr n, size_t *off, int required)
{
    xmlChar *t = xmlNodeGetContent(n);
    if (!t) return csb_oom(b);
    const char *s = (const char *)t;
    while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r') s++;
    int rc = 0;
    if (required && !*s) rc = cs_reportf(b->x, 0, n, NULL, NULL, "must not be empty");
    else if (off && csb_pool_add(b->cs, s, off)) rc = csb_oom(b);
    xmlFree(t);
    return rc;
}

static int parse_conventions(builder *b, xmlNodePtr n)
{
    int have_origin = 0, have_axes = 0;
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        const char *tag = (const char *)c->name;
        if (strcmp(tag, "origin") == 0) have_origin = 1;
        else if (strcmp(tag, "axes") == 0) have_axes = 1;
        else if (strcmp(tag, "finSign") == 0) {
            int fail = 0;
            xmlChar *ch = csb_attr(b, c, "channel", &fail);
            if (fail) return -1;
            int k = ch ? csb_parse_channel((const char *)ch) : -1;
            xmlFree(ch);
            if (k < 0) return cs_reportf(b->x, 0, c, NULL, NULL, "channel must be delta_r, delta_s or delta_b");
            if (b->have_conv_channel[k]) return cs_reportf(b->x, 0, c, NULL, NULL, "duplicate <finSign>");
            b->have_conv_channel[k] = 1;
        } else return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <conventions>");
        if (text_of(b, c, NULL, 1)) return -1;
    }
    if (!have_origin) return cs_reportf(b->x, 0, n, NULL, NULL, "missing <origin> (where the body origin is)");
    if (!have_axes) return cs_reportf(b->x, 0, n, NULL, NULL, "missing <axes> (axis convention)");
    return 0;
}

static int parse_rigid(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    if (csb_parse_role_children(b, n, SEC_RIGID, cs->rb)) return -1;
    int m = cs->rb[RB_MASS - RB_MASS] >= 0, w = cs->rb[RB_WEIGHT - RB_MASS] >= 0;
    if (m == w) return cs_reportf(b->x, 0, n, NULL, NULL, "needs exactly one of <mass> and <weight>");
    const int req[] = {RB_GRAVITY, RB_XG, RB_YG, RB_ZG, RB_IXX, RB_IYY, RB_IZZ};
    for (size_t i = 0; i < sizeof req / sizeof req[0]; i++)
        if (csb_need(b, n, cs->rb[req[i] - RB_MASS], cs_role_get(req[i])->tag)) return -1;
    return 0;
}

static int parse_density_profile(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    if (cs->nrho > 0) return cs_reportf(b->x, 0, n, NULL, NULL, "duplicate element");
    for (xmlNodePtr r = n->children; r; r = r->next) {
        if (r->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)r->name, "row") != 0)
            return cs_reportf(b->x, 0, r, NULL, NULL, "unexpected element in <densityProfile>");
        if (cs->nrho >= VEH_MAX_PROFILE - 2)
            return cs_reportf(b->x, 0, r, NULL, NULL, "more than %d rows", VEH_MAX_PROFILE - 2);
        int *slots = cs->rho_row[cs->nrho];
        slots[0] = slots[1] = -1;
        cs->nrho++;
        if (csb_parse_role_children(b, r, SEC_ROW, slots)) return -1;
        if (csb_need(b, r, slots[0], "depth") || csb_need(b, r, slots[1], "density")) return -1;
    }
    if (cs->nrho == 0) return cs_reportf(b->x, 0, n, NULL, NULL, "needs at least one <row>");
    return 0;
}

static int parse_hydro(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    int first = cs_section_first(SEC_HYDRO);
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "densityProfile") == 0) {
            if (parse_density_profile(b, c)) return -1;
            continue;
        }
        int role = cs_role_lookup(SEC_HYDRO, (const char *)c->name);
        if (role < 0) return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <hydrostatics>");
        if (csb_parse_role(b, c, role, &cs->hy[role - first])) return -1;
    }
    int bu = cs->hy[HY_BUOYANCY - first] >= 0, vo = cs->hy[HY_VOLUME - first] >= 0;
    if (bu == vo) return cs_reportf(b->x, 0, n, NULL, NULL, "needs exactly one of <buoyancy> and <volume>");
    int de = cs->hy[HY_DENSITY - first] >= 0, pr = cs->nrho > 0;
    if (de == pr) return cs_reportf(b->x, 0, n, NULL, NULL, "needs exactly one of <density> and <densityProfile>");
    const int req[] = {HY_XB, HY_YB, HY_ZB};
    for (int i = 0; i < 3; i++)
        if (csb_need(b, n, cs->hy[req[i] - first], cs_role_get(req[i])->tag)) return -1;
    return 0;
}

static int parse_scaling(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    if (csb_parse_role_children(b, n, SEC_SCALING, &cs->scaling_length)) return -1;
    return csb_need(b, n, cs->scaling_length, "length");
}

static int parse_constants(builder *b, xmlNodePtr n)
{
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "constant") != 0)
            return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <constants>");
        if (csb_parse_entry(b, c, R_CONSTANT, 0) < 0) return -1;
    }
    return 0;
}

/* Checks a coefficient's unit against the dimension `want` (force or moment over the
 * product of what it multiplies). Non-dimensional entries must have the right k. */
static int check_coeff_dim(builder *b, xmlNodePtr n, int entry, const int want[UD_COUNT])
{
    const cs_entry *e = &b->cs->e[entry];
    if (e->k >= 0) {
        /* rho/2 L^k has kg m^(k-3); rad is not carried by prime-system coefficients */
        int need_k = want[UD_M] + 3;
        if (want[UD_KG] != 1 || want[UD_S] != 0 || need_k < 0)
            return cs_reportf(b->x, 0, n, NULL, NULL, "cannot be non-dimensional with these factors");
        if (e->k != need_k)
            return cs_reportf(b->x, 0, n, NULL, NULL, "scale=\"%d\" does not fit: rho/2 L^k times "
                           "its factors gives a force/moment only for scale=\"%d\"", e->k, need_k);
        return 0;
    }
    if (unit_same_dim(e->e, want)) return 0;
    char w[64];
    unit_format(want, w, sizeof w);
    return cs_reportf(b->x, 0, n, NULL, NULL, "unit \"%.40s\" has the wrong dimension: expected %s",
                   cs_str(b->cs, e->unit), w[0] ? w : "1 (dimensionless)");
}

static int parse_added_mass(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    int fail = 0;
    xmlChar *cor = csb_attr(b, n, "coriolis", &fail);
    if (fail) return -1;
    if (cor) {
        int bad = 0;
        if (strcmp((const char *)cor, "kirchhoff") == 0) cs->ma_coriolis_in_terms = 0;
        else if (strcmp((const char *)cor, "inTerms") == 0) cs->ma_coriolis_in_terms = 1;
        else bad = 1;
        xmlFree(cor);
        if (bad) return cs_reportf(b->x, 0, n, NULL, NULL, "coriolis must be kirchhoff or inTerms");
    }
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "entry") != 0)
            return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <addedMass>");
        xmlChar *row = csb_attr(b, c, "row", &fail), *col = csb_attr(b, c, "col", &fail);
        int ri = row ? csb_parse_dof((const char *)row) : -1;
        int ci = col ? csb_parse_vel((const char *)col) : -1;
        xmlFree(row);
        xmlFree(col);
        if (fail) return -1;
        if (ri < 0) return cs_reportf(b->x, 0, c, NULL, NULL, "row must be one of X Y Z K M N");
        if (ci < 0) return cs_reportf(b->x, 0, c, NULL, NULL, "col must be one of u v w p q r");
        for (int i = 0; i < cs->nma; i++)
            if (cs->ma[i].row == ri && cs->ma[i].col == ci)
                return cs_reportf(b->x, 0, c, NULL, NULL, "M_A(%d,%d) already given by \"%s\"", ri + 1,
                               ci + 1, cs_str(cs, cs->e[cs->ma[i].entry].name));
        if (cs->nma >= CS_MAX_ADDED_MASS) return cs_reportf(b->x, 0, c, NULL, NULL, "too many entries");
        int role = ri == ci ? R_ADDED_MASS_DIAG : R_ADDED_MASS;
        int e = csb_parse_entry(b, c, role, 1);
        if (e < 0) return -1;
        /* force or moment over the acceleration it multiplies (m/s^2 or rad/s^2) */
        int want[UD_COUNT];
        csb_dof_dim(ri, want);
        if (ci < 3) want[UD_M] -= 1;
        else want[UD_RAD] -= 1;
        want[UD_S] += 2;
        if (check_coeff_dim(b, c, e, want)) return -1;
        if (csb_add_use(b, e, 0, role, xmlGetLineNo(c), 0) < 0) return -1;
        cs->ma[cs->nma++] = (cs_added_mass){e, ri, ci};
    }
    if (cs->nma == 0) return cs_reportf(b->x, 0, n, NULL, NULL, "needs at least one <entry>");
    return 0;
}

/* Factor vocabulary of terms: token, enum veh_factor, dimension of the factor. */
static const struct {
    const char *tok;
    int f;
    int e[UD_COUNT];
} factor_table[] = {
    {"u", TF_U, {0, 1, -1, 0}}, {"v", TF_V, {0, 1, -1, 0}}, {"w", TF_W, {0, 1, -1, 0}},
    {"p", TF_P, {0, 0, -1, 1}}, {"q", TF_Q, {0, 0, -1, 1}}, {"r", TF_R, {0, 0, -1, 1}},
    {"|u|", TF_ABS_U, {0, 1, -1, 0}}, {"|v|", TF_ABS_V, {0, 1, -1, 0}},
    {"|w|", TF_ABS_W, {0, 1, -1, 0}}, {"|p|", TF_ABS_P, {0, 0, -1, 1}},
    {"|q|", TF_ABS_Q, {0, 0, -1, 1}}, {"|r|", TF_ABS_R, {0, 0, -1, 1}},
    {"vw", TF_VW, {0, 1, -1, 0}}, {"speed", TF_SPEED, {0, 1, -1, 0}},
    {"delta_r", TF_DR, {0, 0, 0, 1}}, {"delta_s", TF_DS, {0, 0, 0, 1}},
    {"delta_b", TF_DB, {0, 0, 0, 1}}, {"|delta_r|", TF_ABS_DR, {0, 0, 0, 1}},
    {"|delta_s|", TF_ABS_DS, {0, 0, 0, 1}}, {"|delta_b|", TF_ABS_DB, {0, 0, 0, 1}},
    {"n", TF_N, {0, 0, -1, 0}}, {"|n|", TF_ABS_N, {0, 0, -1, 0}}, {"eps", TF_EPS, {0, 0, 0, 0}},
};

static int parse_factors(builder *b, xmlNodePtr n, const char *s, cs_term *t, int want[UD_COUNT])
{
    t->nfactors = 0;
    const char *p = s;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\n') p++;
        if (!*p) break;
        const char *q = p;
        while (*q && *q != ' ' && *q != '\t' && *q != '\n') q++;
        size_t len = (size_t)(q - p);
        int found = -1;
        for (size_t i = 0; i < sizeof factor_table / sizeof factor_table[0]; i++)
            if (strlen(factor_table[i].tok) == len && strncmp(factor_table[i].tok, p, len) == 0)
                found = (int)i;
        if (found < 0)
            return cs_reportf(b->x, 0, n, NULL, NULL, "unknown factor \"%.*s\" (allowed: u v w p q r "
                           "|u| |v| |w| |p| |q| |r| vw speed delta_r delta_s delta_b |delta_r| "
                           "|delta_s| |delta_b| n |n| eps)", (int)(len > 20 ? 20 : len), p);
        if (t->nfactors >= VEH_MAX_TERM_FACTORS)
            return cs_reportf(b->x, 0, n, NULL, NULL, "more than %d factors", VEH_MAX_TERM_FACTORS);
        t->factor[t->nfactors++] = (unsigned char)factor_table[found].f;
        for (int i = 0; i < UD_COUNT; i++) want[i] -= factor_table[found].e[i];
        if (factor_table[found].f == TF_EPS && !b->uses_eps) {
            b->uses_eps = 1;
            b->eps_line = xmlGetLineNo(n);
        }
        p = q;
    }
    return 0;
}

static int parse_terms(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "term") != 0)
            return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <terms>");
        if (cs->nterms >= VEH_MAX_TERMS)
            return cs_reportf(b->x, 0, c, NULL, NULL, "more than %d terms", VEH_MAX_TERMS);
        int fail = 0;
        xmlChar *dof = csb_attr(b, c, "dof", &fail), *fam = csb_attr(b, c, "family", &fail);
        xmlChar *fac = csb_attr(b, c, "factors", &fail), *mul = csb_attr(b, c, "multiplicity", &fail);
        cs_term t;
        memset(&t, 0, sizeof t);
        int want[UD_COUNT], rc = -1, d = -1;
        t.multiplicity = 1;
        if (fail) goto next;
        d = dof ? csb_parse_dof((const char *)dof) : -1;
        if (d < 0) {
            cs_reportf(b->x, 0, c, NULL, NULL, "dof must be one of X Y Z K M N");
            goto next;
        }
        t.dof = (unsigned char)d;
        if (fam && strcmp((const char *)fam, "damping") == 0) t.family = VF_DAMPING;
        else if (fam && strcmp((const char *)fam, "fins") == 0) t.family = VF_FINS;
        else if (fam && strcmp((const char *)fam, "propulsion") == 0) t.family = VF_PROPULSION;
        else {
            cs_reportf(b->x, 0, c, NULL, NULL, "family must be damping, fins or propulsion");
            goto next;
        }
        if (mul && csb_parse_int((const char *)mul, 1, 8, &t.multiplicity)) {
            cs_reportf(b->x, 0, c, NULL, NULL, "multiplicity must be an integer 1..8");
            goto next;
        }
        csb_dof_dim(d, want);
        if (!fac) {
            cs_reportf(b->x, 0, c, NULL, NULL, "needs factors=\"...\"");
            goto next;
        }
        if (parse_factors(b, c, (const char *)fac, &t, want)) goto next;
        t.entry = csb_parse_entry(b, c, R_TERM, 1);
        if (t.entry < 0 || check_coeff_dim(b, c, t.entry, want)) goto next;
        if (csb_add_use(b, t.entry, 0, R_TERM, xmlGetLineNo(c), 0) < 0) goto next;
        cs->term[cs->nterms++] = t;
        rc = 0;
    next:
        xmlFree(dof);
        xmlFree(fam);
        xmlFree(fac);
        xmlFree(mul);
        if (rc) return -1;
    }
    return 0;
}

static int parse_crossflow(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    int fail = 0;
    xmlChar *kind = csb_attr(b, n, "kind", &fail), *law = csb_attr(b, n, "law", &fail);
    xmlChar *en = csb_attr(b, n, "enabled", &fail), *ng = csb_attr(b, n, "gaussPoints", &fail);
    int rc = -1;
    cs->cf.present = 1;
    cs->cf.enabled = 1;
    cs->cf.ngauss = CS_DEFAULT_GAUSS;
    if (fail) goto done;
    if (kind && strcmp((const char *)kind, "myring") == 0) cs->cf.kind = CF_MYRING;
    else if (kind && strcmp((const char *)kind, "table") == 0) cs->cf.kind = CF_TABLE;
    else {
        cs_reportf(b->x, 0, n, NULL, NULL, "kind must be myring or table");
        goto done;
    }
    if (law && strcmp((const char *)law, "single") == 0) cs->cf.law = CF_SINGLE_CD;
    else if (law && strcmp((const char *)law, "two") == 0) cs->cf.law = CF_TWO_CD;
    else {
        cs_reportf(b->x, 0, n, NULL, NULL, "law must be single (eq. 16) or two (eq. 36a)");
        goto done;
    }
    if (en && csb_parse_bool((const char *)en, &cs->cf.enabled)) {
        cs_reportf(b->x, 0, n, NULL, NULL, "enabled must be true or false");
        goto done;
    }
    if (ng && csb_parse_int((const char *)ng, 1, VEH_MAX_GAUSS, &cs->cf.ngauss)) {
        cs_reportf(b->x, 0, n, NULL, NULL, "gaussPoints must be an integer 1..%d", VEH_MAX_GAUSS);
        goto done;
    }
    int first = cs_section_first(SEC_CROSSFLOW);
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "station") == 0) {
            if (cs->cf.nst >= VEH_MAX_STATIONS) {
                cs_reportf(b->x, 0, c, NULL, NULL, "more than %d stations", VEH_MAX_STATIONS);
                goto done;
            }
            int *st = cs->cf.st[cs->cf.nst++];
            st[0] = st[1] = st[2] = -1;
            if (csb_parse_role_children(b, c, SEC_STATION, st)) goto done;
            if (csb_need(b, c, st[0], "x") || csb_need(b, c, st[1], "h") || csb_need(b, c, st[2], "b")) goto done;
            continue;
        }
        int role = cs_role_lookup(SEC_CROSSFLOW, (const char *)c->name);
        if (role < 0) {
            cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <crossflow>");
            goto done;
        }
        if (csb_parse_role(b, c, role, &cs->cf.slot[role - first])) goto done;
    }
    unsigned long myring = 0;
    for (int r = CF_NOSE_LENGTH; r <= CF_NOSE_X; r++) myring |= BIT(r, first);
    unsigned long law_bits = cs->cf.law == CF_SINGLE_CD ? BIT(CF_CD, first)
                                                        : (BIT(CF_CDY, first) | BIT(CF_CDZ, first));
    const char *what = cs->cf.kind == CF_MYRING ? "a Myring hull" : "a station table";
    unsigned long allowed = law_bits | (cs->cf.kind == CF_MYRING ? myring : 0);
    if (csb_check_allowed(b, cs->cf.slot, CS_CF_N, first, allowed, what)) goto done;
    if (csb_check_required(b, n, cs->cf.slot, CS_CF_N, first, allowed, what)) goto done;
    if (cs->cf.kind == CF_MYRING && cs->cf.nst > 0) {
        cs_reportf(b->x, 0, n, NULL, NULL, "<station> is not used by a Myring hull");
        goto done;
    }
    if (cs->cf.kind == CF_TABLE && cs->cf.nst < 2) {
        cs_reportf(b->x, 0, n, NULL, NULL, "a station table needs at least 2 <station>");
        goto done;
    }
    rc = 0;
done:
    xmlFree(kind);
    xmlFree(law);
    xmlFree(en);
    xmlFree(ng);
    return rc;
}

static int parse_propeller(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    int fail = 0, rc = -1;
    xmlChar *form = csb_attr(b, n, "form", &fail), *der = csb_attr(b, n, "derived", &fail);
    xmlChar *hand = csb_attr(b, n, "hand", &fail);
    cs->prop.present = 1;
    if (fail) goto done;
    static const char *const forms[] = {"ktkq", "direct", "constant", "healey"};
    cs->prop.form = -1;
    for (int i = 0; i < 4; i++)
        if (form && strcmp((const char *)form, forms[i]) == 0) cs->prop.form = i;
    if (cs->prop.form < 0) {
        cs_reportf(b->x, 0, n, NULL, NULL, "form must be ktkq, direct, constant or healey");
        goto done;
    }
    if (der && csb_parse_bool((const char *)der, &cs->prop.derived)) {
        cs_reportf(b->x, 0, n, NULL, NULL, "derived must be true or false");
        goto done;
    }
    if (hand) {
        if (strcmp((const char *)hand, "right") == 0) cs->prop.hand = -1;
        else if (strcmp((const char *)hand, "left") == 0) cs->prop.hand = 1;
        else {
            cs_reportf(b->x, 0, n, NULL, NULL, "hand must be right or left");
            goto done;
        }
    }
    if (csb_parse_role_children(b, n, SEC_PROPELLER, cs->prop.slot)) goto done;
    const int f = PR_DIAMETER;
    unsigned long req = 0, opt = BIT(PR_NMAX, f);
    switch (cs->prop.form) {
    case PF_KTKQ:
        req = BIT(PR_DIAMETER, f) | BIT(PR_A1, f) | BIT(PR_B1, f) | BIT(PR_HULL_RESISTANCE, f);
        opt |= BIT(PR_A2, f) | BIT(PR_B2, f) | BIT(PR_WAKE, f) | BIT(PR_THRUST_DEDUCTION, f);
        break;
    case PF_DIRECT:
        req = BIT(PR_TNN, f) | BIT(PR_QNN, f) | BIT(PR_HULL_RESISTANCE, f);
        opt |= BIT(PR_TNU, f) | BIT(PR_QNU, f) | BIT(PR_WAKE, f) | BIT(PR_THRUST_DEDUCTION, f);
        break;
    case PF_CONSTANT:
        req = BIT(PR_THRUST, f) | BIT(PR_TORQUE, f) | BIT(PR_NOMINAL_SPEED, f) |
              BIT(PR_HULL_RESISTANCE, f);
        break;
    default: /* PF_HEALEY */
        req = BIT(PR_CD0, f) | BIT(PR_ETA_GAIN, f) | BIT(PR_CT_GAIN, f);
        break;
    }
    char what[64];
    snprintf(what, sizeof what, "form \"%s\"", forms[cs->prop.form]);
    if (csb_check_allowed(b, cs->prop.slot, CS_PR_N, f, req | opt, what)) goto done;
    if (csb_check_required(b, n, cs->prop.slot, CS_PR_N, f, req, what)) goto done;
    if ((cs->prop.form == PF_KTKQ || cs->prop.form == PF_DIRECT) && !cs->prop.hand) {
        cs_reportf(b->x, 0, n, NULL, NULL, "%s needs hand=\"right\" or \"left\" (sign of the torque "
                "on the hull)", what);
        goto done;
    }
    if ((cs->prop.form == PF_CONSTANT || cs->prop.form == PF_HEALEY) && cs->prop.hand) {
        cs_reportf(b->x, 0, n, NULL, NULL, "%s takes no hand attribute (%s)", what,
                cs->prop.form == PF_CONSTANT ? "the sign of <torque> says it" : "no torque model");
        goto done;
    }
    if (cs->prop.form == PF_CONSTANT && !cs->prop.derived) {
        cs_reportf(b->x, 0, n, NULL, NULL, "form \"constant\" turns a constant thrust/torque into an "
                "n|n| law: mark it derived=\"true\"");
        goto done;
    }
    rc = 0;
done:
    xmlFree(form);
    xmlFree(der);
    xmlFree(hand);
    return rc;
}

static int parse_thrusters(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "thruster") != 0)
            return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <thrusters>");
        if (cs->nthr >= VEH_MAX_THRUSTERS)
            return cs_reportf(b->x, 0, c, NULL, NULL, "more than %d thrusters", VEH_MAX_THRUSTERS);
        int fail = 0, rc = -1;
        xmlChar *name = csb_attr(b, c, "name", &fail), *form = csb_attr(b, c, "form", &fail);
        xmlChar *axis = csb_attr(b, c, "axis", &fail);
        int i = cs->nthr;
        for (int k = 0; k < CS_TH_N; k++) cs->thr[i].slot[k] = -1;
        if (fail) goto next;
        if (!name || !axis || !form) {
            cs_reportf(b->x, 0, c, NULL, NULL, "needs name, form and axis");
            goto next;
        }
        if (csb_check_new_name(b, c, (const char *)name)) goto next;
        if (csb_pool_add(cs, (const char *)name, &cs->thr[i].name)) {
            csb_oom(b);
            goto next;
        }
        if (strcmp((const char *)form, "ktkq") == 0) cs->thr[i].form = TF_FORM_KTKQ;
        else if (strcmp((const char *)form, "direct") == 0) cs->thr[i].form = TF_FORM_DIRECT;
        else {
            cs_reportf(b->x, 0, c, NULL, NULL, "form must be ktkq or direct");
            goto next;
        }
        if (csb_parse_axis(b, c, (const char *)axis, cs->thr[i].axis)) goto next;
        cs->thr[i].line = (int)xmlGetLineNo(c);
        cs->nthr++; /* from here on the name counts for uniqueness */
        if (csb_parse_role_children(b, c, SEC_THRUSTER, cs->thr[i].slot)) goto next;
        const int f = TH_X;
        unsigned long req = BIT(TH_X, f) | BIT(TH_Y, f) | BIT(TH_Z, f), opt = BIT(TH_NMAX, f);
        if (cs->thr[i].form == TF_FORM_KTKQ) {
            req |= BIT(TH_DIAMETER, f) | BIT(TH_A1, f);
            opt |= BIT(TH_A2, f);
        } else {
            req |= BIT(TH_TNN, f);
            opt |= BIT(TH_TNU, f);
        }
        const char *what = cs->thr[i].form == TF_FORM_KTKQ ? "a ktkq thruster" : "a direct thruster";
        if (csb_check_allowed(b, cs->thr[i].slot, CS_TH_N, f, req | opt, what)) goto next;
        if (csb_check_required(b, c, cs->thr[i].slot, CS_TH_N, f, req, what)) goto next;
        rc = 0;
    next:
        xmlFree(name);
        xmlFree(form);
        xmlFree(axis);
        if (rc) return -1;
    }
    return 0;
}

static int parse_fins(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "fin") != 0)
            return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <fins>");
        if (cs->nfins >= VEH_MAX_FINS)
            return cs_reportf(b->x, 0, c, NULL, NULL, "more than %d fins", VEH_MAX_FINS);
        int fail = 0, rc = -1, i = cs->nfins;
        xmlChar *ch = csb_attr(b, c, "channel", &fail), *gain = csb_attr(b, c, "gain", &fail);
        xmlChar *axis = csb_attr(b, c, "axis", &fail);
        for (int k = 0; k < CS_FN_N; k++) cs->fin[i].slot[k] = -1;
        cs->fin[i].gain = 1.0;
        cs->fin[i].line = (int)xmlGetLineNo(c);
        if (fail) goto next;
        cs->fin[i].channel = ch ? csb_parse_channel((const char *)ch) : -1;
        if (cs->fin[i].channel < 0) {
            cs_reportf(b->x, 0, c, NULL, NULL, "channel must be delta_r, delta_s or delta_b");
            goto next;
        }
        if (gain && (csb_parse_number((const char *)gain, &cs->fin[i].gain) || cs->fin[i].gain == 0.0 ||
                     fabs(cs->fin[i].gain) > 10.0)) {
            cs_reportf(b->x, 0, c, NULL, NULL, "gain must be a non-zero number with |gain| <= 10");
            goto next;
        }
        if (!axis) {
            cs_reportf(b->x, 0, c, NULL, NULL, "needs axis=\"ax ay az\"");
            goto next;
        }
        if (csb_parse_axis(b, c, (const char *)axis, cs->fin[i].axis)) goto next;
        if (fabs(cs->fin[i].axis[0]) > 1.0 - 1e-6) {
            cs_reportf(b->x, 0, c, NULL, NULL, "axis along body x leaves no plane of action");
            goto next;
        }
        cs->nfins++;
        if (csb_parse_role_children(b, c, SEC_FIN, cs->fin[i].slot)) goto next;
        const int f = FN_X;
        unsigned long req = BIT(FN_X, f) | BIT(FN_Y, f) | BIT(FN_Z, f) | BIT(FN_AREA, f) |
                            BIT(FN_LIFT_SLOPE, f);
        if (csb_check_required(b, c, cs->fin[i].slot, CS_FN_N, f, req, "a fin")) goto next;
        rc = 0;
    next:
        xmlFree(ch);
        xmlFree(gain);
        xmlFree(axis);
        if (rc) return -1;
    }
    return 0;
}

static int parse_actuators(builder *b, xmlNodePtr n)
{
    coeffset *cs = b->cs;
    for (xmlNodePtr c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        if (strcmp((const char *)c->name, "actuator") != 0)
            return cs_reportf(b->x, 0, c, NULL, NULL, "unexpected element in <actuators>");
        int fail = 0;
        xmlChar *ch = csb_attr(b, c, "channel", &fail);
        if (fail) return -1;
        int k = ch ? csb_parse_channel((const char *)ch) : -1;
        xmlFree(ch);
        if (k < 0) return cs_reportf(b->x, 0, c, NULL, NULL, "channel must be delta_r, delta_s or delta_b");
        if (cs->act[k].present) return cs_reportf(b->x, 0, c, NULL, NULL, "duplicate actuator for this channel");
        cs->act[k].present = 1;
        cs->act[k].line = (int)xmlGetLineNo(c);
        if (csb_parse_role_children(b, c, SEC_ACTUATOR, cs->act[k].slot)) return -1;
        if (csb_need(b, c, cs->act[k].slot[0], "max")) return -1;
    }
    return 0;
}

/* ---- whole document --------------------------------------------------------------------- */

typedef struct {
    const char *tag;
    int required;
    int (*fn)(builder *, xmlNodePtr);
} section_parser;

static int parse_source(builder *b, xmlNodePtr n) { return text_of(b, n, &b->cs->source, 1); }

static const section_parser section_parsers[] = {
    {"source", 1, parse_source},          {"conventions", 1, parse_conventions},
    {"scaling", 0, parse_scaling},        {"constants", 0, parse_constants},
    {"rigidBody", 1, parse_rigid},        {"hydrostatics", 1, parse_hydro},
    {"addedMass", 1, parse_added_mass},   {"terms", 0, parse_terms},
    {"crossflow", 0, parse_crossflow},    {"propeller", 0, parse_propeller},
    {"thrusters", 0, parse_thrusters},    {"fins", 0, parse_fins},
    {"actuators", 0, parse_actuators},
};
#define N_SECTIONS (sizeof section_parsers / sizeof section_parsers[0])

/* Resolves ref="" uses: the entry must exist, be dimensional and have the role's dimension. */
static int resolve_refs(builder *b)
{
    coeffset *cs = b->cs;
    for (size_t i = 0; i < cs->nu; i++) {
        cs_use *u = &cs->u[i];
        if (u->entry >= 0) continue;
        const char *ref = cs_str(cs, u->ref);
        const cs_role *r = cs_role_get(u->role);
        int k = csb_find_entry(cs, ref);
        if (k < 0) return cs_reportf(b->x, u->line, NULL, r->tag, ref, "ref names no entry of this file");
        cs_entry *e = &cs->e[k];
        if (e->k >= 0)
            return cs_reportf(b->x, u->line, NULL, r->tag, ref, "ref to a non-dimensional entry");
        if (!unit_same_dim(e->e, r->e)) {
            char want[64], have[64];
            unit_format(r->e, want, sizeof want);
            unit_format(e->e, have, sizeof have);
            return cs_reportf(b->x, u->line, NULL, r->tag, ref, "ref to an entry of dimension %s, "
                           "expected %s", have[0] ? have : "1", want[0] ? want : "1");
        }
        u->entry = k;
        e->referenced = 1;
    }
    return 0;
}

/* Every use's value must satisfy its role's range. */
static int check_ranges(builder *b)
{
    coeffset *cs = b->cs;
    for (size_t i = 0; i < cs->nu; i++) {
        const cs_use *u = &cs->u[i];
        const cs_role *r = cs_role_get(u->role);
        double v = cs_use_value(cs, (int)i);
        const char *why = cs_range_check(r->range, v);
        if (why) {
            const cs_entry *e = &cs->e[u->entry];
            return cs_reportf(b->x, u->line, NULL, r->tag, cs_str(cs, e->name), "value %g %s%s%s", v,
                           cs_str(cs, e->si_unit), why[0] ? " " : "", why);
        }
    }
    for (size_t i = 0; i < cs->ne; i++)
        if (cs->e[i].role == R_CONSTANT && !cs->e[i].referenced)
            return cs_reportf(b->x, cs->e[i].line, NULL, "constant", cs_str(cs, cs->e[i].name),
                           "is never referenced (ref=\"...\"): it would have no effect");
    return 0;
}

static int check_whole(builder *b, xmlNodePtr root)
{
    coeffset *cs = b->cs;
    if (b->have_nondim && cs->scaling_length < 0)
        return cs_reportf(b->x, b->nondim_line, NULL, "coefficientSet", "", "non-dimensional entries "
                       "need <scaling><length .../></scaling> (the L of rho/2 L^k)");
    if (cs->prop.present && cs->prop.form == PF_HEALEY && cs->scaling_length < 0)
        return cs_reportf(b->x, 0, root, NULL, "", "<propeller form=\"healey\"> needs <scaling>");
    if (b->uses_eps && !(cs->prop.present && cs->prop.form == PF_HEALEY))
        return cs_reportf(b->x, b->eps_line, NULL, "term", "", "factor eps needs the propeller-race "
                       "model of <propeller form=\"healey\">");
    /* M_A symmetry, with the line of the second entry of a pair (mixed dimensional and
       non-dimensional pairs need rho and are checked by coeffset_to_params) */
    double L = cs->scaling_length >= 0 ? cs_use_value(cs, cs->scaling_length) : 1.0;
    for (int i = 0; i < cs->nma; i++)
        for (int j = 0; j < i; j++) {
            const cs_added_mass *a = &cs->ma[i], *o = &cs->ma[j];
            if (a->row != o->col || a->col != o->row) continue;
            const cs_entry *ea = &cs->e[a->entry], *eo = &cs->e[o->entry];
            if ((ea->k < 0) != (eo->k < 0)) continue;
            double va = ea->k >= 0 ? ea->value * pow(L, ea->k) : ea->value;
            double vo = eo->k >= 0 ? eo->value * pow(L, eo->k) : eo->value;
            if (fabs(va - vo) > 1e-9 * (fabs(va) + fabs(vo)))
                return cs_reportf(b->x, ea->line, NULL, "entry", cs_str(cs, ea->name), "M_A must be "
                               "symmetric: this entry (%g) differs from \"%s\" (%g, line %d)",
                               ea->value, cs_str(cs, eo->name), eo->value, eo->line);
        }
    int present[FIN_NCHAN] = {0, 0, 0};
    for (int i = 0; i < cs->nterms; i++)
        for (int k = 0; k < cs->term[i].nfactors; k++) {
            int f = cs->term[i].factor[k];
            if (f == TF_DR || f == TF_ABS_DR) present[FIN_RUDDER] = 1;
            if (f == TF_DS || f == TF_ABS_DS) present[FIN_STERN] = 1;
            if (f == TF_DB || f == TF_ABS_DB) present[FIN_BOW] = 1;
        }
    for (int i = 0; i < cs->nfins; i++) present[cs->fin[i].channel] = 1;
    for (int c = 0; c < FIN_NCHAN; c++) {
        if (present[c] && !cs->act[c].present)
            return cs_reportf(b->x, 0, root, NULL, "", "channel %s has fins but no <actuator "
                           "channel=\"%s\"> (its deflection limit)", channel_names[c], channel_names[c]);
        if (present[c] && !b->have_conv_channel[c])
            return cs_reportf(b->x, 0, root, NULL, "", "channel %s has fins but <conventions> has no "
                           "<finSign channel=\"%s\"> saying what a positive deflection does",
                           channel_names[c], channel_names[c]);
    }
    return 0;
}

static int is_identifier(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 64) return 0;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        int ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || (i > 0 && c >= '0' && c <= '9');
        if (!ok) return 0;
    }
    return 1;
}

int csb_build(builder *b, xmlDocPtr doc)
{
    coeffset *cs = b->cs;
    xmlNodePtr root = xmlDocGetRootElement(doc);
    if (!root) return cs_reportf(b->x, 1, NULL, "none", "", "no root element");
    if (strcmp((const char *)root->name, "coefficientSet") != 0)
        return cs_reportf(b->x, 0, root, NULL, "", "root element must be <coefficientSet>");
    int fail = 0;
    xmlChar *veh = csb_attr(b, root, "vehicle", &fail), *ver = csb_attr(b, root, "version", &fail);
    int rc = 0;
    if (fail) rc = -1;
    else if (!veh || !is_identifier((const char *)veh))
        rc = cs_reportf(b->x, 0, root, NULL, "", "vehicle=\"...\" must be a C identifier");
    else if (!ver || strcmp((const char *)ver, "1") != 0)
        rc = cs_reportf(b->x, 0, root, NULL, "", "version must be \"1\"");
    else if (csb_pool_add(cs, (const char *)veh, &cs->vehicle))
        rc = csb_oom(b);
    xmlFree(veh);
    xmlFree(ver);
    if (rc) return -1;

    int seen[N_SECTIONS] = {0};
    for (xmlNodePtr c = root->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE) continue;
        size_t s = 0;
        while (s < N_SECTIONS && strcmp(section_parsers[s].tag, (const char *)c->name) != 0) s++;
        if (s == N_SECTIONS) return cs_reportf(b->x, 0, c, NULL, "", "unexpected element in <coefficientSet>");
        if (seen[s]) return cs_reportf(b->x, 0, c, NULL, "", "duplicate section");
        seen[s] = 1;
        if (section_parsers[s].fn(b, c)) return -1;
    }
    for (size_t s = 0; s < N_SECTIONS; s++)
        if (section_parsers[s].required && !seen[s])
            return cs_reportf(b->x, 0, root, NULL, "", "missing required element <%s>", section_parsers[s].tag);
    if (resolve_refs(b) || check_ranges(b) || check_whole(b, root)) return -1;

    /* a set that loads must also build and prepare */
    vehicle_params *p = malloc(sizeof *p);
    if (!p) return csb_oom(b);
    char msg[400];
    rc = coeffset_to_params(cs, p, msg, sizeof msg);
    if (rc == 0 && vehicle_prepare(p, msg, sizeof msg) != 0) rc = -1;
    free(p);
    if (rc) {
        /* coeffset_to_params names the file for callers without context; here it is known */
        const char *m = msg, *file = cs_str(cs, cs->file);
        size_t fl = strlen(file);
        if (strncmp(m, file, fl) == 0 && m[fl] == ':' && m[fl + 1] == ' ') m += fl + 2;
        return cs_reportf(b->x, 0, root, NULL, "", "%s", m);
    }
    return 0;
}
