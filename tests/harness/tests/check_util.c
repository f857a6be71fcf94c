/* Helpers of the harness.* test programs (see check_util.h). */
#include "check_util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* The harness does not link testutil.c (it would bring the vehicle model): the counter
 * behind CHECK lives here. Each program is single-threaded. */
int tu_failures;

char *cu_path(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    snprintf(p, n, "%s/%s", dir, name);
    return p;
}

char *cu_fmu_path(const char *fmudir, const char *id)
{
    char name[128];
    snprintf(name, sizeof name, "%s.fmu", id);
    return cu_path(fmudir, name);
}

char *cu_read_text(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0, k;
    char *buf = malloc(cap);
    while ((k = fread(buf + n, 1, cap - n - 1, f)) > 0) {
        n += k;
        if (cap - n < 2) buf = realloc(buf, cap *= 2);
    }
    fclose(f);
    buf[n] = '\0';
    if (len) *len = n;
    return buf;
}

void cu_write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        fprintf(stderr, "cannot write %s: %s\n", path, strerror(errno));
        exit(1);
    }
    fputs(text, f);
    fclose(f);
}

int cu_copy_file(const char *from, const char *to)
{
    size_t n;
    char *data = cu_read_text(from, &n);
    if (!data) return -1;
    FILE *f = fopen(to, "wb");
    int rc = f && fwrite(data, 1, n, f) == n ? 0 : -1;
    if (f && fclose(f) != 0) rc = -1;
    free(data);
    return rc;
}

int cu_count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

void cu_rm_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        if (d) {
            for (struct dirent *e; (e = readdir(d));) {
                if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
                char *sub = cu_path(path, e->d_name);
                cu_rm_tree(sub);
                free(sub);
            }
            closedir(d);
        }
        rmdir(path);
    } else {
        unlink(path);
    }
}

int cu_make_dirs(const char *dir)
{
    if (!*dir) return -1;
    char *p = strdup(dir);
    if (!p) return -1;
    for (char *s = p + 1; *s; s++)
        if (*s == '/') {
            *s = '\0';
            mkdir(p, 0755);
            *s = '/';
        }
    int rc = mkdir(p, 0755), e = errno;
    struct stat st;
    if (rc != 0 && e == EEXIST && stat(p, &st) == 0 && S_ISDIR(st.st_mode)) rc = 0;
    free(p);
    errno = e;
    return rc == 0 ? 0 : -1;
}

int cu_fresh_dir(const char *dir)
{
    cu_rm_tree(dir);
    return cu_make_dirs(dir);
}

void cu_free_result(cu_result *r)
{
    free(r->out);
    free(r->err);
}

cu_result cu_run(const cu_fmurun *how, const char *const *args)
{
    cu_result r = {-1, NULL, NULL};
    char *tmp = cu_path(how->work, "tmp");
    cu_rm_tree(tmp);
    mkdir(tmp, 0700);
    char *out = cu_path(how->work, "stdout.txt"), *err = cu_path(how->work, "stderr.txt");
    size_t n = 0;
    while (args[n]) n++;
    /* HARNESS_WRAPPER="valgrind --error-exitcode=99 ..." runs fmurun under a checker. */
    const char *wrapper = how->sigint_after_ms > 0 ? NULL : getenv("HARNESS_WRAPPER");
    char *wcopy = wrapper ? strdup(wrapper) : NULL;
    char *words[32];
    size_t nw = 0;
    for (char *save = NULL, *tok = wcopy ? strtok_r(wcopy, " ", &save) : NULL; tok && nw < 32;
         tok = strtok_r(NULL, " ", &save))
        words[nw++] = tok;
    char **argv = calloc(nw + n + 2, sizeof *argv);
    for (size_t i = 0; i < nw; i++) argv[i] = words[i];
    argv[nw] = (char *)how->fmurun;
    for (size_t i = 0; i < n; i++) argv[nw + 1 + i] = (char *)args[i];
    fprintf(stderr, "$ fmurun");
    for (size_t i = 0; i < n; i++) fprintf(stderr, " %s", args[i]);
    fputc('\n', stderr);
    pid_t pid = fork();
    if (pid == 0) {
        setenv("TMPDIR", tmp, 1);
        if (how->path_env) setenv("PATH", how->path_env, 1);
        int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0) _exit(126);
        dup2(fo, 1);
        dup2(fe, 2);
        if (nw) execvp(argv[0], argv);
        else execv(how->fmurun, argv);
        _exit(127);
    }
    if (how->sigint_after_ms > 0) {
        const int ms = how->sigint_after_ms;
        struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
        nanosleep(&ts, NULL);
        kill(pid, SIGINT);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (WIFSIGNALED(status)) fprintf(stderr, "fmurun died from signal %d\n", WTERMSIG(status));
    r.out = cu_read_text(out, NULL);
    r.err = cu_read_text(err, NULL);
    if (!r.out) r.out = strdup("");
    if (!r.err) r.err = strdup("");
    fprintf(stderr, "  exit %d; stderr:\n%s", r.code, r.err);
    int left = cu_count_entries(tmp);
    CHECK(left == 0, "fmurun left %d entries in its TMPDIR %s%s", left, tmp,
          how->sigint_after_ms > 0 ? " after SIGINT" : "");
    free(argv);
    free(wcopy);
    free(tmp);
    free(out);
    free(err);
    return r;
}

void cu_expect_fail(cu_result r, int code, const char *what)
{
    CHECK(r.code == code, "exit status %d, expected %d", r.code, code);
    CHECK(strstr(r.err, what) != NULL, "stderr lacks \"%s\"", what);
    cu_free_result(&r);
}

int cu_main(int argc, char **argv, const char *prog, const cu_case *cases, size_t ncases,
            const char **fmurun, const char **fmudir, const char **work)
{
    if (argc != 5) {
        fprintf(stderr, "usage: %s TEST FMURUN FMUDIR WORKDIR\n", prog);
        return 2;
    }
    *fmurun = argv[2];
    *fmudir = argv[3];
    *work = argv[4];
    if (cu_fresh_dir(*work) != 0) {
        fprintf(stderr, "cannot create %s: %s\n", *work, strerror(errno));
        return 2;
    }
    for (size_t i = 0; i < ncases; i++) {
        if (strcmp(cases[i].name, argv[1]) != 0) continue;
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        cases[i].fn();
        clock_gettime(CLOCK_MONOTONIC, &t1);
        double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        fprintf(stderr, "%s %s: %s (%d failed checks, %.2f s)\n", prog, argv[1],
                tu_failures ? "FAILED" : "passed", tu_failures, dt);
        return tu_failures ? 1 : 0;
    }
    fprintf(stderr, "%s: no test '%s'\n", prog, argv[1]);
    return 2;
}
