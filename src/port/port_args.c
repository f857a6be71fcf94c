/* port_utf8_args (see port.h): kept apart from port.c, so that only programs, never the FMU
 * DLLs, link the Windows shell's CommandLineToArgvW. */
#include "port.h"

#ifdef _WIN32
#include <stdlib.h>
#include <windows.h>
#include <shellapi.h>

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
int port_utf8_args(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return 0; /* POSIX hands main() the bytes as given: UTF-8 here */
}
#endif
