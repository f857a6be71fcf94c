#define _XOPEN_SOURCE 700 /* realpath, symlink */
/* Resource locations in every spelling importers use, the fallback to the shared object's
 * own directory, and the coefficient_file parameter: a bad file fails cleanly with a message
 * naming the problem; another valid file (absolute or relative) is used. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fmi/fmi_common.h"
#include "fmu_driver.h"
#include "testutil.h"

static fmud_fmu F;

static int works(const char *uri)
{
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = F.Instantiate("uri", fmi2CoSimulation, F.guid, uri, &cb, fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "instantiate with %s failed: %s\n", uri ? uri : "(null)", log.text);
        return 0;
    }
    int ok = F.SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2OK && F.EnterInitializationMode(c) == fmi2OK &&
             F.ExitInitializationMode(c) == fmi2OK && F.DoStep(c, 0, 0.1, fmi2True) == fmi2OK;
    F.FreeInstance(c);
    return ok;
}

/* Percent-encodes every byte outside [A-Za-z0-9/._-]. */
static void encode(const char *in, char *out, size_t n)
{
    size_t j = 0;
    for (; *in && j + 4 < n; in++) {
        unsigned char ch = (unsigned char)*in;
        if ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
            strchr("/._-", ch))
            out[j++] = (char)ch;
        else
            j += (size_t)snprintf(out + j, n - j, "%%%02X", ch);
    }
    out[j] = '\0';
}

static fmi2Status set_file(fmi2Component c, const char *file)
{
    fmi2ValueReference vr = fmud_vr(&F, "coefficient_file");
    return F.SetString(c, &vr, 1, &file);
}

