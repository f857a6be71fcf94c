/* port_utf8_args and port_run_threads (see port.h): kept apart from port.c, so that only
 * programs, never the FMU DLLs, link the Windows shell's CommandLineToArgvW. */
#include "port.h"

#include <stdlib.h>

typedef struct {
    void (*fn)(void *);
    void *arg;
} thread_job;

#ifdef _WIN32
#include <windows.h>
#include <shellapi.h>

static DWORD WINAPI thread_main(LPVOID p)
{
    thread_job *j = p;
    j->fn(j->arg);
    return 0;
}

int port_run_threads(int n, void (*fn)(void *), void *const *args)
{
    HANDLE *h = calloc((size_t)n, sizeof *h);
    thread_job *jobs = calloc((size_t)n, sizeof *jobs);
    int rc = h && jobs ? 0 : -1;
    for (int i = 0; i < n && rc == 0; i++) {
        jobs[i] = (thread_job){fn, args[i]};
        h[i] = CreateThread(NULL, 0, thread_main, &jobs[i], 0, NULL);
        if (!h[i])
            rc = -1;
    }
    for (int i = 0; h && i < n; i++)
        if (h[i]) {
            if (WaitForSingleObject(h[i], INFINITE) != WAIT_OBJECT_0)
                rc = -1;
            CloseHandle(h[i]);
        }
    free(h);
    free(jobs);
    return rc;
}

int port_utf8_args(int *argc, char ***argv)
{
    int n = 0;
    wchar_t **w = CommandLineToArgvW(GetCommandLineW(), &n);
    if (!w)
        return -1;
    char **out = calloc((size_t)n + 1, sizeof *out);
    int rc = out ? 0 : -1;
    for (int i = 0; i < n && rc == 0; i++) {
        int len = WideCharToMultiByte(CP_UTF8, 0, w[i], -1, NULL, 0, NULL, NULL);
        out[i] = len > 0 ? malloc((size_t)len) : NULL;
        if (!out[i] || WideCharToMultiByte(CP_UTF8, 0, w[i], -1, out[i], len, NULL, NULL) != len)
            rc = -1;
    }
    LocalFree(w);
    if (rc != 0)
        return -1; /* the partial copy stays until exit, as argv does */
    *argc = n;
    *argv = out;
    return 0;
}
#else
#include <pthread.h>

static void *thread_main(void *p)
{
    thread_job *j = p;
    j->fn(j->arg);
    return NULL;
}

int port_run_threads(int n, void (*fn)(void *), void *const *args)
{
    pthread_t *t = calloc((size_t)n, sizeof *t);
    thread_job *jobs = calloc((size_t)n, sizeof *jobs);
    int *started = calloc((size_t)n, sizeof *started);
    int rc = t && jobs && started ? 0 : -1;
    for (int i = 0; i < n && rc == 0; i++) {
        jobs[i] = (thread_job){fn, args[i]};
        started[i] = pthread_create(&t[i], NULL, thread_main, &jobs[i]) == 0;
        if (!started[i])
            rc = -1;
    }
    for (int i = 0; started && i < n; i++)
        if (started[i] && pthread_join(t[i], NULL) != 0)
            rc = -1;
    free(t);
    free(jobs);
    free(started);
    return rc;
}

int port_utf8_args(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return 0; /* POSIX hands main() the bytes as given: UTF-8 here */
}
#endif
