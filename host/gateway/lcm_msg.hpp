// LCM channels of kinsync and byte-level encode/decode of their messages (lcmtypes/*.lcm).
#pragma once

#include <cstdint>
#include <vector>

namespace ks::gw {

constexpr const char *kChanObjectPoses = "OBJECT_POSES";
constexpr const char *kChanCommand = "COMMAND";
constexpr const char *kChanPlannerStatus = "PLANNER_STATUS";
constexpr const char *kChanEeState = "EE_STATE";
constexpr const char *kChanJointState = "JOINT_STATE";
constexpr const char *kChanFaults = "FAULTS";

// Largest message the gateway decodes; anything longer is refused without decoding.
constexpr int kMaxLcmBytes = 1 << 16;

// Decodes exactly len bytes as T: false for a wrong type hash, a truncated or garbled buffer, trailing
// bytes, or a length field the generated decoder cannot honour (it throws; caught here).
template <class T>
bool lcm_decode(const void *data, int len, T &out)
{
    if (!data || len < 8 || len > kMaxLcmBytes) return false;
    try {
        return out.decode(data, 0, len) == len;
    } catch (...) {
        return false;
    }
}

// The encoded bytes of msg (empty if it cannot be encoded).
template <class T>
std::vector<uint8_t> lcm_encode(const T &msg)
{
    std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
    if (msg.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) buf.clear();
    return buf;
}

}  // namespace ks::gw
