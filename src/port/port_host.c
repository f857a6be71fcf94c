/* The services of port.h that only programs use (fmurun and the test hosts): files and
 * folders, temporary folders, child processes, interrupts, threads' mutexes, time. Kept
 * apart from port.c so that the FMU binaries never link them. */
#ifndef _WIN32
#define _GNU_SOURCE /* fopencookie, mkdtemp, openat */
#endif
#include "port.h"

#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The line splitting both implementations of port_line_stream share. */
struct port_line_stream {
    void (*line)(void *ctx, const char *text, size_t n);
    void *ctx;
    FILE *f;
    char *buf; /* the line so far, without its '\n' */
    size_t n, cap;
};

/* Appends n bytes to the line so far; 0 or -1. */
static int line_append(port_line_stream *s, const char *p, size_t n)
{
    if (s->n + n > s->cap) {
        size_t cap = s->cap ? s->cap : 256;
        while (cap < s->n + n) cap *= 2;
        char *q = realloc(s->buf, cap);
        if (!q) return -1;
        s->buf = q;
        s->cap = cap;
    }
    memcpy(s->buf + s->n, p, n);
    s->n += n;
    return 0;
}

/* Hands on every complete line in data, keeping the rest; a line that does not fit in
 * memory goes out cut rather than not at all. */
static void line_feed(port_line_stream *s, const char *data, size_t size)
{
    size_t done = 0;
    while (done < size) {
        const char *nl = memchr(data + done, '\n', size - done);
        size_t piece = nl ? (size_t)(nl - (data + done)) : size - done;
        if (!nl && line_append(s, data + done, piece) == 0) break;
        if (s->n == 0) {
            s->line(s->ctx, data + done, piece);
        } else if (line_append(s, data + done, piece) == 0) {
            s->line(s->ctx, s->buf, s->n);
        } else {
            s->line(s->ctx, s->buf, s->n);
            s->line(s->ctx, data + done, piece);
        }
        s->n = 0;
        done += piece + (nl ? 1 : 0);
    }
}

/* The last line without its '\n', then the stream's memory. */
static void line_finish(port_line_stream *s)
{
    if (s->n) s->line(s->ctx, s->buf, s->n);
    free(s->buf);
    free(s);
}

FILE *port_line_file(port_line_stream *s)
{
    return s->f;
}

char *port_realpath_dup(const char *path)
{
    char *buf = malloc(PORT_PATH_MAX);
    if (!buf) return NULL;
    if (port_realpath(path, buf, PORT_PATH_MAX) != 0) {
        free(buf);
        return NULL;
    }
    char *p = realloc(buf, strlen(buf) + 1);
    return p ? p : buf;
}

#ifdef _WIN32
long port_getline(char **line, size_t *cap, FILE *f)
{
    size_t n = 0;
    for (int c; (c = getc(f)) != EOF;) {
        if (n + 2 > *cap || !*line) {
            size_t grown = *cap < 128 ? 128 : *cap * 2;
            char *p = realloc(*line, grown);
            if (!p) {
                errno = ENOMEM;
                return -1;
            }
            *line = p;
            *cap = grown;
        }
        (*line)[n++] = (char)c;
        if (c == '\n') break;
    }
    if (n == 0 || n > LONG_MAX) return -1;
    (*line)[n] = '\0';
    return (long)n;
}

#include <fcntl.h>
#include <io.h>
#include <signal.h>
#include <windows.h>

