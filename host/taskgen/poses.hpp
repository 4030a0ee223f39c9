// What kinsync-taskgen publishes: the object frames of a task as one OBJECT_POSES message, and the
// task time of a run that holds the start poses before the motion (the reach phase).
#pragma once

#include <cstdint>

#include "kinsync/ks_object_poses_t.hpp"
#include "task_motion.hpp"

namespace ks {

// Every object frame of `task` at task time tau, stamped stamp_us (host CLOCK_MONOTONIC, us, the
// generation instant, as a camera stamps its capture), quality 1, source "taskgen". Orientations
// are unit quaternions w, x, y, z with w >= 0.
kinsync::ks_object_poses_t object_poses(const TaskMotion &task, double tau, int64_t stamp_us, int32_t seq);

// Task time t_run seconds after the generator started, when it holds the start poses for hold
// seconds first: 0 during the hold, then the time since the hold ended.
double task_time(double t_run, double hold);

}  // namespace ks
