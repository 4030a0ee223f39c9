/* FK and geometric Jacobians of the float core against Orocos KDL in double: the generic path (ks_fk,
 * ks_jacobian) and the robot's specialised one (ks_model.kin: fk, task_jacobian with L = 1).
 * The KDL::Tree is built inside the test from the same URDF file (urdfdom parser, own
 * urdf -> KDL conversion, no kdl_parser), so the only shared input is the URDF text. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>

extern "C" {
#include "ks_kin.h"
#include "ks_robots.h"
/* last: cmocka's fail() macro would clash with std::ios::fail() in the C++ headers */
#include <cmocka.h>
}

#include "ks_test_util.h"
#include "urdf_kdl.hpp"

namespace {

const int N_CONFIGS = 2000; /* random configurations per robot */
const double TOL = 1e-5;    /* m, rad, and m/rad | 1 for the Jacobian entries */

/* Outcome of one robot's comparison. Plain data: the C++ work runs in functions that return before
 * any cmocka assertion, because a failing assertion longjmps and would skip C++ destructors. */
enum { GENERIC, SPECIALISED, PATHS };
const char *const PATH_NAME[PATHS] = {"generic", "specialised"};

/* vs KDL: position (m), rotation (rad), Jacobian linear / angular rows */
struct Errors {
    double max_p, max_r, max_jv, max_jw;
};

struct Outcome {
    char why[400];    /* empty when every step worked */
    Errors path[PATHS];
    double conv_fd, conv_base_ref;       /* KDL convention check, see check_kdl_convention */
};

#define REQUIRE(out, cond, ...)                                          \
    do {                                                                 \
        if (!(cond)) {                                                   \
            snprintf((out).why, sizeof (out).why, __VA_ARGS__);          \
            return false;                                                \
        }                                                                \
    } while (0)

using Fixture = ks_kdl::RobotTree;

bool load(const char *name, Fixture &fx, Outcome &out)
{
    std::string why;
    if (ks_kdl::load_robot_tree(name, fx, why)) return true;
    snprintf(out.why, sizeof out.why, "%s", why.c_str());
    return false;
}

/* Random configuration within the model's limits: float for the core, the same values (exactly) for KDL. */
void random_config(const Fixture &fx, ks_test_rng *g, float *theta, KDL::JntArray &q)
{
    for (int j = 0; j < fx.m->n_joints; j++) {
        const ks_joint &jt = fx.m->joints[j];
        theta[j] = (float)ks_test_range(g, (double)jt.lower, (double)jt.upper);
        q(fx.q_nr[j]) = (double)theta[j];
    }
}

/* What KDL's TreeJntToJacSolver returns, checked in double against central differences of KDL's
 * own FK (h = 1e-6): columns [v; w] in the base frame with the reference point at the segment's tip
 * (the EE origin), so no changeRefPoint is needed. Also records how far the same Jacobian referred
 * to the base origin would be, to show the check tells the two conventions apart. */
bool check_kdl_convention(const Fixture &fx, Outcome &out)
{
    KDL::TreeFkSolverPos_recursive fk(fx.tree);
    KDL::TreeJntToJacSolver jacs(fx.tree);
    ks_test_rng g = {12345};
    const unsigned n = fx.m->n_joints;
    const double h = 1e-6;
    out.conv_fd = 0.0;
    out.conv_base_ref = 1e9;
    float theta[KS_MAX_JOINTS];
    for (int c = 0; c < 20; c++) {
        KDL::JntArray q(n);
        random_config(fx, &g, theta, q);
        for (const std::string &ee : fx.ee_seg) {
            KDL::Jacobian jac(n);
            KDL::Frame f;
            REQUIRE(out, jacs.JntToJac(q, jac, ee) >= 0 && fk.JntToCart(q, f, ee) >= 0, "KDL solver failed");
            KDL::Jacobian base_ref = jac;
            base_ref.changeRefPoint(-f.p); /* the same Jacobian referred to the base origin */
            double col_base = 0.0;
            for (unsigned k = 0; k < n; k++) {
                KDL::JntArray qp = q, qm = q;
                qp(k) += h;
                qm(k) -= h;
                KDL::Frame fp, fm;
                REQUIRE(out, fk.JntToCart(qp, fp, ee) >= 0 && fk.JntToCart(qm, fm, ee) >= 0, "KDL fk failed");
                const KDL::Twist t = KDL::diff(fm, fp, 2.0 * h); /* [v of the tip; w], base frame */
                double col = 0.0;
                for (int r = 0; r < 6; r++) {
                    out.conv_fd = std::fmax(out.conv_fd, std::fabs(jac(r, k) - t(r)));
                    col = std::fmax(col, std::fabs(base_ref(r, k) - t(r)));
                }
                col_base = std::fmax(col_base, col);
            }
            out.conv_base_ref = std::fmin(out.conv_base_ref, col_base);
        }
    }
    return true;
}

bool compare_robot(const char *name, uint64_t seed, Outcome &out)
{
    out = Outcome{};
    Fixture fx;
    if (!load(name, fx, out) || !check_kdl_convention(fx, out)) return false;

    KDL::TreeFkSolverPos_recursive fk(fx.tree);
    KDL::TreeJntToJacSolver jacs(fx.tree);
    const int n = fx.m->n_joints;
    ks_test_rng g = {seed};
    float theta[KS_MAX_JOINTS];
    static ks_kin k[PATHS]; /* large: keep them off the stack */
    float jac[6][KS_MAX_JOINTS];
    static float jw[6 * KS_MAX_EES][KS_MAX_JOINTS];
    memset(jw, 0, sizeof jw); /* where no joint is upstream it stays 0 */
    REQUIRE(out, fx.m->kin != nullptr, "%s has no specialised kinematics", name);
    const uint8_t *rows = ks_task_rows(fx.m);
    const int b = fx.m->task_dim;
    for (int c = 0; c < N_CONFIGS; c++) {
        KDL::JntArray q(n);
        random_config(fx, &g, theta, q);
        if (c < 3) /* first: zero (arms stretched), all at the lower, all at the upper limit */
            for (int j = 0; j < n; j++) {
                theta[j] = c == 0 ? 0.0f : c == 1 ? fx.m->joints[j].lower : fx.m->joints[j].upper;
                q(fx.q_nr[j]) = (double)theta[j];
            }
        ks_fk(fx.m, theta, &k[GENERIC]);
        fx.m->kin->fk(theta, &k[SPECIALISED]);
        fx.m->kin->task_jacobian(&k[SPECIALISED], 1.0f, jw);
        for (int i = 0; i < fx.m->n_ees; i++) {
            KDL::Frame f;
            KDL::Jacobian jk(n);
            REQUIRE(out, fk.JntToCart(q, f, fx.ee_seg[i]) >= 0 && jacs.JntToJac(q, jk, fx.ee_seg[i]) >= 0,
                    "KDL solver failed");
            ks_jacobian(fx.m, &k[GENERIC], i, jac);
            for (int path = 0; path < PATHS; path++) {
                Errors &er = out.path[path];
                const ks_frame &e = k[path].ee[i];
                double dp = 0.0, rk[9], rr[9];
                for (int a = 0; a < 3; a++) {
                    const double d = (double)e.p[a] - f.p(a);
                    dp += d * d;
                    for (int c = 0; c < 3; c++) {
                        rk[3 * a + c] = (double)e.r[3 * a + c];
                        rr[3 * a + c] = f.M(a, c);
                    }
                }
                er.max_p = std::fmax(er.max_p, std::sqrt(dp));
                er.max_r = std::fmax(er.max_r, ks_test_rot_dist(rk, rr));
                for (int j = 0; j < n; j++)
                    for (int r = 0; r < (path == GENERIC ? 6 : b); r++) {
                        const int row = path == GENERIC ? r : rows[r];
                        const float got = path == GENERIC ? jac[r][j] : jw[i * b + r][j];
                        const double d = std::fabs((double)got - jk(row, fx.q_nr[j]));
                        double &worst = row < 3 ? er.max_jv : er.max_jw;
                        worst = std::fmax(worst, d);
                    }
            }
        }
    }
    return true;
}

void check_robot(const char *name, uint64_t seed)
{
    Outcome out;
    const bool ok = compare_robot(name, seed, out);
    if (!ok) fail_msg("%s", out.why);
    printf("  KDL convention (%s): |J_kdl - FD of KDL fk| <= %.2e with the EE origin as reference point; "
           "referred to the base origin it would be off by >= %.2e\n",
           name, out.conv_fd, out.conv_base_ref);
    for (int path = 0; path < PATHS; path++) {
        const Errors &er = out.path[path];
        printf("  %s, %s: %d configs (zero, limits, random), every EE, vs KDL: max |dp| = %.3e m, max rotation error = "
               "%.3e rad, max |dJ| linear rows = %.3e m/rad, angular rows = %.3e (tolerance %.0e)\n",
               name, PATH_NAME[path], N_CONFIGS, er.max_p, er.max_r, er.max_jv, er.max_jw, TOL);
    }
    assert_true(out.conv_fd < 1e-7);
    assert_true(out.conv_base_ref > 1e-3);
    for (const Errors &er : out.path) {
        assert_true(er.max_p <= TOL);
        assert_true(er.max_r <= TOL);
        assert_true(er.max_jv <= TOL);
        assert_true(er.max_jw <= TOL);
    }
}

void test_three_arm_15(void **state)
{
    (void)state;
    check_robot("three_arm_15", 0x15153ull);
}

void test_dual_arm_13(void **state)
{
    (void)state;
    check_robot("dual_arm_13", 0x13132ull);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_arm_15),
        cmocka_unit_test(test_dual_arm_13),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
