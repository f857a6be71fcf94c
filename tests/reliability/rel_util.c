/* Reliability test helpers: see rel_util.h. */
#include "rel_util.h"

#include <errno.h>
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
