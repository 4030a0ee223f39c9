/* The competitive network: worked example by hand, invariants over random inputs, first period. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_network.h"
#include "ks_planner.h"
#include "ks_robots.h"

static const ks_network_params PAPER = {.eta = 0.03f, .c = 2.0f, .sigma = 1e-5f, .delta = 1e-5f};

/* w = (0.2, 0.5, 1.0): p = 0.2, sum = 1.7.
 * EE1 is the minimum: Y = 0, g = 1.
 * EE2: dw = 0.03 (0.2 - 0.5) = -0.009, tanh(2 * 0.5 / 1.70001) = 0.528623, g = 1 + 0.009 * 0.528623 / 0.50001 = 1.009515
 * EE3: dw = 0.03 (0.2 - 1.0) = -0.024, tanh(2 * 1.0 / 1.70001) = 0.826333, g = 1 + 0.024 * 0.826333 / 1.00001 = 1.019832 */
static void test_worked_example(void **state)
{
    (void)state;
    float w[3] = {0.2f, 0.5f, 1.0f}, g[3];
    bool y[3];
    ks_network_gains(&PAPER, 3, w, g, y);
    assert_false(y[0]);
    assert_true(y[1]);
    assert_true(y[2]);
    assert_float_equal(g[0], 1.0f, 0.0f);
    assert_float_equal(g[1], 1.009515f, 2e-6f);
    assert_float_equal(g[2], 1.019832f, 2e-6f);
}

static float frand(float lo, float hi) { return lo + (hi - lo) * (float)rand() / (float)RAND_MAX; }

static void test_invariants_random(void **state)
{
    (void)state;
    srand(7);
    float bound = 1.0f + PAPER.eta * tanhf(PAPER.c);
    for (int trial = 0; trial < 100000; trial++) {
        int n = 2 + trial % 3;
        float w[4], g[4];
        bool y[4];
        int imin = 0;
        for (int i = 0; i < n; i++) {
            w[i] = (trial % 5 == 0) ? frand(0.0f, 1e-4f) : frand(0.0f, 100.0f);
            if (w[i] < w[imin]) imin = i;
        }
        ks_network_gains(&PAPER, n, w, g, y);
        assert_false(y[imin]);
        assert_float_equal(g[imin], 1.0f, 0.0f);
        for (int i = 0; i < n; i++) {
            assert_true(g[i] >= 1.0f);
            assert_true(g[i] <= bound);
            assert_true(y[i] == (w[i] > w[imin]));
        }
    }
}

static void test_no_winner_when_synchronous(void **state)
{
    (void)state;
    float w[3] = {0.4f, 0.4f, 0.4f}, z[3] = {0.0f, 0.0f, 3.0f}, g[3];
    bool y[3];
    ks_network_gains(&PAPER, 3, w, g, y);
    for (int i = 0; i < 3; i++) {
        assert_false(y[i]);
        assert_float_equal(g[i], 1.0f, 0.0f);
    }
    /* p = 0: eq 20 with epsilon = p^2 admits nobody */
    ks_network_gains(&PAPER, 3, z, g, y);
    for (int i = 0; i < 3; i++) assert_false(y[i]);
}

/* The first period has no previous EE pose, so no velocity: every gain is 1; later ones move off 1. */
static void test_first_period_factor_one(void **state)
{
    (void)state;
    const ks_model *m = ks_robot_find("three_arm_15");
    assert_non_null(m);
    static ks_planner pl;
    ks_params p;
    ks_params_default(&p);
    float q[KS_MAX_JOINTS] = {0}, cmd[KS_MAX_JOINTS];
    for (int j = 0; j < m->n_joints; j++) q[j] = 0.3f;
    assert_int_equal(ks_planner_init(&pl, m, &p, q), KS_OK);
    ks_target t[3] = {{{{2.49f, 2.79f, 0}, {0, 0, 1.536f}}, {{2.49f, 2.79f, 0}, {0, 0, 1.536f}}},
                      {{{5.0f, -0.7f, 0}, {0, 0, 1.536f}}, {{5.0f, -0.7f, 0}, {0, 0, 1.536f}}},
                      {{{4.49f, 1.5f, 0}, {0, 0, 1.536f}}, {{4.49f, 1.5f, 0}, {0, 0, 1.536f}}}};
    assert_int_equal(ks_planner_step(&pl, q, t, cmd), KS_OK);
    for (int i = 0; i < 3; i++) assert_float_equal(pl.report.gain[i], 1.0f, 0.0f);
    int raised = 0;
    for (int k = 0; k < 5; k++) {
        assert_int_equal(ks_planner_step(&pl, cmd, t, cmd), KS_OK);
        for (int i = 0; i < 3; i++) raised += pl.report.gain[i] > 1.0f;
    }
    assert_true(raised > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_worked_example),
        cmocka_unit_test(test_invariants_random),
        cmocka_unit_test(test_no_winner_when_synchronous),
        cmocka_unit_test(test_first_period_factor_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
