// One simulated run: a scenario, a planner combination and a joint model, period by period.
#pragma once

#include <cstdio>
#include <optional>
#include <vector>

#include "joint_model.hpp"
#include "scenarios.hpp"
#include "synchrony.hpp"

namespace ks {

struct RunMetrics {
    int periods = 0;
    int reach_periods = 0;                      // periods before the task started
    bool reach_converged = false;
    int rejected = 0;                           // periods the planner refused (status != ok)
    float min_vel_scale = 1.0f;                 // smallest velocity-limit scale seen
    int clamped_periods = 0;                    // periods with a joint held at a position limit
    std::vector<std::optional<int>> periods_to_tol;  // static: first k from which |e_i| < 1e-3 for good
    std::vector<double> max_pos_err;            // task phase, m
    std::vector<double> max_rot_err;            // task phase, rad
    double max_velocity_error_gap = 0.0;        // task phase: max over periods of max_i w_i - min_i w_i
    SynchronyMetrics synchrony;                 // arrival, joint speed and acceleration, internal error
};

// Pose as the planner takes it (float position and rotation vector), and back.
ks_pose to_pose(const Eigen::Isometry3d &f);
Eigen::Isometry3d to_frame(const ks_pose &p);

// Periods of a task phase at the most: as many as a reach phase may take (reach.periods_max).
constexpr int kMaxTaskPeriods = 10000000;

// Periods of sc's task phase; throws TaskFileError when its duration holds more than kMaxTaskPeriods.
int task_periods(const Scenario &sc);

// Runs scenario sc with combination c; writes one CSV row per period to csv when not null.
RunMetrics run(const Scenario &sc, const Combination &c, JointModel jm, std::FILE *csv);

}  // namespace ks
