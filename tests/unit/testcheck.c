/* The failure counter behind CHECK (see testcheck.h). */
#include "testcheck.h"

int tu_failures = 0;

int tu_finish(const char *name)
{
    if (tu_failures) {
        printf("%s: %d check(s) failed\n", name, tu_failures);
        return 1;
    }
    printf("%s: all checks passed\n", name);
    return 0;
}
