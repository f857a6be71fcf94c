/* Reliability test helpers: see rel_util.h. */
#define _XOPEN_SOURCE 700 /* realpath, symlink */
#include "rel_util.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"

const char *const rel_motion_names[REL_NMOTION] = {"x", "y", "z", "phi", "theta", "psi",
                                                   "u", "v", "w", "p", "q", "r"};

int rel_open(fmud_fmu *f, const char *id)
{
    char dir[1024], err[512];
    snprintf(dir, sizeof dir, "%s/%s", AUV_FMU_ROOT, id);
    if (fmud_open(f, dir, err, sizeof err) != 0) {
        CHECK(0, "open %s: %s", dir, err);
        return -1;
    }
    return 0;
}

void rel_motion_vrs(const fmud_fmu *f, fmi2ValueReference vr[REL_NMOTION])
{
    for (int i = 0; i < REL_NMOTION; i++)
        vr[i] = fmud_vr(f, rel_motion_names[i]);
}

int rel_count(const fmud_log *log, const char *needle)
{
    int n = 0;
    size_t len = strlen(needle);
    for (const char *p = log->text; len && (p = strstr(p, needle)); p += len)
        n++;
    return n;
}

fmi2ValueReference *rel_real_vrs_of(const fmud_fmu *f, const char *causality, size_t *n)
{
    fmi2ValueReference *v = calloc(f->nvars ? f->nvars : 1, sizeof *v);
    *n = 0;
    if (!v)
        return NULL;
    for (size_t i = 0; i < f->nvars; i++)
        if (strcmp(f->vars[i].type, "Real") == 0 &&
            (!causality || strcmp(f->vars[i].causality, causality) == 0))
            v[(*n)++] = f->vars[i].vr;
    return v;
}

fmi2ValueReference *rel_real_vrs(const fmud_fmu *f, size_t *n)
{
    return rel_real_vrs_of(f, NULL, n);
}

const fmud_var *rel_real_var(const fmud_fmu *f, fmi2ValueReference vr)
{
    for (size_t i = 0; i < f->nvars; i++)
        if (f->vars[i].vr == vr && strcmp(f->vars[i].type, "Real") == 0)
            return &f->vars[i];
    return NULL;
}

void rel_raw_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                    fmi2String category, fmi2String message, ...)
{
    fmud_log *log = env;
    if (!log)
        return;
    if (!instanceName || !category || !message) {
        log->bad_args++;
        return;
    }
    log->count++;
    if (status >= fmi2Error)
        log->errors++;
    int n = snprintf(log->text + log->len, sizeof log->text - log->len, "[%s] %s\n", category,
                     message);
    if (n > 0 && log->len + (size_t)n < sizeof log->text)
        log->len += (size_t)n;
}

double rel_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rel_link_tree(const char *dir, const char *id, const char *name, char *out, size_t outlen)
{
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !tmp[0])
        tmp = "/tmp";
    char a[4096], b[4096];
    if ((size_t)snprintf(out, outlen, "%s/%s", tmp, name) >= outlen)
        return -1;
    rel_unlink_tree(out, id);
    if (mkdir(out, 0700) != 0 && errno != EEXIST)
        return -1;
    snprintf(a, sizeof a, "%s/binaries", out);
    if (mkdir(a, 0700) != 0 && errno != EEXIST)
        return -1;
    snprintf(a, sizeof a, "%s/binaries/linux64", out);
    if (mkdir(a, 0700) != 0 && errno != EEXIST)
        return -1;
    snprintf(a, sizeof a, "%s/binaries/linux64/%s.so", dir, id);
    snprintf(b, sizeof b, "%s/binaries/linux64/%s.so", out, id);
    if (symlink(a, b) != 0)
        return -1;
    snprintf(a, sizeof a, "%s/modelDescription.xml", dir);
    snprintf(b, sizeof b, "%s/modelDescription.xml", out);
    if (symlink(a, b) != 0)
        return -1;
    snprintf(a, sizeof a, "%s/resources", dir);
    snprintf(b, sizeof b, "%s/resources", out);
    if (symlink(a, b) != 0)
        return -1;
    return 0;
}

void rel_unlink_tree(const char *tree, const char *id)
{
    char p[4096];
    snprintf(p, sizeof p, "%s/binaries/linux64/%s.so", tree, id);
    unlink(p);
    snprintf(p, sizeof p, "%s/binaries/linux64", tree);
    rmdir(p);
    snprintf(p, sizeof p, "%s/binaries", tree);
    rmdir(p);
    snprintf(p, sizeof p, "%s/modelDescription.xml", tree);
    unlink(p);
    snprintf(p, sizeof p, "%s/resources", tree);
    unlink(p);
    rmdir(tree);
}

