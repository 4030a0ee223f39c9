// Flags poses that jump faster than the task allows: a step from a frame's last good pose must
// stay within max_speed * dt + a noise allowance (position and rotation). A flagged pose is
// published with quality 0 (the gateway forwards none of those), never as good. A frame's first
// pose is taken as good; kReacquire flagged poses in a row that agree with each other are a new
// good track (a wrong pose taken as good would otherwise lock every later one out).
#pragma once

#include <cstdint>
#include <vector>

#include "detection.hpp"
#include "task_vision.hpp"

namespace ks::vision {

class PoseGate {
public:
    static constexpr int kReacquire = 3;
    static constexpr double kNoisePos = 0.005, kNoiseRot = 0.05;  // m, rad: a detection's jitter

    PoseGate(const TaskVision &vision, size_t n_frames);
    // True if d (captured at stamp_us) is good; false: flagged (its quality set to 0).
    bool check(Detection &d, int64_t stamp_us);

private:
    struct Track {
        bool have = false;
        Eigen::Isometry3d pose;
        int64_t stamp_us = 0;
        int run = 0;  // consecutive flagged poses, each within the limits of the one before
        Eigen::Isometry3d cand;
        int64_t cand_stamp_us = 0;
    };
    bool within(int frame, const Eigen::Isometry3d &from, int64_t from_us, const Eigen::Isometry3d &to, int64_t to_us) const;

    const TaskVision &vision_;
    std::vector<Track> tracks_;
};

}  // namespace ks::vision
