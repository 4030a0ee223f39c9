/* The camera calibration file (host/vision/camera_model.cpp): a file in the layout OpenCV's
 * calibration sample writes, written here with cv::FileStorage, loads to the same numbers; our
 * own writer round-trips; each broken file gives its message (file, field, fix). */
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include <opencv2/core.hpp>

#include "camera_model.hpp"
#include "vision_error.hpp"
#include "vision_fixture.hpp"

#include <csetjmp>
#include <cstdarg>
#include <cstddef>

extern "C" {
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

using namespace ks::vision;

std::string g_dir;

// What load_camera throws for path ("" when it loads).
std::string error_of(const std::string &path, bool require_pose = true)
{
    try {
        load_camera(path, require_pose);
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

// A calibration in the sample's layout (calibration.cpp's saveCameraParams), extra keys included.
std::string opencv_sample_file(const std::string &name, bool with_pose)
{
    const std::string path = g_dir + "/" + name + ".yaml";
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "calibration_time" << "Thu Dec 17 07:00:00 2026";
    fs << "nframes" << 20 << "image_width" << 1280 << "image_height" << 720;
    fs << "board_width" << 9 << "board_height" << 6 << "square_size" << 0.025 << "flags" << 0;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 910.5, 0, 641.2, 0, 909.8, 362.7, 0, 0, 1);
    fs << "distortion_coefficients" << (cv::Mat_<double>(5, 1) << 0.11, -0.23, 0.001, -0.002, 0.09);
    fs << "avg_reprojection_error" << 0.31;
    if (with_pose) {
        fs << "camera_pose" << "{";
        fs << "position" << "[:" << 0.1 << -0.6 << 0.4 << "]";
        fs << "rotvec" << "[:" << -2.5 << 0.0 << 0.1 << "]";
        fs << "}";
    }
    return path;
}

// The sample's file with one node replaced by `line` (or removed): the first line starting with
// `key` (after spaces) and the lines after it indented deeper (its value's continuation).
std::string edited(const std::string &name, const std::string &key, const std::string &line)
{
    std::ifstream in(opencv_sample_file("src_" + name, true));
    const std::string path = g_dir + "/" + name + ".yaml";
    std::ofstream out(path);
    std::string l;
    size_t node_indent = std::string::npos;  // set while skipping the node
    bool done = false;
    while (std::getline(in, l)) {
        const size_t at = l.find_first_not_of(' ');
        if (node_indent != std::string::npos && at != std::string::npos && at > node_indent) continue;
        node_indent = std::string::npos;
        if (!done && at != std::string::npos && l.compare(at, key.size(), key) == 0) {
            done = true;
            node_indent = at;
            if (!line.empty()) out << line << "\n";
            continue;
        }
        out << l << "\n";
    }
    assert_true(done);
    return path;
}

void opencv_layout_loads(void **)
{
    const CameraModel c = load_camera(opencv_sample_file("sample", true), true);
    assert_int_equal(c.size.width, 1280);
    assert_int_equal(c.size.height, 720);
    assert_true(c.K(0, 0) == 910.5 && c.K(1, 1) == 909.8 && c.K(0, 2) == 641.2 && c.K(1, 2) == 362.7);
    assert_int_equal(c.dist.total(), 5);
    assert_true(c.dist.at<double>(0, 4) == 0.09);
    assert_true(c.has_pose);
    assert_true((c.base_T_cam.translation() - Eigen::Vector3d(0.1, -0.6, 0.4)).norm() < 1e-12);
    assert_true(std::fabs(Eigen::AngleAxisd(c.base_T_cam.linear()).angle() - std::hypot(2.5, 0.1)) < 1e-12);
    // without camera_pose: fine for calibrate, an error for a run
    const std::string bare = opencv_sample_file("bare", false);
    assert_false(load_camera(bare, false).has_pose);
    assert_string_equal(error_of(bare).c_str(),
                        (bare + ": camera_pose: missing; expected the camera's pose in the robot base frame {position: [x, y, z] (m), "
                                "rotvec: [rx, ry, rz] (rad)} (docs/vision.md#camera-pose)").c_str());
}

void round_trip(void **)
{
    const CameraModel a = vt::synthetic_camera();
    const std::string path = g_dir + "/ours.yaml";
    CalibrationInfo info{12, 0.27, "chessboard 9x6 0.025 m"};
    save_camera(path, a, &info);
    const CameraModel b = load_camera(path, true);
    assert_true(a.size == b.size);
    assert_true(cv::norm(cv::Mat(a.K), cv::Mat(b.K)) == 0);
    assert_true(cv::norm(a.dist, b.dist) == 0);
    assert_true((a.base_T_cam.matrix() - b.base_T_cam.matrix()).norm() < 1e-12);
    cv::FileStorage fs(path, cv::FileStorage::READ);
    assert_int_equal(int(fs["nframes"]), 12);
    assert_true(double(fs["avg_reprojection_error"]) == 0.27);
}

void broken_files(void **)
{
    struct Case {
        const char *name, *key, *line, *message;
    } cases[] = {
        {"no_matrix", "camera_matrix", "", "camera_matrix: missing; expected a 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1]"
                                           " (docs/vision.md: calibrate with kinsync-vision calibrate)"},
        {"no_width", "image_width", "", "image_width: missing; expected the image size in pixels (docs/vision.md: calibrate with kinsync-vision calibrate)"},
        {"width_type", "image_width", "image_width: wide", "image_width: expected a positive integer up to 16384 (pixels)"},
        // the synthetic camera would render 100000 px wide: cv::remap's assertion aborted the run
        {"width_huge", "image_width", "image_width: 100000", "image_width: expected a positive integer up to 16384 (pixels)"},
        // dt u read fx 910.5 as 255 and passed
        {"dt_uchar", "dt", "   dt: u", "camera_matrix.dt: expected d or f (the data as doubles or floats), got 'u'"},
        {"dt_channels", "dt", "   dt: \"2d\"", "camera_matrix.dt: expected d or f (the data as doubles or floats), got '2d'"},
        {"dt_missing", "dt", "", "camera_matrix.dt: expected d or f (the data as doubles or floats), got none"},
        {"rows_huge", "rows", "   rows: 100000", "camera_matrix.rows: expected a count from 1 to 14"},
        {"cols_type", "cols", "   cols: three", "camera_matrix.cols: expected a count from 1 to 14"},
        {"data_short", "data", "   data: [ 910.5, 0., 641.2 ]", "camera_matrix.data: expected rows x cols = 9 numbers [a, b, ...]"},
        {"data_text", "data", "   data: [ 910.5, 0., 641.2, 0., 909.8, 362.7, 0., 0., one ]", "camera_matrix.data[8]: expected a number"},
        {"no_dist", "distortion_coefficients", "", "distortion_coefficients: missing; expected 4, 5, 8, 12 or 14 distortion coefficients "
                                                   "(k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]) (docs/vision.md: calibrate with kinsync-vision calibrate)"},
        {"matrix_plain", "camera_matrix", "camera_matrix: [1, 2, 3]",
         "camera_matrix: expected a 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1] as an opencv-matrix (rows, cols, dt, data)"},
        {"pose_list", "camera_pose", "camera_pose: [1, 2]", "camera_pose: expected a map {position, rotvec}"},
        {"pose_degrees", "rotvec", "   rotvec: [ 180., 0., 0. ]", "camera_pose.rotvec: expected an angle <= pi (rad, not degrees)"},
        {"pose_short", "position", "   position: [ 0.1, 0.2 ]", "camera_pose.position: expected a position [x, y, z] (m, robot base frame)"},
    };
    int bad = 0;
    for (const Case &c : cases) {
        const std::string path = edited(c.name, c.key, c.line);
        const std::string want = path + ": " + c.message, got = error_of(path);
        if (got != want) {
            std::printf("%s:\n  want %s\n  got  %s\n", c.name, want.c_str(), got.c_str());
            bad++;
        }
    }
    // values, not layout: a focal length of 0, a principal point outside the image, 3 coefficients
    const std::string f0 = g_dir + "/f0.yaml";
    CameraModel c = vt::synthetic_camera();
    c.K(0, 0) = 0;
    save_camera(f0, c);
    bad += error_of(f0) != f0 + ": camera_matrix: focal lengths fx, fy must be > 0 (pixels)";
    c = vt::synthetic_camera();
    c.K(0, 2) = 700;
    save_camera(f0, c);
    bad += error_of(f0) != f0 + ": camera_matrix: principal point (cx, cy) outside the image_width x image_height image";
    c = vt::synthetic_camera();
    c.dist = (cv::Mat_<double>(1, 3) << 0.1, 0.2, 0.3);
    save_camera(f0, c);
    bad += error_of(f0).rfind(f0 + ": distortion_coefficients: expected 4, 5, 8, 12 or 14", 0) != 0;
    c = vt::synthetic_camera();
    c.K(1, 1) = std::nan("");
    save_camera(f0, c);
    bad += error_of(f0) != f0 + ": camera_matrix: has a value that is not a finite number";
    const std::string none = g_dir + "/none.yaml";
    bad += error_of(none) != none + ": cannot open the camera calibration file (is the path right?)";
    const std::string big = g_dir + "/big.yaml";
    std::ofstream(big) << "%YAML:1.0\n---\n#" << std::string(1 << 20, 'x') << "\n";
    bad += error_of(big) != big + ": larger than 1048576 bytes; expected a calibration file of about 1 kB (is it the right file?)";
    const std::string junk = g_dir + "/junk.yaml";
    std::ofstream(junk) << "%YAML:1.0\n---\ncamera_matrix: [ 1, 2\n";
    bad += error_of(junk).rfind(junk + ": not a calibration file OpenCV can read (", 0) != 0;
    assert_int_equal(bad, 0);
}

}  // namespace

int main()
{
    char tmpl[] = "/tmp/kinsync-camera-XXXXXX";
    g_dir = mkdtemp(tmpl);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(opencv_layout_loads),
        cmocka_unit_test(round_trip),
        cmocka_unit_test(broken_files),
    };
    const int r = cmocka_run_group_tests(tests, nullptr, nullptr);
    std::system(("rm -rf " + g_dir).c_str());
    return r;
}
