// OpenCV calibration YAML in and out, checked field by field.
#include "camera_model.hpp"

#include <cmath>
#include <ctime>
#include <opencv2/core/eigen.hpp>

#include "task_motion.hpp"
#include "vision_error.hpp"

namespace ks::vision {

namespace {

const char *const kFix = " (docs/vision.md: calibrate with kinsync-vision calibrate)";

[[noreturn]] void fail(const std::string &path, const std::string &field, const std::string &what)
{
    throw Error(path + ": " + field + ": " + what);
}

int read_int(const cv::FileNode &root, const std::string &path, const char *key)
{
    cv::FileNode n = root[key];
    if (n.empty()) fail(path, key, std::string("missing; expected the image size in pixels") + kFix);
    if (!n.isInt() || int(n) <= 0) fail(path, key, "expected a positive integer (pixels)");
    return int(n);
}

// An opencv-matrix node of rows x cols doubles (cols < 0: a row or column of any of the counts).
cv::Mat read_matrix(const cv::FileNode &root, const std::string &path, const char *key, const char *what)
{
    cv::FileNode n = root[key];
    if (n.empty()) fail(path, key, std::string("missing; expected ") + what + kFix);
    cv::Mat m;
    try {
        n >> m;
    } catch (const cv::Exception &) {
        m.release();
    }
    if (m.empty()) fail(path, key, std::string("expected ") + what + " as an opencv-matrix (rows, cols, dt, data)");
    m.convertTo(m, CV_64F);
    if (!cv::checkRange(m)) fail(path, key, "has a value that is not a finite number");
    return m;
}

cv::Mat read_dist(const cv::FileNode &root, const std::string &path)
{
    const char *what = "4, 5, 8, 12 or 14 distortion coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]])";
    cv::Mat d = read_matrix(root, path, "distortion_coefficients", what);
    const int n = static_cast<int>(d.total());
    if ((d.rows != 1 && d.cols != 1) || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14))
        fail(path, "distortion_coefficients", std::string("expected ") + what + ", got " + std::to_string(d.rows) + "x" + std::to_string(d.cols));
    return d.reshape(1, 1).clone();
}

Eigen::Vector3d read_vec3(const cv::FileNode &pose, const std::string &path, const char *key, const char *what)
{
    cv::FileNode n = pose[key];
    const std::string field = std::string("camera_pose.") + key;
    if (n.empty()) fail(path, field, std::string("missing; expected ") + what);
    if (!n.isSeq() || n.size() != 3) fail(path, field, std::string("expected ") + what);
    Eigen::Vector3d v;
    for (int i = 0; i < 3; i++) {
        if (!n[i].isReal() && !n[i].isInt()) fail(path, field, std::string("expected ") + what);
        v[i] = double(n[i]);
        if (!std::isfinite(v[i])) fail(path, field, "has a value that is not a finite number");
    }
    return v;
}

CameraModel read_camera(const cv::FileStorage &fs, const std::string &path, bool require_pose)
{
    cv::FileNode root = fs.root();
    CameraModel c;
    c.size = cv::Size(read_int(root, path, "image_width"), read_int(root, path, "image_height"));
    cv::Mat k = read_matrix(root, path, "camera_matrix", "a 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1]");
    if (k.rows != 3 || k.cols != 3) fail(path, "camera_matrix", "expected 3x3, got " + std::to_string(k.rows) + "x" + std::to_string(k.cols));
    c.K = cv::Matx33d(k);
    if (!(c.K(0, 0) > 0 && c.K(1, 1) > 0)) fail(path, "camera_matrix", "focal lengths fx, fy must be > 0 (pixels)");
    if (c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1)
        fail(path, "camera_matrix", "expected a pinhole matrix: bottom row 0 0 1 and zero below the diagonal");
    if (c.K(0, 2) < 0 || c.K(0, 2) > c.size.width || c.K(1, 2) < 0 || c.K(1, 2) > c.size.height)
        fail(path, "camera_matrix", "principal point (cx, cy) outside the image_width x image_height image");
    c.dist = read_dist(root, path);
    cv::FileNode pose = root["camera_pose"];
    if (pose.empty()) {
        if (require_pose)
            fail(path, "camera_pose", "missing; expected the camera's pose in the robot base frame {position: [x, y, z] (m), "
                                      "rotvec: [rx, ry, rz] (rad)} (docs/vision.md#camera-pose)");
        return c;
    }
    if (!pose.isMap()) fail(path, "camera_pose", "expected a map {position, rotvec}");
    Eigen::Vector3d p = read_vec3(pose, path, "position", "a position [x, y, z] (m, robot base frame)");
    Eigen::Vector3d rv = read_vec3(pose, path, "rotvec", "a rotation vector [rx, ry, rz] (rad)");
    if (rv.norm() > M_PI + 1e-6) fail(path, "camera_pose.rotvec", "expected an angle <= pi (rad, not degrees)");
    c.has_pose = true;
    c.base_T_cam = pose_from_rotvec(p, rv);
    return c;
}

}  // namespace

CameraModel load_camera(const std::string &path, bool require_pose)
{
    cv::FileStorage fs;
    try {
        if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
            throw Error(path + ": cannot open the camera calibration file (is the path right?)");
    } catch (const cv::Exception &e) {
        throw Error(path + ": not a calibration file OpenCV can read (" + e.err + ")");
    }
    return read_camera(fs, path, require_pose);
}

void check_image_size(cv::Size image, cv::Size calibrated)
{
    if (image != calibrated)
        throw Error("image of " + std::to_string(image.width) + "x" + std::to_string(image.height) + " px, but the calibration is for " +
                    std::to_string(calibrated.width) + "x" + std::to_string(calibrated.height) + ": calibrate at this size (docs/vision.md)");
}

void save_camera(const std::string &path, const CameraModel &cam, const CalibrationInfo *info)
{
    cv::FileStorage fs;
    try {
        fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    } catch (const cv::Exception &e) {
        throw Error(path + ": cannot write (" + e.err + ")");
    }
    if (!fs.isOpened()) throw Error(path + ": cannot write the camera calibration file (does its folder exist?)");
    char when[64];
    const std::time_t now = std::time(nullptr);
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::gmtime(&now));
    fs << "calibration_time" << when;
    if (info) {
        fs << "nframes" << info->n_images;
        fs << "board" << info->board;
    }
    fs << "image_width" << cam.size.width << "image_height" << cam.size.height;
    fs << "camera_matrix" << cv::Mat(cam.K);
    fs << "distortion_coefficients" << cam.dist;
    if (info) fs << "avg_reprojection_error" << info->rms_px;
    if (cam.has_pose) {
        const Eigen::Vector3d p = cam.base_T_cam.translation(), rv = rotvec_of(cam.base_T_cam.linear());
        fs << "camera_pose" << "{";
        fs << "position" << "[:" << p.x() << p.y() << p.z() << "]";
        fs << "rotvec" << "[:" << rv.x() << rv.y() << rv.z() << "]";
        fs << "}";
    }
}

}  // namespace ks::vision
