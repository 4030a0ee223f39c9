// Readers of task-file fields shared by the files of the task-file parser (task_file.cpp,
// task_vision.cpp); everything else reads task files through task_file.hpp.
#pragma once

#include <Eigen/Geometry>

#include "json_fields.hpp"
#include "task_motion.hpp"
#include "task_vision.hpp"

namespace ks {

// A pose {position, rotvec or quaternion}.
Eigen::Isometry3d read_task_pose(const jsonf::Field &f);

// The "vision" section; frames checks the object frame ids and gives the default speed limits.
TaskVision read_task_vision(const jsonf::Field &f, const std::vector<FrameMotion> &frames);

}  // namespace ks
