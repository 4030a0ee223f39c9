#include "urdf_kdl.hpp"

#include <cstdio>
#include <map>
#include <utility>

#include <urdf_parser/urdf_parser.h>

extern "C" {
#include "ks_robots.h"
}

namespace ks_kdl {

namespace {

#define REQUIRE(cond, ...)                                    \
    do {                                                      \
        if (!(cond)) {                                        \
            char buf[400];                                    \
            std::snprintf(buf, sizeof buf, __VA_ARGS__);      \
            why = buf;                                        \
            return false;                                     \
        }                                                     \
    } while (0)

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

}  // namespace

bool load_robot_tree(const char *name, RobotTree &fx, std::string &why)
{
    fx.m = ks_robot_find(name);
    REQUIRE(fx.m != nullptr, "robot %s not in the registry", name);
    const std::string path = std::string("firmware/robots/") + name + ".urdf";
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
    REQUIRE(model != nullptr, "cannot parse %s (run from the repository root)", path.c_str());
    REQUIRE(urdf_to_kdl(*model, fx.tree), "%s: URDF -> KDL conversion failed", name);
    REQUIRE(fx.tree.getNrOfJoints() == fx.m->n_joints, "%s: KDL has %u joints, the model %d", name,
            fx.tree.getNrOfJoints(), fx.m->n_joints);

    /* joint order: match KDL's q_nr to the model's order by joint name; the numbering must survive
     * the copy that every KDL solver makes of the tree */
    const auto by_name = joint_numbers(fx.tree);
    REQUIRE(by_name == joint_numbers(KDL::Tree(fx.tree)), "%s: KDL renumbers the joints of a copy", name);
    fx.q_nr.assign(fx.m->n_joints, 0u);
    std::vector<int> used(fx.m->n_joints, 0);
    for (int j = 0; j < fx.m->n_joints; j++) {
        auto it = by_name.find(fx.m->joint_names[j]);
        REQUIRE(it != by_name.end(), "%s: model joint %s not in the URDF", name, fx.m->joint_names[j]);
        const int type = it->second.second == KDL::Joint::RotAxis ? KS_JOINT_REVOLUTE : KS_JOINT_PRISMATIC;
        REQUIRE(type == fx.m->joints[j].type, "%s: joint %s has another type in the URDF", name,
                fx.m->joint_names[j]);
        fx.q_nr[j] = it->second.first;
        REQUIRE(fx.q_nr[j] < fx.m->n_joints && ++used[fx.q_nr[j]] == 1, "%s: bad KDL q_nr %u", name,
                fx.q_nr[j]);
    }

    /* EE i is the link named ee_names[i] (or, failing that, the child link of the joint of that name) */
    fx.ee_seg.clear();
    for (int i = 0; i < fx.m->n_ees; i++) {
        std::string seg = fx.m->ee_names[i];
        if (fx.tree.getSegment(seg) == fx.tree.getSegments().end()) {
            urdf::JointConstSharedPtr j = model->getJoint(seg);
            REQUIRE(j != nullptr, "%s: EE %s is neither a link nor a joint of the URDF", name, seg.c_str());
            seg = j->child_link_name;
        }
        REQUIRE(fx.tree.getSegment(seg) != fx.tree.getSegments().end(), "%s: no KDL segment %s", name,
                seg.c_str());
        fx.ee_seg.push_back(seg);
    }
    return true;
}

}  // namespace ks_kdl
