#include "ks_planner.h"

#include <math.h>
#include <string.h>

#include "ks_limits.h"
#include "ks_math.h"

/* W d6 scaled by k in task rows (task_dim values); inv_len = 1 / L, computed once per period. */
static void weigh(const ks_model *m, float inv_len, const float *d6, float k, float *out)
{
    const uint8_t *rows = ks_task_rows(m);
    const float kp = k * inv_len;
    for (int r = 0; r < m->task_dim; r++) out[r] = (rows[r] < 3 ? kp : k) * d6[rows[r]];
}

/* d = a - b as position difference and rotation vector of Ra Rb^T (SI). */
static void frame_diff(const ks_frame *a, const ks_frame *b, float *d)
{
    float r[9];
    for (int i = 0; i < 3; i++) d[i] = a->p[i] - b->p[i];
    ks_rot_mul_bt(a->r, b->r, r);
    ks_rot_log(r, d + 3);
}

static void pose_to_frame(const ks_pose *p, ks_frame *f)
{
    for (int i = 0; i < 3; i++) f->p[i] = p->p[i];
    ks_rot_exp(p->rv, f->r);
}

static int same_pose(const ks_pose *a, const ks_pose *b) { return !memcmp(a, b, sizeof *a); }

/* The frame of target pose p, from the cache when p is one of its two poses (bit for bit); else
 * computed into the slot the other pose of this period (slot keep) does not hold. Returns the slot. */
static int target_frame(ks_target_frames *c, const ks_pose *p, int keep)
{
    for (int k = 0; k < 2; k++)
        if ((c->valid & (1u << k)) && same_pose(&c->pose[k], p)) return k;
    const int k = (keep == 0) ? 1 : 0;
    c->pose[k] = *p;
    pose_to_frame(p, &c->frame[k]);
    c->valid |= (uint8_t)(1u << k);
    return k;
}

static int check_model(const ks_model *m)
{
    if (m->n_joints < 1 || m->n_joints > KS_MAX_JOINTS || m->n_ees < 1 || m->n_ees > KS_MAX_EES) return 0;
    if (m->task_dim != 3 && m->task_dim != 6) return 0;
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint *jt = &m->joints[j];
        if (jt->parent >= j || jt->parent < -1 || jt->type > KS_JOINT_PRISMATIC) return 0;
        if (fabsf(ks_norm(jt->axis, 3) - 1.0f) > 1e-4f || !(jt->lower < jt->upper) || !(jt->max_velocity > 0.0f))
            return 0;
    }
    for (int i = 0; i < m->n_ees; i++)
        if (m->ees[i].parent >= m->n_joints || m->ees[i].parent < -1) return 0;
    return 1;
}

void ks_params_default(ks_params *params)
{
    params->method = KS_METHOD_SUBBASE;
    params->network = true;
    params->mu = 0.08f;
    params->lambda = 0.01f;
    params->dt = 0.05f;
    params->char_length = 1.0f;
    for (int s = 0; s < KS_MAX_SEGMENTS; s++) params->subbase_gain[s] = 1.0f / 6.0f;
    params->net.eta = 0.03f;
    params->net.c = 2.0f;
    params->net.sigma = 1e-5f;
    params->net.delta = 1e-5f;
    ks_sync_params_default(&params->sync);
}

ks_status ks_params_check(const ks_params *p)
{
    if (p->method != KS_METHOD_TRADITIONAL && p->method != KS_METHOD_SUBBASE && p->method != KS_METHOD_SYNC)
        return KS_ERR_PARAMS;
    if (!ks_sync_params_ok(&p->sync, KS_MAX_EES)) return KS_ERR_PARAMS;
    if (!(p->mu > 0.0f && p->mu < 1.0f) || !(p->lambda > 0.0f) || !isfinite(p->lambda)) return KS_ERR_PARAMS;
    if (!(p->dt > 0.0f) || !isfinite(p->dt) || !(p->char_length > 0.0f) || !isfinite(p->char_length))
        return KS_ERR_PARAMS;
    for (int s = 0; s < KS_MAX_SEGMENTS; s++)
        if (!(p->subbase_gain[s] >= 0.0f) || !isfinite(p->subbase_gain[s])) return KS_ERR_PARAMS;
    const ks_network_params *n = &p->net;
    if (!(n->eta >= 0.0f && n->eta < 1.0f) || !(n->c > 0.0f) || !isfinite(n->c) || !(n->sigma > 0.0f) ||
        !isfinite(n->sigma) || !(n->delta > 0.0f) || !isfinite(n->delta))
        return KS_ERR_PARAMS;
    return KS_OK;
}

