// What kinsync-vision's detectors report per image.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "frame.hpp"

namespace ks::vision {

// One object frame seen in one image.
struct Detection {
    int frame = 0;                 // object frame id of the task
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the robot base frame
    int features = 0;              // markers (or colour balls) it was fitted to
    double reproj_px = 0.0;        // RMS reprojection error of their corners (or centres), px
    float quality = 0.0f;          // 0 unusable .. 1: share of the frame's features seen / (1 + reproj_px)
};

struct DetectStats {
    int features = 0;              // markers (balls) of the task found in the image
    int unsolved = 0;              // object frames seen but without a usable pose (too few, bad fit)
    bool full_image = true;        // searched the whole image (tracking: false when the search boxes sufficed)
};

// A detector: the object frames of the task seen in one frame.
class Detector {
public:
    virtual ~Detector() = default;
    // stats may be null. Throws Error for an image that does not fit the calibration.
    virtual std::vector<Detection> detect(const Frame &frame, DetectStats *stats) = 0;
};

}  // namespace ks::vision
