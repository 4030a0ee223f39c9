// Task files (host/tasks/*.json): which object frame drives which EE, grasp offsets, start
// configuration, object motion and planner gains of one cooperative task. Read by the simulator,
// the task generator and the gateway: one format, one parser. docs/tasks.md describes the fields.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "task_motion.hpp"
#include "task_vision.hpp"

extern "C" {
#include "ks_planner.h"
}

namespace ks {

// A task file that cannot be used; what() names the file, the field and what is expected there,
// e.g. "host/tasks/carry.json: ees[1].frame: expected an object frame id 0..0, got 3".
struct TaskFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The pose rates a task's pose_rate and the tools' --rate take (Hz): at least one pose in 10 s, the
// longest pose timeout of the gateway and the firmware (--pose-timeout 10000 ms).
constexpr double kPoseRateMinHz = 0.1, kPoseRateMaxHz = 1000.0;

// Planner settings the gateway sends to the firmware (LINK_COMMAND set mode / set parameter).
struct FirmwareGains {
    ks_method method = KS_METHOD_SUBBASE;
    bool network = true;
    float mu = 0.02f, lambda = 0.01f, subbase_gain = 5.0f, network_eta = 0.03f;
};

struct TaskFile {
    std::string path;           // as given to load_task_file
    std::string name;           // carry, pliers, rudder, wrench, ...
    std::string description;    // one line for people (optional in the file)
    std::string robot;          // URDF robot name (dual_arm_13)
    TaskMotion task;            // object frames, grasps (one per EE, in the robot's EE order), duration
    std::vector<float> start;   // joint positions at start (rad), one per joint
    ks_params sim_params;       // the simulator's planner parameters (paper units and period)
    FirmwareGains firmware;     // what the gateway sets on the firmware
    float reach_tol = 1e-3f;    // weighted error norm that ends the reach phase
    int reach_periods_max = 0;  // simulator: reach phase cut after this many periods
    double rate_hz = 30.0;      // object pose rate of the task generator
    TaskVision vision;          // markers and colour balls on the object frames (optional)
};

// Reads and checks a task file; throws TaskFileError. robot_joints/robot_ees > 0: the robot's sizes,
// checked against start and ees.
TaskFile load_task_file(const std::string &path, int robot_joints = 0, int robot_ees = 0);

// Same for the generated robot the file names (firmware/robots/, ks_robot_find; task_robot.cpp):
// an unknown robot, sizes that differ from it or a start outside its joint limits is an error.
TaskFile load_task_for_robot(const std::string &path);

// Path of the shipped task `name`: $KINSYNC_TASKS/name.json when that variable is set, else
// <repo>/host/tasks/name.json (the directory the build was made from).
std::string task_path(const std::string &name);

}  // namespace ks