ks_status ks_planner_init(ks_planner *pl, const ks_model *model, const ks_params *params, const float *theta)
{
    if (!check_model(model) || ks_segments_find(model, &pl->seg) != 0) return KS_ERR_MODEL;
    ks_status st = ks_params_check(params);
    if (st != KS_OK) return st;
    if (!ks_sync_params_ok(&params->sync, model->n_ees)) return KS_ERR_PARAMS; /* a group of a missing EE */
    if (!ks_all_finite(theta, model->n_joints)) return KS_ERR_FEEDBACK_NONFINITE;
    pl->model = model;
    pl->params = *params;
    memset(pl->jw, 0, sizeof pl->jw); /* the entries of joints not upstream of an EE stay 0 */
    pl->full_report = false;
    ks_lag_reset(&pl->sync.lag);
    ks_planner_reset(pl, theta);
    return KS_OK;
}

ks_status ks_planner_set_params(ks_planner *pl, const ks_params *params)
{
    ks_status st = ks_params_check(params);
    if (st == KS_OK && !ks_sync_params_ok(&params->sync, pl->model->n_ees)) st = KS_ERR_PARAMS;
    if (st != KS_OK) return st;
    pl->params = *params;
    ks_sync_restart(&pl->sync);
    return KS_OK;
}

void ks_planner_reset(ks_planner *pl, const float *theta)
{
    for (int j = 0; j < pl->model->n_joints; j++) {
        pl->theta_cmd[j] = theta[j];
        pl->theta_carry[j] = 0.0f;
    }
    pl->have_prev = false;
    for (int i = 0; i < KS_MAX_EES; i++) pl->target_cache[i].valid = 0;
    ks_sync_restart(&pl->sync);
    ks_lag_break(&pl->sync.lag);
}

/* No motion: repeat the previous command and forget the previous EE poses. */
static ks_status hold(ks_planner *pl, float *theta_cmd, ks_status why)
{
    for (int j = 0; j < pl->model->n_joints; j++) theta_cmd[j] = pl->theta_cmd[j];
    pl->have_prev = false;
    ks_sync_restart(&pl->sync);
    ks_lag_break(&pl->sync.lag);
    return why;
}

static int targets_finite(const ks_target *t, int n)
{
    for (int i = 0; i < n; i++)
        if (!ks_all_finite(t[i].now.p, 3) || !ks_all_finite(t[i].now.rv, 3) || !ks_all_finite(t[i].next.p, 3) ||
            !ks_all_finite(t[i].next.rv, 3))
            return 0;
    return 1;
}

/* Traditional method: one DLS over the stacked Jacobian of all EEs. */
static int step_traditional(ks_planner *pl, float vbar[][6], float *dtheta)
{
    const ks_model *m = pl->model;
    int b = m->task_dim;
    for (int i = 0; i < m->n_ees; i++)
        for (int r = 0; r < b; r++) {
            for (int j = 0; j < m->n_joints; j++) pl->dls.a[i * b + r][j] = pl->jw[i * b + r][j];
            pl->dls.b[i * b + r] = vbar[i][r];
        }
    return ks_dls_solve(&pl->dls, m->n_ees * b, m->n_joints, pl->params.lambda, dtheta);
}

/* Sub-base method: one DLS per segment of the block-diagonal Jacobian (eqs 8-15, 30). */
static int step_subbase(ks_planner *pl, float vhat[][6], float vbar[][6], float *dtheta)
{
    const ks_model *m = pl->model;
    int b = m->task_dim;
    for (int j = 0; j < m->n_joints; j++) dtheta[j] = 0.0f;
    for (int s = 0; s < pl->seg.count; s++) {
        const ks_segment *sg = &pl->seg.s[s];
        if (sg->n_ees == 0) continue; /* joints that move no EE stay put */
        float task_gain = pl->params.subbase_gain[s] / (float)sg->n_ees;
        for (int r = 0; r < b; r++) {
            for (int c = 0; c < sg->n_joints; c++) pl->dls.a[r][c] = 0.0f;
            pl->dls.b[r] = 0.0f;
            for (int i = 0; i < m->n_ees; i++) {
                if (!(sg->ee_mask & (1u << i))) continue;
                for (int c = 0; c < sg->n_joints; c++) pl->dls.a[r][c] += pl->jw[i * b + r][sg->joints[c]];
                pl->dls.b[r] += (sg->n_ees > 1) ? task_gain * vhat[i][r] : vbar[i][r];
            }
        }
        float x[KS_MAX_JOINTS];
        if (ks_dls_solve(&pl->dls, b, sg->n_joints, pl->params.lambda, x) != 0) return -1;
        for (int c = 0; c < sg->n_joints; c++) dtheta[sg->joints[c]] = x[c];
    }
    return 0;
}

