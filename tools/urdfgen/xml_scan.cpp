// urdfgen: checks on the raw XML (tinyxml), before urdfdom sees it: syntax, names, joint types,
// numbers, and the shape of the link tree. urdfdom keeps joints in a std::map (no file order),
// words several of these errors misleadingly and silently accepts a link with two parents.
#include "urdfgen.h"

#include <tinyxml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

namespace urdfgen {

bool is_c_identifier(const std::string &s)
{
    if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
    for (char c : s) {
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
        if (!ok) return false;
    }
    return true;
}

std::string printable(const std::string &s)
{
    std::string out;
    for (unsigned char c : s) {
        if (c >= 0x20 && c != 0x7f) {
            out += static_cast<char>(c);
        } else {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02X", c);
            out += hex;
        }
    }
    return out;
}

std::string excerpt(const std::string &s, size_t keep)
{
    return s.size() <= keep ? s : s.substr(0, keep) + "... (" + std::to_string(s.size()) + " characters)";
}

namespace {

std::string quoted(const char *kind, const std::string &name) { return std::string(kind) + " '" + name + "'"; }

// Attributes that hold numbers in the URDF elements urdfdom reads.
const std::set<std::string> kNumericAttributes = {
    "xyz", "rpy", "lower", "upper", "velocity", "effort", "damping", "friction", "value",
    "ixx", "ixy", "ixz", "iyy", "iyz", "izz", "size", "radius", "length", "scale", "rgba",
    "multiplier", "offset", "soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity",
    "rising", "falling"};

// Every number in the numeric attributes of e and its descendants must be finite. Linear in the
// attribute's length: the message naming it is built only on error. Recursive: read_raw() has
// refused nesting deeper than kMaxXmlDepth.
void check_numbers(const TiXmlElement *e, const std::string &owner)
{
    for (const TiXmlAttribute *a = e->FirstAttribute(); a; a = a->Next()) {
        if (!kNumericAttributes.count(a->Name())) continue;
        auto fail = [&](const std::string &tok, const char *problem, const char *fix) {
            throw InputError(owner, "<" + e->ValueStr() + " " + a->Name() + "=\"" + excerpt(a->ValueStr()) + "\">: '" +
                                        excerpt(tok) + "' " + problem, fix);
        };
        std::istringstream tokens(a->ValueStr());
        std::string tok;
        while (tokens >> tok) {
            char *end = nullptr;
            double v = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end != '\0') fail(tok, "is not a number", "write decimal numbers separated by spaces");
            if (!std::isfinite(v)) fail(tok, "is not a finite number", "write a finite value in meters or radians");
        }
    }
    for (const TiXmlElement *c = e->FirstChildElement(); c; c = c->NextSiblingElement()) check_numbers(c, owner);
}

std::string required_attribute(const TiXmlElement *e, const char *attr, const std::string &owner)
{
    const char *v = e->Attribute(attr);
    if (!v || !*v)
        throw InputError(owner, "<" + e->ValueStr() + "> has no " + attr + " attribute",
                         std::string("add ") + attr + "=\"...\"");
    return v;
}

// The link named by <parent link="..."/> or <child link="..."/> of joint j.
std::string joint_link(const TiXmlElement *j, const char *which, const std::string &owner)
{
    const TiXmlElement *e = j->FirstChildElement(which);
    if (!e)
        throw InputError(owner, std::string("has no <") + which + "> element",
                         std::string("add <") + which + " link=\"LINK\"/>");
    return required_attribute(e, "link", owner);
}

void check_joint_type(const RawJoint &j, const std::string &owner)
{
    if (j.type == "revolute" || j.type == "prismatic" || j.type == "fixed") return;
    if (j.type == "continuous")
        throw InputError(owner, "type 'continuous' is not supported",
                         "use type=\"revolute\" with <limit lower=\"-3.14159265\" upper=\"3.14159265\" .../>");
    if (j.type == "floating")
        throw InputError(owner, "type 'floating' is not supported",
                         "the planner needs a fixed base: make the floating body the root link, "
                         "or use three prismatic and three revolute joints");
    if (j.type == "planar")
        throw InputError(owner, "type 'planar' is not supported",
                         "use two prismatic joints in the plane followed by one revolute joint");
    throw InputError(owner, "unknown type '" + j.type + "'", "use revolute, prismatic or fixed");
}

}  // namespace

