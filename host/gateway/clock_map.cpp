#include "clock_map.hpp"

namespace ks::gw {

ClockMap::ClockMap(int64_t window_us, int64_t jump_us, int64_t confirm_us)
    : window_us_(window_us), jump_us_(jump_us), confirm_us_(confirm_us)
{
}

void ClockMap::push(const Sample &s)
{
    while (!window_.empty() && window_.back().offset >= s.offset) window_.pop_back();
    window_.push_back(s);
    while (window_.front().host < s.host - window_us_) window_.pop_front();
}

int64_t ClockMap::sample(uint32_t fw, int64_t host_us)
{
    if (have_fw_) fw_unwrapped_ += static_cast<int32_t>(fw - last_fw_);
    else fw_unwrapped_ = fw;
    have_fw_ = true;
    last_fw_ = fw;
    Sample s{host_us, host_us - fw_unwrapped_};
    if (!window_.empty() && s.offset > offset_us() + jump_us_) {
        if (!high_ || s.offset < high_best_.offset) high_best_ = s;
        if (!high_) {
            high_ = true;
            high_since_ = host_us;
        }
        if (host_us - high_since_ < confirm_us_) return fw_unwrapped_;  // a late arrival, or a jump not yet confirmed
        window_.clear();
        window_.push_back(high_best_);
        resets_++;
    }
    high_ = false;
    push(s);
    return fw_unwrapped_;
}

}  // namespace ks::gw
