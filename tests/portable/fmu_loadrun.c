/* fmu_loadrun: the smallest FMI 2.0 co-simulation host, for running a shipped FMU in a bare
 * root of an older distribution. It needs nothing but the C library (it reads the
 * modelDescription.xml by plain string search), and when built portable it brings its own
 * program entry so that it asks for no glibc symbol newer than GLIBC_2.28 either.
 *
 *   fmu_loadrun TREE STOP STEP NAME=VALUE... NAME...
 *
 * TREE is an unpacked FMU. Each NAME=VALUE sets a Real before initialisation; every bare NAME
 * is a Real printed, as %.17g, after each step (CSV on stdout). Exit 0 only if every call
 * succeeded. Built for win64 as well (fmu/win64), where it loads binaries/win64/<id>.dll. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h"
#include "port.h"

#ifdef AUV_LOADRUN_OWN_START
/* glibc 2.34 moved __libc_start_main to a new version, and the usual crt1.o refers to it;
 * this entry calls the GLIBC_2.2.5 one instead (x86_64 System V process start). */
__asm__(".symver __libc_start_main,__libc_start_main@GLIBC_2.2.5");
__asm__(".text\n.globl _start\n.type _start,@function\n_start:\n"
        "  xor %ebp, %ebp\n  mov %rdx, %r9\n  pop %rsi\n  mov %rsp, %rdx\n"
        "  and $-16, %rsp\n  push %rax\n  push %rsp\n  xor %r8d, %r8d\n  xor %ecx, %ecx\n"
        "  lea main(%rip), %rdi\n  call __libc_start_main@PLT\n  hlt\n");
#endif

enum { MAX_VARS = 64, MAX_XML = 8 << 20 };

typedef struct {
    const char *name;
    fmi2ValueReference vr;
    double value;
    int is_set;
} loadrun_var;

