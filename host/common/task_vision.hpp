// The optional "vision" section of a task file: which fiducial markers sit where on the object
// frames, and how fast vision may see each frame move. Read with the rest of the task file
// (task_file.cpp); kinsync-vision checks the marker ids against the dictionary (it links OpenCV).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ks {

// One square marker on an object frame. `at` is the marker's pose in its object frame, in
// OpenCV's ArUco convention: the marker's centre at the origin, x to the right and y up as the
// marker is printed, z out of its face; `size` is the side of the black square (m).
struct MarkerSpec {
    int id = 0;
    int frame = 0;
    double size = 0.0;
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
};

// A colour blob on an object frame for the colour detector (the paper's approach): a disc of
// `diameter` (m) whose HSV colour lies in [hsv_low, hsv_high] (OpenCV ranges: H 0..180, S and V
// 0..255), centred at `at` in its object frame.
struct BlobSpec {
    int frame = 0;
    Eigen::Vector3d hsv_low = Eigen::Vector3d::Zero(), hsv_high = Eigen::Vector3d::Zero();
    double diameter = 0.0;
    Eigen::Vector3d at = Eigen::Vector3d::Zero();
};

struct TaskVision {
    bool present = false;        // the task file has a vision section
    std::string dictionary;      // OpenCV's predefined ArUco dictionary, e.g. "DICT_4X4_50"
    std::vector<MarkerSpec> markers;
    std::vector<BlobSpec> blobs;
    // Per object frame: the fastest vision may see it move (m/s, rad/s); faster steps are flagged.
    std::vector<double> max_speed, max_rot_speed;
};

}  // namespace ks
