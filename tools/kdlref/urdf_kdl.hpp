// Orocos KDL as a reference for the planner core: a KDL::Tree built from the same URDF file
// (urdfdom parser, own urdf -> KDL conversion, no kdl_parser) and the index maps between the tree
// and a generated ks_model. Used by the tests and by make bench.
#pragma once

#include <string>
#include <vector>

#include <kdl/tree.hpp>

extern "C" {
#include "ks_model.h"
}

namespace ks_kdl {

// One robot: model from the registry, tree from its URDF, and the index maps between them.
struct RobotTree {
    const ks_model *m = nullptr;
    KDL::Tree tree;
    std::vector<unsigned> q_nr;       // model joint j -> KDL q index
    std::vector<std::string> ee_seg;  // model EE i -> KDL segment name
};

// Loads robot `name` (registry + firmware/robots/<name>.urdf, read from the repository root).
// Returns false with the reason in why.
bool load_robot_tree(const char *name, RobotTree &out, std::string &why);

}  // namespace ks_kdl
