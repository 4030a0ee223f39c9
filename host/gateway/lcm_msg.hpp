// LCM channels of kinsync and byte-level encode/decode of their messages (lcmtypes/*.lcm).
#pragma once

#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "ks_lcm_schema.hpp"
#include "lcm_bounds.hpp"

namespace ks::gw {

constexpr const char *kChanObjectPoses = "OBJECT_POSES";
constexpr const char *kChanCommand = "COMMAND";
constexpr const char *kChanPlannerStatus = "PLANNER_STATUS";
constexpr const char *kChanEeState = "EE_STATE";
constexpr const char *kChanJointState = "JOINT_STATE";
constexpr const char *kChanFaults = "FAULTS";

// Largest message the gateway decodes; anything longer is refused without decoding.
constexpr int kMaxLcmBytes = 1 << 16;

// The layout of T from lcmtypes/*.lcm (build/lcmtypes/cpp/ks_lcm_schema.hpp), by T's LCM type name.
template <class T>
const lcmb::Type *lcm_layout()
{
    static const lcmb::Type *const layout = [] {
        for (const lcmb::Type *t : lcm_schema::kTypes)
            if (std::string(t->name) == T::getTypeName()) return t;
        return static_cast<const lcmb::Type *>(nullptr);
    }();
    return layout;
}

// Decodes exactly len bytes as T. The bounds check (lcm_bounds.hpp) goes first, so the generated decoder
// only sees lengths and counts that fit; false for a wrong type hash, a length or count that does not
// fit the bytes, trailing bytes, or more than kMaxLcmBytes, with *why saying so unless why is null.
template <class T>
bool lcm_decode(const void *data, int len, T &out, std::string *why)
{
    auto refuse = [why](const std::string &text) {
        if (why) *why = text;
        return false;
    };
    const lcmb::Type *layout = lcm_layout<T>();
    if (!layout) return refuse(std::string("no layout of ") + T::getTypeName() + " in ks_lcm_schema.hpp");
    if (len > kMaxLcmBytes) return refuse("more than " + std::to_string(kMaxLcmBytes) + " bytes");
    if (len < 0 || !lcmb::check(*layout, data, static_cast<size_t>(len), why, lcm_schema::kTypes, std::size(lcm_schema::kTypes)))
        return false;
    if (out.decode(data, 0, len) != len) return refuse("the generated decoder refused what the bounds check passed (a bug)");
    return true;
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