/* GetLastError() as the nearest errno. */
static void set_errno_win(void)
{
    switch (GetLastError()) {
    case ERROR_FILE_NOT_FOUND:
    case ERROR_PATH_NOT_FOUND:
    case ERROR_INVALID_DRIVE:
    case ERROR_BAD_NETPATH:
    case ERROR_BAD_NET_NAME: errno = ENOENT; break;
    case ERROR_ACCESS_DENIED:
    case ERROR_SHARING_VIOLATION:
    case ERROR_LOCK_VIOLATION: errno = EACCES; break;
    case ERROR_FILE_EXISTS:
    case ERROR_ALREADY_EXISTS: errno = EEXIST; break;
    case ERROR_DIR_NOT_EMPTY: errno = ENOTEMPTY; break;
    case ERROR_NOT_ENOUGH_MEMORY:
    case ERROR_OUTOFMEMORY: errno = ENOMEM; break;
    case ERROR_INVALID_NAME:
    case ERROR_BAD_PATHNAME:
    case ERROR_DIRECTORY: errno = EINVAL; break;
    case ERROR_DISK_FULL:
    case ERROR_HANDLE_DISK_FULL: errno = ENOSPC; break;
    case ERROR_FILENAME_EXCED_RANGE: errno = ENAMETOOLONG; break;
    default: errno = EIO; break;
    }
}

/* UTF-8 -> malloc'd wide string with room for extra more characters; NULL (errno) on failure. */
static wchar_t *widen_extra(const char *s, size_t extra)
{
    int n = MultiByteToWideChar(CP_UTF8, MB_ERR_INVALID_CHARS, s, -1, NULL, 0);
    if (n <= 0) {
        errno = EINVAL; /* not UTF-8 */
        return NULL;
    }
    wchar_t *w = malloc(((size_t)n + extra) * sizeof *w);
    if (!w) {
        errno = ENOMEM;
        return NULL;
    }
    if (MultiByteToWideChar(CP_UTF8, MB_ERR_INVALID_CHARS, s, -1, w, n) != n) {
        free(w);
        errno = EINVAL;
        return NULL;
    }
    return w;
}

/* Wide -> UTF-8 into out with '/' separators; 0 or -1. */
static int narrow_to(const wchar_t *w, char *out, size_t outlen)
{
    int n = WideCharToMultiByte(CP_UTF8, 0, w, -1, out, outlen > INT_MAX ? INT_MAX : (int)outlen, NULL, NULL);
    if (n <= 0) {
        errno = ENAMETOOLONG;
        return -1;
    }
    for (char *p = out; *p; p++)
        if (*p == '\\') *p = '/';
    return 0;
}

/* a + '\' + b as a malloc'd wide string; NULL (errno) on failure. */
static wchar_t *wjoin(const wchar_t *a, const wchar_t *b)
{
    size_t na = wcslen(a), nb = wcslen(b);
    wchar_t *p = malloc((na + nb + 2) * sizeof *p);
    if (!p) {
        errno = ENOMEM;
        return NULL;
    }
    memcpy(p, a, na * sizeof *p);
    p[na] = L'\\';
    memcpy(p + na + 1, b, (nb + 1) * sizeof *p);
    return p;
}

port_kind port_file_kind(const char *path, int nofollow)
{
    wchar_t *w = widen_extra(path, 0);
    if (!w) return PORT_NONE;
    DWORD a = GetFileAttributesW(w);
    if (a == INVALID_FILE_ATTRIBUTES) {
        set_errno_win();
        free(w);
        return PORT_NONE;
    }
    if (a & FILE_ATTRIBUTE_REPARSE_POINT) {
        if (nofollow) {
            free(w);
            return PORT_OTHER;
        }
        HANDLE h = CreateFileW(w, 0, FILE_SHARE_READ | FILE_SHARE_WRITE | FILE_SHARE_DELETE, NULL, OPEN_EXISTING,
                               FILE_FLAG_BACKUP_SEMANTICS, NULL);
        BY_HANDLE_FILE_INFORMATION info;
        int ok = h != INVALID_HANDLE_VALUE && GetFileInformationByHandle(h, &info);
        if (!ok) set_errno_win();
        if (h != INVALID_HANDLE_VALUE) CloseHandle(h);
        if (!ok) {
            free(w);
            return PORT_NONE;
        }
        a = info.dwFileAttributes;
    }
    free(w);
    return a & FILE_ATTRIBUTE_DIRECTORY ? PORT_DIR : a & FILE_ATTRIBUTE_DEVICE ? PORT_OTHER : PORT_FILE;
}

