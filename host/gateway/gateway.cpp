// The gateway core: LCM input, task setup, --autostart, publishing, the status line.
// CAN input is in gateway_can.cpp.
#include "gateway.hpp"

#include <cstdio>

#include "command.hpp"
#include "faults.hpp"
#include "kinsync/ks_ee_state_t.hpp"
#include "kinsync/ks_fault_t.hpp"
#include "kinsync/ks_joint_state_t.hpp"
#include "kinsync/ks_planner_status_t.hpp"
#include "lcm_msg.hpp"

namespace ks::gw {

namespace {

const TaskFile &checked(const TaskFile &t, const ks_model *m)
{
    if (!m) throw TaskFileError("no robot model");
    if (t.task.grasps.size() != m->n_ees)
        throw TaskFileError(t.path + ": ees: robot " + m->name + " has " + std::to_string(m->n_ees) + " EEs, the task " +
                            std::to_string(t.task.grasps.size()));
    if (t.task.frames.empty() || t.task.frames.size() > KS_LINK_MAX_FRAMES)
        throw TaskFileError(t.path + ": frames: the host link carries 1.." + std::to_string(KS_LINK_MAX_FRAMES) +
                            " object frames, not " + std::to_string(t.task.frames.size()));
    return t;
}

}  // namespace

Gateway::Gateway(GatewayConfig cfg, GatewayIo io)
    : cfg_(std::move(cfg)), io_(std::move(io)), setup_frames_(task_setup_frames(checked(cfg_.task, cfg_.robot))),
      poses_(static_cast<int>(cfg_.task.task.frames.size()), cfg_.limits), status_period_(cfg_.robot->n_ees),
      joints_(cfg_.robot), ees_(cfg_.robot, cfg_.task.task.grasps),
      frame_sent_at_(cfg_.task.task.frames.size(), -1), frame_flow_since_(cfg_.task.task.frames.size(), -1),
      autostart_armed_(cfg_.autostart)
{
}

void Gateway::on_lcm(const std::string &channel, const void *data, int len, int64_t now)
{
    if (channel == kChanObjectPoses) on_object_poses(data, len, now);
    else if (channel == kChanCommand) on_command(data, len, now);
    flush(now);
}

void Gateway::on_object_poses(const void *data, int len, int64_t now)
{
    PoseBatch b = poses_.on_message(data, len, now, clock_, event_due(static_cast<int>(Reject::LcmDecode), now));
    n_.pose_msgs += b.decoded;
    n_.pose_seq_gaps += b.seq_gaps;
    n_.poses_unusable += b.unusable;
    n_.poses_no_clock += b.no_clock;
    for (const auto &r : b.rejects) reject(r.first, r.second, now);
    for (const ks_link_pose &p : b.poses) {
        ks_can_frame f[KS_LINK_N_PARTS];
        if (ks_link_enc_pose(f, &p) != 0) continue;  // checked by the forwarder
        for (const auto &part : f) send(part, now);
        n_.poses_sent++;
        int64_t &last = frame_sent_at_[p.frame_id];
        if (last < 0 || now - last > cfg_.flow_us) frame_flow_since_[p.frame_id] = now;
        last = now;
    }
}

void Gateway::on_command(const void *data, int len, int64_t now)
{
    ks_link_command c;
    std::string why;
    bool decoded;
    if (!command_from_lcm(data, len, c, why, decoded, event_due(static_cast<int>(Reject::LcmDecode), now))) {
        reject(decoded ? Reject::LcmCommand : Reject::LcmDecode, why, now);
        return;
    }
    ks_can_frame f;
    ks_link_enc_command(&f, &c);
    send(f, now);
    n_.commands_sent++;
    autostart_armed_ = false;  // someone steers: --autostart stays out of the way
    io_.log(std::string("kinsync-gateway: command ") + ks_link_cmd_name(c.command) + " sent");
}

void Gateway::tick(int64_t now)
{
    flush(now);
    autostart(now);
    if (now >= next_status_line_) {
        if (next_status_line_ != 0) io_.log(status_line());
        next_status_line_ = now + cfg_.status_period_us;
    }
}

void Gateway::autostart(int64_t now)
{
    if (!autostart_armed_ || !have_status_ || status_.state != KS_LINK_STATE_READY || !upload_.confirmed()) return;
    for (const Grasp &g : cfg_.task.task.grasps) {
        const auto fr = static_cast<size_t>(g.frame);
        const int64_t at = frame_sent_at_[fr];
        if (at < 0 || now - at > cfg_.flow_us || now - frame_flow_since_[fr] < cfg_.flow_settle_us) return;
    }
    if (n_.autostarts > 0 && now - autostart_at_ < cfg_.autostart_retry_us) return;
    ks_link_command c{KS_LINK_CMD_START, 0, 0, 0, 0.0f};
    ks_can_frame f;
    ks_link_enc_command(&f, &c);
    send(f, now);
    n_.autostarts++;
    autostart_at_ = now;
    io_.log("kinsync-gateway: --autostart: task on the firmware and poses flowing: start sent");
}

void Gateway::send(const ks_can_frame &f, int64_t now)
{
    if (!txq_.push(f)) {
        n_.tx_dropped++;
        event(kRejectKinds, "tx_queue_full", n_.tx_dropped,
              "CAN transmit queue full (bus down or too slow): frames dropped", now);
    }
    flush(now);
}

void Gateway::flush(int64_t) { n_.can_tx += txq_.flush(io_.send_can); }

void Gateway::reject(Reject r, const std::string &text, int64_t now)
{
    n_[r]++;
    event(static_cast<int>(r), reject_name(r), n_[r], text, now);
}

bool Gateway::event_due(int key, int64_t now) const
{
    const size_t k = static_cast<size_t>(key);
    return !event_any_[k] || now - event_at_[k] >= cfg_.event_interval_us;
}

void Gateway::event(int key, const std::string &kind, int64_t count, const std::string &text, int64_t now)
{
    const size_t k = static_cast<size_t>(key);
    if (!event_due(key, now)) return;
    event_any_[k] = true;
    event_at_[k] = now;
    auto f = fault_from_gateway(kind, count, text, now);
    publish(kChanFaults, f, seq_.fault);
    io_.log("kinsync-gateway: " + kind + " (" + std::to_string(count) + " so far): " + text);
}

template <class Msg>
void Gateway::publish(const char *channel, Msg &m, int32_t &seq)
{
    m.seq = seq++;
    const std::vector<uint8_t> bytes = lcm_encode(m);
    if (!bytes.empty() && !io_.publish(channel, bytes)) n_.publish_failed++;
}

std::string Gateway::status_line() const
{
    char fw[96], clk[48];
    if (have_status_)
        std::snprintf(fw, sizeof fw, "fw %s reason %s task %s", ks_link_state_name(status_.state),
                      ks_link_reason_name(status_.reason), status_.task_ready ? "ready" : "missing");
    else
        std::snprintf(fw, sizeof fw, "fw silent (no FW_STATUS yet)");
    if (clock_.valid()) std::snprintf(clk, sizeof clk, "clock offset %.3f ms", static_cast<double>(clock_.offset_us()) / 1e3);
    else std::snprintf(clk, sizeof clk, "clock unknown");
    char b[1024];
    std::snprintf(b, sizeof b,
                  "kinsync-gateway: %s | can rx %lld tx %lld rejects %lld | poses msgs %lld sent %lld gaps %lld | "
                  "lcm rejects %lld publish failed %lld | commands %lld | uploads %lld | %s | rejects: %s",
                  fw, static_cast<long long>(n_.can_rx), static_cast<long long>(n_.can_tx),
                  static_cast<long long>(n_.can_rejects()), static_cast<long long>(n_.pose_msgs),
                  static_cast<long long>(n_.poses_sent), static_cast<long long>(n_.pose_seq_gaps),
                  static_cast<long long>(n_.lcm_rejects()), static_cast<long long>(n_.publish_failed),
                  static_cast<long long>(n_.commands_sent),
                  static_cast<long long>(n_.task_uploads), clk, n_.rejects_summary().c_str());
    return b;
}

template void Gateway::publish(const char *, kinsync::ks_planner_status_t &, int32_t &);
template void Gateway::publish(const char *, kinsync::ks_joint_state_t &, int32_t &);
template void Gateway::publish(const char *, kinsync::ks_ee_state_t &, int32_t &);
template void Gateway::publish(const char *, kinsync::ks_fault_t &, int32_t &);

}  // namespace ks::gw
