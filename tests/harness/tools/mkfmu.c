/* mkfmu OUT.fmu DIR: packs an FMU folder (modelDescription.xml, binaries/, resources/...)
 * into a zip, entries sorted and dated 1980-01-01 so the same folder gives the same file. */
#include <stdio.h>

#include "zipwrite.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: mkfmu OUT.fmu DIR\n");
        return 2;
    }
    zw *z = zw_open(argv[1]);
    if (!z) {
        fprintf(stderr, "mkfmu: cannot create %s\n", argv[1]);
        return 1;
    }
    int rc = zw_add_tree(z, argv[2]);
    if (zw_close(z) != 0) rc = -1;
    if (rc != 0) {
        fprintf(stderr, "mkfmu: failed to pack %s into %s\n", argv[2], argv[1]);
        remove(argv[1]);
        return 1;
    }
    return 0;
}
