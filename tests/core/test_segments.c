/* Sub-base segment detection on both robots and on a deeper tree (a branch of a branch). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ks_math.h"
#include "ks_planner.h"
#include "ks_robots.h"
#include "ks_segments.h"

/* expects segment s to hold joints first..last (0-based, contiguous) with EE mask `mask` */
static void expect_segment(const ks_segments *sg, int s, int first, int last, unsigned mask)
{
    assert_true(s < sg->count);
    assert_int_equal(sg->s[s].n_joints, last - first + 1);
    for (int c = 0; c <= last - first; c++) assert_int_equal(sg->s[s].joints[c], first + c);
    assert_int_equal(sg->s[s].ee_mask, mask);
}

static void test_three_arm(void **state)
{
    (void)state;
    ks_segments sg;
    assert_int_equal(ks_segments_find(ks_robot_find("three_arm_15"), &sg), 0);
    assert_int_equal(sg.count, 4);
    expect_segment(&sg, 0, 0, 2, 0x7);  /* trunk: the sub-base chain of Table 3 (M_0,1 = 3) */
    expect_segment(&sg, 1, 3, 6, 0x1);
    expect_segment(&sg, 2, 7, 10, 0x2);
    expect_segment(&sg, 3, 11, 14, 0x4);
}

static void test_dual_arm(void **state)
{
    (void)state;
    ks_segments sg;
    assert_int_equal(ks_segments_find(ks_robot_find("dual_arm_13"), &sg), 0);
    assert_int_equal(sg.count, 3);
    expect_segment(&sg, 0, 0, 0, 0x3);  /* the shared base joint (M_0,1 = 1) */
    expect_segment(&sg, 1, 1, 6, 0x1);
    expect_segment(&sg, 2, 7, 12, 0x2);
}

/* A planar tree with a branch of a branch and a joint that moves no EE:
 *   j0 - j1 <  j2 < (j3 j4 j5 -> EE0)
 *                 < (j6 j7 j8 -> EE1)
 *           <  j9 j10 j11 -> EE2
 *           <  j12 (no EE)                                              */
static void deep_tree(ks_model *m)
{
    static const int8_t parent[13] = {-1, 0, 1, 2, 3, 4, 2, 6, 7, 1, 9, 10, 1};
    memset(m, 0, sizeof *m);
    m->name = "deep_tree";
    m->n_joints = 13;
    m->n_ees = 3;
    m->task_dim = 3;
    for (int j = 0; j < 13; j++) {
        ks_joint *jt = &m->joints[j];
        jt->parent = parent[j];
        jt->type = KS_JOINT_REVOLUTE;
        jt->origin.r[0] = jt->origin.r[4] = jt->origin.r[8] = 1.0f;
        jt->origin.p[0] = j == 0 ? 0.0f : 0.4f;
        jt->axis[2] = 1.0f;
        jt->lower = -3.0f;
        jt->upper = 3.0f;
        jt->max_velocity = 2.0f;
    }
    static const int8_t ee_parent[3] = {5, 8, 11};
    for (int i = 0; i < 3; i++) {
        m->ees[i].parent = ee_parent[i];
        m->ees[i].offset.r[0] = m->ees[i].offset.r[4] = m->ees[i].offset.r[8] = 1.0f;
        m->ees[i].offset.p[0] = 0.3f;
    }
}

static void test_branch_of_branch(void **state)
{
    (void)state;
    ks_model m;
    deep_tree(&m);
    ks_segments sg;
    assert_int_equal(ks_segments_find(&m, &sg), 0);
    assert_int_equal(sg.count, 6);
    expect_segment(&sg, 0, 0, 1, 0x7);   /* root: every EE */
    expect_segment(&sg, 1, 2, 2, 0x3);   /* the branch of the branch: EE0, EE1 */
    expect_segment(&sg, 2, 3, 5, 0x1);
    expect_segment(&sg, 3, 6, 8, 0x2);
    expect_segment(&sg, 4, 9, 11, 0x4);
    expect_segment(&sg, 5, 12, 12, 0x0); /* carries no EE */
    for (int s = 0; s < sg.count; s++) {
        int n = 0;
        for (unsigned k = sg.s[s].ee_mask; k; k &= k - 1) n++;
        assert_int_equal(sg.s[s].n_ees, n);
    }
}

/* The sub-base step on the deeper tree reaches targets taken from FK of another configuration,
 * and never moves the joint that carries no EE. */
static void test_branch_of_branch_reaches(void **state)
{
    (void)state;
    ks_model m;
    deep_tree(&m);
    static ks_planner pl;
    ks_params p;
    ks_params_default(&p);
    float q[13], goal[13], cmd[13];
    for (int j = 0; j < 13; j++) {
        q[j] = (j % 3 == 0) ? 0.5f : -0.9f;
        /* every arm's middle joint stays well bent: the sub-base method moves an arm with its own
         * joints only, and with lambda = 0.01 an arm near its own singularity converges slowly */
        goal[j] = q[j] + ((j % 3 == 0) ? 0.15f : -0.15f) + 0.02f * (float)j;
    }
    ks_kin k;
    ks_fk(&m, goal, &k);
    ks_target t[3];
    for (int i = 0; i < 3; i++) {
        memcpy(t[i].now.p, k.ee[i].p, sizeof t[i].now.p);
        ks_rot_log(k.ee[i].r, t[i].now.rv);
        t[i].next = t[i].now;
    }
    assert_int_equal(ks_planner_init(&pl, &m, &p, q), KS_OK);
    float q12 = q[12];
    for (int it = 0; it < 400; it++) {
        assert_int_equal(ks_planner_step(&pl, q, t, cmd), KS_OK);
        memcpy(q, cmd, sizeof q);
        assert_float_equal(q[12], q12, 0.0f);
    }
    for (int i = 0; i < 3; i++) print_message("EE%d error %g\n", i, (double)pl.report.err_norm[i]);
    for (int i = 0; i < 3; i++) assert_true(pl.report.err_norm[i] < 1e-4f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_arm),
        cmocka_unit_test(test_dual_arm),
        cmocka_unit_test(test_branch_of_branch),
        cmocka_unit_test(test_branch_of_branch_reaches),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
