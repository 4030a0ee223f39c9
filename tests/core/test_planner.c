/* Planner statuses: rejected inputs command no motion; bad parameters and models are refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ks_planner.h"
#include "ks_robots.h"

static ks_planner pl;
static ks_target targets[KS_MAX_EES];

static const ks_model *dual(void) { return ks_robot_find("dual_arm_13"); }

static void start(ks_params *p, float *q)
{
    ks_params_default(p);
    for (int j = 0; j < KS_MAX_JOINTS; j++) q[j] = 0.2f * (float)(j % 5) - 0.3f;
    assert_int_equal(ks_planner_init(&pl, dual(), p, q), KS_OK);
    for (int i = 0; i < 2; i++) {
        ks_pose t = {{0.1f * (float)(2 * i - 1), -0.34f, 0.0f}, {1.2092f, -1.2092f, -1.2092f}};
        targets[i].now = targets[i].next = t;
    }
}

static void expect_no_motion(ks_status want, const float *q)
{
    float before[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
    memcpy(before, pl.theta_cmd, sizeof before);
    assert_int_equal(ks_planner_step(&pl, q, targets, cmd), want);
    for (int j = 0; j < dual()->n_joints; j++) assert_float_equal(cmd[j], before[j], 0.0f);
}

static void test_nonfinite_feedback(void **state)
{
    (void)state;
    ks_params p;
    float q[KS_MAX_JOINTS], cmd[KS_MAX_JOINTS];
    start(&p, q);
    assert_int_equal(ks_planner_step(&pl, q, targets, cmd), KS_OK); /* moves */
    q[4] = NAN;
    expect_no_motion(KS_ERR_FEEDBACK_NONFINITE, q);
    q[4] = INFINITY;
    expect_no_motion(KS_ERR_FEEDBACK_NONFINITE, q);
    q[4] = 0.1f;
    assert_int_equal(ks_planner_step(&pl, q, targets, cmd), KS_OK); /* recovers */
    for (int i = 0; i < 2; i++) assert_float_equal(pl.report.gain[i], 1.0f, 0.0f); /* forgot the old pose */
}

static void test_nonfinite_target(void **state)
{
    (void)state;
    ks_params p;
    float q[KS_MAX_JOINTS];
    start(&p, q);
    targets[1].now.rv[2] = NAN;
    expect_no_motion(KS_ERR_TARGET_NONFINITE, q);
    targets[1].now.rv[2] = -1.2092f;
    targets[0].next.p[0] = -INFINITY;
    expect_no_motion(KS_ERR_TARGET_NONFINITE, q);
}

static void test_bad_params(void **state)
{
    (void)state;
    ks_params p;
    float q[KS_MAX_JOINTS];
    start(&p, q);
    const ks_params good = p;
    float *fields[] = {&p.mu, &p.lambda, &p.dt, &p.char_length, &p.subbase_gain[2], &p.net.c, &p.net.sigma,
                       &p.net.delta, &p.net.eta};
    const float bad[] = {0.0f, -1.0f, NAN, INFINITY};
    for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
        for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
            p = good;
            *fields[f] = bad[b];
            int zero_ok = (fields[f] == &p.subbase_gain[2] || fields[f] == &p.net.eta) && bad[b] == 0.0f;
            assert_int_equal(ks_params_check(&p), zero_ok ? KS_OK : KS_ERR_PARAMS);
        }
    p = good;
    p.mu = 1.0f;
    assert_int_equal(ks_planner_set_params(&pl, &p), KS_ERR_PARAMS);
    assert_float_equal(pl.params.mu, good.mu, 0.0f); /* the old parameters stay */
    p.method = (ks_method)7;
    assert_int_equal(ks_params_check(&p), KS_ERR_PARAMS);
}

