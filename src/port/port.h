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

/* 1 when path is absolute: "/..." and, on Windows, also "C:\...", "C:/...", "\\server\..."
 * and "\..." (the current drive's root); relative paths are relative to something else. */
static inline int port_path_is_absolute(const char *path)
{
    if (path[0] == '/')
        return 1;
    if (!PORT_WINDOWS)
        return 0;
    const int drive = ((path[0] >= 'A' && path[0] <= 'Z') || (path[0] >= 'a' && path[0] <= 'z')) &&
                      path[1] == ':' && (path[2] == '/' || path[2] == '\\');
    return drive || path[0] == '\\';
}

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

/* ---- For programs only (port_host.c): files, folders, processes, threads, time. Errors
 * set errno, so strerror() describes them the same way on every system. ---- */

/* True for a path separator: '/', and on Windows also '\\'. */
static inline int port_is_sep(char c)
{
    return c == '/' || (PORT_WINDOWS && c == '\\');
}

/* Room for any path these functions return, in UTF-8 bytes. */
#define PORT_PATH_MAX 4096

/* What a path names. */
typedef enum { PORT_NONE, PORT_FILE, PORT_DIR, PORT_OTHER } port_kind;

/* What path is; with nofollow a symbolic link (a reparse point on Windows) is PORT_OTHER
 * instead of what it points to. PORT_NONE with errno set if it cannot be examined. */
port_kind port_file_kind(const char *path, int nofollow);

/* port_realpath into a malloc'd string, or NULL. */
char *port_realpath_dup(const char *path);

/* Path of the running program (its .exe), '/' separators; 0 or -1. */
int port_exe_path(char *out, size_t outlen);

/* Calls fn(name, ctx) for each entry of the folder path except "." and ".."; 0 or -1. */
int port_list_dir(const char *path, void (*fn)(const char *name, void *ctx), void *ctx);

/* Creates a new private folder "<temporary folder>/<prefix>XXXXXX" ($TMPDIR or /tmp on
 * POSIX, the user's %TEMP% on Windows) and writes its canonical path to out; 0 or -1. */
int port_make_temp_dir(const char *prefix, char *out, size_t outlen);

/* getline(): reads a line with its '\n' into *line (grown as needed); its length, or -1
 * at the end of the file or on an error. */
long port_getline(char **line, size_t *cap, FILE *f);

/* Removes path and, for a folder, everything below it; links are removed, never followed.
 * 0, or -1 if something could not be removed. */
int port_remove_tree(const char *path);

/* A folder opened for creating entries below it that never go through a link. */
typedef struct port_dir port_dir;

/* Opens an existing folder; NULL (errno set) on failure. */
port_dir *port_dir_open(const char *path);

/* Opens the folder name inside d, creating it if missing; a link there is refused. */
port_dir *port_dir_child(port_dir *d, const char *name);

/* Creates the new file name inside d (never an existing one, never through a link) and
 * opens it for binary writing; NULL (errno: EEXIST if it exists) on failure. A name that
 * is not a plain file name on this system (on Windows "a:b", "CON", "x.") is EINVAL. */
FILE *port_dir_create(port_dir *d, const char *name);

/* Closes d (NULL is fine). */
void port_dir_close(port_dir *d);

/* Writes f's bytes as they are (Windows: no LF -> CR LF; a no-op elsewhere); 0 or -1. */
int port_binary_stream(FILE *f);

/* True if an executable prog is found on PATH (on Windows also as prog.exe). */
int port_on_path(const char *prog);

/* Runs argv[0] (looked up on PATH) with the arguments argv[1..] (NULL-terminated) and
 * waits for it: its exit status, or -1 if it could not be started or did not exit. */
int port_spawn_wait(const char *const *argv);

/* Calls fn(signal) once on the first Ctrl-C, SIGTERM or SIGHUP (Windows: Ctrl-C,
 * Ctrl-Break, SIGTERM); the next one ends the program as usual. fn must only set a
 * volatile sig_atomic_t. */
void port_catch_interrupts(void (*fn)(int));

/* Processors online (at least 1). */
unsigned port_cpu_count(void);

/* Seconds on a monotonic clock, for measuring durations. */
double port_seconds(void);

/* A mutex; port_mutex_init before use. */
#ifdef _WIN32
typedef struct {
    void *opaque; /* an SRWLOCK */
} port_mutex;
#else
typedef pthread_mutex_t port_mutex;
#endif

/* Initialises m; 0 or -1. */
int port_mutex_init(port_mutex *m);
/* Locks m. */
void port_mutex_lock(port_mutex *m);
/* Unlocks m. */
void port_mutex_unlock(port_mutex *m);
/* Releases m (unlocked, and no longer used). */
void port_mutex_destroy(port_mutex *m);

/* A write-only stream that hands its text on one complete line at a time. */
typedef struct port_line_stream port_line_stream;

/* Opens a stream whose every line reaches line(ctx, text, length) without its '\n', a last
 * line without '\n' at close. With glibc each line goes on as soon as it is complete; on
 * Windows (no stream callbacks in its C library) the text is kept in a temporary file and
 * handed on at port_line_close. NULL (errno set) on failure. */
port_line_stream *port_line_open(void (*line)(void *ctx, const char *text, size_t n), void *ctx);

/* The stream's FILE, for fprintf and the like (never fclose it). */
FILE *port_line_file(port_line_stream *s);

/* Hands on what is left, closes and frees the stream; 0, or -1 if text was lost. */
int port_line_close(port_line_stream *s);

#endif
