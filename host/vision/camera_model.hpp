// The camera of kinsync-vision: pinhole intrinsics and lens distortion in OpenCV's calibration
// YAML (the FileStorage layout of OpenCV's calibration sample: image_width, image_height,
// camera_matrix, distortion_coefficients), plus the camera's pose in the robot base frame
// (camera_pose: position, rotvec), which kinsync adds to the same file. docs/vision.md.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>

namespace ks::vision {

// The longest image side kinsync-vision reads, renders or takes from a calibration file (px; a
// 16384x16384 grey image is 256 MiB).
constexpr int kMaxImageSide = 16384;

struct CameraModel {
    cv::Size size;                // image size the intrinsics are for (px)
    cv::Matx33d K;                // fx 0 cx; 0 fy cy; 0 0 1
    cv::Mat dist;                 // 1xN double, N of 4, 5, 8, 12, 14 (OpenCV's order k1 k2 p1 p2 k3 ...)
    bool has_pose = false;        // camera_pose given
    Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();  // camera axes: x right, y down, z forward
};

// What calibrate adds to the file besides the model.
struct CalibrationInfo {
    int n_images = 0;
    double rms_px = 0.0;          // RMS reprojection error over all views
    std::string board;            // "chessboard 9x6 0.025 m", ...
};

// Reads path; throws Error naming the file, the field and the fix (missing, wrong type or size,
// non-finite, focal lengths <= 0, principal point outside the image). require_pose: camera_pose
// must be there too.
CameraModel load_camera(const std::string &path, bool require_pose);

// Throws Error unless an image of `image` px has the calibration's size (a camera at another resolution).
void check_image_size(cv::Size image, cv::Size calibrated);

// Writes path in the same layout (OpenCV's FileStorage YAML); throws Error if it cannot.
void save_camera(const std::string &path, const CameraModel &cam, const CalibrationInfo *info = nullptr);

}  // namespace ks::vision