/* The sync method's step (ks_sync.h): with its lag compensation, planned from where each joint will be
 * when this command starts acting (ks_lag_predict; when that is not the measured position, a period on:
 * the kinematics redone there and the errors taken to the targets' next poses) and asking each joint for
 * 1 / a of its share. dtheta is the step from the
 * last command. 0 or -1. */
static int step_sync(ks_planner *pl, const float *theta, const ks_frame *const *t_next, const float tp[][3],
                     float d_err[][6], float d_ff[][6], float inv_len, float *dtheta)
{
    const ks_model *m = pl->model;
    const ks_params *pr = &pl->params;
    const int n = m->n_joints, ne = m->n_ees;
    ks_lag *lag = &pl->sync.lag;
    ks_lag_observe(lag, n, theta);
    float base[KS_MAX_JOINTS], gain[KS_MAX_JOINTS];
    bool predicted = false;
    for (int j = 0; j < n; j++) {
        base[j] = pr->sync.lag_comp ? ks_lag_predict(lag, j, theta[j]) : theta[j];
        gain[j] = pr->sync.lag_comp ? ks_lag_fit_of(lag, j).gain : 1.0f;
        predicted = predicted || base[j] != theta[j];
    }
    ks_frame measured[KS_MAX_EES];
    if (predicted) {
        for (int i = 0; i < ne; i++) measured[i] = pl->kin.ee[i];
        ks_kin_fk(m, base, &pl->kin);
        /* the joints get there a period on, when the target is at its next pose and then moves by what
         * its last two periods' motions extrapolate to */
        for (int i = 0; i < ne; i++) {
            frame_diff(t_next[i], &pl->kin.ee[i], d_err[i]);
            for (int k = 0; k < 6; k++) {
                const float ff = d_ff[i][k];
                if (pl->sync.have_ff) d_ff[i][k] = 2.0f * ff - pl->sync.ff_prev[i][k];
                pl->sync.ff_prev[i][k] = ff;
            }
        }
    } else {
        for (int i = 0; i < ne; i++)
            for (int k = 0; k < 6; k++) pl->sync.ff_prev[i][k] = d_ff[i][k];
    }
    pl->sync.have_ff = true;
    ks_kin_task_jacobian(m, &pl->kin, inv_len, pl->jw);
    const ks_sync_in in = {m, tp, (const float(*)[6])d_err, (const float(*)[6])d_ff, (const float(*)[KS_MAX_JOINTS])pl->jw,
                           inv_len, pr->dt};
    const int rc = ks_sync_step(&pr->sync, &pl->sync, &in, &pl->dls, dtheta);
    if (predicted)
        for (int i = 0; i < ne; i++) pl->kin.ee[i] = measured[i]; /* the next period's velocities are measured */
    if (rc != 0) return -1;
    ks_sync_limit_accel(&pr->sync, &pl->sync, n, pr->dt, dtheta);
    for (int j = 0; j < n; j++) dtheta[j] = (base[j] - pl->theta_cmd[j]) + gain[j] * dtheta[j];
    pl->report.progress = pl->sync.progress;
    return 0;
}

