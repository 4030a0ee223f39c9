// One camera frame as kinsync-vision's sources deliver it.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace ks::vision {

struct Frame {
    cv::Mat image;       // 8-bit, grey (1 channel) or BGR (3)
    cv::Mat depth;       // CV_32F, metres along the optical axis (0: none there); empty: no depth camera
    int64_t stamp_us = 0;  // capture time, host CLOCK_MONOTONIC
    int64_t index = 0;     // 0, 1, ... per source
    // Synthetic camera only: the true pose of every object frame at the capture instant (base frame).
    std::vector<Eigen::Isometry3d> truth;
};

}  // namespace ks::vision
