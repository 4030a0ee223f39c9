#include "ks_app.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ks_app_internal.h"
#include "ks_counts.h"

void ks_app_config_default(ks_app_config *c, const ks_model *model, uint32_t period_us)
{
    memset(c, 0, sizeof *c);
    c->model = model;
    ks_params_default(&c->params);
    c->params.mu = 0.02f;
    c->params.lambda = 1e-4f; /* damping (1 cm)^2: 0.01 damps the arms' position rows (singular values ~0.3 m) into mm lags */
    c->params.dt = (float)period_us * 1e-6f;
    c->period_us = period_us;
    c->tpdo_deadline_us = period_us * 6u / 10u;
    c->silent_periods = 3;
    c->targets.timeout_us = 200000u;
    c->stale_resume_periods = 3;
    c->targets.max_speed = 1.0f;
    c->targets.max_rate = 3.0f;
    c->co.period_us = period_us;
    c->co.heartbeat_ms = 100;
    c->co.heartbeat_timeout_ms = 350;
    c->co.sdo_timeout_us = 300000u; /* what other CANopen masters wait: a drive on a busy bus or host answers late */
    c->co.sdo_retries = 2;
    c->co.boot_wait_us = 500000u;
}

void ks_app_init(ks_app *a, const ks_app_config *c, const ks_can_tx *tx, uint32_t now_us)
{
    memset(a, 0, sizeof *a);
    a->cfg = *c;
    a->tx = *tx;
    a->state = KS_LINK_STATE_BOOT;
    ks_link_rx_init(&a->rx);
    ks_link_setup_init(&a->setup);
    if (c->targets.timeout_us == 0 || c->targets.timeout_us > KS_TARGETS_MAX_TIMEOUT_US ||
        ks_co_init(&a->co, tx, c->model->n_joints, &c->co) != 0 ||
        ks_planner_init(&a->pl, c->model, &c->params, a->theta) != KS_OK) {
        a->reason = KS_LINK_REASON_CONFIG_FAILED;
        a->state = KS_LINK_STATE_FAULT;
        return;
    }
    a->init_ok = true;
    ks_co_configure(&a->co, now_us);
    a->state = KS_LINK_STATE_CONFIGURE;
}

void ks_app_enter(ks_app *a, uint8_t state)
{
    if (state == KS_LINK_STATE_RUN) {
        ks_planner_reset(&a->pl, a->theta);
        a->reason = KS_LINK_REASON_NONE;
        a->fault_node = 0;
        a->emcy_code = 0;
    }
    if (state == KS_LINK_STATE_CONFIGURE) ks_co_configure(&a->co, a->sync_us);
    a->state = state;
}

/* Measured positions from this period's TPDOs; missing ones keep their last value and are counted. */
static void take_feedback(ks_app *a)
{
    const ks_model *m = a->cfg.model;
    for (int j = 0; j < m->n_joints; j++) {
        const ks_co_drive *d = &a->co.drive[j];
        if (!d->tpdo_fresh) {
            if (a->missing[j] < 255) a->missing[j]++;
            continue;
        }
        a->missing[j] = 0;
        a->theta[j] = ks_from_counts(d->position, m->joints[j].type == KS_JOINT_PRISMATIC);
    }
}

void ks_app_hold_here(ks_app *a)
{
    for (int j = 0; j < a->cfg.model->n_joints; j++) a->hold[j] = a->co.drive[j].position;
}

static int all_seen(const ks_app *a)
{
    for (int j = 0; j < a->cfg.model->n_joints; j++)
        if (!a->co.drive[j].tpdo_seen) return 0;
    return 1;
}

static int all_enabled(const ks_app *a)
{
    for (int j = 0; j < a->cfg.model->n_joints; j++)
        if (ks_co_drive_state(&a->co, j) != KS_402_OPERATION_ENABLED) return 0;
    return 1;
}

/* How far q lies outside the joint's limits (0 inside). */
static float outside(const ks_joint *jt, float q) { return q < jt->lower ? jt->lower - q : q > jt->upper ? q - jt->upper : 0.0f; }

/* The last line of defence before the bus: every command finite, in counts, and inside its joint's
 * limits or no further outside than the last command or the measured position, give or take a count
 * (the planner steps from either and moves a joint that is outside back in). The planner promises
 * all of it; a broken promise must not reach a drive. */
static bool commands_ok(const ks_app *a, const float *cmd, int32_t *counts)
{
    const ks_model *m = a->cfg.model;
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint *jt = &m->joints[j];
        int prismatic = jt->type == KS_JOINT_PRISMATIC;
        float out = outside(jt, cmd[j]);
        float was = fmaxf(outside(jt, ks_from_counts(a->hold[j], prismatic)), outside(jt, a->theta[j]));
        if (ks_to_counts(cmd[j], prismatic, &counts[j]) != 0 || (out > 0.0f && out > was + ks_from_counts(1, prismatic)))
            return false;
    }
    return true;
}