/* Reads a whole file into a NUL-terminated buffer, or NULL. */
static char *read_file(const char *path)
{
    FILE *f = port_fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = malloc(MAX_XML + 1);
    size_t n = buf ? fread(buf, 1, MAX_XML, f) : 0;
    fclose(f);
    if (!buf || n == 0 || n == MAX_XML) {
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    return buf;
}

/* Copies the value of attribute ATTR of the first tag at or after FROM into OUT. */
static int attr_after(const char *from, const char *attr, char *out, size_t cap)
{
    const char *end = strchr(from, '>');
    char key[64];
    snprintf(key, sizeof key, " %s=\"", attr);
    const char *p = strstr(from, key);
    if (!p || (end && p > end))
        return -1;
    p += strlen(key);
    const char *q = strchr(p, '"');
    if (!q || (size_t)(q - p) >= cap)
        return -1;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = '\0';
    return 0;
}

/* Value reference of the ScalarVariable NAME, or -1. */
static long find_vr(const char *xml, const char *name)
{
    char key[160];
    snprintf(key, sizeof key, "<ScalarVariable name=\"%s\"", name);
    const char *p = strstr(xml, key);
    char buf[32];
    if (!p || attr_after(p, "valueReference", buf, sizeof buf) != 0)
        return -1;
    return strtol(buf, NULL, 10);
}

static void logger(fmi2ComponentEnvironment env, fmi2String inst, fmi2Status st,
                   fmi2String cat, fmi2String msg, ...)
{
    (void)env;
    va_list ap;
    va_start(ap, msg);
    fprintf(stderr, "[%s %d %s] ", inst ? inst : "", (int)st, cat ? cat : "");
    vfprintf(stderr, msg, ap);
    fputc('\n', stderr);
    va_end(ap);
}

#define RESOLVE(T, name)                                                                    \
    T##TYPE *name;                                                                          \
    *(void **)(&name) = port_dlsym(so, #T); /* POSIX: symbol addresses convert to functions */\
    if (!name) {                                                                            \
        fprintf(stderr, "fmu_loadrun: %s missing\n", #T);                                   \
        return 1;                                                                           \
    }

int main(int argc, char **argv)
{
    if (port_utf8_args(&argc, &argv) != 0) {
        fprintf(stderr, "fmu_loadrun: cannot read the command line\n");
        return 2;
    }
    if (argc < 5) {
        fprintf(stderr, "usage: %s TREE STOP STEP NAME=VALUE... NAME...\n", argv[0]);
        return 2;
    }
    const char *tree = argv[1];
    double stop = strtod(argv[2], NULL), step = strtod(argv[3], NULL);
    char path[4096], id[256], guid[128];
    snprintf(path, sizeof path, "%s/modelDescription.xml", tree);
    char *xml = read_file(path);
    const char *md = xml ? strstr(xml, "<fmiModelDescription") : NULL;
    const char *cs = xml ? strstr(xml, "<CoSimulation") : NULL;
    if (!md || attr_after(md, "guid", guid, sizeof guid) != 0 || !cs ||
        attr_after(cs, "modelIdentifier", id, sizeof id) != 0) {
        fprintf(stderr, "fmu_loadrun: cannot read %s\n", path);
        return 1;
    }
    loadrun_var vars[MAX_VARS];
    int nvars = 0;
    for (int i = 4; i < argc && nvars < MAX_VARS; i++) {
        char *eq = strchr(argv[i], '=');
        loadrun_var *v = &vars[nvars++];
        v->is_set = eq != NULL;
        if (eq) {
            *eq = '\0';
            v->value = strtod(eq + 1, NULL);
        }
        v->name = argv[i];
        long vr = find_vr(xml, v->name);
        if (vr < 0) {
            fprintf(stderr, "fmu_loadrun: no variable %s\n", v->name);
            return 1;
        }
        v->vr = (fmi2ValueReference)vr;
    }
    free(xml);

    snprintf(path, sizeof path, "%s/binaries/" PORT_FMI_PLATFORM "/%s" PORT_SHLIB_SUFFIX, tree, id);
    char dlerr[600];
    void *so = port_dlopen(path, dlerr, sizeof dlerr);
    if (!so) {
        fprintf(stderr, "fmu_loadrun: %s\n", dlerr);
        return 1;
    }
    RESOLVE(fmi2Instantiate, inst_fn)
    RESOLVE(fmi2SetupExperiment, setup_fn)
    RESOLVE(fmi2EnterInitializationMode, enter_fn)
    RESOLVE(fmi2ExitInitializationMode, exit_fn)
    RESOLVE(fmi2DoStep, step_fn)
    RESOLVE(fmi2GetReal, get_fn)
    RESOLVE(fmi2SetReal, set_fn)
    RESOLVE(fmi2Terminate, term_fn)
    RESOLVE(fmi2FreeInstance, free_fn)

    char uri[4200];
    /* file:///C:/x on Windows (a tree given as C:\\x or C:/x), file:///x elsewhere */
    snprintf(uri, sizeof uri, "file://%s%s/resources", tree[0] == '/' ? "" : "/", tree);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = inst_fn("run", fmi2CoSimulation, guid, uri, &cb, fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "fmu_loadrun: fmi2Instantiate failed\n");
        return 1;
    }
    int rc = 0;
    if (setup_fn(c, fmi2False, 0.0, 0.0, fmi2True, stop) > fmi2Warning)
        rc = 1;
    for (int i = 0; i < nvars && rc == 0; i++)
        if (vars[i].is_set && set_fn(c, &vars[i].vr, 1, &vars[i].value) > fmi2Warning)
            rc = 1;
    if (rc == 0 && (enter_fn(c) > fmi2Warning || exit_fn(c) > fmi2Warning))
        rc = 1;
    printf("time");
    for (int i = 0; i < nvars; i++)
        if (!vars[i].is_set)
            printf(",%s", vars[i].name);
    printf("\n");
    long nsteps = (long)(stop / step + 0.5);
    for (long k = 0; k < nsteps && rc == 0; k++) {
        double t = (double)k * step;
        if (step_fn(c, t, step, fmi2True) > fmi2Warning) {
            rc = 1;
            break;
        }
        printf("%.17g", t + step);
        for (int i = 0; i < nvars; i++) {
            double y;
            if (vars[i].is_set)
                continue;
            if (get_fn(c, &vars[i].vr, 1, &y) > fmi2Warning) {
                rc = 1;
                break;
            }
            printf(",%.17g", y);
        }
        printf("\n");
    }
    if (term_fn(c) > fmi2Warning)
        rc = 1;
    free_fn(c);
    if (rc)
        fprintf(stderr, "fmu_loadrun: an FMI call failed\n");
    return rc;
}
