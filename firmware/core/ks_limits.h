/* Joint limits on a planned step (docs/planner.md, "One period" step 10). */
#ifndef KS_LIMITS_H
#define KS_LIMITS_H

#include "ks_model.h"

/* From the previous command prev and step dtheta, writes cmd: dtheta scaled uniformly so no joint
 * exceeds its speed over dt, then each joint held inside its position limits, never moving faster
 * than its speed even when prev lies outside them. carry[j] holds the part of earlier steps that
 * float rounding of prev + step lost (compensated summation); it is added to the step and updated.
 * Returns the scale; *clamped counts clamped joints. */
float ks_limit_step(const ks_model *m, float dt, const float *prev, const float *dtheta, float *carry, float *cmd,
                    int *clamped);

#endif
