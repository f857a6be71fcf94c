/* fmuzip: packs a directory tree into an .fmu or .ssp (zip), entries sorted and dated
 * 1980-01-01 so the archive depends only on the files. Written to OUT.tmp and renamed, so a
 * failed run leaves no half archive. Usage: fmuzip OUT DIR */
#include <stdio.h>

#include "zipwrite.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: fmuzip OUT.fmu DIR\n");
        return 2;
    }
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", argv[1]) >= (int)sizeof tmp) {
        fprintf(stderr, "fmuzip: %s: path too long\n", argv[1]);
        return 1;
    }
    zw *z = zw_open(tmp);
    if (!z) {
        fprintf(stderr, "fmuzip: cannot create %s\n", tmp);
        return 1;
    }
    int rc = zw_add_tree(z, argv[2]);
    if (zw_close(z) != 0)
        rc = -1;
    if (rc != 0 || rename(tmp, argv[1]) != 0) {
        fprintf(stderr, "fmuzip: failed to pack %s into %s\n", argv[2], argv[1]);
        remove(tmp);
        return 1;
    }
    return 0;
}
