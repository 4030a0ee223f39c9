// Object motions of cooperative tasks as rigid-body motions of object frames, and the
// EE targets they drive (paper eq. 1: target = object frame * grasp offset).
// Shared by the simulator and the task generator: one implementation.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ks {

// How an object frame moves along its out-and-back path: at constant speed, reversing at once (the
// paper's triangle), or smoothly, at rest at the start and at every reversal (same path, same time).
enum class MotionProfile { Triangle, MinJerk, Cosine };

// The profile a task file names ("triangle", "minjerk", "cosine"); false when it names none.
bool parse_motion_profile(const std::string &name, MotionProfile &p);
const char *motion_profile_name(MotionProfile p);

// One object frame: starts at `start` and moves back and forth: for half a period it rotates about
// `axis` (base frame, through the frame origin) and translates, as far as `rot_rate` and `lin_vel` take
// it in that half period at constant speed, then retraces the same path for the other half; `profile`
// says how the path is timed.
struct FrameMotion {
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double rot_rate = 0.0;                              // rad/s while moving out
    Eigen::Vector3d lin_vel = Eigen::Vector3d::Zero();  // m/s while moving out
    double period = 0.0;                                // s; 0 = the frame stays at start
    MotionProfile profile = MotionProfile::Triangle;

    // Frame pose at task time tau (s); tau <= 0 gives start.
    Eigen::Isometry3d at(double tau) const;
};

// Which object frame drives an EE, and the EE target in that frame.
struct Grasp {
    int frame = 0;
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
};

struct TaskMotion {
    std::vector<FrameMotion> frames;
    std::vector<Grasp> grasps;  // one per EE, in the robot's EE order
    double duration = 0.0;      // s of motion after the reach phase
    bool holds = true;          // EEs on one frame hold one object (false: the frame only places targets)
    std::vector<std::vector<int>> couplings;  // frames that are parts of one object (the pliers' handles)

    // Target of EE `ee` at task time tau.
    Eigen::Isometry3d target(int ee, double tau) const;

    // Per EE, the object it holds with others (the sync method's groups, 1..): EEs on one frame, or on
    // frames of one coupling; 0 for an EE that holds nothing with another.
    std::vector<int> ee_groups() const;
};

// Grasp whose target at tau = 0 is `init` (base frame) on frame `frame` of `task`.
Grasp grasp_at(const TaskMotion &task, int frame, const Eigen::Isometry3d &init);

// Pose from position and rotation vector (the paper's t_i = (Q_i, f_i psi_i)).
Eigen::Isometry3d pose_from_rotvec(const Eigen::Vector3d &p, const Eigen::Vector3d &rv);

// Rotation vector (angle in [0, pi]) of a rotation.
Eigen::Vector3d rotvec_of(const Eigen::Matrix3d &r);

}  // namespace ks
