// The simulator's scenarios: robot, planner parameters, start configuration, task motion. The
// dual-arm tasks come from the task files host/tasks/*.json (task_path); the three-arm reach is here.
#pragma once

#include <string>
#include <vector>

#include "task_file.hpp"

extern "C" {
#include "ks_planner.h"
}

namespace ks {

struct Scenario {
    std::string name;         // three_arm_reach, carry, pliers, rudder
    std::string path;         // the task file it comes from ("" for three_arm_reach)
    std::string robot;        // URDF robot name
    ks_params params;         // method and network are set per run
    std::vector<float> start; // joint positions at period 0 (rad)
    TaskMotion task;          // the object motion; duration 0 = static targets
    int reach_periods_max;    // reach phase ends when every EE is within reach_tol, or after this many periods
    float reach_tol;          // weighted error norm that ends the reach phase
    int static_periods;       // static scenarios: periods simulated in all
};

// The paper's scenarios, in report order: three_arm_reach, carry, pliers, rudder. Throws
// TaskFileError when a task file is missing or wrong.
std::vector<Scenario> paper_scenarios();

// The paper's scenarios and the tasks of our own (wrench): what kinsync-sim runs by default.
std::vector<Scenario> all_scenarios();

// The scenario of a task file (load_task_for_robot).
Scenario task_scenario(const std::string &path);

// The four planner combinations, in report order: traditional, subbase, traditional+network, subbase+network.
struct Combination {
    std::string name;
    ks_method method;
    bool network;
};
const std::vector<Combination> &combinations();

}  // namespace ks
