/* Host-link commands, the task setup, and what holds the robot. */
#include <string.h>

#include "ks_app_internal.h"
#include "ks_math.h"

uint8_t ks_app_cause(const ks_app *a, uint8_t *node, uint16_t *emcy_code)
{
    int j;
    *emcy_code = 0;
    ks_co_fault f = ks_co_first_fault(&a->co, &j);
    if (f != KS_CO_FAULT_NONE) {
        const ks_co_drive *d = &a->co.drive[j];
        *node = d->node;
        if (d->emcy_pending) *emcy_code = d->last_emcy.code; /* explains a drive fault too */
        switch (f) {
        case KS_CO_FAULT_HEARTBEAT_LOST: return KS_LINK_REASON_HEARTBEAT_LOST;
        case KS_CO_FAULT_EMCY: return KS_LINK_REASON_EMCY;
        default: return KS_LINK_REASON_DRIVE_FAULT; /* in fault, or rebooted / left Operational */
        }
    }
    for (j = 0; j < a->cfg.model->n_joints; j++)
        if (a->missing[j] >= a->cfg.silent_periods) {
            *node = a->co.drive[j].node;
            return KS_LINK_REASON_DRIVE_SILENT;
        }
    *node = 0;
    return KS_LINK_REASON_NONE;
}

void ks_app_hold(ks_app *a, uint8_t reason, uint8_t node, uint16_t emcy_code)
{
    a->reason = reason;
    a->fault_node = node;
    a->emcy_code = emcy_code;
    a->fresh_periods = 0;
    if (a->state == KS_LINK_STATE_RUN) a->state = KS_LINK_STATE_HOLD;
    ks_link_fault x = {reason, node, emcy_code, a->n.periods};
    ks_can_frame f;
    if (ks_link_enc_fault(&f, &x) == 0) a->tx.send(a->tx.ctx, &f);
}

void ks_app_load_task(ks_app *a)
{
    const ks_link_setup *s = &a->setup;
    if (a->state == KS_LINK_STATE_RUN) ks_app_hold(a, KS_LINK_REASON_TASK_MISSING, 0, 0); /* changed under way */
    a->task_ok = false;
    if (!s->ready || s->n_ees != a->cfg.model->n_ees) return;
    a->task.n_ees = s->n_ees;
    for (int i = 0; i < s->n_ees; i++) {
        const ks_link_setup_ee *e = &s->ee[i];
        if (e->frame_id >= KS_TARGETS_MAX_FRAMES) return;
        a->task.frame_id[i] = e->frame_id;
        memcpy(a->task.grasp[i].p, e->grasp, 3 * sizeof(float));
        ks_rot_exp(e->grasp + 3, a->task.grasp[i].r);
    }
    a->task_ok = true;
}

/* START: from READY or HOLD when the task is set and nothing holds the robot. */
static int start(ks_app *a)
{
    if (a->state != KS_LINK_STATE_READY && a->state != KS_LINK_STATE_HOLD) return -1;
    if (!a->task_ok) {
        a->reason = KS_LINK_REASON_TASK_MISSING;
        return -1;
    }
    uint8_t node;
    uint16_t emcy;
    uint8_t cause = ks_app_cause(a, &node, &emcy);
    if (cause != KS_LINK_REASON_NONE) {
        a->reason = cause;
        a->fault_node = node;
        return -1;
    }
    ks_app_enter(a, KS_LINK_STATE_RUN);
    return 0;
}

/* A drive lost its configuration or supervision: rebooted, left Operational, or its heartbeat stopped
 * (a rebooted drive's heartbeat time is back at 0). */
static bool needs_configure(const ks_app *a)
{
    for (int j = 0; j < a->co.n_drives; j++) {
        ks_co_fault f = ks_co_drive_fault(&a->co.drive[j]);
        if (f == KS_CO_FAULT_HEARTBEAT_LOST || f == KS_CO_FAULT_NOT_OPERATIONAL) return true;
    }
    return false;
}

/* FAULT_RESET (not in RUN, where nothing is held): clears EMCYs and silence counts, resets drive faults,
 * holds where the drives are (a re-enabled drive must not jump to an old target); drives that lost their
 * configuration or supervision, or a failed configuration, are configured again (CONFIGURE -> ENABLE ->
 * READY). */
static int fault_reset(ks_app *a)
{
    if (!a->init_ok || a->state == KS_LINK_STATE_RUN) return -1; /* start-up refused: nothing to redo */
    ks_co_clear_emcy(&a->co);
    memset(a->missing, 0, sizeof a->missing);
    a->fault_reset = true;
    if (a->state >= KS_LINK_STATE_ENABLE) ks_app_hold_here(a);
    if (a->state == KS_LINK_STATE_FAULT || needs_configure(a)) ks_app_enter(a, KS_LINK_STATE_CONFIGURE);
    return 0;
}

static int set_param(ks_app *a, const ks_link_command *c)
{
    ks_params p = a->pl.params;
    switch (c->param) {
    case KS_LINK_PARAM_MU: p.mu = c->value; break;
    case KS_LINK_PARAM_LAMBDA: p.lambda = c->value; break;
    case KS_LINK_PARAM_NETWORK_ETA: p.net.eta = c->value; break;
    case KS_LINK_PARAM_SUBBASE_GAIN:
        for (int s = 0; s < KS_MAX_SEGMENTS; s++) p.subbase_gain[s] = c->value;
        break;
    default: return -1;
    }
    return ks_planner_set_params(&a->pl, &p) == KS_OK ? 0 : -1;
}

void ks_app_command(ks_app *a, const ks_can_frame *f)
{
    ks_link_command c;
    a->n.commands++;
    int rc = -1;
    if (ks_link_dec_command(f, &c) == 0 && ks_link_command_check(&c) == 0) {
        ks_params p = a->pl.params;
        switch (c.command) {
        case KS_LINK_CMD_START: rc = start(a); break;
        case KS_LINK_CMD_STOP:
            rc = (a->state == KS_LINK_STATE_RUN || a->state == KS_LINK_STATE_HOLD) ? 0 : -1;
            if (rc == 0) ks_app_enter(a, KS_LINK_STATE_READY);
            break;
        case KS_LINK_CMD_HOLD:
            rc = a->state == KS_LINK_STATE_RUN ? 0 : -1;
            if (rc == 0) ks_app_hold(a, KS_LINK_REASON_COMMAND, 0, 0);
            break;
        case KS_LINK_CMD_FAULT_RESET: rc = fault_reset(a); break;
        case KS_LINK_CMD_SET_MODE:
            p.method = c.method ? KS_METHOD_SUBBASE : KS_METHOD_TRADITIONAL;
            p.network = c.network != 0;
            rc = ks_planner_set_params(&a->pl, &p) == KS_OK ? 0 : -1;
            break;
        case KS_LINK_CMD_SET_PARAM: rc = set_param(a, &c); break;
        case KS_LINK_CMD_WATCHDOG_TEST: /* never while the robot moves under control */
            rc = (a->cfg.watchdog_test && a->state != KS_LINK_STATE_RUN && a->state != KS_LINK_STATE_HOLD) ? 0 : -1;
            if (rc == 0) a->cfg.watchdog_test();
            break;
        default: break;
        }
    }
    if (rc != 0) a->n.commands_refused++;
}