int port_exe_path(char *out, size_t outlen)
{
    wchar_t w[32768];
    DWORD n = GetModuleFileNameW(NULL, w, sizeof w / sizeof w[0]);
    if (n == 0 || n >= sizeof w / sizeof w[0]) return -1;
    return narrow_to(w, out, outlen);
}

int port_list_dir(const char *path, void (*fn)(const char *name, void *ctx), void *ctx)
{
    wchar_t *w = widen_extra(path, 3);
    if (!w) return -1;
    wcscat(w, L"\\*");
    WIN32_FIND_DATAW fd;
    HANDLE h = FindFirstFileW(w, &fd);
    free(w);
    if (h == INVALID_HANDLE_VALUE) {
        set_errno_win();
        return -1;
    }
    char name[MAX_PATH * 4];
    do {
        if (wcscmp(fd.cFileName, L".") == 0 || wcscmp(fd.cFileName, L"..") == 0) continue;
        if (narrow_to(fd.cFileName, name, sizeof name) == 0) fn(name, ctx);
    } while (FindNextFileW(h, &fd));
    FindClose(h);
    return 0;
}

int port_make_temp_dir(const char *prefix, char *out, size_t outlen)
{
    wchar_t tmp[MAX_PATH + 1];
    DWORD n = GetTempPathW(sizeof tmp / sizeof tmp[0], tmp);
    if (n == 0 || n >= sizeof tmp / sizeof tmp[0]) {
        set_errno_win();
        return -1;
    }
    wchar_t *wp = widen_extra(prefix, 0);
    if (!wp) return -1;
    /* %TEMP% is the user's own; CreateDirectoryW fails on a name that exists, so a
     * predictable name can only cost another attempt */
    LARGE_INTEGER c;
    QueryPerformanceCounter(&c);
    unsigned long long seed = (unsigned long long)c.QuadPart ^ ((unsigned long long)GetCurrentProcessId() << 32);
    int rc = -1;
    for (int attempt = 0; attempt < 100 && rc != 0; attempt++) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        wchar_t path[MAX_PATH + 64];
        _snwprintf(path, sizeof path / sizeof path[0], L"%ls%ls%06lx", tmp, wp, (unsigned long)((seed >> 40) & 0xffffffu));
        path[sizeof path / sizeof path[0] - 1] = L'\0';
        if (CreateDirectoryW(path, NULL)) {
            wchar_t full[32768];
            DWORD m = GetFullPathNameW(path, sizeof full / sizeof full[0], full, NULL);
            rc = m > 0 && m < sizeof full / sizeof full[0] ? narrow_to(full, out, outlen) : -1;
            if (rc != 0) RemoveDirectoryW(path);
        } else if (GetLastError() != ERROR_ALREADY_EXISTS) {
            set_errno_win();
            break;
        }
    }
    free(wp);
    return rc;
}

/* Removes the wide path w and what is below it; links are removed themselves. */
static int remove_w(const wchar_t *w)
{
    DWORD a = GetFileAttributesW(w);
    if (a == INVALID_FILE_ATTRIBUTES) {
        set_errno_win();
        return -1;
    }
    if (a & FILE_ATTRIBUTE_READONLY) SetFileAttributesW(w, a & ~(DWORD)FILE_ATTRIBUTE_READONLY);
    int rc = 0;
    if ((a & FILE_ATTRIBUTE_DIRECTORY) && !(a & FILE_ATTRIBUTE_REPARSE_POINT)) {
        wchar_t *pattern = wjoin(w, L"*");
        if (!pattern) return -1;
        WIN32_FIND_DATAW fd;
        HANDLE h = FindFirstFileW(pattern, &fd);
        free(pattern);
        if (h != INVALID_HANDLE_VALUE) {
            do {
                if (wcscmp(fd.cFileName, L".") == 0 || wcscmp(fd.cFileName, L"..") == 0) continue;
                wchar_t *child = wjoin(w, fd.cFileName);
                if (!child || remove_w(child) != 0) rc = -1;
                free(child);
            } while (FindNextFileW(h, &fd));
            FindClose(h);
        }
    }
    BOOL ok = a & FILE_ATTRIBUTE_DIRECTORY ? RemoveDirectoryW(w) : DeleteFileW(w);
    if (!ok) {
        set_errno_win();
        rc = -1;
    }
    return rc;
}

