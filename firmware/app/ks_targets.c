#include "ks_targets.h"

#include "ks_math.h"

ks_track_result ks_track_push(ks_frame_track *t, const ks_stamped_pose *pose, uint32_t now_us, uint32_t timeout_us)
{
    /* within the timeout of now, the stamp's offsets to now and to the newest pose (tracks are
     * forgotten before KS_TRACK_FORGET_US) are exact */
    int32_t age = ks_time_offset(now_us, pose->stamp_us);
    if (age > (int32_t)timeout_us || age < -(int32_t)timeout_us) return KS_TRACK_BAD_STAMP;
    if (t->count > 0 && ks_time_offset(pose->stamp_us, t->p[1].stamp_us) <= 0) return KS_TRACK_NOT_NEWER;
    t->p[0] = t->p[1];
    t->p[1] = *pose;
    if (t->count < 2) t->count++;
    ks_age_restart(&t->age, pose->stamp_us, 0);
    return KS_TRACK_TAKEN;
}

void ks_track_age(ks_frame_track *t, uint32_t now_us)
{
    if (t->count > 0 && ks_age_update(&t->age, now_us) > KS_TRACK_FORGET_US) t->count = 0;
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
    float span = (float)ks_time_offset(n->stamp_us, o->stamp_us) * 1e-6f;
    float ahead = (float)ks_time_offset(t, n->stamp_us) * 1e-6f;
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
        if (ks_age_at(&tr->age, t_us) > lim->timeout_us) return KS_TARGETS_STALE;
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