/* RUN: targets at the SYNC instant, one planner step, the command. */
static void run_step(ks_app *a)
{
    const ks_model *m = a->cfg.model;
    ks_target tg[KS_MAX_EES];
    uint8_t bad;
    ks_targets_status ts = ks_targets_at(&a->task, a->track, &a->cfg.targets, a->sync_us, a->cfg.period_us, tg, &bad);
    if (ts != KS_TARGETS_OK) {
        uint8_t why = ts == KS_TARGETS_TOO_FAST ? KS_LINK_REASON_TARGET_INVALID : KS_LINK_REASON_TARGET_STALE;
        ks_app_hold(a, why, 0, 0);
        return;
    }
    float cmd[KS_MAX_JOINTS];
    ks_status st = ks_planner_step(&a->pl, a->theta, tg, cmd);
    if (st != KS_OK) {
        a->n.planner_rejects++;
        ks_app_hold(a, st == KS_ERR_TARGET_NONFINITE ? KS_LINK_REASON_TARGET_INVALID : KS_LINK_REASON_PLANNER_ERROR,
                    0, 0);
        return;
    }
    int32_t counts[KS_MAX_JOINTS];
    if (!commands_ok(a, cmd, counts)) {
        a->n.commands_blocked++;
        ks_app_hold(a, KS_LINK_REASON_PLANNER_ERROR, 0, 0); /* every joint keeps its last command */
        return;
    }
    memcpy(a->hold, counts, sizeof(int32_t) * m->n_joints);
}

/* HOLD on stale poses: back to RUN once they have been usable for stale_resume_periods in a row and
 * nothing else holds the robot; this period is planned then. */
static void resume_when_fresh(ks_app *a, uint8_t cause)
{
    ks_target tg[KS_MAX_EES];
    uint8_t bad;
    if (cause != KS_LINK_REASON_NONE ||
        ks_targets_at(&a->task, a->track, &a->cfg.targets, a->sync_us, a->cfg.period_us, tg, &bad) != KS_TARGETS_OK) {
        a->fresh_periods = 0;
        return;
    }
    if (++a->fresh_periods < a->cfg.stale_resume_periods) return;
    a->fresh_periods = 0;
    ks_app_enter(a, KS_LINK_STATE_RUN);
    run_step(a);
}

/* The period's work, once feedback is in (or its deadline passed). */
static void plan(ks_app *a)
{
    a->planned = true;
    take_feedback(a);
    uint8_t node;
    uint16_t emcy;
    uint8_t cause = ks_app_cause(a, &node, &emcy);
    bool send = a->state >= KS_LINK_STATE_ENABLE && a->state <= KS_LINK_STATE_HOLD;
    switch (a->state) {
    case KS_LINK_STATE_ENABLE:
        if (!all_seen(a)) { /* no target before every drive said where it is */
            send = false;
            break;
        }
        ks_app_hold_here(a);
        if (cause == KS_LINK_REASON_NONE && all_enabled(a)) {
            ks_planner_reset(&a->pl, a->theta);
            ks_app_enter(a, KS_LINK_STATE_READY);
        }
        break;
    case KS_LINK_STATE_RUN:
        if (cause != KS_LINK_REASON_NONE) ks_app_hold(a, cause, node, emcy);
        else run_step(a);
        break;
    case KS_LINK_STATE_HOLD:
        if (a->reason == KS_LINK_REASON_TARGET_STALE && a->cfg.stale_resume_periods) resume_when_fresh(a, cause);
        break;
    default:
        break;
    }
    if (send) {
        ks_co_send_rpdo(&a->co, a->hold, true, a->fault_reset);
        a->fault_reset = false;
    }
    if (a->cfg.clock) {
        uint32_t t = ks_time_elapsed(a->sync_us, a->cfg.clock(a->cfg.clock_ctx));
        a->n.loop_time_us = (uint16_t)(t > 65535u ? 65535u : t);
        if (a->n.loop_time_us > a->n.loop_time_max_us) a->n.loop_time_max_us = a->n.loop_time_us;
    }
    ks_app_telemetry(a);
}