static void test_bad_model(void **state)
{
    (void)state;
    ks_params p;
    ks_params_default(&p);
    float q[KS_MAX_JOINTS] = {0};
    static ks_model m;
    m = *dual();
    m.joints[3].parent = 5; /* a child before its parent */
    assert_int_equal(ks_planner_init(&pl, &m, &p, q), KS_ERR_MODEL);
    m = *dual();
    m.joints[2].axis[2] = 0.5f;
    assert_int_equal(ks_planner_init(&pl, &m, &p, q), KS_ERR_MODEL);
    m = *dual();
    m.task_dim = 4;
    assert_int_equal(ks_planner_init(&pl, &m, &p, q), KS_ERR_MODEL);
    q[0] = NAN;
    assert_int_equal(ks_planner_init(&pl, dual(), &p, q), KS_ERR_FEEDBACK_NONFINITE);
}

/* A moving target, the paper's methods with the network on and off and the sync method: a planner whose target-frame cache is emptied
 * before every period, and one without the report-only fields, command bit for bit what a planner
 * with the cache and the full report commands; the report-only fields are 0 when not asked for. */
static void test_cache_and_report_change_nothing(void **state)
{
    (void)state;
    static ks_planner ref, nocache;
    for (int c = 0; c < 5; c++) {
        ks_params p;
        float q[KS_MAX_JOINTS], cmd[3][KS_MAX_JOINTS];
        start(&p, q);
        p.method = (c == 4) ? KS_METHOD_SYNC : (c & 1) ? KS_METHOD_TRADITIONAL : KS_METHOD_SUBBASE;
        p.network = (c & 2) != 0;
        assert_int_equal(ks_planner_set_params(&pl, &p), KS_OK);
        ref = pl;
        ref.full_report = true;
        nocache = ref;
        const int n = dual()->n_joints;
        for (int k = 0; k < 20; k++) {
            for (int i = 0; i < 2; i++) { /* now = the previous next: what the cache is for */
                targets[i].now = targets[i].next;
                targets[i].next.p[0] += 0.002f;
                targets[i].next.rv[1] += 0.003f * (float)(i + 1);
            }
            memset(nocache.target_cache, 0, sizeof nocache.target_cache);
            assert_int_equal(ks_planner_step(&ref, q, targets, cmd[0]), KS_OK);
            assert_int_equal(ks_planner_step(&nocache, q, targets, cmd[1]), KS_OK);
            assert_int_equal(ks_planner_step(&pl, q, targets, cmd[2]), KS_OK);
            assert_memory_equal(cmd[0], cmd[1], (size_t)n * sizeof(float));
            assert_memory_equal(cmd[0], cmd[2], (size_t)n * sizeof(float));
            assert_memory_equal(&ref.report, &nocache.report, sizeof ref.report);
            for (int i = 0; i < 2; i++) {
                assert_float_equal(pl.report.err_norm[i], ref.report.err_norm[i], 0.0f);
                assert_float_equal(pl.report.gain[i], ref.report.gain[i], 0.0f);
                assert_float_equal(pl.report.vel_err[i], p.network ? ref.report.vel_err[i] : 0.0f, 0.0f);
                assert_float_equal(pl.report.ee[i].rv[0], 0.0f, 0.0f);
                assert_float_equal(pl.report.ee[i].p[2], 0.0f, 0.0f);
                assert_float_equal(ref.report.ee[i].p[2], pl.kin.ee[i].p[2], 0.0f);
                if (k > 0) assert_true(ref.report.vel_err[i] > 0.0f);
            }
            for (int j = 0; j < n; j++) q[j] = 0.5f * (q[j] + cmd[0][j]); /* drives halfway there */
        }
    }
}

static void test_status_names(void **state)
{
    (void)state;
    for (int s = KS_OK; s <= KS_ERR_SOLVE; s++) assert_string_not_equal(ks_status_str((ks_status)s), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nonfinite_feedback), cmocka_unit_test(test_nonfinite_target),
        cmocka_unit_test(test_bad_params),         cmocka_unit_test(test_bad_model),
        cmocka_unit_test(test_status_names),       cmocka_unit_test(test_cache_and_report_change_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
