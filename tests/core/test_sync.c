/* The sync method (ks_sync.h) on both robots: EEs that arrive within one period of each other on random
 * reachable targets, an internal error within the bound while two EEs hold an object that moves
 * by a random rigid motion, commands that stay finite, within the joint limits and speeds when the
 * feedback is frozen, noisy or reversed (the lag compensation's bad days), and every new parameter's
 * range check. Joints follow the commands exactly unless said otherwise. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ks_kin.h"
#include "ks_math.h"
#include "ks_planner.h"
#include "ks_robots.h"

static ks_planner pl;
static ks_kin kin;

static uint32_t rng = 4242u;
static float uniform(float lo, float hi)
{
    rng = rng * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(rng >> 8) / 16777216.0f;
}

static ks_pose pose_of(const ks_frame *f)
{
    ks_pose p;
    for (int k = 0; k < 3; k++) p.p[k] = f->p[k];
    ks_rot_log(f->r, p.rv);
    return p;
}

/* random joints inside the limits, off them by margin */
static void random_joints(const ks_model *m, float margin, float *q)
{
    for (int j = 0; j < m->n_joints; j++) {
        const float lo = fmaxf(m->joints[j].lower + margin, -2.5f), hi = fminf(m->joints[j].upper - margin, 2.5f);
        q[j] = uniform(lo, hi);
    }
}

static void sync_params(const ks_model *m, ks_params *p)
{
    ks_params_default(p);
    p->method = KS_METHOD_SYNC;
    (void)m; /* the firmware's L = 1 m and lambda = 1e-4 (ks_app.c) */
    p->lambda = 1e-4f;
}

/* a reach: static targets where random joints put the EEs, the planner started up to +-off from them */
static void start_reach(const ks_model *m, float off, float *q, ks_target *t, ks_params *p)
{
    float goal[KS_MAX_JOINTS];
    random_joints(m, 0.5f, goal);
    ks_fk(m, goal, &kin);
    for (int i = 0; i < m->n_ees; i++) t[i].now = t[i].next = pose_of(&kin.ee[i]);
    for (int j = 0; j < m->n_joints; j++) q[j] = goal[j] + uniform(-off, off);
    sync_params(m, p);
    assert_int_equal(ks_planner_init(&pl, m, p, q), KS_OK);
}

