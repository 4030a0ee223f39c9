// The synchrony metrics of a run (docs/synchrony.md): when each EE arrives, the joint speed and
// acceleration used, and the internal error of the EEs that hold one object.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace ks {

struct InternalError {
    double max_mm = 0, rms_mm = 0, max_mrad = 0, rms_mrad = 0;  // worst pair of a held object
};

struct SynchronyMetrics {
    std::vector<std::optional<int>> arrival;  // per EE: periods to 1e-3 in the reach (the whole run if static)
    std::optional<int> arrival_spread;        // last EE's arrival minus the first's (all arrived)
    double peak_joint_speed = 0;              // rad/s (m/s), the whole run
    double peak_joint_accel = 0;              // rad/s^2 (m/s^2), the whole run
    std::optional<InternalError> internal;    // task phase; none when no EEs hold one object
};

class SynchronyMeter {
public:
    // groups: per EE, its held object (TaskMotion::ee_groups); dt: the period.
    SynchronyMeter(std::vector<int> groups, double dt);

    // One period: joint positions, per EE the weighted error norm, measured pose and target pose.
    void period(bool in_task, const std::vector<float> &q, const std::vector<float> &err_norm,
                const std::vector<Eigen::Isometry3d> &ee, const std::vector<Eigen::Isometry3d> &target);

    SynchronyMetrics result() const;

private:
    std::vector<int> groups_;
    double dt_;
    std::vector<std::vector<float>> q_;  // the last two periods' joints
    std::vector<int> last_bad_;          // per EE: the last reach period with an error >= 1e-3
    int reach_periods_ = 0;
    double peak_speed_ = 0, peak_accel_ = 0;
    long internal_n_ = 0;
    double max_mm_ = 0, sum_mm2_ = 0, max_mrad_ = 0, sum_mrad2_ = 0;
};

}  // namespace ks
