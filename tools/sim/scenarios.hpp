// The paper's scenarios: robot, planner parameters (Tables 3, 5, 6), start configuration, task motion.
#pragma once

#include <string>
#include <vector>

#include "task_motion.hpp"

extern "C" {
#include "ks_planner.h"
}

namespace ks {

struct Scenario {
    std::string name;         // three_arm_reach, carry, pliers, rudder
    std::string robot;        // URDF robot name
    ks_params params;         // method and network are set per run
    std::vector<float> start; // joint positions at period 0 (rad)
    TaskMotion task;          // the object motion; duration 0 = static targets
    int reach_periods_max;    // reach phase ends when every EE is within reach_tol, or after this many periods
    float reach_tol;          // weighted error norm that ends the reach phase
    int static_periods;       // static scenarios: periods simulated in all
};

// All scenarios, in report order.
std::vector<Scenario> paper_scenarios();

// The four planner combinations, in report order: traditional, subbase, traditional+network, subbase+network.
struct Combination {
    std::string name;
    ks_method method;
    bool network;
};
const std::vector<Combination> &combinations();

}  // namespace ks
