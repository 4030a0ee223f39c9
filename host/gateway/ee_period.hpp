// EE_STATE of one period: each EE's pose by forward kinematics (ks_fk) of the drives' positions, its
// target at the period's instant by the firmware's rule (docs/firmware.md#targets: the two newest
// valid poses of its frame extrapolated, times the grasp offset; the firmware's ks_targets_at), the
// errors between them, and velocities: the EE's from its poses of successive periods, the target's
// from the two newest poses of its object frame (over their stamps).
// Target fields, errors and the target velocity are NaN until the EE's object frame has a pose; the
// target velocity is 0 while it has one, the EE velocity 0 in the first period.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "kinsync/ks_ee_state_t.hpp"
#include "pose_forward.hpp"
#include "task_motion.hpp"

extern "C" {
#include "ks_model.h"
}

namespace ks::gw {

// Linear (m/s) and angular (rad/s, base frame) velocity that takes pose a to pose b in dt_s seconds.
Eigen::Matrix<double, 6, 1> twist_between(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, double dt_s);

class EePeriod {
public:
    // grasps: one per EE of m, in the robot's EE order.
    EePeriod(const ks_model *m, std::vector<Grasp> grasps);

    // The EE state at host time t (us) for joint positions q (one per joint of m) and the object
    // frames' poses. seq is left unset.
    kinsync::ks_ee_state_t update(const std::vector<double> &q, int64_t t, const std::vector<FrameTrack> &frames);

private:
    const ks_model *m_;
    std::vector<Grasp> grasps_;
    bool have_prev_ = false;
    int64_t prev_t_ = 0;
    std::vector<Eigen::Isometry3d> prev_;
};

}  // namespace ks::gw