int main(void)
{
    char dir[1024], err[512];
    if (!realpath(AUV_FMU_ROOT "/REMUS100", dir) || fmud_open(&F, dir, err, sizeof err) != 0) {
        CHECK(0, "open %s", AUV_FMU_ROOT);
        return tu_finish("fmu.resources");
    }
    char uri[8192];
    const char *forms[] = {"file://%s/resources/", "file://%s/resources", "file:%s/resources/",
                           "file://localhost%s/resources/", "file:///%s/resources/",
                           "FILE://%s/resources/", "%s/resources"};
    for (size_t i = 0; i < sizeof forms / sizeof forms[0]; i++) {
        snprintf(uri, sizeof uri, forms[i], dir);
        CHECK(works(uri), "URI %s", uri);
    }
    /* percent-encoded and a path with a space (a symlink to the tree) */
    char spaced[PATH_MAX], enc[4096];
    snprintf(spaced, sizeof spaced, "/tmp/auv fmu %d", (int)getpid());
    unlink(spaced);
    CHECK(symlink(dir, spaced) == 0, "symlink %s", spaced);
    encode(spaced, enc, sizeof enc);
    snprintf(uri, sizeof uri, "file://%s/resources/", enc);
    CHECK(works(uri), "encoded URI %s", uri);
    snprintf(uri, sizeof uri, "file://%s/resources/", spaced);
    CHECK(works(uri), "unencoded URI with a space %s", uri);
    unlink(spaced);
    /* missing or unusable: the shared object's own ../../resources */
    CHECK(works(NULL), "NULL location");
    CHECK(works(""), "empty location");
    CHECK(works("file:///nonexistent/resources/"), "wrong location falls back");
    CHECK(works("http://example.invalid/x"), "non-file URI falls back");

    /* the URI parser itself */
    {
        char out[512], e[256];
        CHECK(fmic_uri_to_dir("file:///a%20b/c%2Fd", out, sizeof out, e, sizeof e) == 0 &&
              strcmp(out, "/a b/c/d/") == 0, "decode: %s", out);
        CHECK(fmic_uri_to_dir("file://otherhost/x", out, sizeof out, e, sizeof e) != 0, "remote host");
        CHECK(fmic_uri_to_dir("file:relative/x", out, sizeof out, e, sizeof e) != 0, "relative");
        CHECK(fmic_uri_to_dir("file:///x%00y", out, sizeof out, e, sizeof e) != 0, "%%00 rejected");
        CHECK(fmic_uri_to_dir("file:////x//", out, sizeof out, e, sizeof e) == 0 &&
              strcmp(out, "/x/") == 0, "four slashes, trailing slashes: %s", out);
        CHECK(fmic_uri_to_dir("file:///x%zz", out, sizeof out, e, sizeof e) == 0 &&
              strcmp(out, "/x%zz/") == 0, "a stray %% stays literal: %s", out);
    }

    /* a packaged set changed after the build is validated again at instantiation: a copy of
       resources/ whose remus100.xml breaks the schema (its root renamed) is refused */
    {
        char res[PATH_MAX], cmd[6 * PATH_MAX];
        snprintf(res, sizeof res, "/tmp/auv_res_%d", (int)getpid());
        snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -r '%s/resources' '%s' && "
                 "sed -i 's/<coefficientSet/<vehicleSet/; s#</coefficientSet>#</vehicleSet>#' "
                 "'%s/remus100.xml'", res, dir, res, res);
        CHECK(system(cmd) == 0, "copy resources/ with a changed set: %s", cmd);
        fmud_log tl = {0};
        fmi2CallbackFunctions tcb = FMUD_CALLBACKS(&tl);
        snprintf(uri, sizeof uri, "file://%s/", res);
        fmi2Component t = F.Instantiate("tampered", fmi2CoSimulation, F.guid, uri, &tcb, fmi2False,
                                        fmi2False);
        CHECK(t == NULL && fmud_log_has(&tl, "remus100.xml:") && fmud_log_has(&tl, "schema"),
              "changed packaged set refused by the schema: %s", tl.text);
        if (t)
            F.FreeInstance(t);
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", res);
        CHECK(system(cmd) == 0, "clean up");
    }

    /* coefficient_file */
    fmud_log log = {0};
    fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
    fmi2Component c = fmud_instantiate(&F, "cf", &cb, 0);
    CHECK(c != NULL, "instantiate");
    CHECK(set_file(c, "/nonexistent/set.xml") == fmi2Error, "missing file rejected");
    CHECK(fmud_log_has(&log, "/nonexistent/set.xml"), "message names the file: %s", log.text);
    F.Reset(c);
    fmud_log_clear(&log);
    /* '%' in a message reaches the host escaped (the message is a printf format there) */
    CHECK(set_file(c, "/nonexistent/50%d%s.xml") == fmi2Error, "missing file with %% rejected");
    CHECK(fmud_log_has(&log, "/nonexistent/50%d%s.xml"), "%% escaped: %s", log.text);
    F.Reset(c);
    fmud_log_clear(&log);
    char bad[256];
    snprintf(bad, sizeof bad, "/tmp/auv_bad_%d.xml", (int)getpid());
    FILE *fp = fopen(bad, "w");
    fputs("<?xml version=\"1.0\"?>\n<coefficientSet>\n  <oops>\n</coefficientSet>\n", fp);
    fclose(fp);
    CHECK(set_file(c, bad) == fmi2Error, "malformed file rejected");
    CHECK(fmud_log_has(&log, bad) && fmud_log_has(&log, ":"), "message with file and line: %s", log.text);
    remove(bad);
    F.Reset(c);
    fmud_log_clear(&log);
    fmi2String got = NULL;
    fmi2ValueReference vcf = fmud_vr(&F, "coefficient_file");
    /* an existing set elsewhere (absolute path) */
    CHECK(set_file(c, AUV_RESOURCES_DIR "/remus100_liftdrag.xml") == fmi2OK, "absolute path: %s", log.text);
    CHECK(F.SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2OK && F.EnterInitializationMode(c) == fmi2OK &&
          F.ExitInitializationMode(c) == fmi2OK, "init with the other set: %s", log.text);
    CHECK(F.GetString(c, &vcf, 1, &got) == fmi2OK && got && strstr(got, "remus100_liftdrag.xml"),
          "reads back");
    CHECK(F.DoStep(c, 0, 1.0, fmi2True) == fmi2OK, "runs");
    /* relative to resources/ and the empty default */
    F.Reset(c);
    CHECK(set_file(c, "remus100.xml") == fmi2OK, "relative path");
    CHECK(set_file(c, "") == fmi2OK, "back to the packaged set");
    /* a coefficient override beyond its range is rejected by name */
    fmud_log_clear(&log);
    double neg = -5.0;
    fmi2ValueReference vm = 0;
    int found = 0;
    for (size_t i = 0; i < F.nvars; i++)
        if (F.vars[i].vr >= 100000 && strcmp(F.vars[i].name, "W") == 0) {
            vm = F.vars[i].vr;
            found = 1;
        }
    if (found) {
        CHECK(F.SetReal(c, &vm, 1, &neg) == fmi2Error, "negative weight rejected");
        CHECK(fmud_log_has(&log, "W"), "message names the coefficient: %s", log.text);
    }
    F.FreeInstance(c);
    fmud_close(&F);
    return tu_finish("fmu.resources");
}
