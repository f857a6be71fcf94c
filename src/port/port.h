/* The few operating-system services the FMUs and hosts need, one spelling for POSIX and
 * Windows: once-initialisation, opening files by UTF-8 path, the FMU binary's own path,
 * path canonicalisation and loading a shared library. Paths are UTF-8 with '/' or '\'
 * separators; on Windows they go through the wide-character APIs, so spaces and non-ASCII
 * names work whatever the ANSI code page. */
#ifndef AUV_PORT_H
#define AUV_PORT_H

#include <stddef.h>
#include <stdio.h>

#ifdef _WIN32
/* Same layout as the Windows INIT_ONCE (one pointer), without pulling in <windows.h>. */
typedef struct {
    void *opaque;
} port_once_t;
#define PORT_ONCE_INIT {0}
#else
#include <pthread.h>
typedef pthread_once_t port_once_t;
#define PORT_ONCE_INIT PTHREAD_ONCE_INIT
#endif

/* The FMI 2.0 and FMI 3.0 platform folders and the shared-library suffix of this build; PORT_WINDOWS is 1 on
 * Windows, for the few rules (UNC shares) that exist only there. */
#ifdef _WIN32
#define PORT_WINDOWS 1
#define PORT_FMI_PLATFORM "win64"
#define PORT_FMI3_PLATFORM "x86_64-windows"
#define PORT_SHLIB_SUFFIX ".dll"
#else
#define PORT_WINDOWS 0
#define PORT_FMI_PLATFORM "linux64"
#define PORT_FMI3_PLATFORM "x86_64-linux"
#define PORT_SHLIB_SUFFIX ".so"
#endif

/* printf-style format checking; mingw-w64 builds use its C99 printf (__USE_MINGW_ANSI_STDIO),
 * whose checker is gnu_printf (plain printf there means the msvcrt dialect, without %zu). */
#ifdef __MINGW32__
#define PORT_PRINTF(fmt, args) __attribute__((format(gnu_printf, fmt, args)))
#else
#define PORT_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#endif

/* Runs fn exactly once per process for this once, however many threads call it at once. */
void port_once(port_once_t *once, void (*fn)(void));

/* fopen() with a UTF-8 path. */
FILE *port_fopen(const char *path, const char *mode);

/* Makes a directory by UTF-8 path; an existing one is fine. 0 or -1. */
int port_mkdir(const char *path);

/* Absolute path of the shared object (DLL) that contains addr, with '/' separators; 0 or -1. */
int port_module_path(const void *addr, char *out, size_t outlen);

/* Canonical absolute path of an existing file or directory, '/' separators; 0 or -1. */
int port_realpath(const char *path, char *out, size_t outlen);

/* Loads a shared library by UTF-8 path; NULL with a reason in err on failure. */
void *port_dlopen(const char *path, char *err, size_t errlen);

/* Address of an exported symbol of a library from port_dlopen, or NULL. */
void *port_dlsym(void *lib, const char *name);

/* Unloads a library from port_dlopen; 0 or -1. */
int port_dlclose(void *lib);

/* Replaces main()'s argc/argv by the command line in UTF-8 (Windows hands main() the ANSI
 * code page); a no-op elsewhere. For programs only: it is not in the FMU binaries. 0 or -1. */
int port_utf8_args(int *argc, char ***argv);

/* Runs fn(args[i]) for i < n, each in a thread of its own, and waits for all; 0, or -1 when a
 * thread could not be started (those started are still waited for). For programs only. */
int port_run_threads(int n, void (*fn)(void *), void *const *args);

#endif
