// kinsync-vision's one-line status each second: fps, latency, detections, rejects, tracking.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "detection.hpp"

namespace ks::vision {

class StatusLine {
public:
    explicit StatusLine(size_t n_frames) : n_frames_(n_frames) {}
    // One camera frame: capture to publish (or to the decision not to) in us, what the detector
    // found, how many of its detections the pose gate flagged.
    void frame(int64_t latency_us, const DetectStats &stats, size_t detections, size_t flagged);
    // The line for the frames since the last take (over period_s seconds), then starts again;
    // skipped_total: the source's frames skipped so far (late: this process was too slow for them).
    std::string take(double period_s, int64_t skipped_total);

    // Totals since the start.
    int64_t frames = 0, no_object = 0, flagged = 0, unsolved = 0;

private:
    size_t n_frames_;
    std::vector<int64_t> latency_;
    int64_t n_ = 0, dets_ = 0, none_ = 0, flagged_ = 0, unsolved_ = 0, tracked_ = 0, skipped_before_ = 0;
};

}  // namespace ks::vision