static void test_arrival_within_one_period(void **state)
{
    (void)state;
    const char *robots[] = {"dual_arm_13", "three_arm_15"};
    int arrived = 0, tried = 0;
    for (int r = 0; r < 2; r++) {
        const ks_model *m = ks_robot_find(robots[r]);
        for (int trial = 0; trial < 60; trial++) {
            float q[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
            ks_target t[KS_MAX_EES];
            ks_params p;
            start_reach(m, 0.4f, q, t, &p);
            int last_bad[KS_MAX_EES];
            for (int i = 0; i < m->n_ees; i++) last_bad[i] = -1;
            const int periods = 300;
            for (int k = 0; k < periods; k++) {
                assert_int_equal(ks_planner_step(&pl, q, t, cmd), KS_OK);
                for (int i = 0; i < m->n_ees; i++)
                    if (pl.report.err_norm[i] >= 1e-3f) last_bad[i] = k;
                memcpy(q, cmd, sizeof q);
            }
            tried++;
            int lo = periods, hi = 0, done = 1;
            for (int i = 0; i < m->n_ees; i++) {
                done = done && last_bad[i] < periods - 1;
                lo = (last_bad[i] + 1 < lo) ? last_bad[i] + 1 : lo;
                hi = (last_bad[i] + 1 > hi) ? last_bad[i] + 1 : hi;
            }
            if (!done) continue; /* a joint limit or a local minimum of the linearization: not a synchrony question */
            arrived++;
            if (hi - lo > 1) fail_msg("%s trial %d: EEs arrived %d and %d periods in", robots[r], trial, lo, hi);
        }
    }
    if (!(arrived >= tried * 9 / 10)) fail_msg("only %d of %d reaches arrived", arrived, tried);
}

/* the pose of EE 1 seen from EE 0, against the same of their targets: position (m), rotation (rad) */
static void internal_error(const ks_frame *ee, const ks_frame *tg, float *pos, float *rot)
{
    float ra[9], rb[9], d[3], e[3], pa[3], pb[3], rv[3];
    ks_rot_mul_bt(ee[1].r, ee[0].r, ra); /* R1 R0^T, the relative rotation in the base frame */
    ks_rot_mul_bt(tg[1].r, tg[0].r, rb);
    float r[9];
    ks_rot_mul_bt(ra, rb, r);
    ks_rot_log(r, rv);
    *rot = ks_norm(rv, 3);
    for (int k = 0; k < 3; k++) {
        d[k] = ee[1].p[k] - ee[0].p[k];
        e[k] = tg[1].p[k] - tg[0].p[k];
    }
    float t0[9];
    for (int k = 0; k < 9; k++) t0[k] = ee[0].r[(k % 3) * 3 + k / 3]; /* R0^T */
    ks_rot_apply(t0, d, pa);
    for (int k = 0; k < 9; k++) t0[k] = tg[0].r[(k % 3) * 3 + k / 3];
    ks_rot_apply(t0, e, pb);
    for (int k = 0; k < 3; k++) pa[k] -= pb[k];
    *pos = ks_norm(pa, 3);
}

/* the object's pose at time t: a smooth rigid motion about a random axis and along a random direction */
static void object_at(const float *axis, const float *dir, float w, float v, float t, const ks_frame *o0, ks_frame *o)
{
    const float a = w * sinf(1.3f * t), s = v * (1.0f - cosf(0.9f * t));
    float rv[3], r[9];
    for (int k = 0; k < 3; k++) rv[k] = a * axis[k];
    ks_rot_exp(rv, r);
    ks_rot_mul(r, o0->r, o->r);
    for (int k = 0; k < 3; k++) o->p[k] = o0->p[k] + s * dir[k];
}

/* joints where no task direction needs more than 10 rad of joint motion per m (or rad) of EE motion:
 * away from singular poses, where holding an object is a question of the damping, not of this method */
static int well_conditioned(const ks_model *m, const float *q)
{
    static float jw[6 * KS_MAX_EES][KS_MAX_JOINTS];
    static ks_dls_work w;
    memset(jw, 0, sizeof jw);
    ks_fk(m, q, &kin);
    ks_task_jacobian(m, &kin, 1.0f, jw);
    const int rows = m->n_ees * m->task_dim;
    for (int d = 0; d < rows; d++) {
        float x[KS_MAX_JOINTS];
        for (int r = 0; r < rows; r++) {
            for (int j = 0; j < m->n_joints; j++) w.a[r][j] = jw[r][j];
            w.b[r] = (r == d) ? 1.0f : 0.0f;
        }
        assert_int_equal(ks_dls_solve(&w, rows, m->n_joints, 1e-8f, x), 0);
        for (int j = 0; j < m->n_joints; j++)
            if (fabsf(x[j]) > 10.0f) return 0;
    }
    return 1;
}

static void test_held_object_keeps_its_shape(void **state)
{
    (void)state;
    const ks_model *m = ks_robot_find("dual_arm_13");
    float worst_pos = 0.0f, worst_rot = 0.0f;
    for (int trial = 0; trial < 20; trial++) {
        float q[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
        do random_joints(m, 0.6f, q);
        while (!well_conditioned(m, q));
        ks_fk(m, q, &kin);
        /* the object between the EEs, its grasps where the EEs are */
        ks_frame o0, grasp[2];
        ks_frame_identity(&o0);
        for (int k = 0; k < 3; k++) o0.p[k] = 0.5f * (kin.ee[0].p[k] + kin.ee[1].p[k]);
        for (int i = 0; i < 2; i++) {
            grasp[i] = kin.ee[i]; /* o0 has no rotation: the offset is the EE frame moved by -o0.p */
            for (int k = 0; k < 3; k++) grasp[i].p[k] -= o0.p[k];
        }
        float axis[3], dir[3];
        for (int k = 0; k < 3; k++) {
            axis[k] = uniform(-1.0f, 1.0f);
            dir[k] = uniform(-1.0f, 1.0f);
        }
        const float na = ks_norm(axis, 3), nd = ks_norm(dir, 3);
        for (int k = 0; k < 3; k++) {
            axis[k] /= na;
            dir[k] /= nd;
        }
        ks_params p;
        sync_params(m, &p);
        p.sync.group[0] = p.sync.group[1] = 1;
        assert_int_equal(ks_planner_init(&pl, m, &p, q), KS_OK);
        const float dt = p.dt;
        for (int k = 0; k < 200; k++) {
            ks_frame o, on, tg[2], tn[2];
            object_at(axis, dir, 0.02f, 0.005f, (float)k * dt, &o0, &o);
            object_at(axis, dir, 0.02f, 0.005f, (float)(k + 1) * dt, &o0, &on);
            ks_target t[2];
            for (int i = 0; i < 2; i++) {
                ks_frame_mul(&o, &grasp[i], &tg[i]);
                ks_frame_mul(&on, &grasp[i], &tn[i]);
                t[i].now = pose_of(&tg[i]);
                t[i].next = pose_of(&tn[i]);
            }
            assert_int_equal(ks_planner_step(&pl, q, t, cmd), KS_OK);
            memcpy(q, cmd, sizeof q);
            if (k < 20) continue; /* the first periods take up the motion */
            ks_fk(m, q, &kin);
            float pos, rot;
            internal_error(kin.ee, tn, &pos, &rot);
            worst_pos = fmaxf(worst_pos, pos);
            worst_rot = fmaxf(worst_rot, rot);
        }
    }
    /* the goal for ideal joints: 0.005 mm, 0.01 mrad */
    if (!(worst_pos <= 5e-6f && worst_rot <= 1e-5f))
        fail_msg("internal error %g mm, %g mrad", (double)worst_pos * 1e3, (double)worst_rot * 1e3);
}

enum feedback { FROZEN, NOISY, REVERSED };

static void test_bad_feedback_stays_bounded(void **state)
{
    (void)state;
    const ks_model *m = ks_robot_find("dual_arm_13");
    for (int f = 0; f < 3; f++) {
        float q[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS], prev[KS_MAX_JOINTS];
        ks_target t[KS_MAX_EES];
        ks_params p;
        start_reach(m, 0.5f, q, t, &p);
        memcpy(prev, q, sizeof prev);
        float truth[KS_MAX_JOINTS];
        memcpy(truth, q, sizeof truth);
        for (int k = 0; k < 400; k++) {
            assert_int_equal(ks_planner_step(&pl, q, t, cmd), KS_OK);
            for (int j = 0; j < m->n_joints; j++) {
                const ks_joint *jt = &m->joints[j];
                assert_true(isfinite(cmd[j]) && cmd[j] >= jt->lower && cmd[j] <= jt->upper);
                assert_true(fabsf(cmd[j] - prev[j]) <= jt->max_velocity * p.dt * 1.0001f);
                const float g = ks_lag_fit_of(&pl.sync.lag, j).gain;
                assert_true(g >= 1.0f && g <= KS_LAG_GAIN_MAX);
                prev[j] = cmd[j];
                switch (f) {
                case FROZEN: break;                                                    /* q never moves */
                case NOISY: truth[j] += 0.5f * (cmd[j] - truth[j]); q[j] = truth[j] + uniform(-0.02f, 0.02f); break;
                case REVERSED: q[j] -= 0.3f * (cmd[j] - q[j]); q[j] = fmaxf(jt->lower, fminf(jt->upper, q[j])); break;
                }
            }
        }
    }
}

static void test_param_ranges(void **state)
{
    (void)state;
    const ks_model *m = ks_robot_find("dual_arm_13");
    ks_params p, good;
    sync_params(m, &good);
    float q[KS_MAX_JOINTS] = {0};
    assert_int_equal(ks_planner_init(&pl, m, &good, q), KS_OK);
    float *fields[] = {&p.sync.accel_limit, &p.sync.speed_limit, &p.sync.rel_weight, &p.sync.gain, &p.sync.replan,
                       &p.sync.integral, &p.sync.arrive, &p.sync.damping, &p.sync.lever};
    const float bad[] = {-1.0f, NAN, INFINITY, 0.0f, 0.5f, 1.5f};
    for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
        for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
            p = good;
            *fields[f] = bad[b];
            const float v = bad[b];
            const int ok = (f == 0 && v > 0.0f && isfinite(v)) || (f == 1 && v >= 0.0f && isfinite(v)) ||
                           (f == 2 && v >= 1.0f && isfinite(v)) || (f == 3 && v > 0.0f && v <= 1.0f) ||
                           (f == 4 && v > 0.0f && isfinite(v)) || (f == 5 && v >= 0.0f && v <= 1.0f) ||
                           (f >= 6 && v > 0.0f && isfinite(v));
            assert_int_equal(ks_params_check(&p), ok ? KS_OK : KS_ERR_PARAMS);
        }
    p = good;
    p.sync.profile = (ks_profile)2;
    assert_int_equal(ks_params_check(&p), KS_ERR_PARAMS);
    p = good;
    p.sync.group[1] = KS_SYNC_MAX_GROUP + 1;
    assert_int_equal(ks_params_check(&p), KS_ERR_PARAMS);
    p = good;
    p.sync.group[2] = 1; /* the dual arm has two EEs */
    assert_int_equal(ks_params_check(&p), KS_OK);
    assert_int_equal(ks_planner_set_params(&pl, &p), KS_ERR_PARAMS);
    assert_int_equal(pl.params.sync.group[2], 0); /* the old parameters stay */
    assert_int_equal(ks_planner_init(&pl, m, &p, q), KS_ERR_PARAMS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arrival_within_one_period),
        cmocka_unit_test(test_held_object_keeps_its_shape),
        cmocka_unit_test(test_bad_feedback_stays_bounded),
        cmocka_unit_test(test_param_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
