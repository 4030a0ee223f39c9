// Smooths each object frame's poses before they are published: an alpha-beta filter (constant
// velocity) on position and on rotation. The firmware extrapolates a frame's two newest poses to
// each SYNC at constant velocity; from raw detections at 5 Hz that velocity carried twice the
// pose noise over the pose period, and the targets jumped by several times the detection's jitter
// (docs/vision.md). Exact for constant velocity; lags an acceleration a by a dt^2 / beta.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "detection.hpp"

namespace ks::vision {

class PoseFilter {
public:
    static constexpr double kAlpha = 0.5, kBeta = 0.25;
    // n_frames object frames; a gap longer than restart_us (a drop-out) starts a frame afresh.
    PoseFilter(size_t n_frames, int64_t restart_us);
    // d's pose (captured at stamp_us) becomes the frame's filtered pose. Only good poses: a
    // flagged one (quality 0) passes unchanged and leaves the frame's state alone.
    void update(Detection &d, int64_t stamp_us);

private:
    struct State {
        bool have = false;
        int64_t stamp_us = 0;
        Eigen::Vector3d p, v;      // m, m/s
        Eigen::Matrix3d r;
        Eigen::Vector3d w;         // rad/s, base frame
    };
    std::vector<State> states_;
    int64_t restart_us_;
};

}  // namespace ks::vision
