// Where kinsync-vision's frames come from: the synthetic camera (the default), a V4L2 camera
// (device path or index), a video file or a folder of images. docs/vision.md.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "frame.hpp"
#include "synthetic.hpp"

namespace ks::vision {

class Source {
public:
    virtual ~Source() = default;
    // The next frame; false at the end (of a file, a folder, the synthetic run) or on a lost camera
    // (then why() says so).
    virtual bool next(Frame &out) = 0;
    virtual std::string why() const { return ""; }
    // Frames the camera took that the caller was too slow to get (the synthetic camera counts them).
    virtual int64_t skipped() const { return 0; }
    virtual std::string describe() const = 0;
};

struct SyntheticRun {
    SyntheticOptions render;
    double rate_hz = 30.0;
    double duration_s = 0.0;  // run time; frames at k / rate_hz for k / rate_hz < duration_s
    std::vector<std::pair<double, double>> dropouts;  // [start, end) run times without frames
    bool realtime = true;     // each frame at its capture time (sleeps); false: at once (tests, bench)
};

// The synthetic camera over task and cam. Its clock starts at the first next().
std::unique_ptr<Source> synthetic_source(const TaskFile &task, const CameraModel &cam, const SyntheticRun &run);

// "camera:N" or /dev/videoN (V4L2), a folder of images (.png .jpg .jpeg .bmp .tif .tiff, in name
// order) or a video file; rate_hz > 0 paces a file or folder at that rate (else its own rate, or
// 30 Hz for a folder). Throws Error naming the source and the likely fix if it cannot be opened.
// A video of another size than `calibrated`, or (without rate_hz) whose own rate is outside
// [0.1, 1000] Hz, is refused when opened; a folder's image of another size ends the run before it
// is decoded (why()).
std::unique_ptr<Source> open_source(const std::string &spec, double rate_hz, cv::Size calibrated);

}  // namespace ks::vision
