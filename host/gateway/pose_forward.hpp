// OBJECT_POSES -> host link: checks every frame of a message, keeps the two newest valid poses of each
// object frame (the EE targets of EE_STATE) and turns the usable ones into ks_link_pose (rotation
// vector, firmware-time stamp, quality 0..255) for ks_link_enc_pose.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "clock_map.hpp"
#include "counters.hpp"

extern "C" {
#include "ks_link.h"
}

namespace ks::gw {

struct PoseLimits {
    double quat_tol = 1e-3;          // | |q| - 1 | allowed
    int64_t future_us = 20000;       // a stamp this far ahead of the host clock is refused
    int64_t max_age_us = 1000000;    // a stamp older than this is refused
};

// A valid object pose, in the robot base frame, with its capture time (host us).
struct StampedPose {
    int64_t stamp_us = 0;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// The two newest valid poses of one object frame.
struct FrameTrack {
    int n = 0;              // 0, 1 or 2 poses held
    StampedPose newest, before;
};

// What one OBJECT_POSES message gave.
struct PoseBatch {
    std::vector<ks_link_pose> poses;                  // to send, in message order
    std::vector<std::pair<Reject, std::string>> rejects;
    int64_t seq_gaps = 0;
    int64_t unusable = 0, no_clock = 0;               // valid, not forwarded
    bool decoded = false;
};

// Rotation vector (angle in [0, pi]) of a unit quaternion.
Eigen::Vector3d quat_to_rotvec(const Eigen::Quaterniond &q);

class PoseForwarder {
public:
    // n_frames: the task's object frames (valid ids 0..n_frames-1).
    PoseForwarder(int n_frames, PoseLimits limits = {});

    // One OBJECT_POSES message (raw LCM bytes) at host time now. A decode refusal gets its text only when
    // explain_decode (it is reported): a flood of garbage costs no formatting.
    PoseBatch on_message(const void *data, int len, int64_t now, const ClockMap &clock, bool explain_decode = true);

    const std::vector<FrameTrack> &tracks() const { return tracks_; }

private:
    struct SourceSeq {
        std::string source;
        int32_t seq;
    };
    void count_seq(const std::string &source, int32_t seq, PoseBatch &b);

    int n_frames_;
    PoseLimits limits_;
    std::vector<FrameTrack> tracks_;
    std::vector<uint8_t> link_seq_;   // per frame id: Seq of the next LINK_POSE
    std::vector<SourceSeq> sources_;  // last seq per publisher (a few)
};

}  // namespace ks::gw
