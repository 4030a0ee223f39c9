/* Joint limits are never exceeded: 1e5 random limit steps and 1e5 random planner steps per robot. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_limits.h"
#include "ks_planner.h"
#include "ks_robots.h"

static float frand(float lo, float hi) { return lo + (hi - lo) * (float)rand() / (float)RAND_MAX; }

/* speed bound with one float rounding of slack on |q| <= 2 pi */
static void expect_within(const ks_model *m, float dt, const float *prev, const float *cmd, int prev_inside)
{
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint *jt = &m->joints[j];
        assert_true(fabsf(cmd[j] - prev[j]) <= jt->max_velocity * dt + 2e-6f);
        if (prev_inside) {
            assert_true(cmd[j] >= jt->lower);
            assert_true(cmd[j] <= jt->upper);
        }
    }
}

static void random_limit_steps(const char *robot)
{
    const ks_model *m = ks_robot_find(robot);
    assert_non_null(m);
    float prev[KS_MAX_JOINTS], d[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
    const float dt = 0.05f;
    for (int trial = 0; trial < 100000; trial++) {
        int inside = trial % 10 != 0; /* one in ten starts outside the position limits */
        for (int j = 0; j < m->n_joints; j++) {
            const ks_joint *jt = &m->joints[j];
            float span = jt->upper - jt->lower;
            prev[j] = inside ? frand(jt->lower, jt->upper) : frand(jt->lower - span, jt->upper + span);
            d[j] = frand(-1.0f, 1.0f) * ((trial % 3 == 0) ? 10.0f : 0.05f);
        }
        int clamped;
        float carry[KS_MAX_JOINTS] = {0};
        float s = ks_limit_step(m, dt, prev, d, carry, cmd, &clamped);
        assert_true(s > 0.0f && s <= 1.0f);
        expect_within(m, dt, prev, cmd, inside);
        if (clamped == 0) /* pure scaling keeps the direction of the step */
            for (int j = 0; j < m->n_joints; j++) assert_float_equal(cmd[j] - prev[j], s * d[j], 1e-5f);
    }
}

static void test_limit_steps_three_arm(void **state)
{
    (void)state;
    srand(11);
    random_limit_steps("three_arm_15");
}

static void test_limit_steps_dual_arm(void **state)
{
    (void)state;
    srand(12);
    random_limit_steps("dual_arm_13");
}

/* The whole planner, fed random (often unreachable, jumping) targets and the command as feedback. */
static void random_planner_steps(const char *robot, ks_method method)
{
    const ks_model *m = ks_robot_find(robot);
    static ks_planner pl;
    ks_params p;
    ks_params_default(&p);
    p.method = method;
    p.mu = 0.5f;
    float q[KS_MAX_JOINTS] = {0}, cmd[KS_MAX_JOINTS];
    assert_int_equal(ks_planner_init(&pl, m, &p, q), KS_OK);
    ks_target t[KS_MAX_EES];
    int clamped_seen = 0, scaled_seen = 0;
    for (int k = 0; k < 100000; k++) {
        if (k % 50 == 0)
            for (int i = 0; i < m->n_ees; i++)
                for (int c = 0; c < 3; c++) {
                    t[i].now.p[c] = (m->task_dim == 3 && c == 2) ? 0.0f : frand(-6.0f, 6.0f);
                    t[i].now.rv[c] = (m->task_dim == 3 && c < 2) ? 0.0f : frand(-1.8f, 1.8f);
                    t[i].next = t[i].now;
                }
        assert_int_equal(ks_planner_step(&pl, q, t, cmd), KS_OK);
        expect_within(m, p.dt, q, cmd, 1);
        clamped_seen += pl.report.clamped > 0;
        scaled_seen += pl.report.vel_scale < 1.0f;
        memcpy(q, cmd, sizeof q);
    }
    /* the limits were really exercised */
    assert_true(scaled_seen > 100);
    print_message("%s method %d: %d periods velocity-scaled, %d with a position clamp\n", robot, method, scaled_seen,
                  clamped_seen);
}

static void test_planner_three_arm(void **state)
{
    (void)state;
    srand(13);
    random_planner_steps("three_arm_15", KS_METHOD_TRADITIONAL);
    random_planner_steps("three_arm_15", KS_METHOD_SUBBASE);
}

static void test_planner_dual_arm(void **state)
{
    (void)state;
    srand(14);
    random_planner_steps("dual_arm_13", KS_METHOD_TRADITIONAL);
    random_planner_steps("dual_arm_13", KS_METHOD_SUBBASE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limit_steps_three_arm),
        cmocka_unit_test(test_limit_steps_dual_arm),
        cmocka_unit_test(test_planner_three_arm),
        cmocka_unit_test(test_planner_dual_arm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
