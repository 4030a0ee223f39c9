#include "fz_check.h"

#include <stdio.h>
#include <stdlib.h>

void fz_fail(const char *what, const char *file, int line)
{
    fprintf(stderr, "%s:%d: invariant broken: %s\n", file, line, what);
    abort();
}
