// libFuzzer harness: LCM messages into the gateway (host/gateway), on every channel it subscribes to
// (OBJECT_POSES, COMMAND), through the generated decoders and the gateway's checks, with the firmware's
// clock known from FW_STATUS frames. The input: the host time and firmware time at the start, then
// operations: a message on OBJECT_POSES or COMMAND (2-byte length, bytes), or time passing with an
// FW_STATUS. Invariants: every message is decoded or counted as a reject; what goes onto the CAN bus is
// well-formed (commands the firmware can act on, whole poses in order, the task setup); every message
// the gateway publishes decodes.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "fz_check.h"
#include "gw_fixture.hpp"
#include "lcm_msg.hpp"

using ks::gw::Reject;

namespace {

// The firmware's side of the link, judging what the gateway sends.
struct Firmware {
    ks_link_rx rx;
    ks_link_setup setup;
    int64_t commands = 0;
    Firmware()
    {
        ks_link_rx_init(&rx);
        ks_link_setup_init(&setup);
    }
    bool take(const ks_can_frame &f)
    {
        ks_link_command c;
        if (ks_link_rx_frame(&rx, &f) >= 0 || ks_link_setup_frame(&setup, &f) >= 0) return true;
        FZ_CHECK(ks_link_dec_command(&f, &c) == 0 && ks_link_command_check(&c) == 0);
        commands++;
        return true;
    }
};

template <class T>
bool decodes(const std::vector<uint8_t> &b)
{
    T m;
    return m.decode(b.data(), 0, static_cast<int>(b.size())) == static_cast<int>(b.size());
}

bool published_ok(const std::string &ch, const std::vector<uint8_t> &b)
{
    if (ch == ks::gw::kChanPlannerStatus) return decodes<kinsync::ks_planner_status_t>(b);
    if (ch == ks::gw::kChanJointState) return decodes<kinsync::ks_joint_state_t>(b);
    if (ch == ks::gw::kChanEeState) return decodes<kinsync::ks_ee_state_t>(b);
    if (ch == ks::gw::kChanFaults) return decodes<kinsync::ks_fault_t>(b);
    return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    int64_t now = static_cast<int64_t>(fz_u32(&in)) + (static_cast<int64_t>(fz_u32(&in) & 0xFFFF) << 32);
    uint32_t fw = fz_u32(&in), fw_start = fw;
    int64_t start = now;
    Firmware firmware;
    ks::gw::GatewayIo io;
    io.send_can = [&firmware](const ks_can_frame &f) { return firmware.take(f); };
    io.publish = [](const char *ch, const std::vector<uint8_t> &b) {
        FZ_CHECK(published_ok(ch, b));
        return true;
    };
    io.log = [](const std::string &) {};
    const ks::gw::GatewayConfig cfg = gwt::config();
    int64_t upload_commands = 0;  // the task upload's SET_MODE and SET_PARAMs
    for (const ks_can_frame &f : ks::gw::task_setup_frames(cfg.task)) upload_commands += f.id == KS_ID_LINK_COMMAND;
    ks::gw::Gateway gw(cfg, io);
    gw.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, fw), now);
    while (fz_more(&in)) {
        const uint8_t op = fz_u8(&in);
        if (op % 4 == 3) {
            now += fz_u16(&in) * 16;
            fw = fw_start + static_cast<uint32_t>(now - start);
            gw.on_can(gwt::status_frame(KS_LINK_STATE_READY, firmware.setup.ready, fw), now);
            gw.tick(now);
            continue;
        }
        const size_t len = fz_u16(&in) % (in.n + 1);
        const std::vector<uint8_t> msg(in.p, in.p + len);
        in.p += len;
        in.n -= len;
        const ks::gw::Counters was = gw.counters();
        const bool poses = op % 4 < 2;
        gw.on_lcm(poses ? ks::gw::kChanObjectPoses : ks::gw::kChanCommand, msg.data(), static_cast<int>(len), now);
        const ks::gw::Counters &n = gw.counters();
        const int64_t decode_rejects = n[Reject::LcmDecode] - was[Reject::LcmDecode];
        if (poses) FZ_CHECK(n.pose_msgs - was.pose_msgs + decode_rejects == 1);
        else FZ_CHECK(n.commands_sent - was.commands_sent + n[Reject::LcmCommand] - was[Reject::LcmCommand] + decode_rejects == 1);
    }
    const ks::gw::Counters &n = gw.counters();
    FZ_CHECK(ks_link_rx_dropped(&firmware.rx) == 0 && static_cast<int64_t>(firmware.rx.complete) == n.poses_sent);
    FZ_CHECK(ks_link_setup_refused(&firmware.setup) == 0 && 
             firmware.commands == n.commands_sent + n.autostarts + upload_commands * n.task_uploads);
    return 0;
}
