// Host clock (CLOCK_MONOTONIC, us) <-> firmware clock (FW_STATUS.TimeUs, a wrapping uint32 in us).
//
// Each FW_STATUS gives one sample: the firmware time of a period's SYNC and the host time at which
// that SYNC (or, without it, the FW_STATUS itself) arrived. Transport and scheduling only ever delay
// an arrival, so host - fw of a sample is the true offset plus a delay >= 0: the estimate is the
// minimum of host - fw over the samples of the last `window_us`. A firmware clock that jumps (a
// reboot) is followed: a lower sample is taken at once (it can only be more accurate), and samples
// that stay more than `jump_us` above the estimate for `confirm_us` restart the window from them.
// A reboot steps the clock back by the firmware's uptime (boot and drive setup alone take over a
// second), while a congested link only delays: on the STM32 image's SLCAN line, FW_STATUS arrived
// 30-94 ms late for seconds, which the earlier 2 s window, 50 ms jump and 0.5 s confirmation took
// for a new offset (every pose then looked 94 ms older, and the firmware held on stale targets).
#pragma once

#include <cstdint>
#include <deque>

namespace ks::gw {

class ClockMap {
public:
    explicit ClockMap(int64_t window_us = 5000000, int64_t jump_us = 500000, int64_t confirm_us = 2000000);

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
    // Times the window restarted on a clock jump.
    int64_t resets() const { return resets_; }

private:
    struct Sample {
        int64_t host, offset;
    };
    void push(const Sample &s);

    int64_t window_us_, jump_us_, confirm_us_;
    std::deque<Sample> window_;  // increasing offsets: front is the minimum (sliding-window minimum)
    bool have_fw_ = false;
    uint32_t last_fw_ = 0;
    int64_t fw_unwrapped_ = 0;
    bool high_ = false;           // samples have stayed above estimate + jump since high_since_
    int64_t high_since_ = 0;
    Sample high_best_{0, 0};     // the lowest of those samples
    int64_t resets_ = 0;
};

}  // namespace ks::gw
