#include "clock_map.hpp"

namespace ks::gw {

ClockMap::ClockMap(int64_t window_us, int64_t jump_us) : window_us_(window_us), jump_us_(jump_us) {}

void ClockMap::push(const Sample &s)
{
    while (!window_.empty() && window_.back().offset >= s.offset) window_.pop_back();
    window_.push_back(s);
    while (window_.front().host < s.host - window_us_) window_.pop_front();
}

int64_t ClockMap::sample(uint32_t fw, int64_t host_us)
{
    // how far the sample's firmware time is from the estimate's, modulo 2^32: -delay for the same clock
    const int64_t off = static_cast<int32_t>(fw - to_fw(host_us));
    if (have_fw_ && (off > jump_us_ || off < -jump_us_)) {
        window_.clear(); /* a new clock: its own epoch from here */
        fw_unwrapped_ = fw;
        resets_++;
    } else if (have_fw_) {
        fw_unwrapped_ += static_cast<int32_t>(fw - last_fw_);
    } else {
        fw_unwrapped_ = fw;
    }
    have_fw_ = true;
    last_fw_ = fw;
    push(Sample{host_us, host_us - fw_unwrapped_});
    return fw_unwrapped_;
}

}  // namespace ks::gw
