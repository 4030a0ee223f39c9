/* The soak's invariants, checked after every period from the frames the app sent and the host's own
 * record of time (64-bit, never wrapped): not from the app's clock arithmetic, which is under test. */
#ifndef SOAK_CHECK_H
#define SOAK_CHECK_H

#include <stdbool.h>
#include <stdint.h>

#include "soak_bus.h"

typedef struct {
    uint64_t last_pose_stamp; /* capture instant of the newest pose the host sent, 0: none yet */
    bool have_last;
    int32_t last_target[KS_MAX_JOINTS]; /* the previous RPDO1 target of each drive */
    bool seen_target[KS_MAX_JOINTS];
    bool last_in_run[KS_MAX_JOINTS];    /* ... and it was planned (sent in RUN) */
    uint64_t violations;
    uint64_t motion_periods;    /* periods in which some target moved in RUN */
    uint64_t max_motion_age_us; /* oldest newest-pose at a period with motion */
    double max_step_ratio;      /* largest target step / (speed limit x period) */
    char first[256];            /* the first violation, said */
} soak_check;

/* Checks the period just run (b->sent, b->app, b->now) against every invariant; false on a violation
 * (counted, the first ten said on stderr, the first kept in c->first). */
bool soak_check_period(soak_check *c, const soak_bus *b, uint32_t timeout_us);

#endif
