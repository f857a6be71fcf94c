/* The FMU never writes to the host's stdout or stderr: every message goes through the
 * logger (or nowhere, without one). With both file descriptors redirected to a file, the
 * failure paths that reach libraries with their own output - libxml2 (a coefficient file
 * whose declared encoding does not match its bytes, which libxml2 reports on its generic
 * error channel; malformed and schema-invalid files; a bad schema location), CVODE (a failed
 * step), the state deserializer (garbage) - and the illegal calls run with loggingOn, and
 * the file must stay empty while the logger gets the error. */
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rel_util.h"
#include "testutil.h"

static fmud_fmu F;

static int write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    const int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok ? 0 : -1;
}

int main(void)
{
    if (rel_open(&F, "REMUS100") != 0)
        return tu_finish("reliability.quiet");
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !tmp[0])
        tmp = "/tmp";
    char cap[4096], bad[3][4096];
    snprintf(cap, sizeof cap, "%s/rel_quiet_%ld.out", tmp, (long)getpid());
    const char *texts[3] = {
        /* bytes that are not UTF-32: libxml2's "encoding error" goes to its generic channel */
        "<?xml version=\"1.0\" encoding=\"UTF-32\"?>\n<coefficientSet vehicle=\"X\" version=\"1\"/>\n",
        "<?xml version=\"1.0\"?>\n<coefficientSet vehicle=\"X\" version=\"1\"><mass",
        "<?xml version=\"1.0\"?>\n<coefficientSet vehicle=\"X\" version=\"1\"><nonsense/></coefficientSet>\n"};
    for (int i = 0; i < 3; i++) {
        snprintf(bad[i], sizeof bad[i], "%s/rel_quiet_%ld_%d.xml", tmp, (long)getpid(), i);
        CHECK(write_file(bad[i], texts[i]) == 0, "write %s", bad[i]);
    }

    /* stdout and stderr into the capture file */
    fflush(stdout);
    fflush(stderr);
    const int saved_out = dup(1), saved_err = dup(2);
    const int fd = open(cap, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0 || saved_out < 0 || saved_err < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) {
        CHECK(0, "cannot redirect stdout/stderr");
        return tu_finish("reliability.quiet");
    }
    close(fd);

    int refused = 0, logged = 0, discarded = 0, illegal = 0, garbage = 0, nolog_ok = 1;
    for (int withlog = 0; withlog < 2; withlog++) {
        fmud_log log = {0};
        fmi2CallbackFunctions cb = FMUD_CALLBACKS(&log);
        fmi2CallbackFunctions none = {NULL, calloc, free, NULL, NULL};
        fmi2Component c = F.Instantiate("quiet", fmi2CoSimulation, F.guid, F.resource_uri,
                                        withlog ? &cb : &none, fmi2False, fmi2True);
        if (!c) {
            nolog_ok = 0;
            continue;
        }
        const fmi2String all[] = {"logAll"};
        F.SetDebugLogging(c, fmi2True, 1, all);
        const fmi2ValueReference vf = fmud_vr(&F, "coefficient_file");
        for (int i = 0; i < 3; i++) {
            fmi2String v = bad[i];
            refused += F.SetString(c, &vf, 1, &v) == fmi2Error;
            F.Reset(c);
        }
        /* garbage state */
        fmi2Byte junk[256];
        for (size_t i = 0; i < sizeof junk; i++)
            junk[i] = (fmi2Byte)(i * 37u + 11u);
        fmi2FMUstate st = NULL;
        garbage += F.DeSerializeFMUstate(c, junk, sizeof junk, &st) == fmi2Error;
        F.Reset(c);
        /* illegal call, then a failing step */
        illegal += F.DoStep(c, 0.0, 0.1, fmi2True) == fmi2Error;
        F.Reset(c);
        fmud_set(&F, c, "Xuu", -1e308);
        fmud_set(&F, c, "u0", 2.0);
        F.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
        F.EnterInitializationMode(c);
        F.ExitInitializationMode(c);
        discarded += F.DoStep(c, 0.0, 0.5, fmi2True) == fmi2Discard;
        F.FreeInstance(c);
        if (withlog)
            logged = log.errors >= 5 && rel_count(&log, "encod") >= 1;
    }

    fflush(stdout);
    fflush(stderr);
    dup2(saved_out, 1);
    dup2(saved_err, 2);
    close(saved_out);
    close(saved_err);
    struct stat sb;
    const long captured = stat(cap, &sb) == 0 ? (long)sb.st_size : -1;
    if (captured != 0) {
        char text[2048] = "";
        FILE *f = fopen(cap, "rb");
        if (f) {
            const size_t n = fread(text, 1, sizeof text - 1, f);
            text[n] = '\0';
            fclose(f);
        }
        CHECK(0, "the FMU wrote %ld bytes to stdout/stderr:\n%s", captured, text);
    }
    CHECK(nolog_ok, "instances with and without a logger");
    CHECK(refused == 6, "the bad coefficient files are refused (%d of 6)", refused);
    CHECK(garbage == 2 && illegal == 2 && discarded == 2,
          "garbage state %d, illegal call %d, failed step %d (of 2 each)", garbage, illegal, discarded);
    CHECK(logged, "the logger got the errors, the encoding one included");
    unlink(cap);
    for (int i = 0; i < 3; i++)
        unlink(bad[i]);
    fmud_close(&F);
    return tu_finish("reliability.quiet");
}
