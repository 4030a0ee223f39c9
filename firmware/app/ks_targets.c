#include "ks_targets.h"

#include "ks_math.h"

int ks_track_push(ks_frame_track *t, const ks_stamped_pose *pose)
{
    if (t->count > 0 && (int32_t)(pose->stamp_us - t->p[1].stamp_us) <= 0) return 0;
    t->p[0] = t->p[1];
    t->p[1] = *pose;
    if (t->count < 2) t->count++;
    return 1;
}

static void to_frame(const ks_pose *p, ks_frame *f)
{
    for (int i = 0; i < 3; i++) f->p[i] = p->p[i];
    ks_rot_exp(p->rv, f->r);
}

/* Frame pose at time t from the track: newest pose moved on by its velocity over (t - newest). */
static ks_targets_status frame_at(const ks_frame_track *tr, const ks_targets_limits *lim, uint32_t t, ks_frame *out)
{
    const ks_stamped_pose *n = &tr->p[1];
    ks_frame newest;
    to_frame(&n->pose, &newest);
    if (tr->count < 2) {
        *out = newest;
        return KS_TARGETS_OK;
    }
    const ks_stamped_pose *o = &tr->p[0];
    float span = (float)(int32_t)(n->stamp_us - o->stamp_us) * 1e-6f;
    float ahead = (float)(int32_t)(t - n->stamp_us) * 1e-6f;
    ks_frame older;
    to_frame(&o->pose, &older);
    float dp[3], rr[9], drv[3];
    for (int i = 0; i < 3; i++) dp[i] = newest.p[i] - older.p[i];
    ks_rot_mul_bt(newest.r, older.r, rr);
    ks_rot_log(rr, drv);
    if (ks_norm(dp, 3) > lim->max_speed * span || ks_norm(drv, 3) > lim->max_rate * span) return KS_TARGETS_TOO_FAST;
    float k = ahead / span, step[3], r[9];
    for (int i = 0; i < 3; i++) {
        out->p[i] = newest.p[i] + k * dp[i];
        step[i] = k * drv[i];
    }
    ks_rot_exp(step, r);
    ks_rot_mul(r, newest.r, out->r);
    return KS_TARGETS_OK;
}

static void frame_to_pose(const ks_frame *f, ks_pose *p)
{
    for (int i = 0; i < 3; i++) p->p[i] = f->p[i];
    ks_rot_log(f->r, p->rv);
}

ks_targets_status ks_targets_at(const ks_task *task, const ks_frame_track *tracks, const ks_targets_limits *lim,
                                uint32_t t_us, uint32_t dt_us, ks_target *out, uint8_t *bad_ee)
{
    for (uint8_t i = 0; i < task->n_ees; i++) {
        const ks_frame_track *tr = &tracks[task->frame_id[i]];
        *bad_ee = i;
        if (tr->count == 0) return KS_TARGETS_NO_POSE;
        if ((int32_t)(t_us - tr->p[1].stamp_us) > (int32_t)lim->timeout_us) return KS_TARGETS_STALE;
        ks_frame now, next, ee;
        ks_targets_status st = frame_at(tr, lim, t_us, &now);
        if (st == KS_TARGETS_OK) st = frame_at(tr, lim, t_us + dt_us, &next);
        if (st != KS_TARGETS_OK) return st;
        ks_frame_mul(&now, &task->grasp[i], &ee);
        frame_to_pose(&ee, &out[i].now);
        ks_frame_mul(&next, &task->grasp[i], &ee);
        frame_to_pose(&ee, &out[i].next);
    }
    return KS_TARGETS_OK;
}
