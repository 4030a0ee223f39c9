#include "lock_memory.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

int ks_lock_memory(const char *prog)
{
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return 0;
    fprintf(stderr, "%s: warning: cannot lock the memory in RAM (%s): page faults may delay the loop; run as root"
            " or raise the locked-memory limit (ulimit -l unlimited)\n", prog, strerror(errno));
    return -1;
}
