// Detections of one camera frame as the LCM OBJECT_POSES message (docs/lcm.md), source "vision".
#pragma once

#include <cstdint>
#include <vector>

#include "detection.hpp"
#include "kinsync/ks_object_poses_t.hpp"

namespace ks::vision {

// One frame per detection, stamped with the capture time; orientations as unit quaternions
// w, x, y, z with w >= 0; utime is the publish time now_us.
kinsync::ks_object_poses_t poses_message(const std::vector<Detection> &dets, int64_t capture_us, int32_t seq, int64_t now_us);

}  // namespace ks::vision
