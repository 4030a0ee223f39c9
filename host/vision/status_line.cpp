#include "status_line.hpp"

#include <algorithm>
#include <cstdio>

namespace ks::vision {

void StatusLine::frame(int64_t latency_us, const DetectStats &stats, size_t detections, size_t flagged_now)
{
    latency_.push_back(latency_us);
    n_++;
    dets_ += int64_t(detections);
    const bool none = detections == 0;
    none_ += none;
    flagged_ += int64_t(flagged_now);
    unsolved_ += stats.unsolved;
    tracked_ += !stats.full_image;
    frames++;
    no_object += none;
    flagged += int64_t(flagged_now);
    unsolved += stats.unsolved;
}

std::string StatusLine::take(double period_s, int64_t skipped_total)
{
    double med = 0, max = 0;
    if (!latency_.empty()) {
        std::sort(latency_.begin(), latency_.end());
        med = double(latency_[latency_.size() / 2]) / 1e3;
        max = double(latency_.back()) / 1e3;
    }
    char b[320];
    std::snprintf(b, sizeof b,
                  "kinsync-vision: %.1f fps | latency %.1f ms median, %.1f max | object frames seen %.2f of %zu per image | "
                  "no object %lld | rejects: jumps %lld, unsolved %lld | tracked %lld of %lld | skipped (late) %lld",
                  double(n_) / period_s, med, max, n_ ? double(dets_) / double(n_) : 0.0, n_frames_, (long long)none_,
                  (long long)flagged_, (long long)unsolved_, (long long)tracked_, (long long)n_,
                  (long long)(skipped_total - skipped_before_));
    skipped_before_ = skipped_total;
    latency_.clear();
    n_ = dets_ = none_ = flagged_ = unsolved_ = tracked_ = 0;
    return b;
}

}  // namespace ks::vision
