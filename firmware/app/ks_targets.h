/* EE targets at the SYNC instant from the latest object poses (docs/firmware.md, "Targets"):
 * each EE follows one object frame through a grasp offset (paper eq. 1). */
#ifndef KS_TARGETS_H
#define KS_TARGETS_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_planner.h"
#include "ks_time.h"

#define KS_TARGETS_MAX_FRAMES 8
#define KS_TARGETS_MAX_TIMEOUT_US 60000000u /* a pose timeout longer than a minute is refused */
#define KS_TRACK_FORGET_US 0x40000000u      /* 17.9 min: an older pose pairs with nothing, its stamp
                                                is not compared (stamp offsets are exact to 35.8 min) */

/* One received object pose in firmware time. */
typedef struct {
    ks_pose pose;
    uint32_t stamp_us;
} ks_stamped_pose;

/* The latest two poses of an object frame: count 0, 1 or 2 of them are valid (newest in [1]); age:
 * the newest pose's, from its stamp on (a stamp in the future is age 0 until then). */
typedef struct {
    ks_stamped_pose p[2];
    uint8_t count;
    ks_age age;
} ks_frame_track;

typedef struct {
    uint8_t n_ees;
    uint8_t frame_id[KS_MAX_EES];  /* object frame that drives each EE */
    ks_frame grasp[KS_MAX_EES];    /* EE target in that object frame */
} ks_task;

typedef enum {
    KS_TARGETS_OK = 0,
    KS_TARGETS_NO_POSE,   /* an EE's frame has not been seen yet */
    KS_TARGETS_STALE,     /* its newest pose is older than the timeout */
    KS_TARGETS_TOO_FAST   /* two poses imply a speed above the limit: a jump, not a motion */
} ks_targets_status;

typedef struct {
    uint32_t timeout_us;  /* newest pose older than this at the SYNC instant: stale */
    float max_speed;      /* m/s of an object frame's origin */
    float max_rate;       /* rad/s of its rotation */
} ks_targets_limits;

typedef enum {
    KS_TRACK_TAKEN = 0,
    KS_TRACK_NOT_NEWER,   /* its stamp is not after the newest pose's: nothing changes */
    KS_TRACK_BAD_STAMP    /* older than timeout_us at now_us, or as far in the future: refused */
} ks_track_result;

/* Adds pose, received at now_us, to a track (drops the oldest). */
ks_track_result ks_track_push(ks_frame_track *t, const ks_stamped_pose *pose, uint32_t now_us, uint32_t timeout_us);

/* Brings the track's age to now_us; a track whose newest pose is older than KS_TRACK_FORGET_US is
 * emptied. Called at least every KS_TRACK_FORGET_US (every period in the app). */
void ks_track_age(ks_frame_track *t, uint32_t now_us);

/* Targets of every EE of task at time t_us and t_us + dt_us, extrapolated from each frame's two newest
 * poses (constant velocity; one pose: at rest); stale when the newest pose's age at t_us is above
 * lim->timeout_us (at most KS_TARGETS_MAX_TIMEOUT_US). On a non-OK status *bad_ee names the EE. */
ks_targets_status ks_targets_at(const ks_task *task, const ks_frame_track *tracks, const ks_targets_limits *lim,
                                uint32_t t_us, uint32_t dt_us, ks_target *out, uint8_t *bad_ee);

#endif
