// The gateway core, CAN side: every received frame is classified by id, decoded with the firmware's
// codecs (ks_cia.h, ks_link.h) and checked; what passes feeds the period assemblers and FAULTS.
#include <cmath>
#include <cstdio>

#include "faults.hpp"
#include "gateway.hpp"
#include "lcm_msg.hpp"

extern "C" {
#include "ks_cia.h"
}

namespace ks::gw {

namespace {

// SYNC instant as host time: the SYNC's arrival when it came in this period, not long before the status.
constexpr int64_t kSyncToStatusMaxUs = 50000;

std::string frame_text(const ks_can_frame &f, const char *what)
{
    char b[160];
    std::snprintf(b, sizeof b, "CAN 0x%03X [%u]: %s", static_cast<unsigned>(f.id), static_cast<unsigned>(f.dlc), what);
    return b;
}

bool is_host_link(uint32_t id)
{
    return id == KS_ID_LINK_COMMAND || id == KS_ID_LINK_TASK || (id >= KS_ID_LINK_POSE_X && id <= KS_ID_LINK_POSE_STAMP);
}

// Frames that only need their length checked: NMT, SDO, heartbeat and the host-link frames the gateway
// itself sends. 1 = known and well-formed, 0 = known with a wrong length, -1 = not one of these.
int check_length_only(const ks_can_frame &f)
{
    uint8_t a, b;
    ks_sdo sdo;
    ks_link_command c;
    ks_link_task t;
    ks_link_pose_part pp;
    if (f.id == KS_ID_NMT) return ks_dec_nmt(&f, &a, &b) == 0;
    if (ks_node_of(f.id, KS_ID_SDO_TX)) return ks_dec_sdo(&f, KS_ID_SDO_TX, &a, &sdo) == 0;
    if (ks_node_of(f.id, KS_ID_SDO_RX)) return ks_dec_sdo(&f, KS_ID_SDO_RX, &a, &sdo) == 0;
    if (ks_node_of(f.id, KS_ID_HEARTBEAT)) return ks_dec_heartbeat(&f, &a, &b) == 0;
    if (f.id == KS_ID_LINK_COMMAND) return ks_link_dec_command(&f, &c) == 0;
    if (f.id == KS_ID_LINK_TASK) return ks_link_dec_task(&f, &t) == 0;
    if (is_host_link(f.id)) return ks_link_dec_pose_part(&f, &pp) == 0;
    return -1;
}

}  // namespace

void Gateway::on_can(const ks_can_frame &f, int64_t now)
{
    n_.can_rx++;
    const uint8_t n_joints = cfg_.robot->n_joints;
    uint8_t node = 0;
    ks_pdo pdo;
    ks_emcy emcy;
    ks_link_status st;
    ks_link_ee ee;
    ks_link_loop loop;
    ks_link_fault fault;
    const bool pdo_id = ks_node_of(f.id, KS_ID_TPDO1) || ks_node_of(f.id, KS_ID_RPDO1);
    if (f.id == KS_ID_SYNC) {
        if (f.dlc != 0) return reject(Reject::CanDlc, frame_text(f, "SYNC carries no data"), now);
        on_sync(now);
    } else if (ks_node_of(f.id, KS_ID_EMCY) || pdo_id) {
        const bool tpdo = ks_node_of(f.id, KS_ID_TPDO1) != 0;
        const int rc = pdo_id ? ks_dec_pdo(&f, tpdo ? KS_ID_TPDO1 : KS_ID_RPDO1, &node, &pdo) : ks_dec_emcy(&f, &node, &emcy);
        if (rc != 0) return reject(Reject::CanDlc, frame_text(f, pdo_id ? "a PDO carries 6 bytes" : "EMCY carries 8 bytes"), now);
        if (node > n_joints) return reject(Reject::CanNode, frame_text(f, "no such drive on this robot"), now);
        if (!pdo_id) {
            auto m = fault_from_emcy(node, emcy, now);
            publish(kChanFaults, m, seq_.fault);
        } else if (tpdo) {
            joints_.on_tpdo(node, pdo);
        } else {
            joints_.on_rpdo(node, pdo);
        }
    } else if (f.id == KS_ID_FW_STATUS) {
        if (ks_link_dec_status(&f, &st) != 0) return reject(Reject::CanDlc, frame_text(f, "FW_STATUS carries 8 bytes"), now);
        if (st.state > KS_LINK_STATE_FAULT || st.reason > KS_LINK_REASON_TASK_MISSING || st.fault_node > KS_BUS_MAX_NODE)
            return reject(Reject::CanValue, frame_text(f, "FW_STATUS state, reason or node out of range"), now);
        on_status(st, now);
    } else if (f.id == KS_ID_FW_EE) {
        if (ks_link_dec_ee(&f, &ee) != 0) return reject(Reject::CanDlc, frame_text(f, "FW_EE carries 8 bytes"), now);
        if (ee.ee >= cfg_.robot->n_ees || !std::isfinite(ee.err_norm))
            return reject(Reject::CanValue, frame_text(f, "FW_EE of an EE the robot does not have, or a NaN error"), now);
        status_period_.on_ee(ee);
    } else if (f.id == KS_ID_FW_LOOP) {
        if (ks_link_dec_loop(&f, &loop) != 0) return reject(Reject::CanDlc, frame_text(f, "FW_LOOP carries 8 bytes"), now);
        if (auto m = status_period_.on_loop(loop)) publish_status(*m);
    } else if (f.id == KS_ID_FW_FAULT) {
        if (ks_link_dec_fault(&f, &fault) != 0) return reject(Reject::CanDlc, frame_text(f, "FW_FAULT carries 8 bytes"), now);
        if (fault.reason > KS_LINK_REASON_TASK_MISSING || fault.node > KS_BUS_MAX_NODE)
            return reject(Reject::CanValue, frame_text(f, "FW_FAULT reason or node out of range"), now);
        auto m = fault_from_fw(fault, now);
        publish(kChanFaults, m, seq_.fault);
    } else {
        const int known = check_length_only(f);
        if (known < 0) return reject(Reject::CanUnknownId, frame_text(f, "no kinsync node sends this id"), now);
        if (known == 0) return reject(Reject::CanDlc, frame_text(f, "wrong length for this id"), now);
        if (is_host_link(f.id))
            event(kRejectKinds + 1, "foreign_link", ++foreign_link_,
                  frame_text(f, "another node sends host-link frames (a second gateway or kinsync-linksend?)"), now);
    }
    flush(now);
}

void Gateway::on_sync(int64_t now)
{
    if (joints_.open()) close_joint_period(joints_.sync_at());  // that period's FW_STATUS never came
    joints_.on_sync(now);
    last_sync_ = now;
    sync_since_status_ = true;
}

void Gateway::close_joint_period(int64_t t)
{
    auto js = joints_.close(t);
    if (!js) return;
    publish(kChanJointState, *js, seq_.joint);
    auto es = ees_.update(joints_.positions(), t, poses_.tracks());
    publish(kChanEeState, es, seq_.ee);
}

void Gateway::on_status(const ks_link_status &s, int64_t now)
{
    const bool paired = sync_since_status_ && now - last_sync_ <= kSyncToStatusMaxUs;
    const int64_t fw = clock_.sample(s.time_us, paired ? last_sync_ : now);
    sync_since_status_ = false;
    if (joints_.open()) close_joint_period(clock_.to_host(fw));
    if (s.state == KS_LINK_STATE_FAULT && (!have_status_ || status_.state != KS_LINK_STATE_FAULT)) {
        auto m = fault_from_state(s, now);
        publish(kChanFaults, m, seq_.fault);
    }
    if (s.state == KS_LINK_STATE_RUN && autostart_armed_) {
        autostart_armed_ = false;
        io_.log("kinsync-gateway: firmware in run");
    }
    if (auto m = status_period_.on_status(s, fw, now)) publish_status(*m);
    status_ = s;
    have_status_ = true;
    if (upload_.on_status(s, now)) {
        for (const ks_can_frame &f : setup_frames_) send(f, now);
        n_.task_uploads++;
        io_.log("kinsync-gateway: firmware ready: task '" + cfg_.task.name + "' sent (" +
                std::to_string(setup_frames_.size()) + " frames: mode, 4 parameters, grasps of " +
                std::to_string(cfg_.task.task.grasps.size()) + " EEs)");
    }
}

void Gateway::publish_status(kinsync::ks_planner_status_t &m)
{
    m.gw_can_rx = n_.can_rx;
    m.gw_can_rejects = n_.can_rejects();
    m.gw_lcm_rejects = n_.lcm_rejects();
    m.gw_poses_sent = n_.poses_sent;
    publish(kChanPlannerStatus, m, seq_.status);
}

}  // namespace ks::gw
