// Task setup on the firmware: the frames that carry a task file's planner settings and grasps, and
// when to send them: at the first FW_STATUS READY, and again whenever the firmware reports READY without
// TaskReady (the setup did not arrive, or the firmware lost it), at most once per retry_us.
#pragma once

#include <cstdint>
#include <vector>

#include "task_file.hpp"

extern "C" {
#include "ks_link.h"
}

namespace ks::gw {

// SET_MODE (method, network), SET_PARAM mu, lambda, subbase_gain, network_eta, then six LINK_TASK
// frames per EE (grasp x, y, z in m and rotation vector rx, ry, rz in rad, in the EE's object frame).
// Throws TaskFileError when the task cannot be carried (more than KS_LINK_MAX_EES EEs, a frame id
// >= KS_LINK_MAX_FRAMES, a value the frames cannot encode).
std::vector<ks_can_frame> task_setup_frames(const TaskFile &t);

class TaskUploader {
public:
    // retry_us: how long to wait for TaskReady after an upload before sending it again.
    explicit TaskUploader(int64_t retry_us = 1000000) : retry_us_(retry_us) {}

    // One FW_STATUS at host time now: true when the setup is to be sent now.
    bool on_status(const ks_link_status &s, int64_t now);
    // The firmware reported TaskReady after this gateway's upload (last FW_STATUS).
    bool confirmed() const { return confirmed_; }

private:
    int64_t retry_us_;
    bool sent_ = false, confirmed_ = false;
    int64_t sent_at_ = 0;
};

}  // namespace ks::gw