int port_remove_tree(const char *path)
{
    wchar_t *w = widen_extra(path, 0);
    if (!w) return -1;
    for (wchar_t *p = w; *p; p++)
        if (*p == L'/') *p = L'\\';
    int rc = remove_w(w);
    free(w);
    return rc;
}

struct port_dir {
    wchar_t *path; /* absolute, '\' separators */
};

/* True if name is one plain Windows file name: no separators, no ':' (streams), no
 * device name (CON, NUL, COM1, ... with any extension), no trailing dot or space. */
static int plain_name(const char *name)
{
    static const char *const devices[] = {"CON", "PRN", "AUX", "NUL", "COM", "LPT", "CONIN$", "CONOUT$"};
    size_t n = strlen(name);
    if (n == 0 || name[n - 1] == '.' || name[n - 1] == ' ' || strpbrk(name, "<>:\"/\\|?*")) return 0;
    size_t stem = strcspn(name, ".");
    for (size_t i = 0; i < sizeof devices / sizeof devices[0]; i++) {
        size_t d = strlen(devices[i]);
        if (_strnicmp(name, devices[i], d) != 0) continue;
        if (stem == d) return 0;
        if ((strcmp(devices[i], "COM") == 0 || strcmp(devices[i], "LPT") == 0) && stem == d + 1 &&
            name[d] >= '0' && name[d] <= '9')
            return 0;
    }
    return 1;
}

/* The wide path of name inside d, after checking name; NULL (errno) on failure. */
static wchar_t *dir_entry(port_dir *d, const char *name)
{
    if (!plain_name(name)) {
        errno = EINVAL;
        return NULL;
    }
    wchar_t *wn = widen_extra(name, 0);
    if (!wn) return NULL;
    wchar_t *p = wjoin(d->path, wn);
    free(wn);
    return p;
}

/* A port_dir for the wide path p (taken over) if it is a real folder, not a link. */
static port_dir *dir_from(wchar_t *p)
{
    DWORD a = GetFileAttributesW(p);
    if (a == INVALID_FILE_ATTRIBUTES || !(a & FILE_ATTRIBUTE_DIRECTORY) || (a & FILE_ATTRIBUTE_REPARSE_POINT)) {
        if (a == INVALID_FILE_ATTRIBUTES) set_errno_win();
        else errno = a & FILE_ATTRIBUTE_DIRECTORY ? ELOOP : ENOTDIR;
        free(p);
        return NULL;
    }
    port_dir *d = malloc(sizeof *d);
    if (!d) {
        errno = ENOMEM;
        free(p);
        return NULL;
    }
    d->path = p;
    return d;
}

port_dir *port_dir_open(const char *path)
{
    wchar_t *w = widen_extra(path, 0);
    if (!w) return NULL;
    wchar_t full[32768];
    DWORD n = GetFullPathNameW(w, sizeof full / sizeof full[0], full, NULL);
    free(w);
    if (n == 0 || n >= sizeof full / sizeof full[0]) {
        set_errno_win();
        return NULL;
    }
    while (n > 3 && (full[n - 1] == L'\\' || full[n - 1] == L'/')) full[--n] = L'\0';
    wchar_t *p = malloc(((size_t)n + 1) * sizeof *p);
    if (!p) {
        errno = ENOMEM;
        return NULL;
    }
    memcpy(p, full, ((size_t)n + 1) * sizeof *p);
    return dir_from(p);
}

port_dir *port_dir_child(port_dir *d, const char *name)
{
    wchar_t *p = dir_entry(d, name);
    if (!p) return NULL;
    if (!CreateDirectoryW(p, NULL) && GetLastError() != ERROR_ALREADY_EXISTS) {
        set_errno_win();
        free(p);
        return NULL;
    }
    return dir_from(p);
}

