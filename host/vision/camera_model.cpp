// OpenCV calibration YAML in and out, checked field by field.
#include "camera_model.hpp"

#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <opencv2/core/eigen.hpp>

#include "task_motion.hpp"
#include "vision_error.hpp"

namespace ks::vision {

namespace {

const char *const kFix = " (docs/vision.md: calibrate with kinsync-vision calibrate)";
constexpr uintmax_t kMaxFileBytes = 1 << 20;  // a calibration file is about 1 kB
constexpr int kMaxMatrixCount = 14;           // rows or columns: 14 distortion coefficients at most

[[noreturn]] void fail(const std::string &path, const std::string &field, const std::string &what)
{
    throw Error(path + ": " + field + ": " + what);
}

int read_int(const cv::FileNode &root, const std::string &path, const char *key)
{
    cv::FileNode n = root[key];
    if (n.empty()) fail(path, key, std::string("missing; expected the image size in pixels") + kFix);
    if (!n.isInt() || int(n) <= 0 || int(n) > kMaxImageSide)
        fail(path, key, "expected a positive integer up to " + std::to_string(kMaxImageSide) + " (pixels)");
    return int(n);
}

// An opencv-matrix node of real numbers, its layout checked before OpenCV reads it: with dt u it
// read 600 as 255, and it allocates rows x cols before it counts the data (cols: three, 48 GB).
cv::Mat read_matrix(const cv::FileNode &root, const std::string &path, const char *key, const char *what)
{
    cv::FileNode n = root[key];
    if (n.empty()) fail(path, key, std::string("missing; expected ") + what + kFix);
    if (!n.isMap()) fail(path, key, std::string("expected ") + what + " as an opencv-matrix (rows, cols, dt, data)");
    const std::string field = key;
    for (const char *count : {"rows", "cols"}) {
        const cv::FileNode c = n[count];
        if (!c.isInt() || int(c) < 1 || int(c) > kMaxMatrixCount)
            fail(path, field + "." + count, "expected a count from 1 to " + std::to_string(kMaxMatrixCount));
    }
    const cv::FileNode dt = n["dt"];
    if (!dt.isString() || (dt.string() != "d" && dt.string() != "f"))
        fail(path, field + ".dt", "expected d or f (the data as doubles or floats), got " +
                                        (dt.isString() ? "'" + dt.string() + "'" : dt.empty() ? "none" : "no letter"));
    const cv::FileNode data = n["data"];
    const size_t values = size_t(int(n["rows"]) * int(n["cols"]));
    if (!data.isSeq() || data.size() != values)
        fail(path, field + ".data", "expected rows x cols = " + std::to_string(values) + " numbers [a, b, ...]");
    for (size_t i = 0; i < values; i++)
        if (!data[int(i)].isReal() && !data[int(i)].isInt()) fail(path, field + ".data[" + std::to_string(i) + "]", "expected a number");
    cv::Mat m;
    n >> m;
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
    std::error_code ec;
    const uintmax_t bytes = std::filesystem::file_size(path, ec);  // fails for what is not a regular file: OpenCV says why
    if (!ec && bytes > kMaxFileBytes)
        throw Error(path + ": larger than " + std::to_string(kMaxFileBytes) + " bytes; expected a calibration file of about 1 kB (is it the right file?)");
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
