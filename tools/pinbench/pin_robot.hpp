// A robot as a Pinocchio model, built by Pinocchio's own URDF parser from the same URDF file as the
// generated ks_model, with the index maps between the two (by joint and EE name).
#pragma once

#include <string>
#include <vector>

#include <pinocchio/multibody/model.hpp>

extern "C" {
#include "ks_model.h"
}

namespace ks_pin {

struct PinRobot {
    const ks_model *m = nullptr;
    pinocchio::Model model;                       // double; model.cast<float>() for the float step
    std::vector<int> q_idx;                       // model joint j -> Pinocchio q (and v) index
    std::vector<pinocchio::FrameIndex> ee_frame;  // model EE i -> Pinocchio frame
};

// Loads robot `name` (registry + firmware/robots/<name>.urdf, read from the repository root).
// Returns false with the reason in why.
bool load_pin_robot(const char *name, PinRobot &out, std::string &why);

}  // namespace ks_pin
