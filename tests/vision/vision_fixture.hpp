// Shared by the vision tests: the carry task and the synthetic camera, loaded from the repository.
#pragma once

#include <cmath>

#include <algorithm>
#include <vector>

#include "camera_model.hpp"
#include "detection.hpp"
#include "frame.hpp"
#include "options.hpp"
#include "task_file.hpp"

namespace vt {

inline ks::TaskFile carry() { return ks::load_task_for_robot(ks::task_path("carry")); }
inline ks::vision::CameraModel synthetic_camera() { return ks::vision::load_camera(ks::vision::synthetic_camera_file(), true); }

// Position (m) and rotation (rad) between two poses.
inline double pos_err(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b) { return (a.translation() - b.translation()).norm(); }
inline double rot_err(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b)
{
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Worst errors of a detector's object frame 0 over a sequence of synthetic frames.
struct Errors {
    int frames = 0, detected = 0;
    double pos_max = 0, rot_max = 0, quality_min = 1;

    void add(const std::vector<ks::vision::Detection> &d, const ks::vision::Frame &f)
    {
        frames++;
        if (d.empty()) return;
        detected++;
        pos_max = std::max(pos_max, pos_err(d[0].pose, f.truth[0]));
        rot_max = std::max(rot_max, rot_err(d[0].pose, f.truth[0]));
        quality_min = std::min(quality_min, double(d[0].quality));
    }
};

}  // namespace vt
