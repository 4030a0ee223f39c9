#include "counters.hpp"

namespace ks::gw {

const char *reject_name(Reject r)
{
    static const char *const names[kRejectKinds] = {
        "can_unknown_id", "can_dlc",        "can_node",    "can_value", "lcm_decode",
        "lcm_frames",     "lcm_frame_id",   "lcm_not_finite", "lcm_quaternion", "lcm_quality",
        "lcm_stamp",      "lcm_range",      "lcm_command",
    };
    int i = static_cast<int>(r);
    return i >= 0 && i < kRejectKinds ? names[i] : "unknown";
}

bool reject_is_can(Reject r) { return r <= Reject::CanValue; }

int64_t Counters::can_rejects() const
{
    int64_t n = 0;
    for (int i = 0; i < kRejectKinds; i++)
        if (reject_is_can(static_cast<Reject>(i))) n += rejects[static_cast<size_t>(i)];
    return n;
}

int64_t Counters::lcm_rejects() const
{
    int64_t n = 0;
    for (int64_t r : rejects) n += r;
    return n - can_rejects();
}

std::string Counters::rejects_summary() const
{
    std::string s;
    for (int i = 0; i < kRejectKinds; i++) {
        if (rejects[static_cast<size_t>(i)] == 0) continue;
        if (!s.empty()) s += ", ";
        s += reject_name(static_cast<Reject>(i));
        s += ' ';
        s += std::to_string(rejects[static_cast<size_t>(i)]);
    }
    return s.empty() ? "none" : s;
}

}  // namespace ks::gw
