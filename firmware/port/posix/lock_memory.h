/* Real-time hygiene for the rig's Linux programs (firmware loop, drives, gateway, task generator). */
#ifndef KS_LOCK_MEMORY_H
#define KS_LOCK_MEMORY_H

#ifdef __cplusplus
extern "C" {
#endif

/* Locks every page of the process in RAM, now and later (mlockall), so no page fault (a code page
 * read from disk or a network file system the first time a path runs) delays a control period.
 * Not fatal: on failure prog prints a warning with the fix and runs on. 0 if locked, else -1. */
int ks_lock_memory(const char *prog);

#ifdef __cplusplus
}
#endif

#endif
