#include "soak_check.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "ks_cia.h"
#include "ks_counts.h"

/* Counts a violation; the first ones are said on stderr, the first is kept. */
static bool fail(soak_check *c, const soak_bus *b, const char *fmt, ...)
{
    if (c->violations++ >= 10) return false;
    char what[200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    char line[sizeof c->first];
    snprintf(line, sizeof line, "day %.4f (t %.3f s), state %s reason %s: %s", (double)b->now / 86400e6,
             (double)b->now * 1e-6, ks_link_state_name(b->app.state), ks_link_reason_name(b->app.reason), what);
    fprintf(stderr, "soak: VIOLATION %s\n", line);
    if (c->violations == 1) memcpy(c->first, line, sizeof line);
    return false;
}

/* What the app may put on the bus in a state without drives under control: no SYNC, no RPDO1. */
static bool controls_drives(uint8_t state) { return state >= KS_LINK_STATE_ENABLE && state <= KS_LINK_STATE_HOLD; }

bool soak_check_period(soak_check *c, const soak_bus *b, uint32_t timeout_us)
{
    const ks_app *a = &b->app;
    const ks_model *m = b->m;
    bool ok = true;
    if ((a->state == KS_LINK_STATE_HOLD || a->state == KS_LINK_STATE_FAULT) && a->reason == KS_LINK_REASON_NONE)
        ok = fail(c, b, "held without a reason");
    bool moved = false;
    double dt = (double)b->period_us * 1e-6;
    for (unsigned k = 0; k < b->n_sent; k++) {
        const ks_can_frame *f = &b->sent[k];
        uint8_t state = b->sent_state[k];
        ks_link_status st;
        if (ks_link_dec_status(f, &st) == 0 && (st.state == KS_LINK_STATE_HOLD || st.state == KS_LINK_STATE_FAULT) &&
            st.reason == KS_LINK_REASON_NONE)
            ok = fail(c, b, "FW_STATUS says %s without a reason", ks_link_state_name(st.state));
        if (f->id == KS_ID_SYNC && !controls_drives(state)) ok = fail(c, b, "SYNC sent in %s", ks_link_state_name(state));
        ks_pdo p;
        uint8_t node;
        if (ks_dec_pdo(f, KS_ID_RPDO1, &node, &p) != 0 || node < 1 || node > m->n_joints) continue;
        if (!controls_drives(state)) ok = fail(c, b, "RPDO1 to node %u sent in %s", node, ks_link_state_name(state));
        int j = node - 1;
        const ks_joint *jt = &m->joints[j];
        int prismatic = jt->type == KS_JOINT_PRISMATIC;
        float q = ks_from_counts(p.position, prismatic), count = ks_from_counts(1, prismatic);
        if (q < jt->lower - count || q > jt->upper + count)
            ok = fail(c, b, "node %u commanded to %.6f, limits [%.6f, %.6f]", node, (double)q, (double)jt->lower,
                      (double)jt->upper);
        double limit = (double)jt->max_velocity * dt, where = ks_from_counts(ks_drive_position(&b->drive[j]), prismatic);
        bool changed = c->seen_target[j] && p.position != c->last_target[j];
        if (state == KS_LINK_STATE_RUN) {
            /* a planned step: from the last planned target, or from where the drive is when RUN begins */
            double from = c->seen_target[j] && c->last_in_run[j] ? (double)ks_from_counts(c->last_target[j], prismatic) : where;
            double ratio = fabs((double)q - from) / (limit + (double)count);
            if (ratio > c->max_step_ratio) c->max_step_ratio = ratio;
            if (ratio > 1.0) ok = fail(c, b, "node %u target stepped %.6f in a period (limit %.6f)", node, ratio * limit, limit);
            moved |= changed;
        } else if (changed && fabs((double)q - where) > limit) {
            /* outside RUN a target only changes to where the drive is (fault reset, ENABLE) */
            ok = fail(c, b, "node %u target changed in %s to %.6f from where the drive is", node, ks_link_state_name(state),
                      fabs((double)q - where));
        }
        c->last_in_run[j] = state == KS_LINK_STATE_RUN;
        c->last_target[j] = p.position;
        c->seen_target[j] = true;
    }
    if (moved) {
        c->motion_periods++;
        uint64_t sync = b->now - b->period_us;
        uint64_t age = c->have_last && sync > c->last_pose_stamp ? sync - c->last_pose_stamp : 0;
        if (!c->have_last || age > timeout_us)
            ok = fail(c, b, "targets moved with the newest pose %.3f s old (timeout %.3f s)", (double)age * 1e-6,
                      (double)timeout_us * 1e-6);
        if (age > c->max_motion_age_us) c->max_motion_age_us = age;
    }
    return ok;
}