void rel_encode_uri(const char *prefix, const char *path, const char *suffix, char *out,
                    size_t outlen)
{
    size_t j = (size_t)snprintf(out, outlen, "%s", prefix);
    for (const unsigned char *p = (const unsigned char *)path; *p && j + 4 < outlen; p++) {
        const unsigned char c = *p;
        if (c == '/' || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
            (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.' || c == '~')
            out[j++] = (char)c;
        else
            j += (size_t)snprintf(out + j, outlen - j, "%%%02X", c);
    }
    if (j < outlen)
        snprintf(out + j, outlen - j, "%s", suffix);
}

int rel_importer_tree(const char *id, const char *setfile, const char *name,
                      const char *const coef[], const char *const value[], size_t ncoef,
                      char *out, size_t outlen)
{
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !tmp[0])
        tmp = "/tmp";
    char src[PATH_MAX], a[PATH_MAX + 1024], b[PATH_MAX + 1024];
    snprintf(a, sizeof a, "%s/%s", AUV_FMU_ROOT, id);
    if (!realpath(a, src)) /* src: PATH_MAX bytes, as realpath requires */
        return -1;
    if ((size_t)snprintf(out, outlen, "%s/%s", tmp, name) >= outlen)
        return -1;
    rel_importer_tree_remove(out, id, setfile);
    const char *dirs[] = {"", "/binaries", "/binaries/linux64", "/resources"};
    for (int i = 0; i < 4; i++) {
        snprintf(b, sizeof b, "%s%s", out, dirs[i]);
        if (mkdir(b, 0700) != 0 && errno != EEXIST)
            return -1;
    }
    const char *links[] = {"modelDescription.xml", "resources/coeffset.xsd", NULL};
    char so[512];
    snprintf(so, sizeof so, "binaries/linux64/%s.so", id);
    links[2] = so;
    for (int i = 0; i < 3; i++) {
        snprintf(a, sizeof a, "%s/%s", src, links[i]);
        snprintf(b, sizeof b, "%s/%s", out, links[i]);
        if (symlink(a, b) != 0)
            return -1;
    }
    /* the coefficient set, with the value attribute of each coef[i] replaced */
    snprintf(a, sizeof a, "%s/resources/%s", src, setfile);
    FILE *in = fopen(a, "rb");
    if (!in)
        return -1;
    static char text[1 << 20], edited[1 << 20];
    const size_t n = fread(text, 1, sizeof text - 1, in);
    fclose(in);
    text[n] = '\0';
    for (size_t i = 0; i < ncoef; i++) {
        char key[256];
        snprintf(key, sizeof key, "name=\"%s\" value=\"", coef[i]);
        char *k = strstr(text, key);
        char *vend = k ? strchr(k + strlen(key), '"') : NULL;
        if (!vend)
            return -1;
        const int head = (int)((size_t)(k - text) + strlen(key));
        if ((size_t)snprintf(edited, sizeof edited, "%.*s%s%s", head, text, value[i], vend) >=
            sizeof edited)
            return -1;
        memcpy(text, edited, strlen(edited) + 1);
    }
    snprintf(b, sizeof b, "%s/resources/%s", out, setfile);
    FILE *o = fopen(b, "wb");
    if (!o)
        return -1;
    int ok = fputs(text, o) >= 0;
    ok &= fclose(o) == 0;
    return ok ? 0 : -1;
}

void rel_importer_tree_remove(const char *tree, const char *id, const char *setfile)
{
    char p[4096];
    const char *files[] = {"modelDescription.xml", "resources/coeffset.xsd", NULL, NULL};
    char so[512], set[512];
    snprintf(so, sizeof so, "binaries/linux64/%s.so", id);
    snprintf(set, sizeof set, "resources/%s", setfile);
    files[2] = so;
    files[3] = set;
    for (int i = 0; i < 4; i++) {
        snprintf(p, sizeof p, "%s/%s", tree, files[i]);
        unlink(p);
    }
    const char *dirs[] = {"/binaries/linux64", "/binaries", "/resources", ""};
    for (int i = 0; i < 4; i++) {
        snprintf(p, sizeof p, "%s%s", tree, dirs[i]);
        rmdir(p);
    }
}

int rel_replay_open(fmud_fmu *f, const char *name, char *tree, size_t treelen)
{
    if (rel_open(f, "REMUS100") != 0)
        return -1;
    /* the marked Xuu, and the symmetric vehicle (rel_util.h) */
    static const char *const coef[] = {"Xuu", "B", "zg", "Kprop"};
    static const char *const value[] = {REL_REPLAY_XUU_TEXT, "299.0", "0.0", "0.0"};
    if (rel_importer_tree("REMUS100", "remus100.xml", name, coef, value, 4, tree, treelen) != 0) {
        CHECK(0, "cannot make the unpacked tree");
        fmud_close(f);
        return -1;
    }
    return 0;
}

void rel_replay_close(fmud_fmu *f, const char *tree)
{
    rel_importer_tree_remove(tree, "REMUS100", "remus100.xml");
    fmud_close(f);
}

const char *const rel_input_names[REL_NINPUT] = {"delta_r", "delta_s", "delta_b", "n",
                                                 "current_north", "current_east", "current_down"};

void rel_trim_inputs(const fmud_fmu *f, fmi2Component c, double v[REL_NINPUT])
{
    v[0] = fmud_get(f, c, "trim_delta_r");
    v[1] = fmud_get(f, c, "trim_delta_s");
    v[2] = fmud_get(f, c, "trim_delta_b");
    v[3] = fmud_get(f, c, "trim_n");
    v[4] = v[5] = v[6] = 0.0;
}

int rel_set_inputs(const fmud_fmu *f, fmi2Component c, const double v[REL_NINPUT])
{
    fmi2ValueReference vr[REL_NINPUT];
    for (int i = 0; i < REL_NINPUT; i++)
        vr[i] = fmud_vr(f, rel_input_names[i]);
    return f->SetReal(c, vr, REL_NINPUT, v) == fmi2OK;
}

int rel_snap_get(const fmud_fmu *f, fmi2Component c, double t, rel_snap *s)
{
    fmi2ValueReference vr[REL_NMOTION + 1];
    rel_motion_vrs(f, vr);
    vr[REL_NMOTION] = fmud_vr(f, "U");
    double v[REL_NMOTION + 1];
    if (f->GetReal(c, vr, REL_NMOTION + 1, v) != fmi2OK)
        return -1;
    s->t = t;
    memcpy(s->m, v, sizeof s->m);
    s->U = v[REL_NMOTION];
    return 0;
}

int rel_check_steady(const rel_snap *a, const rel_snap *b, double U, const char *who)
{
    const int before = tu_failures;
    const double ph = a->m[3], th = a->m[4], ps = a->m[5];
    const double u = a->m[6], v = a->m[7], w = a->m[8];
    const double cf = cos(ph), sf = sin(ph), ct = cos(th), st = sin(th), cp = cos(ps),
                 sp = sin(ps);
    /* zyx Euler angles: NED velocity = Rz(psi) Ry(theta) Rx(phi) (u, v, w) */
    const double vn = cp * ct * u + (cp * st * sf - sp * cf) * v + (cp * st * cf + sp * sf) * w;
    const double ve = sp * ct * u + (sp * st * sf + cp * cf) * v + (sp * st * cf - cp * sf) * w;
    const double vd = -st * u + ct * sf * v + ct * cf * w;
    const double T = b->t - a->t;
    CHECK_NEAR(sqrt(u * u + v * v + w * w), U, 1e-9 * U, "speed through the water |(u,v,w)|");
    CHECK_NEAR(a->U, U, 1e-9 * U, "output U at the start");
    CHECK_NEAR(b->U, U, 1e-9 * U, "output U at the end");
    CHECK_NEAR(vd, 0.0, 1e-9 * U, "level run: NED vertical velocity");
    for (int i = 3; i < REL_NMOTION; i++)
        CHECK_NEAR(b->m[i], a->m[i], 1e-9, rel_motion_names[i]);
    CHECK_NEAR(b->m[0] - a->m[0], vn * T, 1e-7 * U * T + 1e-9, "north travel = v_N T");
    CHECK_NEAR(b->m[1] - a->m[1], ve * T, 1e-7 * U * T + 1e-9, "east travel = v_E T");
    CHECK_NEAR(b->m[2] - a->m[2], 0.0, 1e-7 * U * T + 1e-9, "depth kept");
    if (tu_failures != before)
        fprintf(stderr, "%s: not the steady straight run (t %g -> %g)\n", who, a->t, b->t);
    return tu_failures - before;
}

int rel_utf8_valid(const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        int n = *p < 0x80 ? 0 : (*p & 0xE0) == 0xC0 ? 1 : (*p & 0xF0) == 0xE0 ? 2
                : (*p & 0xF8) == 0xF0 ? 3 : -1;
        if (n < 0 || (n == 1 && *p < 0xC2))
            return 0;
        p++;
        for (int i = 0; i < n; i++, p++)
            if ((*p & 0xC0) != 0x80)
                return 0;
    }
    return 1;
}