FILE *port_dir_create(port_dir *d, const char *name)
{
    wchar_t *p = dir_entry(d, name);
    if (!p) return NULL;
    /* CREATE_NEW fails on any existing name, a link included */
    HANDLE h = CreateFileW(p, GENERIC_WRITE, 0, NULL, CREATE_NEW, FILE_ATTRIBUTE_NORMAL | FILE_FLAG_OPEN_REPARSE_POINT,
                           NULL);
    free(p);
    if (h == INVALID_HANDLE_VALUE) {
        set_errno_win();
        return NULL;
    }
    int fd = _open_osfhandle((intptr_t)h, _O_WRONLY | _O_BINARY);
    if (fd < 0) {
        CloseHandle(h);
        errno = EMFILE;
        return NULL;
    }
    FILE *f = _fdopen(fd, "wb");
    if (!f) _close(fd);
    return f;
}

void port_dir_close(port_dir *d)
{
    if (!d) return;
    free(d->path);
    free(d);
}

int port_binary_stream(FILE *f)
{
    fflush(f);
    return _setmode(_fileno(f), _O_BINARY) == -1 ? -1 : 0;
}

int port_on_path(const char *prog)
{
    wchar_t *w = widen_extra(prog, 0);
    if (!w) return 0;
    wchar_t found[MAX_PATH];
    DWORD n = SearchPathW(NULL, w, L".exe", sizeof found / sizeof found[0], found, NULL);
    free(w);
    return n > 0 && n < sizeof found / sizeof found[0];
}

/* Appends arg to the command line at *p (room is the caller's) quoted the way
 * CommandLineToArgvW and the C runtime split it again. */
static char *quote_arg(char *p, const char *arg)
{
    if (*arg && !strpbrk(arg, " \t\n\v\"")) {
        size_t n = strlen(arg);
        memcpy(p, arg, n);
        return p + n;
    }
    *p++ = '"';
    for (const char *s = arg;; s++) {
        size_t backslashes = 0;
        while (*s == '\\') {
            backslashes++;
            s++;
        }
        if (!*s) {
            for (size_t i = 0; i < 2 * backslashes; i++) *p++ = '\\';
            break;
        }
        size_t k = *s == '"' ? 2 * backslashes + 1 : backslashes;
        for (size_t i = 0; i < k; i++) *p++ = '\\';
        *p++ = *s;
    }
    *p++ = '"';
    return p;
}

int port_spawn_wait(const char *const *argv)
{
    size_t size = 1;
    for (size_t i = 0; argv[i]; i++) size += 2 * strlen(argv[i]) + 3;
    char *cmd = malloc(size);
    if (!cmd) return -1;
    char *p = cmd;
    for (size_t i = 0; argv[i]; i++) {
        if (i) *p++ = ' ';
        p = quote_arg(p, argv[i]);
    }
    *p = '\0';
    wchar_t *w = widen_extra(cmd, 0);
    free(cmd);
    if (!w) return -1;
    STARTUPINFOW si;
    PROCESS_INFORMATION pi;
    memset(&si, 0, sizeof si);
    si.cb = sizeof si;
    BOOL ok = CreateProcessW(NULL, w, NULL, NULL, TRUE, 0, NULL, NULL, &si, &pi);
    free(w);
    if (!ok) {
        set_errno_win();
        return -1;
    }
    DWORD code = 0;
    int rc = WaitForSingleObject(pi.hProcess, INFINITE) == WAIT_OBJECT_0 && GetExitCodeProcess(pi.hProcess, &code)
                 ? (int)(code & 0x7fffffff)
                 : -1;
    CloseHandle(pi.hThread);
    CloseHandle(pi.hProcess);
    return rc;
}

void port_catch_interrupts(void (*fn)(int))
{
    /* the C runtime resets a handler to SIG_DFL before it calls it */
    signal(SIGINT, fn);
    signal(SIGBREAK, fn);
    signal(SIGTERM, fn);
}

