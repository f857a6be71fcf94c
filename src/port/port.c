/* See port.h. POSIX and Windows implementations side by side; nothing else in the project
 * needs to know which one it is built for. */
#ifndef _WIN32
#define _GNU_SOURCE /* dladdr */
#endif
#include "port.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>

_Static_assert(sizeof(port_once_t) == sizeof(INIT_ONCE), "port_once_t must match INIT_ONCE");

static BOOL CALLBACK once_trampoline(PINIT_ONCE once, PVOID param, PVOID *ctx)
{
    (void)once;
    (void)ctx;
    void (*fn)(void);
    memcpy(&fn, &param, sizeof fn);
    fn();
    return TRUE;
}

void port_once(port_once_t *once, void (*fn)(void))
{
    PVOID param;
    memcpy(&param, &fn, sizeof param);
    /* cannot fail: the callback always returns TRUE */
    (void)InitOnceExecuteOnce((PINIT_ONCE)once, once_trampoline, param, NULL);
}

/* UTF-8 -> newly allocated wide string, or NULL. */
static wchar_t *widen(const char *s)
{
    int n = MultiByteToWideChar(CP_UTF8, MB_ERR_INVALID_CHARS, s, -1, NULL, 0);
    if (n <= 0)
        return NULL;
    wchar_t *w = malloc((size_t)n * sizeof *w);
    if (w && MultiByteToWideChar(CP_UTF8, MB_ERR_INVALID_CHARS, s, -1, w, n) != n) {
        free(w);
        return NULL;
    }
    return w;
}

/* Wide -> UTF-8 into out with '/' separators; 0 or -1. */
static int narrow(const wchar_t *w, char *out, size_t outlen)
{
    if (outlen > INT_MAX)
        outlen = INT_MAX;
    int n = WideCharToMultiByte(CP_UTF8, 0, w, -1, out, (int)outlen, NULL, NULL);
    if (n <= 0)
        return -1;
    for (char *p = out; *p; p++)
        if (*p == '\\')
            *p = '/';
    return 0;
}

FILE *port_fopen(const char *path, const char *mode)
{
    wchar_t *wp = widen(path), *wm = widen(mode);
    FILE *f = wp && wm ? _wfopen(wp, wm) : NULL;
    free(wp);
    free(wm);
    return f;
}

int port_mkdir(const char *path)
{
    wchar_t *wp = widen(path);
    int ok = wp && (CreateDirectoryW(wp, NULL) || GetLastError() == ERROR_ALREADY_EXISTS);
    DWORD why = GetLastError();
    free(wp);
    if (!ok)
        errno = !wp ? EINVAL : why == ERROR_ACCESS_DENIED ? EACCES : why == ERROR_PATH_NOT_FOUND ? ENOENT : EIO;
    return ok ? 0 : -1;
}

int port_module_path(const void *addr, char *out, size_t outlen)
{
    HMODULE mod;
    if (!GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS |
                                GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                            (LPCWSTR)addr, &mod))
        return -1;
    wchar_t w[32768];
    DWORD n = GetModuleFileNameW(mod, w, sizeof w / sizeof w[0]);
    if (n == 0 || n >= sizeof w / sizeof w[0])
        return -1;
    return narrow(w, out, outlen);
}

int port_realpath(const char *path, char *out, size_t outlen)
{
    wchar_t *wp = widen(path);
    if (!wp)
        return -1;
    wchar_t full[32768];
    DWORD n = GetFullPathNameW(wp, sizeof full / sizeof full[0], full, NULL);
    free(wp);
    if (n == 0 || n >= sizeof full / sizeof full[0] ||
        GetFileAttributesW(full) == INVALID_FILE_ATTRIBUTES)
        return -1;
    return narrow(full, out, outlen);
}

void *port_dlopen(const char *path, char *err, size_t errlen)
{
    wchar_t *wp = widen(path);
    /* the DLL's own folder first, as for any FMU binary that ships beside others */
    HMODULE h = wp ? LoadLibraryExW(wp, NULL, LOAD_WITH_ALTERED_SEARCH_PATH) : NULL;
    DWORD code = GetLastError();
    free(wp);
    if (!h)
        snprintf(err, errlen, "LoadLibraryExW(%s) failed: error %lu", path, (unsigned long)code);
    return h;
}

void *port_dlsym(void *lib, const char *name)
{
    FARPROC p = GetProcAddress((HMODULE)lib, name);
    void *v;
    memcpy(&v, &p, sizeof v);
    return v;
}

int port_dlclose(void *lib)
{
    return lib && !FreeLibrary((HMODULE)lib) ? -1 : 0;
}

#else /* POSIX */
#include <dlfcn.h>
#include <sys/stat.h>

void port_once(port_once_t *once, void (*fn)(void))
{
    /* fails only for an invalid once object */
    (void)pthread_once(once, fn);
}

FILE *port_fopen(const char *path, const char *mode)
{
    return fopen(path, mode);
}

int port_mkdir(const char *path)
{
    return mkdir(path, 0777) == 0 || errno == EEXIST ? 0 : -1;
}

int port_module_path(const void *addr, char *out, size_t outlen)
{
    Dl_info info;
    if (!dladdr(addr, &info) || !info.dli_fname || !info.dli_fname[0])
        return -1;
    return port_realpath(info.dli_fname, out, outlen);
}

int port_realpath(const char *path, char *out, size_t outlen)
{
    char buf[PATH_MAX];
    if (!realpath(path, buf))
        return -1;
    size_t n = strlen(buf);
    if (n + 1 > outlen)
        return -1;
    memcpy(out, buf, n + 1);
    return 0;
}

void *port_dlopen(const char *path, char *err, size_t errlen)
{
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(err, errlen, "dlopen: %s", e ? e : path);
    }
    return h;
}

void *port_dlsym(void *lib, const char *name)
{
    return dlsym(lib, name);
}

int port_dlclose(void *lib)
{
    return lib && dlclose(lib) != 0 ? -1 : 0;
}
#endif
