/* The rig (loop_rig.h) brought to RUN on the carry reach: dual_arm_13 with its drives 0.1 rad from the
 * grasp configuration rig_carry_goal, the task (EE i at its pose there, frame 0 resting at the origin)
 * uploaded, the host streaming poses, START. For test_loop.c, the app fuzz harness and the seed log of
 * tests/fuzz. */
#ifndef RIG_CARRY_H
#define RIG_CARRY_H

#include "loop_rig.h"

/* The grasp configuration of dual_arm_13 (rad). */
extern const float rig_carry_goal[13];

/* 1 when the app reached RUN; each_ms (or NULL) is called after every 1 ms of rig time. */
int rig_start_carry(loop_rig *r, void (*each_ms)(const loop_rig *));

#endif
