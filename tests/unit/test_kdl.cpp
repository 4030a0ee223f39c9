/* FK and geometric Jacobians of the float core (ks_fk, ks_jacobian) against Orocos KDL in double.
 * The KDL::Tree is built inside the test from the same URDF file (urdfdom parser, own
 * urdf -> KDL conversion, no kdl_parser), so the only shared input is the URDF text. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

extern "C" {
#include "ks_kin.h"
#include "ks_robots.h"
/* last: cmocka's fail() macro would clash with std::ios::fail() in the C++ headers */
#include <cmocka.h>
}

#include "ks_test_util.h"

namespace {

const int N_CONFIGS = 2000; /* random configurations per robot */
const double TOL = 1e-5;    /* m, rad, and m/rad | 1 for the Jacobian entries */

KDL::Frame to_kdl(const urdf::Pose &p)
{
    return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

/* URDF joint -> KDL joint. KDL's Joint(name, origin, axis, type) takes origin and axis in the
 * segment's root frame (= the parent link frame), and a Segment stores its tip relative to
 * joint.pose(0); so the segment gets the full URDF origin F as its tip and the joint gets F.p
 * and the URDF axis rotated into the parent frame, F.M * axis. */
bool joint_to_kdl(const urdf::Joint &j, KDL::Joint &out)
{
    const KDL::Frame f = to_kdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis = f.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
    switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
        out = KDL::Joint(j.name, f.p, axis, KDL::Joint::RotAxis);
        return true;
    case urdf::Joint::PRISMATIC:
        out = KDL::Joint(j.name, f.p, axis, KDL::Joint::TransAxis);
        return true;
    case urdf::Joint::FIXED:
        out = KDL::Joint(j.name, KDL::Joint::None);
        return true;
    default:
        return false; /* floating / planar: not a kinsync joint */
    }
}

/* Whole URDF model -> KDL::Tree rooted at the URDF root link; one segment per child link, named like
 * the link, carrying the link's parent joint. Segments are added in depth-first preorder (explicit
 * stack, siblings in URDF order): KDL numbers joints (q_nr) in insertion order, and the copy each
 * solver keeps renumbers them in this same preorder, so only then do the numbers agree. */
bool urdf_to_kdl(const urdf::ModelInterface &model, KDL::Tree &tree)
{
    urdf::LinkConstSharedPtr root = model.getRoot();
    if (!root) return false;
    tree = KDL::Tree(root->name);
    std::vector<urdf::LinkConstSharedPtr> stack(root->child_links.rbegin(), root->child_links.rend());
    while (!stack.empty()) {
        urdf::LinkConstSharedPtr link = stack.back();
        stack.pop_back();
        const urdf::JointSharedPtr &pj = link->parent_joint;
        KDL::Joint kj;
        if (!pj || !joint_to_kdl(*pj, kj)) return false;
        KDL::Segment seg(link->name, kj, to_kdl(pj->parent_to_joint_origin_transform));
        if (!tree.addSegment(seg, pj->parent_link_name)) return false;
        stack.insert(stack.end(), link->child_links.rbegin(), link->child_links.rend());
    }
    return true;
}

/* Joint name -> (q_nr, type) of a tree's movable joints. */
std::map<std::string, std::pair<unsigned, KDL::Joint::JointType>> joint_numbers(const KDL::Tree &tree)
{
    std::map<std::string, std::pair<unsigned, KDL::Joint::JointType>> by_name;
    for (const auto &kv : tree.getSegments()) {
        const KDL::Segment &s = GetTreeElementSegment(kv.second);
        if (s.getJoint().getType() != KDL::Joint::None)
            by_name[s.getJoint().getName()] = {GetTreeElementQNr(kv.second), s.getJoint().getType()};
    }
    return by_name;
}

/* Outcome of one robot's comparison. Plain data: the C++ work runs in functions that return before
 * any cmocka assertion, because a failing assertion longjmps and would skip C++ destructors. */
struct Outcome {
    char why[400];    /* empty when every step worked */
    double max_p, max_r, max_jv, max_jw; /* vs KDL: position (m), rotation (rad), Jacobian linear / angular rows */
    double conv_fd, conv_base_ref;       /* KDL convention check, see check_kdl_convention */
};

#define REQUIRE(out, cond, ...)                                          \
    do {                                                                 \
        if (!(cond)) {                                                   \
            snprintf((out).why, sizeof (out).why, __VA_ARGS__);          \
            return false;                                                \
        }                                                                \
    } while (0)

/* One robot: model from the registry, tree from its URDF, and the index maps between them. */
struct Fixture {
    const ks_model *m = nullptr;
    KDL::Tree tree;
    std::vector<unsigned> q_nr;       /* model joint j -> KDL q index */
    std::vector<std::string> ee_seg;  /* model EE i -> KDL segment name */
};

bool load(const char *name, Fixture &fx, Outcome &out)
{
    fx.m = ks_robot_find(name);
    REQUIRE(out, fx.m != nullptr, "robot %s not in the registry", name);
    const std::string path = std::string("firmware/robots/") + name + ".urdf";
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
    REQUIRE(out, model != nullptr, "cannot parse %s (run from the repository root)", path.c_str());
    REQUIRE(out, urdf_to_kdl(*model, fx.tree), "%s: URDF -> KDL conversion failed", name);
    REQUIRE(out, fx.tree.getNrOfJoints() == fx.m->n_joints, "%s: KDL has %u joints, the model %d", name,
            fx.tree.getNrOfJoints(), fx.m->n_joints);

    /* joint order: match KDL's q_nr to the model's order by joint name; the numbering must survive
     * the copy that every KDL solver makes of the tree */
    const auto by_name = joint_numbers(fx.tree);
    REQUIRE(out, by_name == joint_numbers(KDL::Tree(fx.tree)), "%s: KDL renumbers the joints of a copy", name);
    fx.q_nr.assign(fx.m->n_joints, 0u);
    std::vector<int> used(fx.m->n_joints, 0);
    for (int j = 0; j < fx.m->n_joints; j++) {
        auto it = by_name.find(fx.m->joint_names[j]);
        REQUIRE(out, it != by_name.end(), "%s: model joint %s not in the URDF", name, fx.m->joint_names[j]);
        const int type = it->second.second == KDL::Joint::RotAxis ? KS_JOINT_REVOLUTE : KS_JOINT_PRISMATIC;
        REQUIRE(out, type == fx.m->joints[j].type, "%s: joint %s has another type in the URDF", name,
                fx.m->joint_names[j]);
        fx.q_nr[j] = it->second.first;
        REQUIRE(out, fx.q_nr[j] < fx.m->n_joints && ++used[fx.q_nr[j]] == 1, "%s: bad KDL q_nr %u", name,
                fx.q_nr[j]);
    }

    /* EE i is the link named ee_names[i] (or, failing that, the child link of the joint of that name) */
    fx.ee_seg.clear();
    for (int i = 0; i < fx.m->n_ees; i++) {
        std::string seg = fx.m->ee_names[i];
        if (fx.tree.getSegment(seg) == fx.tree.getSegments().end()) {
            urdf::JointConstSharedPtr j = model->getJoint(seg);
            REQUIRE(out, j != nullptr, "%s: EE %s is neither a link nor a joint of the URDF", name, seg.c_str());
            seg = j->child_link_name;
        }
        REQUIRE(out, fx.tree.getSegment(seg) != fx.tree.getSegments().end(), "%s: no KDL segment %s", name,
                seg.c_str());
        fx.ee_seg.push_back(seg);
    }
    return true;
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
    static ks_kin k; /* large: keep it off the stack */
    float jac[6][KS_MAX_JOINTS];
    for (int c = 0; c < N_CONFIGS; c++) {
        KDL::JntArray q(n);
        random_config(fx, &g, theta, q);
        if (c < 3) /* first: zero (arms stretched), all at the lower, all at the upper limit */
            for (int j = 0; j < n; j++) {
                theta[j] = c == 0 ? 0.0f : c == 1 ? fx.m->joints[j].lower : fx.m->joints[j].upper;
                q(fx.q_nr[j]) = (double)theta[j];
            }
        ks_fk(fx.m, theta, &k);
        for (int i = 0; i < fx.m->n_ees; i++) {
            KDL::Frame f;
            KDL::Jacobian jk(n);
            REQUIRE(out, fk.JntToCart(q, f, fx.ee_seg[i]) >= 0 && jacs.JntToJac(q, jk, fx.ee_seg[i]) >= 0,
                    "KDL solver failed");
            ks_jacobian(fx.m, &k, i, jac);

            const ks_frame &e = k.ee[i];
            double dp = 0.0, rk[9], rr[9];
            for (int a = 0; a < 3; a++) {
                const double d = (double)e.p[a] - f.p(a);
                dp += d * d;
                for (int b = 0; b < 3; b++) {
                    rk[3 * a + b] = (double)e.r[3 * a + b];
                    rr[3 * a + b] = f.M(a, b);
                }
            }
            out.max_p = std::fmax(out.max_p, std::sqrt(dp));
            out.max_r = std::fmax(out.max_r, ks_test_rot_dist(rk, rr));
            for (int j = 0; j < n; j++)
                for (int r = 0; r < 6; r++) {
                    const double d = std::fabs((double)jac[r][j] - jk(r, fx.q_nr[j]));
                    double &worst = r < 3 ? out.max_jv : out.max_jw;
                    worst = std::fmax(worst, d);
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
    printf("  %s: %d configs (zero, limits, random), every EE, vs KDL: max |dp| = %.3e m, max rotation error = %.3e rad, "
           "max |dJ| linear rows = %.3e m/rad, angular rows = %.3e (tolerance %.0e)\n",
           name, N_CONFIGS, out.max_p, out.max_r, out.max_jv, out.max_jw, TOL);
    assert_true(out.conv_fd < 1e-7);
    assert_true(out.conv_base_ref > 1e-3);
    assert_true(out.max_p <= TOL);
    assert_true(out.max_r <= TOL);
    assert_true(out.max_jv <= TOL);
    assert_true(out.max_jw <= TOL);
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
