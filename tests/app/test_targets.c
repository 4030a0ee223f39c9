/* EE targets from object poses: extrapolation to the SYNC instant, grasp offsets, stale and jump
 * checks; pose ages across the 2^32 us clock wrap (a pose never looks fresh again by getting older). */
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

/* a pose pushed as it is received: at its stamp */
static ks_track_result push(ks_frame_track *t, const ks_stamped_pose *p)
{
    return ks_track_push(t, p, p->stamp_us, LIM.timeout_us);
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
    assert_int_equal(push(&tr, &a), KS_TRACK_TAKEN);
    assert_int_equal(push(&tr, &b), KS_TRACK_TAKEN);
    assert_int_equal(push(&tr, &old), KS_TRACK_NOT_NEWER); /* older than the newest: ignored */
    assert_int_equal(push(&tr, &b), KS_TRACK_NOT_NEWER);   /* same stamp: ignored */
    assert_int_equal(tr.count, 2);
    assert_float_equal(tr.p[1].pose.p[0], 1.0f, 0.0f);
    assert_float_equal(tr.p[0].pose.p[0], 0.0f, 0.0f);
}

static void test_single_pose_at_rest(void **state)
{
    (void)state;
    ks_frame_track tr[KS_TARGETS_MAX_FRAMES] = {0};
    ks_stamped_pose p = pose(0.2f, -0.3f, 1.5707963f, 5000);
    push(&tr[2], &p);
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
    push(&tr[2], &a);
    push(&tr[2], &b);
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
    push(&tr[2], &a);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 200000, 10000, &t, &bad), KS_TARGETS_OK);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 200001, 10000, &t, &bad), KS_TARGETS_STALE);
    ks_stamped_pose jump = pose(0.05f, 0, 0, 1000 + 33333); /* 1.5 m/s > 1 m/s */
    push(&tr[2], &jump);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 40000, 10000, &t, &bad), KS_TARGETS_TOO_FAST);
    ks_stamped_pose spin = pose(0.05f, 0, 0.2f, 1000 + 66666); /* standing still, turning 6 rad/s > 3 rad/s */
    push(&tr[2], &spin);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, 1000 + 70000, 10000, &t, &bad), KS_TARGETS_TOO_FAST);
}

/* Stamps judged at reception: up to the timeout old or ahead is taken, beyond it refused (the
 * offset to now is then exact however the clock wrapped). */
static void test_bad_stamps_refused(void **state)
{
    (void)state;
    const uint32_t now = 0x00000100u; /* just after the wrap */
    ks_frame_track tr = {0};
    ks_stamped_pose old = pose(0, 0, 0, now - 200001u), ahead = pose(0, 0, 0, now + 200001u);
    ks_stamped_pose far = pose(0, 0, 0, now + 0x80000000u), ok = pose(0, 0, 0, now - 200000u);
    assert_int_equal(ks_track_push(&tr, &old, now, LIM.timeout_us), KS_TRACK_BAD_STAMP);
    assert_int_equal(ks_track_push(&tr, &ahead, now, LIM.timeout_us), KS_TRACK_BAD_STAMP);
    assert_int_equal(ks_track_push(&tr, &far, now, LIM.timeout_us), KS_TRACK_BAD_STAMP);
    assert_int_equal(tr.count, 0);
    assert_int_equal(ks_track_push(&tr, &ok, now, LIM.timeout_us), KS_TRACK_TAKEN);
    ahead.stamp_us = now + 200000u;
    assert_int_equal(ks_track_push(&tr, &ahead, now, LIM.timeout_us), KS_TRACK_TAKEN);
}

/* A pose stamped ahead of the SYNC instant (received between SYNC and plan) is fresh, not stale. */
static void test_stamp_after_sync_is_fresh(void **state)
{
    (void)state;
    ks_frame_track tr[KS_TARGETS_MAX_FRAMES] = {0};
    const uint32_t sync = 0xFFFFFF00u;
    ks_stamped_pose p = pose(0, 0, 0, sync + 3000u); /* past the wrap */
    assert_int_equal(ks_track_push(&tr[2], &p, sync + 4000u, LIM.timeout_us), KS_TRACK_TAKEN);
    ks_task task = one_ee();
    ks_target t;
    uint8_t bad;
    assert_int_equal(ks_targets_at(&task, tr, &LIM, sync, 10000, &t, &bad), KS_TARGETS_OK);
}

/* The fault: a camera unplugged for 36 min; (int32_t)(now - stamp) turned negative after
 * 2^31 us and the pose counted as fresh, extrapolated by -2147 s. Aged every period (10 ms here)
 * for 2^32 + 5 us, the track is stale from the timeout on and empty after KS_TRACK_FORGET_US;
 * never usable again. A pose after the gap starts a new track, at rest. */
static void test_old_pose_never_fresh_again(void **state)
{
    (void)state;
    ks_frame_track tr[KS_TARGETS_MAX_FRAMES] = {0};
    ks_task task = one_ee();
    ks_target t;
    uint8_t bad;
    const uint32_t t0 = 0xF0000000u;
    ks_stamped_pose a = pose(0, 0, 0, t0), b = pose(0.001f, 0, 0, t0 + 10000u);
    push(&tr[2], &a);
    push(&tr[2], &b);
    const uint64_t span = 0x100000005ull, step = 10000u;
    for (uint64_t e = 10000u; e <= span; e += step) {
        uint32_t now = (uint32_t)(t0 + 10000u + e);
        ks_track_age(&tr[2], now);
        ks_targets_status st = ks_targets_at(&task, tr, &LIM, now, 10000, &t, &bad);
        if (e <= LIM.timeout_us) assert_int_equal(st, KS_TARGETS_OK);
        else if (e <= KS_TRACK_FORGET_US) assert_int_equal(st, KS_TARGETS_STALE);
        else assert_int_equal(st, KS_TARGETS_NO_POSE);
    }
    uint32_t later = (uint32_t)(t0 + 10000u + span);
    ks_stamped_pose back = pose(0.5f, 0, 0, later); /* an old-style comparison: "before" the last stamp */
    assert_int_equal(ks_track_push(&tr[2], &back, later, LIM.timeout_us), KS_TRACK_TAKEN);
    assert_int_equal(tr[2].count, 1);
    assert_int_equal(ks_targets_at(&task, tr, &LIM, later + 20000u, 10000, &t, &bad), KS_TARGETS_OK);
    assert_float_equal(t.now.p[0], 0.6f, 1e-6f); /* at rest: no velocity from the pose 71 min ago */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_push_orders_by_stamp),
        cmocka_unit_test(test_single_pose_at_rest),
        cmocka_unit_test(test_extrapolates_constant_velocity),
        cmocka_unit_test(test_stale_missing_and_jump),
        cmocka_unit_test(test_bad_stamps_refused),
        cmocka_unit_test(test_stamp_after_sync_is_fresh),
        cmocka_unit_test(test_old_pose_never_fresh_again),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