RawRobot read_raw(const std::string &xml)
{
    check_depth(xml);
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
        std::ostringstream where;
        where << "XML line " << doc.ErrorRow() << ", column " << doc.ErrorCol();
        throw InputError(where.str(), std::string("malformed XML: ") + doc.ErrorDesc(), "fix the XML syntax");
    }
    const TiXmlElement *root = doc.RootElement();
    if (!root || root->ValueStr() != "robot")
        throw InputError(root ? "element <" + root->ValueStr() + ">" : "document", "the root element is not <robot>",
                         "a URDF file has one <robot name=\"...\"> element");
    RawRobot raw;
    const char *name = root->Attribute("name");
    raw.name = name ? name : "";
    if (!is_c_identifier(raw.name))
        throw InputError(quoted("robot", raw.name), "the name is not a valid C identifier",
                         "use letters, digits and '_', not starting with a digit: it becomes ks_robot_<name>");

    std::set<std::string> link_names, joint_names;
    for (const TiXmlElement *e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
        if (e->ValueStr() == "link") {
            std::string n = required_attribute(e, "name", "link #" + std::to_string(raw.links.size() + 1));
            if (!link_names.insert(n).second)
                throw InputError(quoted("link", n), "the name is used twice", "give every link its own name");
            check_numbers(e, quoted("link", n));
            raw.links.push_back(n);
        } else if (e->ValueStr() == "joint") {
            RawJoint j;
            j.name = required_attribute(e, "name", "joint #" + std::to_string(raw.joints.size() + 1));
            std::string owner = quoted("joint", j.name);
            if (!joint_names.insert(j.name).second)
                throw InputError(owner, "the name is used twice", "give every joint its own name");
            j.type = required_attribute(e, "type", owner);
            check_joint_type(j, owner);
            j.parent = joint_link(e, "parent", owner);
            j.child = joint_link(e, "child", owner);
            j.has_limit = e->FirstChildElement("limit") != nullptr;
            if (j.type != "fixed" && !j.has_limit)
                throw InputError(owner, j.type + " joint has no <limit>",
                                 "add <limit lower=\"..\" upper=\"..\" velocity=\"..\" effort=\"..\"/>");
            check_numbers(e, owner);
            raw.joints.push_back(j);
        }
    }
    if (raw.links.empty())
        throw InputError(quoted("robot", raw.name), "has no <link>", "describe at least the base link");
    for (const RawJoint &j : raw.joints) {
        if (!link_names.count(j.parent))
            throw InputError(quoted("joint", j.name), "parent link '" + j.parent + "' does not exist",
                             "add <link name=\"" + j.parent + "\"/> or fix the name");
        if (!link_names.count(j.child))
            throw InputError(quoted("joint", j.name), "child link '" + j.child + "' does not exist",
                             "add <link name=\"" + j.child + "\"/> or fix the name");
    }
    return raw;
}

std::vector<size_t> tree_order(const RawRobot &raw)
{
    std::map<std::string, size_t> parent_joint;  // link -> the joint whose child it is
    std::map<std::string, std::vector<size_t>> child_joints;  // link -> joints whose parent it is, file order
    for (size_t i = 0; i < raw.joints.size(); i++) {
        const RawJoint &j = raw.joints[i];
        auto [it, fresh] = parent_joint.emplace(j.child, i);
        if (!fresh)
            throw InputError(quoted("joint", j.name),
                             "child link '" + j.child + "' already has parent joint '" + raw.joints[it->second].name + "'",
                             "a URDF is a tree: give every link at most one parent joint");
        child_joints[j.parent].push_back(i);
    }
    std::vector<std::string> roots;
    for (const std::string &l : raw.links)
        if (!parent_joint.count(l)) roots.push_back(l);
    if (roots.empty())
        throw InputError(quoted("robot", raw.name), "no root link: every link has a parent, the joints form a loop",
                         "remove the joint that closes the loop");
    if (roots.size() > 1)
        throw InputError(quoted("link", roots[1]), "second root link besides '" + roots[0] + "'",
                         "connect it to the tree with a joint, or remove it");

    // Depth-first from the root; each link has one parent, so each is pushed once. A joint is
    // recorded when its child link is popped: preorder, children in file order.
    std::vector<size_t> order;
    std::set<std::string> reached;
    std::vector<std::string> stack = {roots[0]};
    while (!stack.empty()) {
        std::string link = stack.back();
        stack.pop_back();
        reached.insert(link);
        if (link != roots[0]) order.push_back(parent_joint.at(link));
        const std::vector<size_t> &kids = child_joints[link];
        for (auto k = kids.rbegin(); k != kids.rend(); ++k) stack.push_back(raw.joints[*k].child);
    }
    for (const std::string &l : raw.links) {
        if (reached.count(l)) continue;
        // l has a parent but the root does not reach it: follow parents until one repeats.
        std::string cycle, at = l;
        std::set<std::string> seen;
        while (seen.insert(at).second) at = raw.joints[parent_joint.at(at)].parent;
        std::string start = at;
        do {
            const RawJoint &pj = raw.joints[parent_joint.at(at)];
            cycle += (cycle.empty() ? "'" : ", '") + pj.name + "'";
            at = pj.parent;
        } while (at != start);
        throw InputError(quoted("joint", raw.joints[parent_joint.at(start)].name),
                         "joints " + cycle + " form a loop not connected to root link '" + roots[0] + "'",
                         "a URDF is a tree: remove the joint that closes the loop");
    }
    return order;
}

}  // namespace urdfgen
