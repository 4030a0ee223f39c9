// --show and --record: the camera image with each detected object frame's axes (x red, y green,
// z blue, flagged frames drawn thin) and a caption.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "camera_model.hpp"
#include "detection.hpp"

namespace ks::vision {

// A BGR copy of image with the axes of dets (axis_m long) and caption drawn.
cv::Mat annotate(const cv::Mat &image, const CameraModel &cam, const std::vector<Detection> &dets, double axis_m, const std::string &caption);

}  // namespace ks::vision
