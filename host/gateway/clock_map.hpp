// Host clock (CLOCK_MONOTONIC, us) <-> firmware clock (FW_STATUS.TimeUs, a wrapping uint32 in us).
//
// Each FW_STATUS gives one sample: the firmware time of a period's SYNC and the host time at which
// that SYNC (or, without it, the FW_STATUS itself) arrived. Transport and scheduling only ever delay
// an arrival, so host - fw of a sample is the true offset plus a delay >= 0: the estimate is the
// minimum of host - fw over the samples of the last `window_us`. A lower sample is taken at once (it
// can only be more accurate). The window restarts from a sample, in the new clock's own epoch, when
// its firmware time differs from the one the estimate predicts by more than `jump_us`: a reboot
// restarts the clock from 0 (compared modulo 2^32, so an uptime past 35.8 min does not look like a step
// ahead). Otherwise a higher sample is only late: a gateway seconds behind, a congested link. (A reboot
// that left the clock within jump_us of the old one's is followed as the window slides, in window_us.) The earlier rule, "samples 500 ms above the estimate for 2 s
// are a new offset", took a gateway 0.6-1.8 s behind on its CAN socket for seconds (the rig's fault
// sweep on a guest 1.5x slower than usual) for a reboot: every pose then looked that much older, and
// the firmware held on stale targets.
#pragma once

#include <cstdint>
#include <deque>

namespace ks::gw {

class ClockMap {
public:
    explicit ClockMap(int64_t window_us = 20000000, int64_t jump_us = 5000000);

    // One sample: firmware time fw of a SYNC and the host time it arrived. Returns fw unwrapped
    // (continuous across 2^32 us wraps; it steps back when the firmware clock does).
    int64_t sample(uint32_t fw, int64_t host_us);

    bool valid() const { return !window_.empty(); }
    // host - fw (unwrapped firmware time), the current estimate; 0 before the first sample.
    int64_t offset_us() const { return window_.empty() ? 0 : window_.front().offset; }
    // Firmware time (wrapping) of host time t. Meaningful only when valid().
    uint32_t to_fw(int64_t host_us) const { return static_cast<uint32_t>(host_us - offset_us()); }
    // Host time of an unwrapped firmware time.
    int64_t to_host(int64_t fw_unwrapped) const { return fw_unwrapped + offset_us(); }
    // Times the window restarted on a firmware clock jump.
    int64_t resets() const { return resets_; }

private:
    struct Sample {
        int64_t host, offset;
    };
    void push(const Sample &s);

    int64_t window_us_, jump_us_;
    std::deque<Sample> window_;  // increasing offsets: front is the minimum (sliding-window minimum)
    bool have_fw_ = false;
    uint32_t last_fw_ = 0;
    int64_t fw_unwrapped_ = 0;
    int64_t resets_ = 0;
};

}  // namespace ks::gw
