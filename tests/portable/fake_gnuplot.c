/* A stand-in for gnuplot.exe in portable.wine_fmurun: writes the arguments it was started
 * with (as UTF-8, one a line) to the file named by $FAKE_GNUPLOT_LOG, so the test can check
 * what fmurun.exe --plot hands to gnuplot through CreateProcessW. Exit 0, or 1 if the log
 * cannot be written. */
#include <stdio.h>
#include <stdlib.h>

#include "port.h"

int main(int argc, char **argv)
{
    const char *log = getenv("FAKE_GNUPLOT_LOG");
    if (!log || port_utf8_args(&argc, &argv) != 0) return 1;
    FILE *f = port_fopen(log, "wb");
    if (!f) return 1;
    for (int i = 0; i < argc; i++) fprintf(f, "%s\n", argv[i]);
    return fclose(f) == 0 ? 0 : 1;
}
