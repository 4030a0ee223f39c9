// urdfgen: urdfdom parse, fixed-joint folding, joint/EE checks and the planar test.
#include "urdfgen.h"

#include "ks_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

static_assert(KS_MAX_JOINTS <= 127, "ks_joint.parent is an int8_t");

namespace urdfgen {

namespace {

// Collects urdfdom's console_bridge errors instead of printing them, for the duration of a parse.
class Capture : public console_bridge::OutputHandler {
public:
    Capture() : level_(console_bridge::getLogLevel())
    {
        console_bridge::useOutputHandler(this);
        console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    }
    ~Capture() override
    {
        console_bridge::setLogLevel(level_);
        console_bridge::restorePreviousOutputHandler();
    }
    void log(const std::string &text, console_bridge::LogLevel level, const char *, int) override
    {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
    }
    std::vector<std::string> errors;

private:
    console_bridge::LogLevel level_;
};

// urdfdom's messages joined into one line, attributed to the joint or link they name. Each is cut
// short: urdfdom quotes a whole vector, however long.
[[noreturn]] void fail_urdfdom(const std::vector<std::string> &errors)
{
    std::string text;
    for (const std::string &e : errors) text += (text.empty() ? "" : "; ") + excerpt(e, 200);
    if (text.empty()) text = "rejected the file without a message";
    std::string element = "robot";  // urdfdom names elements as "joint [NAME]" or "link [NAME]"
    for (const char *kind : {"joint", "link"}) {
        size_t at = text.find(std::string(kind) + " ["), end;
        if (at == std::string::npos || (end = text.find(']', at)) == std::string::npos) continue;
        size_t from = at + std::strlen(kind) + 2;
        element = std::string(kind) + " '" + text.substr(from, end - from) + "'";
        break;
    }
    throw InputError(element, "urdfdom: " + text, "fix the element urdfdom names");
}

Eigen::Isometry3d to_isometry(const urdf::Pose &p)
{
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized()
                     .toRotationMatrix();
    t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return t;
}

std::string num(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

bool fits_float(double v) { return std::isfinite(static_cast<float>(v)); }

// Checks one movable joint's axis and limits and fills the GenJoint fields that come from urdfdom.
GenJoint movable_joint(const urdf::Joint &uj, int parent, const Eigen::Isometry3d &origin)
{
    const std::string owner = "joint '" + uj.name + "'";
    GenJoint g;
    g.name = uj.name;
    g.parent = parent;
    g.prismatic = uj.type == urdf::Joint::PRISMATIC;
    g.origin = origin;
    // Any finite direction, as KDL reads it: stableNorm() neither overflows (1e200 0 0) nor underflows.
    Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    const double length = axis.stableNorm();
    if (!(length > 0))
        throw InputError(owner, "<axis> is the zero vector", "give the motion direction, e.g. <axis xyz=\"0 0 1\"/>");
    if (!std::isfinite(length))
        throw InputError(owner, "<axis> is longer than a double holds (" + num(axis.x()) + " " + num(axis.y()) + " " +
                                    num(axis.z()) + ")",
                         "give the motion direction as a unit vector, e.g. <axis xyz=\"0 0 1\"/>");
    g.axis = axis / length;
    const urdf::JointLimits &lim = *uj.limits;  // read_raw() made sure <limit> exists
    g.lower = lim.lower;
    g.upper = lim.upper;
    g.velocity = lim.velocity;
    const char *unit = g.prismatic ? "m" : "rad";
    if (!fits_float(g.lower) || !fits_float(g.upper) || !fits_float(g.velocity))
        throw InputError(owner, "a <limit> value does not fit in a float", "write limits in SI units (m, rad, s)");
    if (!(static_cast<float>(g.velocity) > 0.0f))
        throw InputError(owner, "<limit velocity=\"" + num(g.velocity) + "\"> must be > 0",
                         std::string("set the joint's top speed in ") + unit + "/s");
    if (!(static_cast<float>(g.lower) < static_cast<float>(g.upper)))
        throw InputError(owner,
                         "<limit> lower " + num(g.lower) + " is not below upper " + num(g.upper),
                         std::string("write lower < upper, in ") + unit);
    for (int i = 0; i < 3; i++)
        if (!fits_float(origin.translation()[i]))
            throw InputError(owner, "origin translation does not fit in a float", "write lengths in meters");
    return g;
}

// True when frame t keeps the xy plane: rotation about z only, no z translation.
bool planar_frame(const Eigen::Isometry3d &t)
{
    const double eps = 1e-9;
    const Eigen::Matrix3d &r = t.linear();
    return std::abs(r(0, 2)) < eps && std::abs(r(1, 2)) < eps && std::abs(r(2, 0)) < eps &&
           std::abs(r(2, 1)) < eps && std::abs(r(2, 2) - 1.0) < eps && std::abs(t.translation().z()) < eps;
}

bool planar_model(const GenModel &m)
{
    const double eps = 1e-9;
    for (const GenJoint &j : m.joints) {
        if (!planar_frame(j.origin)) return false;
        bool in_plane = j.prismatic ? std::abs(j.axis.z()) < eps
                                    : std::abs(j.axis.x()) < eps && std::abs(j.axis.y()) < eps;
        if (!in_plane) return false;
    }
    for (const GenEe &e : m.ees)
        if (!planar_frame(e.offset)) return false;
    return true;
}

}  // namespace

GenModel build_model(const std::string &xml, const RawRobot &raw, const std::vector<std::string> &ee_links)
{
    std::vector<size_t> order = tree_order(raw);  // before urdfdom: it misreports some of these errors
    urdf::ModelInterfaceSharedPtr um;
    {
        Capture capture;
        um = urdf::parseURDF(xml);
        if (!um) fail_urdfdom(capture.errors);
    }

    GenModel m;
    m.name = raw.name;
    // Every link is rigidly attached to the frame of one movable joint (-1: the base) at an offset.
    std::map<std::string, int> carrier;
    std::map<std::string, Eigen::Isometry3d> offset;
    const std::string &root = um->getRoot()->name;
    carrier[root] = -1;
    offset[root] = Eigen::Isometry3d::Identity();
    for (size_t i : order) {
        const RawJoint &rj = raw.joints[i];
        const urdf::Joint &uj = *um->getJoint(rj.name);
        Eigen::Isometry3d t = offset.at(rj.parent) * to_isometry(uj.parent_to_joint_origin_transform);
        if (rj.type == "fixed") {
            carrier[rj.child] = carrier.at(rj.parent);
            offset[rj.child] = t;
            continue;
        }
        if (m.joints.size() >= KS_MAX_JOINTS)
            throw InputError("joint '" + rj.name + "'",
                             "movable joint number " + std::to_string(m.joints.size() + 1) + " exceeds KS_MAX_JOINTS = " +
                                 std::to_string(KS_MAX_JOINTS),
                             "use fewer movable joints, or raise KS_MAX_JOINTS in firmware/core/ks_model.h");
        m.joints.push_back(movable_joint(uj, carrier.at(rj.parent), t));
        carrier[rj.child] = static_cast<int>(m.joints.size()) - 1;
        offset[rj.child] = Eigen::Isometry3d::Identity();
    }
    if (m.joints.empty())
        throw InputError("robot '" + raw.name + "'", "has no movable joint: the planner would have nothing to move",
                         "add a revolute or prismatic joint");

    std::vector<std::string> ees = ee_links;
    if (ees.empty()) {
        std::set<std::string> parents;
        for (const RawJoint &j : raw.joints) parents.insert(j.parent);
        for (const std::string &l : raw.links)
            if (!parents.count(l)) ees.push_back(l);
    }
    std::set<std::string> seen;
    for (const std::string &l : ees) {
        std::string owner = (ee_links.empty() ? "link '" : "--ee link '") + l + "'";
        if (!carrier.count(l))
            throw InputError(owner, "no such link in the URDF", "name an existing link");
        if (!seen.insert(l).second) throw InputError(owner, "listed twice", "name each end-effector once");
        if (m.ees.size() >= KS_MAX_EES)
            throw InputError(owner,
                             "end-effector number " + std::to_string(m.ees.size() + 1) + " exceeds KS_MAX_EES = " +
                                 std::to_string(KS_MAX_EES),
                             "choose the end-effectors with --ee, or raise KS_MAX_EES in firmware/core/ks_model.h");
        for (int i = 0; i < 3; i++)
            if (!fits_float(offset.at(l).translation()[i]))
                throw InputError(owner, "offset translation does not fit in a float", "write lengths in meters");
        m.ees.push_back(GenEe{l, carrier.at(l), offset.at(l)});
    }
    m.task_dim = planar_model(m) ? 3 : 6;
    return m;
}

}  // namespace urdfgen
