// The gateway between LCM and the CAN bus, without either: fed CAN frames and LCM messages with the
// host time (CLOCK_MONOTONIC, us) they arrived, it sends frames and publishes messages through the
// callbacks of GatewayIo. main.cpp connects it to SocketCAN and LCM. docs/gateway.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clock_map.hpp"
#include "counters.hpp"
#include "ee_period.hpp"
#include "joint_period.hpp"
#include "pose_forward.hpp"
#include "status_period.hpp"
#include "task_file.hpp"
#include "task_upload.hpp"
#include "tx_queue.hpp"

extern "C" {
#include "ks_link.h"
#include "ks_model.h"
}

namespace ks::gw {

struct GatewayConfig {
    const ks_model *robot = nullptr;
    TaskFile task;                       // grasps in the robot's EE order, firmware gains
    bool autostart = false;              // send START once the task is on the firmware and poses flow
    PoseLimits limits;
    int64_t status_period_us = 1000000;  // the stderr status line
    int64_t event_interval_us = 1000000; // at most one gateway FAULTS event per kind in this time
    int64_t autostart_retry_us = 1000000;
    int64_t flow_us = 200000;            // "poses flow": every EE's frame forwarded within this time (--pose-timeout)
    int64_t flow_settle_us = 1000000;    // ... and without a longer gap for this long (a starting camera stutters)
};

struct GatewayIo {
    std::function<bool(const ks_can_frame &)> send_can;  // false: the bus refused it for now (retried)
    // false: LCM refused the message (counted; its seq number stays a gap for the subscribers)
    std::function<bool(const char *channel, const std::vector<uint8_t> &bytes)> publish;
    std::function<void(const std::string &line)> log;    // one line for people (stderr)
};

class Gateway {
public:
    // Throws TaskFileError when the task cannot be carried to the firmware (task_setup_frames).
    Gateway(GatewayConfig cfg, GatewayIo io);

    void on_can(const ks_can_frame &f, int64_t now);
    void on_lcm(const std::string &channel, const void *data, int len, int64_t now);
    // Call often (at least every 100 ms): sends queued frames, --autostart, the status line.
    void tick(int64_t now);

    const Counters &counters() const { return n_; }
    bool tx_pending() const { return txq_.size() > 0; }
    const ClockMap &clock() const { return clock_; }
    bool have_status() const { return have_status_; }
    const ks_link_status &fw_status() const { return status_; }
    std::string status_line() const;

private:
    // gateway_can.cpp
    void on_status(const ks_link_status &s, int64_t now);
    void on_sync(int64_t now);
    void close_joint_period(int64_t t);
    void publish_status(kinsync::ks_planner_status_t &m);
    void reject(Reject r, const std::string &text, int64_t now);

    void on_object_poses(const void *data, int len, int64_t now);
    void on_command(const void *data, int len, int64_t now);
    void autostart(int64_t now);
    void send(const ks_can_frame &f, int64_t now);
    void flush(int64_t now);
    template <class Msg>
    void publish(const char *channel, Msg &m, int32_t &seq);
    // A gateway FAULTS event of kind `kind`, at most one per kind per event_interval_us.
    void event(int key, const std::string &kind, int64_t count, const std::string &text, int64_t now);
    // Would an event of this key go out now (else its text is not needed).
    bool event_due(int key, int64_t now) const;

    GatewayConfig cfg_;
    GatewayIo io_;
    std::vector<ks_can_frame> setup_frames_;
    Counters n_;
    ClockMap clock_;
    PoseForwarder poses_;
    TaskUploader upload_;
    StatusPeriod status_period_;
    JointPeriod joints_;
    EePeriod ees_;
    TxQueue txq_;

    bool have_status_ = false;
    ks_link_status status_{};
    int64_t last_sync_ = 0;
    bool sync_since_status_ = false;
    std::vector<int64_t> frame_sent_at_;   // per object frame: host time of its last forwarded pose (-1 never)
    std::vector<int64_t> frame_flow_since_;  // per object frame: first pose of its stream without a gap > flow_us
    bool autostart_armed_;
    int64_t autostart_at_ = 0;
    int64_t next_status_line_ = 0;
    struct Seqs {
        int32_t status = 0, ee = 0, joint = 0, fault = 0;
    } seq_;
    static constexpr int kEventKeys = kRejectKinds + 2;  // reject kinds, tx queue full, foreign link frames
    std::array<int64_t, kEventKeys> event_at_{};
    std::array<bool, kEventKeys> event_any_{};
    int64_t foreign_link_ = 0;
};

}  // namespace ks::gw
