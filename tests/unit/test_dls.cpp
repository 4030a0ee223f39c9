/* ks_dls_solve (float) against double truth on the systems the planner solves (tools/dlsstudy's
 * dls_systems: both robots, stacked and per sub-base segment, every lambda and L each robot runs with,
 * 5000 poses per robot: random within the limits, every joint 0, 0 +- 1e-6..1e-2, half the joints at 0).
 * Reference: LDLT in long double, cross-checked against a double QR of [J; sqrt(lambda) I]; the two
 * must agree to 1e-9, so neither decides a verdict alone.
 * Error e = |x - x_ref| / |x_ref|. Bounds (issue 12): 1e-3 at singular poses (every joint 0, near it, half
 * the joints at 0), 1e-5 elsewhere (the random poses, near singular by chance or not). The QR alone (before
 * issue 12) failed both: 2.5e-2 at q = 0 with lambda 0.01, L 1 mm, and 1.7e-4 at random poses. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dls_systems.hpp"

extern "C" {
#include "ks_dls.h"
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

const double BOUND_SINGULAR = 1e-3, BOUND_REGULAR = 1e-5, REF_AGREE = 1e-9;
const int POSES_PER_ROBOT = 5000;
ks_dls_work ws; /* every solve's workspace (static: 7 KB) */

struct Stats {
    int count = 0, over = 0;
    double max_err = 0.0, sum_err = 0.0, max_ref_diff = 0.0;
};

bool singular(const ks::DlsSystem &s) { return s.pose_kind != 0; }

/* Solves s with ks_dls_solve into st[singular]; J and v must survive the solve. */
void solve_and_compare(const ks::DlsSystem &s, Stats (&st)[2])
{
    const int m = (int)s.j.rows(), n = (int)s.j.cols();
    for (int r = 0; r < m; r++) {
        for (int c = 0; c < n; c++) ws.a[r][c] = s.j(r, c);
        ws.b[r] = s.v(r);
    }
    float x[KS_MAX_JOINTS];
    const double err = ks_dls_solve(&ws, m, n, s.lambda, x) == 0 ? ks::dls_error(s, x) : INFINITY;
    for (int r = 0; r < m; r++) {
        for (int c = 0; c < n; c++) assert_true(ws.a[r][c] == s.j(r, c));
        assert_true(ws.b[r] == s.v(r));
    }
    Stats &t = st[singular(s)];
    t.count++;
    if (!(err <= (singular(s) ? BOUND_SINGULAR : BOUND_REGULAR))) t.over++;
    t.max_err = std::fmax(t.max_err, err);
    t.sum_err += err;
    t.max_ref_diff = std::fmax(t.max_ref_diff, s.ref_diff);
}

void report(const char *what, const Stats &st, double bound)
{
    printf("  %-62s %6d %9.2e %9.2e %8.1e %6.0e%s\n", what, st.count, st.max_err, st.count ? st.sum_err / st.count : 0.0,
           st.max_ref_diff, bound, st.over ? "  OVER THE BOUND" : "");
}

void test_planner_systems(void **state)
{
    (void)state;
    printf("  %-62s %6s %9s %9s %8s %6s\n", "systems", "count", "max err", "mean err", "ref dif", "bound");
    int total = 0, over = 0, poses = 0;
    for (const char *robot : {"dual_arm_13", "three_arm_15"}) {
        const std::vector<ks::DlsWeights> weights = ks::shipped_dls_weights(robot);
        assert_true(!weights.empty());
        for (const ks::DlsWeights &wt : weights) {
            Stats st[2][2];
            ks::for_each_dls_system(robot, wt, POSES_PER_ROBOT,
                                    [&](const ks::DlsSystem &s) { solve_and_compare(s, st[s.segment]); });
            poses += POSES_PER_ROBOT;
            for (int kind = 0; kind < 2; kind++)
                for (int sing = 0; sing < 2; sing++) {
                    char what[160];
                    snprintf(what, sizeof what, "%s %s, lambda %g L %g (%s), %s", robot, kind ? "segments" : "stacked",
                             (double)wt.lambda, (double)wt.char_length, wt.from.c_str(), sing ? "singular poses" : "random poses");
                    report(what, st[kind][sing], sing ? BOUND_SINGULAR : BOUND_REGULAR);
                    total += st[kind][sing].count;
                    over += st[kind][sing].over;
                    assert_true(st[kind][sing].max_ref_diff < REF_AGREE);
                }
            assert_true(st[0][0].count > 0 && st[0][1].count > 0); /* both classes reached */
        }
    }
    printf("  %d systems at %d poses, %d over their bound\n", total, poses, over);
    assert_true(poses >= 10000);
    assert_int_equal(over, 0);
}

/* The documented contract: -1 on bad sizes or lambda <= 0; no rows gives x = 0. */
void test_contract(void **state)
{
    (void)state;
    float x[KS_MAX_JOINTS];
    assert_int_equal(ks_dls_solve(&ws, 6, 6, 0.0f, x), -1);
    assert_int_equal(ks_dls_solve(&ws, 6, 6, -1.0f, x), -1);
    assert_int_equal(ks_dls_solve(&ws, 6, 6, NAN, x), -1);
    assert_int_equal(ks_dls_solve(&ws, 6, 0, 0.01f, x), -1);
    assert_int_equal(ks_dls_solve(&ws, 6, KS_MAX_JOINTS + 1, 0.01f, x), -1);
    assert_int_equal(ks_dls_solve(&ws, -1, 6, 0.01f, x), -1);
    assert_int_equal(ks_dls_solve(&ws, KS_DLS_MAX_ROWS + 1, KS_MAX_JOINTS, 0.01f, x), -1);
    for (int j = 0; j < 6; j++) x[j] = 1.0f;
    assert_int_equal(ks_dls_solve(&ws, 0, 6, 0.01f, x), 0);
    for (int j = 0; j < 6; j++) assert_true(x[j] == 0.0f);
    /* the largest problems, wide and tall, uniform entries */
    uint64_t seed = 77;
    auto uniform = [&seed]() {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        return (float)((double)(seed >> 11) * 0x1.0p-53 * 2.0 - 1.0);
    };
    Stats st[2];
    for (int t = 0; t < 50; t++)
        for (int shape = 0; shape < 2; shape++) {
            ks::DlsSystem s;
            const int m = shape ? KS_DLS_MAX_ROWS : KS_DLS_MAX_ROWS / 2, n = shape ? KS_MAX_JOINTS / 2 : KS_MAX_JOINTS;
            s.j.resize(m, n);
            s.v.resize(m);
            for (int r = 0; r < m; r++) {
                for (int c = 0; c < n; c++) s.j(r, c) = uniform();
                s.v(r) = uniform();
            }
            s.lambda = 0.01f;
            s.pose_kind = 0;
            ks::dls_reference(s);
            solve_and_compare(s, st);
        }
    report("random 12x24 and 24x12, lambda 0.01", st[0], BOUND_REGULAR);
    assert_int_equal(st[0].count, 100);
    assert_int_equal(st[0].over, 0);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planner_systems),
        cmocka_unit_test(test_contract),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
