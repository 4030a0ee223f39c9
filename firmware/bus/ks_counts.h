/* Joint positions on the bus: CiA 402 position values in encoder counts (INT32). */
#ifndef KS_COUNTS_H
#define KS_COUNTS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define KS_COUNTS_PER_REV 1048576.0f          /* 20-bit encoder: revolute joints */
#define KS_COUNTS_PER_RAD (KS_COUNTS_PER_REV / 6.28318531f)
#define KS_COUNTS_PER_M 1000000.0f            /* 1 um per count: prismatic joints */

/* Counts of a joint position (rad, or m when prismatic), rounded: 0, or -1 when q is not finite or
 * its counts do not fit an INT32 (*counts is left as it was: no value is ever made up). */
int ks_to_counts(float q, int prismatic, int32_t *counts);

/* Joint position (rad, or m when prismatic) of a count value. */
float ks_from_counts(int32_t counts, int prismatic);

#ifdef __cplusplus
}
#endif

#endif
