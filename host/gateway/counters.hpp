// What the gateway counts: rejected input per kind (CAN frames and LCM messages it refused) and the
// traffic it handled. docs/gateway.md lists every kind and what makes an input fall into it.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace ks::gw {

// One kind of rejected input; every rejected input is counted in exactly one kind.
enum class Reject {
    CanUnknownId,   // an id no kinsync node sends
    CanDlc,         // a known id with another length than the DBC's
    CanNode,        // a drive frame (EMCY, TPDO1, RPDO1) of a node the robot does not have
    CanValue,       // a firmware frame with a value outside its DBC range (state, reason, EE index, node, NaN)
    LcmDecode,      // an LCM message that is no message of its channel's type (lcm_bounds.hpp: other type hash, a
                    // string length or array count that does not fit, truncated, trailing bytes; > 64 KiB)
    LcmFrames,      // OBJECT_POSES: more than KS_LINK_MAX_FRAMES frames, or one frame id twice
    LcmFrameId,     // OBJECT_POSES: a frame id that is not an object frame of the task
    LcmNotFinite,   // OBJECT_POSES: NaN or infinite position, orientation or quality
    LcmQuaternion,  // OBJECT_POSES: orientation not a unit quaternion within the tolerance
    LcmQuality,     // OBJECT_POSES: quality outside [0, 1]
    LcmStamp,       // OBJECT_POSES: stamp in the future, too old, or not newer than the frame's last pose
    LcmRange,       // OBJECT_POSES: a position the host link cannot carry (|x| > 2147 m)
    LcmCommand,     // COMMAND: a command the firmware cannot act on (ks_link_command_check)
    N
};
constexpr int kRejectKinds = static_cast<int>(Reject::N);

// "can_dlc", "lcm_quaternion", ...
const char *reject_name(Reject r);
bool reject_is_can(Reject r);

struct Counters {
    std::array<int64_t, kRejectKinds> rejects{};
    int64_t can_rx = 0;          // CAN frames received
    int64_t can_tx = 0;          // CAN frames written to the bus
    int64_t tx_dropped = 0;      // CAN frames dropped: the transmit queue was full
    int64_t pose_msgs = 0;       // OBJECT_POSES messages decoded
    int64_t pose_seq_gaps = 0;   // OBJECT_POSES messages missing between two seq numbers of one source
    int64_t poses_sent = 0;      // object poses forwarded (4 frames each)
    int64_t poses_unusable = 0;  // valid poses of quality 0: not forwarded
    int64_t poses_no_clock = 0;  // valid poses that came before the firmware clock was known
    int64_t commands_sent = 0;   // COMMAND messages forwarded as LINK_COMMAND
    int64_t task_uploads = 0;    // task setups sent
    int64_t autostarts = 0;      // START commands sent by --autostart
    int64_t publish_failed = 0;  // messages LCM refused to publish (a full socket buffer, no route)

    int64_t &operator[](Reject r) { return rejects[static_cast<size_t>(r)]; }
    int64_t operator[](Reject r) const { return rejects[static_cast<size_t>(r)]; }
    int64_t can_rejects() const;
    int64_t lcm_rejects() const;
    // "can_dlc 2, lcm_stamp 1" (non-zero kinds only), or "none".
    std::string rejects_summary() const;
};

}  // namespace ks::gw
