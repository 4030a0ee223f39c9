/* EE targets from object poses: extrapolation to the SYNC instant, grasp offsets, stale and jump checks. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ks_math.h"
#include "ks_targets.h"

static const ks_targets_limits LIM = {.timeout_us = 200000, .max_speed = 1.0f, .max_rate = 3.0f};

static ks_stamped_pose pose(float x, float y, float yaw, uint32_t stamp)
{
    ks_stamped_pose p = {{{x, y, 0.3f}, {0.0f, 0.0f, yaw}}, stamp};
    return p;
}

/* task: EE0 on frame 2 with a grasp 0.1 m along the frame's x axis */
static ks_task one_ee(void)
{
    ks_task t;
    memset(&t, 0, sizeof t);
    t.n_ees = 1;
    t.frame_id[0] = 2;
    ks_frame_identity(&t.grasp[0]);
    t.grasp[0].p[0] = 0.1f;
    return t;
}

static void test_push_orders_by_stamp(void **state)
{
    (void)state;
    ks_frame_track tr = {0};
    ks_stamped_pose a = pose(0, 0, 0, 1000), b = pose(1, 0, 0, 2000), old = pose(5, 0, 0, 1500);
    assert_int_equal(ks_track_push(&tr, &a), 1);
    assert_int_equal(ks_track_push(&tr, &b), 1);
    assert_int_equal(ks_track_push(&tr, &old), 0); /* older than the newest: ignored */
    assert_int_equal(ks_track_push(&tr, &b), 0);   /* same stamp: ignored */
    assert_int_equal(tr.count, 2);
    assert_float_equal(tr.p[1].pose.p[0], 1.0f, 0.0f);
    assert_float_equal(tr.p[0].pose.p[0], 0.0f, 0.0f);
}

static void test_single_pose_at_rest(void **state)
{
    (void)state;
    ks_frame_track tr[KS_TARGETS_MAX_FRAMES] = {0};
    ks_stamped_pose p = pose(0.2f, -0.3f, 1.5707963f, 5000);
    ks_track_push(&tr[2], &p);
    ks_task task = one_ee();
    ks_target t;
    uint8_t bad;
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 9000, 10000, &t, &bad), KS_TARGETS_OK);
    /* frame turned 90 deg about z: the grasp's +x lands on +y */
    assert_float_equal(t.now.p[0], 0.2f, 1e-6f);
    assert_float_equal(t.now.p[1], -0.2f, 1e-6f);
    assert_float_equal(t.now.rv[2], 1.5707963f, 1e-6f);
    assert_memory_equal(&t.now, &t.next, sizeof t.now);
}

/* A frame moving at 0.5 m/s along x and turning at 1 rad/s about z: targets at 30 ms and 40 ms after
 * the newest pose match the closed form. Stamps straddle the uint32 wrap. */
static void test_extrapolates_constant_velocity(void **state)
{
    (void)state;
    ks_frame_track tr[KS_TARGETS_MAX_FRAMES] = {0};
    uint32_t t1 = 0xFFFFF000u, t2 = t1 + 33333u; /* wraps past 0 */
    ks_stamped_pose a = pose(0.0f, 0.0f, 0.0f, t1), b = pose(0.0166665f, 0.0f, 0.033333f, t2);
    ks_track_push(&tr[2], &a);
    ks_track_push(&tr[2], &b);
    ks_task task = one_ee();
    ks_target t;
    uint8_t bad;
    assert_int_equal(ks_targets_at(&task, tr, &LIM, t2 + 30000u, 10000u, &t, &bad), KS_TARGETS_OK);
    float ts[2] = {0.063333f, 0.073333f};
    const ks_pose *got[2] = {&t.now, &t.next};
    for (int k = 0; k < 2; k++) {
        float x = 0.5f * ts[k], yaw = 1.0f * ts[k];
        assert_float_equal(got[k]->p[0], x + 0.1f * cosf(yaw), 2e-5f);
        assert_float_equal(got[k]->p[1], 0.1f * sinf(yaw), 2e-5f);
        assert_float_equal(got[k]->rv[2], yaw, 2e-5f);
    }
}

static void test_stale_missing_and_jump(void **state)
{
    (void)state;
    ks_frame_track tr[KS_TARGETS_MAX_FRAMES] = {0};
    ks_task task = one_ee();
    ks_target t;
    uint8_t bad = 9;
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000, 10000, &t, &bad), KS_TARGETS_NO_POSE);
    assert_int_equal(bad, 0);
    ks_stamped_pose a = pose(0, 0, 0, 1000);
    ks_track_push(&tr[2], &a);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 200000, 10000, &t, &bad), KS_TARGETS_OK);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 200001, 10000, &t, &bad), KS_TARGETS_STALE);
    ks_stamped_pose jump = pose(0.05f, 0, 0, 1000 + 33333); /* 1.5 m/s > 1 m/s */
    ks_track_push(&tr[2], &jump);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 40000, 10000, &t, &bad), KS_TARGETS_TOO_FAST);
    ks_stamped_pose spin = pose(0.05f, 0, 0.2f, 1000 + 66666); /* standing still, turning 6 rad/s > 3 rad/s */
    ks_track_push(&tr[2], &spin);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 70000, 10000, &t, &bad), KS_TARGETS_TOO_FAST);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_push_orders_by_stamp),
        cmocka_unit_test(test_single_pose_at_rest),
        cmocka_unit_test(test_extrapolates_constant_velocity),
        cmocka_unit_test(test_stale_missing_and_jump),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
