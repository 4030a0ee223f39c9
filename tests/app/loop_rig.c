#include "loop_rig.h"

#include <stdlib.h>
#include <string.h>

#include "ks_counts.h"

static int enqueue(loop_rig *r, const ks_can_frame *f, uint8_t from)
{
    unsigned next = (r->tail + 1) % RIG_QUEUE;
    if (next == r->head) return -1;
    r->q[r->tail].f = *f;
    r->q[r->tail].from = from;
    r->tail = next;
    return 0;
}

static int app_send(void *ctx, const ks_can_frame *f) { return enqueue(ctx, f, BUS_FROM_APP); }

/* drives send with their node as the source: the context is the drive, the rig is found from it */
static loop_rig *the_rig;
static int drive_send(void *ctx, const ks_can_frame *f) { return enqueue(the_rig, f, ((ks_drive *)ctx)->cfg.node); }

static uint32_t rig_clock(void *ctx) { return ((loop_rig *)ctx)->now_us; }

void rig_init(loop_rig *r, const ks_model *m, const float *q0, uint32_t period_us)
{
    memset(r, 0, sizeof *r);
    the_rig = r;
    r->m = m;
    r->log = calloc(RIG_LOG, sizeof *r->log);
    r->period_us = period_us;
    r->now_us = 1000;
    for (int j = 0; j < m->n_joints; j++) {
        ks_drive_config c;
        ks_drive_config_joint(&c, m, j, 0.02, (uint32_t)j + 1u);
        if (ks_to_counts(q0[j], m->joints[j].type == KS_JOINT_PRISMATIC, &c.start_counts) != 0) abort();
        ks_can_tx tx = {drive_send, &r->drive[j]};
        ks_drive_init(&r->drive[j], &c, tx, r->now_us);
    }
    ks_app_config cfg;
    ks_app_config_default(&cfg, m, period_us);
    cfg.clock = rig_clock;
    cfg.clock_ctx = r;
    ks_can_tx tx = {app_send, r};
    ks_app_init(&r->app, &cfg, &tx, r->now_us);
    r->next_period_us = r->now_us + period_us;
    r->pose.rv[0] = r->pose.rv[1] = r->pose.rv[2] = 0.0f;
}

static void host_take(loop_rig *r, const ks_can_frame *f)
{
    ks_link_ee e;
    if (ks_link_dec_status(f, &r->status) == 0) r->n_status++;
    else if (ks_link_dec_ee(f, &e) == 0 && e.ee < KS_MAX_EES) r->ee[e.ee] = e;
    else if (ks_link_dec_fault(f, &r->last_fault) == 0) r->n_fault_frames++;
}

/* Delivers every queued frame to everyone but its sender (CAN is a broadcast bus). */
static void deliver(loop_rig *r)
{
    while (r->head != r->tail) {
        bus_frame rf = r->q[r->head];
        r->head = (r->head + 1) % RIG_QUEUE;
        if (r->n_log < RIG_LOG) r->log[r->n_log++] = rf;
        if (rf.from != BUS_FROM_APP) ks_app_on_frame(&r->app, &rf.f, r->now_us);
        for (int j = 0; j < r->m->n_joints; j++)
            if (rf.from != r->drive[j].cfg.node) ks_drive_on_frame(&r->drive[j], &rf.f, r->now_us);
        if (rf.from != BUS_FROM_HOST) host_take(r, &rf.f);
    }
}

static void host_poses(loop_rig *r)
{
    if (!r->host_sends_poses || (int32_t)(r->now_us - r->next_pose_us) < 0) return;
    r->next_pose_us = r->now_us + 33333u;
    r->pose.seq = r->seq++;
    r->pose.stamp_us = r->now_us;
    ks_can_frame f[4];
    if (ks_link_enc_pose(f, &r->pose) == 0)
        for (int k = 0; k < 4; k++) enqueue(r, &f[k], BUS_FROM_HOST);
}

void rig_run(loop_rig *r, uint32_t us)
{
    uint32_t end = r->now_us + us;
    while ((int32_t)(end - r->now_us) > 0) {
        r->now_us += 100u;
        for (int j = 0; j < r->m->n_joints; j++) ks_drive_advance(&r->drive[j], r->now_us);
        if ((int32_t)(r->now_us - r->next_period_us) >= 0) {
            r->next_period_us += r->period_us;
            ks_app_period(&r->app, r->now_us, 0);
        }
        host_poses(r);
        deliver(r);
        ks_app_poll(&r->app, r->now_us);
        deliver(r);
    }
}

int rig_run_until_state(loop_rig *r, uint8_t state, uint32_t timeout_us)
{
    for (uint32_t t = 0; t < timeout_us; t += 1000u) {
        if (r->app.state == state) return 1;
        rig_run(r, 1000u);
    }
    return r->app.state == state;
}

void rig_send_task(loop_rig *r, const ks_pose *grasp)
{
    for (uint8_t i = 0; i < r->m->n_ees; i++) {
        const float v[6] = {grasp[i].p[0], grasp[i].p[1], grasp[i].p[2], grasp[i].rv[0], grasp[i].rv[1], grasp[i].rv[2]};
        for (uint8_t field = 0; field < KS_LINK_N_FIELDS; field++) {
            ks_link_task t = {i, 0, field, r->m->n_ees, v[field]};
            ks_can_frame f;
            if (ks_link_enc_task(&f, &t) == 0) enqueue(r, &f, BUS_FROM_HOST);
        }
    }
}

void rig_send_command(loop_rig *r, uint8_t command)
{
    ks_link_command c = {command, 0, 0, 0, 0.0f};
    ks_can_frame f;
    if (ks_link_enc_command(&f, &c) == 0) enqueue(r, &f, BUS_FROM_HOST);
}

void rig_send_raw(loop_rig *r, const ks_can_frame *f) { enqueue(r, f, BUS_FROM_HOST); }

void rig_free(loop_rig *r) { free(r->log); }