unsigned port_cpu_count(void)
{
    DWORD n = GetActiveProcessorCount(ALL_PROCESSOR_GROUPS);
    return n < 1 ? 1u : (unsigned)n;
}

double port_seconds(void)
{
    LARGE_INTEGER c, f;
    QueryPerformanceCounter(&c);
    QueryPerformanceFrequency(&f);
    return (double)c.QuadPart / (double)f.QuadPart;
}

_Static_assert(sizeof(port_mutex) == sizeof(SRWLOCK), "port_mutex must match SRWLOCK");

int port_mutex_init(port_mutex *m)
{
    InitializeSRWLock((PSRWLOCK)m);
    return 0;
}

void port_mutex_lock(port_mutex *m)
{
    AcquireSRWLockExclusive((PSRWLOCK)m);
}

void port_mutex_unlock(port_mutex *m)
{
    ReleaseSRWLockExclusive((PSRWLOCK)m);
}

void port_mutex_destroy(port_mutex *m)
{
    (void)m; /* an SRWLOCK holds no resources */
}

port_line_stream *port_line_open(void (*line)(void *ctx, const char *text, size_t n), void *ctx)
{
    wchar_t dir[MAX_PATH + 1], name[MAX_PATH + 1];
    DWORD n = GetTempPathW(sizeof dir / sizeof dir[0], dir);
    if (n == 0 || n >= sizeof dir / sizeof dir[0] || !GetTempFileNameW(dir, L"fmr", 0, name)) {
        set_errno_win();
        return NULL;
    }
    port_line_stream *s = calloc(1, sizeof *s);
    /* T: kept in memory where possible, D: deleted when closed */
    FILE *f = s ? _wfopen(name, L"w+bTD") : NULL;
    if (!f) {
        if (s) errno = EIO;
        else errno = ENOMEM;
        DeleteFileW(name);
        free(s);
        return NULL;
    }
    s->line = line;
    s->ctx = ctx;
    s->f = f;
    return s;
}

int port_line_close(port_line_stream *s)
{
    int rc = fflush(s->f) == 0 && fseek(s->f, 0, SEEK_SET) == 0 ? 0 : -1;
    char buf[4096];
    size_t n;
    while (rc == 0 && (n = fread(buf, 1, sizeof buf, s->f)) > 0) line_feed(s, buf, n);
    if (ferror(s->f)) rc = -1;
    if (fclose(s->f) != 0) rc = -1;
    line_finish(s);
    return rc;
}

#else /* POSIX */
#include <dirent.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

long port_getline(char **line, size_t *cap, FILE *f)
{
    ssize_t n = getline(line, cap, f);
    return n < 0 || n > LONG_MAX ? -1 : (long)n;
}

port_kind port_file_kind(const char *path, int nofollow)
{
    struct stat st;
    if ((nofollow ? lstat(path, &st) : stat(path, &st)) != 0) return PORT_NONE;
    return S_ISREG(st.st_mode) ? PORT_FILE : S_ISDIR(st.st_mode) ? PORT_DIR : PORT_OTHER;
}

int port_exe_path(char *out, size_t outlen)
{
    char buf[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0 || (size_t)n + 1 > outlen) return -1;
    memcpy(out, buf, (size_t)n);
    out[n] = '\0';
    return 0;
}

int port_list_dir(const char *path, void (*fn)(const char *name, void *ctx), void *ctx)
{
    DIR *d = opendir(path);
    if (!d) return -1;
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) fn(e->d_name, ctx);
    closedir(d);
    return 0;
}

int port_make_temp_dir(const char *prefix, char *out, size_t outlen)
{
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp) tmp = "/tmp";
    size_t n = strlen(tmp) + strlen(prefix) + sizeof "/XXXXXX";
    char *templ = malloc(n);
    if (!templ) return -1;
    snprintf(templ, n, "%s/%sXXXXXX", tmp, prefix);
    int rc = -1;
    if (mkdtemp(templ)) {
        rc = port_realpath(templ, out, outlen);
        if (rc != 0) rmdir(templ);
    }
    free(templ);
    return rc;
}

