// Shared by the vision tests: the carry task and the synthetic camera, loaded from the repository.
#pragma once

#include <cmath>

#include "camera_model.hpp"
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

}  // namespace vt