ks_status ks_planner_step(ks_planner *pl, const float *theta, const ks_target *targets, float *theta_cmd)
{
    const ks_model *m = pl->model;
    const ks_params *pr = &pl->params;
    ks_report *rep = &pl->report;
    int n = m->n_joints, ne = m->n_ees, b = m->task_dim;
    if (!ks_all_finite(theta, n)) return hold(pl, theta_cmd, KS_ERR_FEEDBACK_NONFINITE);
    if (!targets_finite(targets, ne)) return hold(pl, theta_cmd, KS_ERR_TARGET_NONFINITE);

    ks_kin_fk(m, theta, &pl->kin);
    const float inv_len = 1.0f / pr->char_length;
    const bool sync = pr->method == KS_METHOD_SYNC;
    const bool network = pr->network && !sync;
    const bool velocities = pl->have_prev && (network || pl->full_report);
    /* per EE, SI: the error (target now - measured), the target's motion over the period, its position */
    float d_err[KS_MAX_EES][6], d_ff[KS_MAX_EES][6], tp[KS_MAX_EES][3];
    float e[KS_MAX_EES][6], w[KS_MAX_EES];
    const ks_frame *t_next_of[KS_MAX_EES];
    for (int i = 0; i < ne; i++) {
        const ks_frame *s = &pl->kin.ee[i];
        ks_target_frames *tc = &pl->target_cache[i];
        const int k_now = target_frame(tc, &targets[i].now, -1);
        const ks_frame *t_now = &tc->frame[k_now];
        const ks_frame *t_next = &tc->frame[target_frame(tc, &targets[i].next, k_now)];
        t_next_of[i] = t_next;
        float v[6], tdot[6];
        frame_diff(t_now, s, d_err[i]);
        weigh(m, inv_len, d_err[i], 1.0f, e[i]);
        rep->err_norm[i] = ks_norm(e[i], b);
        frame_diff(t_next, t_now, d_ff[i]);
        for (int k = 0; k < 3; k++) tp[i][k] = t_now->p[k];
        w[i] = 0.0f;
        for (int k = 0; k < 6; k++) rep->ee_vel[i][k] = 0.0f;
        if (velocities) {
            frame_diff(s, &pl->ee_prev[i], rep->ee_vel[i]);
            for (int k = 0; k < 6; k++) rep->ee_vel[i][k] /= pr->dt;
            weigh(m, inv_len, d_ff[i], 1.0f / pr->dt, tdot);
            weigh(m, inv_len, rep->ee_vel[i], 1.0f, v);
            for (int k = 0; k < b; k++) v[k] -= tdot[k];
            w[i] = ks_norm(v, b);
        }
        rep->vel_err[i] = w[i];
        rep->ee[i] = (ks_pose){{0.0f}, {0.0f}};
        if (pl->full_report) {
            for (int k = 0; k < 3; k++) rep->ee[i].p[k] = s->p[k];
            ks_rot_log(s->r, rep->ee[i].rv);
        }
    }

    if (network && pl->have_prev) {
        ks_network_gains(&pr->net, ne, w, rep->gain, rep->winner);
    } else {
        for (int i = 0; i < ne; i++) {
            rep->gain[i] = 1.0f;
            rep->winner[i] = false;
        }
    }
    float dtheta[KS_MAX_JOINTS];
    int rc;
    rep->progress = 0.0f;
    if (sync) {
        rc = step_sync(pl, theta, t_next_of, (const float(*)[3])tp, d_err, d_ff, inv_len, dtheta);
    } else {
        ks_kin_task_jacobian(m, &pl->kin, inv_len, pl->jw);
        float vhat[KS_MAX_EES][6], vbar[KS_MAX_EES][6];
        for (int i = 0; i < ne; i++) {
            float dt_task[6];
            weigh(m, inv_len, d_ff[i], 1.0f, dt_task);
            for (int k = 0; k < b; k++) {
                vhat[i][k] = pr->mu * rep->gain[i] * e[i][k]; /* eq 28 */
                vbar[i][k] = vhat[i][k] + dt_task[k];         /* eq 29 */
            }
        }
        rc = (pr->method == KS_METHOD_TRADITIONAL) ? step_traditional(pl, vbar, dtheta)
                                                   : step_subbase(pl, vhat, vbar, dtheta);
    }
    /* the paper's methods integrate their command (eq. 17); the sync method steps from the measured joints */
    if (rc != 0 || !ks_all_finite(dtheta, n)) return hold(pl, theta_cmd, KS_ERR_SOLVE);

    int clamped;
    rep->vel_scale = ks_limit_step(m, pr->dt, pl->theta_cmd, dtheta, pl->theta_carry, theta_cmd, &clamped);
    rep->clamped = (uint16_t)clamped;
    if (sync) ks_lag_sent(&pl->sync.lag, n, theta_cmd);
    for (int j = 0; j < n; j++) pl->theta_cmd[j] = theta_cmd[j];
    for (int i = 0; i < ne; i++) pl->ee_prev[i] = pl->kin.ee[i];
    pl->have_prev = true;
    return KS_OK;
}

const char *ks_status_str(ks_status s)
{
    switch (s) {
    case KS_OK: return "ok";
    case KS_ERR_PARAMS: return "invalid parameters";
    case KS_ERR_MODEL: return "invalid robot model";
    case KS_ERR_FEEDBACK_NONFINITE: return "non-finite joint feedback";
    case KS_ERR_TARGET_NONFINITE: return "non-finite target pose";
    case KS_ERR_SOLVE: return "step solve failed (non-finite step)";
    }
    return "unknown status";
}