static int remove_cb(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path) == 0 ? 0 : -1;
}

int port_remove_tree(const char *path)
{
    return nftw(path, remove_cb, 32, FTW_DEPTH | FTW_PHYS);
}

struct port_dir {
    int fd;
};

/* A port_dir holding fd, or NULL (fd closed) on failure. */
static port_dir *dir_from(int fd)
{
    if (fd < 0) return NULL;
    port_dir *d = malloc(sizeof *d);
    if (!d) {
        close(fd);
        errno = ENOMEM;
        return NULL;
    }
    d->fd = fd;
    return d;
}

port_dir *port_dir_open(const char *path)
{
    return dir_from(open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC));
}

port_dir *port_dir_child(port_dir *d, const char *name)
{
    if (mkdirat(d->fd, name, 0700) != 0 && errno != EEXIST) return NULL;
    return dir_from(openat(d->fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

FILE *port_dir_create(port_dir *d, const char *name)
{
    int fd = openat(d->fd, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) return NULL;
    FILE *f = fdopen(fd, "wb");
    if (!f) {
        int saved = errno;
        close(fd);
        errno = saved;
    }
    return f;
}

void port_dir_close(port_dir *d)
{
    if (!d) return;
    close(d->fd);
    free(d);
}

int port_binary_stream(FILE *f)
{
    (void)f;
    return 0;
}

int port_on_path(const char *prog)
{
    const char *path = getenv("PATH");
    if (!path || !*path) return 0;
    char dir[PATH_MAX];
    for (const char *p = path; *p;) {
        const char *colon = strchr(p, ':');
        size_t n = colon ? (size_t)(colon - p) : strlen(p);
        if (n == 0) {
            snprintf(dir, sizeof dir, "./%s", prog);
        } else {
            snprintf(dir, sizeof dir, "%.*s/%s", (int)n, p, prog);
        }
        struct stat st;
        if (stat(dir, &st) == 0 && S_ISREG(st.st_mode) && access(dir, X_OK) == 0) return 1;
        if (!colon) break;
        p = colon + 1;
    }
    return 0;
}

int port_spawn_wait(const char *const *argv)
{
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        execvp(argv[0], (char *const *)argv);
        _exit(127);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void port_catch_interrupts(void (*fn)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = fn;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

unsigned port_cpu_count(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1u : n > (long)UINT_MAX ? UINT_MAX : (unsigned)n;
}

double port_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int port_mutex_init(port_mutex *m)
{
    int rc = pthread_mutex_init(m, NULL);
    if (rc != 0) errno = rc;
    return rc == 0 ? 0 : -1;
}

void port_mutex_lock(port_mutex *m)
{
    pthread_mutex_lock(m);
}

void port_mutex_unlock(port_mutex *m)
{
    pthread_mutex_unlock(m);
}

void port_mutex_destroy(port_mutex *m)
{
    pthread_mutex_destroy(m);
}

static ssize_t cookie_write(void *cookie, const char *data, size_t size)
{
    line_feed(cookie, data, size);
    return (ssize_t)size;
}

static int cookie_close(void *cookie)
{
    line_finish(cookie);
    return 0;
}

port_line_stream *port_line_open(void (*line)(void *ctx, const char *text, size_t n), void *ctx)
{
    port_line_stream *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->line = line;
    s->ctx = ctx;
    cookie_io_functions_t io = {NULL, cookie_write, NULL, cookie_close};
    s->f = fopencookie(s, "w", io);
    if (!s->f) {
        free(s);
        return NULL;
    }
    setvbuf(s->f, NULL, _IOLBF, 0);
    return s;
}

int port_line_close(port_line_stream *s)
{
    /* the cookie's close hands on the last line and frees s */
    return fclose(s->f) == 0 ? 0 : -1;
}
#endif
