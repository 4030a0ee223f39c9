/* Sub-base segments: the kinematic tree split at its branch points (docs/planner.md). */
#ifndef KS_SEGMENTS_H
#define KS_SEGMENTS_H

#include <stdint.h>
#include "ks_model.h"

typedef struct {
    uint8_t n_joints;
    uint8_t joints[KS_MAX_JOINTS];  /* joint indices, root side first */
    uint8_t ee_mask;                /* bit i: EE i is downstream of this segment */
    uint8_t n_ees;                  /* number of downstream EEs (0: carries no EE) */
} ks_segment;

typedef struct {
    uint8_t count;
    ks_segment s[KS_MAX_SEGMENTS];  /* ordered by their first joint index */
} ks_segments;

/* Bit mask of the EEs downstream of each joint. */
void ks_downstream_ees(const ks_model *m, uint8_t *mask);

/* Groups the joints into segments of equal downstream-EE sets; returns 0, or -1 if too many. */
int ks_segments_find(const ks_model *m, ks_segments *out);

#endif
