// urdfgen: URDF -> constant C tables (ks_model, firmware/core/ks_model.h). Shared declarations.
#ifndef URDFGEN_H
#define URDFGEN_H

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

namespace urdfgen {

// Bad input. what() is "ELEMENT: what is wrong (how to fix)"; main() prefixes "urdfgen: FILE: ".
// s with control bytes (NUL, newlines, ...) written as \xNN: a message quotes the file's own bytes
std::string printable(const std::string &s);

struct InputError : std::runtime_error {
    InputError(const std::string &element, const std::string &problem, const std::string &fix)
        : std::runtime_error(printable(element + ": " + problem) + " (" + fix + ")") {}
};

// OUT.c cannot be written. what() is "what failed: why (how to fix)"; main() prefixes "urdfgen: OUT.c: ".
struct WriteError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A larger input file is refused unread (/dev/zero would fill the memory).
constexpr size_t kMaxUrdfBytes = size_t(16) << 20;

// The whole file at path; throws InputError when it cannot be read or exceeds kMaxUrdfBytes.
std::string read_file(const std::string &path);

// Writes text to path through path.tmp, renamed onto path when complete: a failed run leaves
// neither a partial OUT.c nor the temporary. Throws WriteError.
void write_file(const std::string &path, const std::string &text);

// One <joint> element as written in the file.
struct RawJoint {
    std::string name, type, parent, child;
    bool has_limit = false;
};

// The parts of the URDF that urdfdom does not keep (file order) or does not check.
struct RawRobot {
    std::string name;
    std::vector<std::string> links;  // file order
    std::vector<RawJoint> joints;    // file order
};

// One movable joint of the generated model (ks_joint).
struct GenJoint {
    std::string name;
    int parent = -1;
    bool prismatic = false;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double lower = 0, upper = 0, velocity = 0;
};

// One end-effector of the generated model (ks_ee).
struct GenEe {
    std::string name;
    int parent = -1;
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
};

// Everything the C writer needs.
struct GenModel {
    std::string name;
    std::vector<GenJoint> joints;
    std::vector<GenEe> ees;
    int task_dim = 6;
};

// Elements nested deeper than this are refused (check_depth); a URDF needs about 5 levels.
constexpr size_t kMaxXmlDepth = 64;

// Throws InputError, naming the XML line, when elements nest deeper than kMaxXmlDepth. Runs
// before any parser: tinyxml's recursion would overflow the stack.
void check_depth(const std::string &xml);

// s, or its first `keep` characters and its length when it is longer: what a message quotes of a value.
std::string excerpt(const std::string &s, size_t keep = 40);

// True when s is a valid C identifier.
bool is_c_identifier(const std::string &s);

// Parses the XML with tinyxml and runs the checks that need the raw text or the file order.
RawRobot read_raw(const std::string &xml);

// Orders the joints depth-first from the root link (children in file order) after checking that
// the links form one tree; returns indices into raw.joints.
std::vector<size_t> tree_order(const RawRobot &raw);

// Parses the XML with urdfdom and builds the model; ee_links empty = every leaf link in file order.
GenModel build_model(const std::string &xml, const RawRobot &raw, const std::vector<std::string> &ee_links);

// The float a table holds for v: values within 1e-12 of zero (e.g. cos of a decimal pi/2, ~6e-17) are 0,
// residue of the decimal angles in the URDF, not geometry.
float table_float(double v);

// table_float(v) as the shortest C float literal that reads back as the same float.
std::string c_float(double v);

// The robot's specialised kinematics (ks_kin_ops): straight-line C with the model's constants folded,
// defining the static const ks_kin_ops `ops` that model_to_c's table points at.
std::string kin_to_c(const GenModel &m, const std::string &ops);

// Writes the C definition of ks_robot_<name>; source is quoted in the header comment.
std::string model_to_c(const GenModel &m, const std::string &source);

// Writes the registry ks_robots[] / ks_robot_find() over the given robot names.
std::string registry_to_c(const std::vector<std::string> &names);

}  // namespace urdfgen

#endif