void ks_app_period(ks_app *a, uint32_t now_us, uint32_t missed)
{
    a->n.periods++;
    a->n.overruns += missed;
    if (a->synced && !a->planned) {
        a->n.late_plans++;
        plan(a); /* the deadline was never polled: plan with what arrived */
    }
    a->synced = false;
    a->sync_us = now_us;
    for (int k = 0; k < KS_TARGETS_MAX_FRAMES; k++) ks_track_age(&a->track[k], now_us);
    if (a->state == KS_LINK_STATE_CONFIGURE) {
        if (a->co.cfg == KS_CO_CFG_DONE) {
            ks_app_enter(a, KS_LINK_STATE_ENABLE);
        } else if (a->co.cfg == KS_CO_CFG_FAILED) {
            a->reason = KS_LINK_REASON_CONFIG_FAILED;
            a->fault_node = a->co.cfg_fail_node;
            ks_app_enter(a, KS_LINK_STATE_FAULT);
            ks_app_telemetry(a);
            return;
        }
    }
    if (a->state < KS_LINK_STATE_ENABLE || a->state == KS_LINK_STATE_FAULT) {
        ks_app_telemetry(a);
        return;
    }
    ks_co_sync(&a->co, now_us);
    a->synced = true;
    a->planned = false;
}

static void take_pose(ks_app *a, const ks_can_frame *f, uint32_t now_us)
{
    ks_link_pose_part part;
    if (ks_link_dec_pose_part(f, &part) != 0) return;
    const ks_link_pose *p = ks_link_rx_pose(&a->rx, part.frame_id, 0);
    if (!p || p->frame_id >= KS_TARGETS_MAX_FRAMES) return;
    ks_stamped_pose sp;
    memcpy(sp.pose.p, p->p, sizeof sp.pose.p);
    memcpy(sp.pose.rv, p->rv, sizeof sp.pose.rv);
    sp.stamp_us = p->stamp_us;
    if (ks_track_push(&a->track[p->frame_id], &sp, now_us, a->cfg.targets.timeout_us) == KS_TRACK_BAD_STAMP)
        a->n.poses_bad_stamp++;
}

void ks_app_on_frame(ks_app *a, const ks_can_frame *f, uint32_t now_us)
{
    int r = ks_co_on_frame(&a->co, f, now_us);
    if (r == 1) {
        if (a->synced && !a->planned && ks_co_all_fresh(&a->co)) plan(a);
        return;
    }
    if (r < 0) {
        a->n.rx_malformed++;
        return;
    }
    r = ks_link_rx_frame(&a->rx, f);
    if (r >= 0) {
        if (r == 1) take_pose(a, f, now_us);
        return;
    }
    r = ks_link_setup_frame(&a->setup, f);
    if (r >= 0) {
        ks_app_load_task(a);
        return;
    }
    if (f->id == KS_ID_LINK_COMMAND) {
        ks_app_command(a, f);
        return;
    }
    a->n.rx_unknown++;
}

void ks_app_poll(ks_app *a, uint32_t now_us)
{
    ks_co_poll(&a->co, now_us);
    if (a->synced && !a->planned && ks_time_elapsed(a->sync_us, now_us) >= a->cfg.tpdo_deadline_us) {
        a->n.late_plans++;
        plan(a);
    }
}

uint32_t ks_app_next_wakeup(const ks_app *a, uint32_t now_us)
{
    /* SDO exchanges (start-up configuration) time out and retry in milliseconds */
    uint32_t step = a->co.cfg == KS_CO_CFG_RUNNING ? 1000u : a->cfg.period_us;
    if (a->synced && !a->planned) {
        uint32_t since = ks_time_elapsed(a->sync_us, now_us);
        if (since >= a->cfg.tpdo_deadline_us) return 0;
        uint32_t left = a->cfg.tpdo_deadline_us - since;
        return left < step ? left : step;
    }
    return step;
}

void ks_app_shutdown(ks_app *a, uint32_t now_us)
{
    if (a->co.cfg == KS_CO_CFG_DONE) {
        ks_app_hold_here(a);
        ks_co_send_rpdo(&a->co, a->hold, false, false);
        ks_co_sync(&a->co, now_us); /* RPDO1 is synchronous: the drives apply it at this SYNC */
    }
    ks_co_nmt(&a->co, KS_NMT_PREOP, 0);
}

void ks_app_status_line(const ks_app *a, char *buf, unsigned n)
{
    snprintf(buf, n, "state %s reason %s node %u | periods %lu overruns %lu late %lu | loop %u us (max %u) | "
             "poses %lu dropped %lu bad stamp %lu | rx unknown %lu malformed %lu",
             ks_link_state_name(a->state), ks_link_reason_name(a->reason), a->fault_node, (unsigned long)a->n.periods,
             (unsigned long)a->n.overruns, (unsigned long)a->n.late_plans, a->n.loop_time_us, a->n.loop_time_max_us,
             (unsigned long)a->rx.complete, (unsigned long)ks_link_rx_dropped(&a->rx), (unsigned long)a->n.poses_bad_stamp,
             (unsigned long)a->n.rx_unknown,
             (unsigned long)a->n.rx_malformed);
}
