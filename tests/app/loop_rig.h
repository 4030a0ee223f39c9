/* An in-memory CAN bus with simulated time, joining the firmware app loop, one simulated CiA 402
 * drive per joint (tools/jointsim/drive.c) and a test host that speaks the host link. */
#ifndef LOOP_RIG_H
#define LOOP_RIG_H

#include <stdbool.h>
#include <stdint.h>

#include "bus_frame.h"
#include "drive.h"
#include "ks_app.h"

#define RIG_QUEUE 4096
#define RIG_LOG 200000

typedef struct {
    const ks_model *m;
    ks_app app;
    ks_drive drive[KS_BUS_MAX_NODE];
    bus_frame q[RIG_QUEUE];
    unsigned head, tail;
    bus_frame *log;        /* every frame delivered, in order (heap: test code) */
    unsigned n_log;
    uint32_t now_us, next_period_us, period_us;
    /* the test host */
    ks_link_ee ee[KS_MAX_EES];
    ks_link_status status;
    unsigned n_status, n_fault_frames;
    ks_link_fault last_fault;
    bool host_sends_poses;
    uint32_t next_pose_us;
    uint8_t seq;
    ks_link_pose pose;     /* the object frame the host streams (frame 0) */
} loop_rig;

/* Robot m, drives powered on at q0 (rad), app at period_us with its defaults. */
void rig_init(loop_rig *r, const ks_model *m, const float *q0, uint32_t period_us);

/* Runs simulated time forward by us, in 100 us steps. */
void rig_run(loop_rig *r, uint32_t us);

/* Runs until the app reaches state (or timeout_us passes); returns 1 if reached. */
int rig_run_until_state(loop_rig *r, uint8_t state, uint32_t timeout_us);

/* Host side: task setup making EE i follow frame 0 with grasp[i] (frame 0 at the origin). */
void rig_send_task(loop_rig *r, const ks_pose *grasp);

/* Host side: a LINK_COMMAND. */
void rig_send_command(loop_rig *r, uint8_t command);

/* Host side: a raw frame onto the bus. */
void rig_send_raw(loop_rig *r, const ks_can_frame *f);

/* Frees the log. */
void rig_free(loop_rig *r);

#endif
