/* kinsync-vision calibrate (host/vision/calibrate.cpp): a chessboard and a ChArUco board, rendered
 * here in 12 poses through a known camera (pinhole by homography, k1/k2 distortion by a remap,
 * noise), calibrate back to that camera, through calibrate_images and the command line; the file
 * written loads to what was returned; each bad input gives its message and exit status. */
#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calibrate.hpp"
#include "camera_model.hpp"
#include "vision_fixture.hpp"

extern "C" {
#include <cmocka.h>
}

namespace {

using namespace ks::vision;

// The camera the images are rendered through.
const cv::Size kSize(640, 480);
const cv::Matx33d kK(600, 0, 320, 0, 600, 240, 0, 0, 1);
const cv::Matx<double, 1, 5> kDist(-0.05, 0.01, 0, 0, 0);
constexpr int kViews = 12;
constexpr int kSuper = 4;          // the ideal image is drawn at 4x and area-averaged: no aliasing
constexpr int kSquarePx = 120;     // board images: pixels per square
constexpr double kNoise = 2.0;     // grey levels
constexpr unsigned char kBackground = 110;

const char *const kChessSpec = "chessboard:9x6:0.03";
const char *const kCharucoSpec = "charuco:9x7:0.03:0.015:DICT_4X4_50";

std::string g_dir, g_chess, g_charuco;

// A flat board's printed image: board metres (x right, y down from its top left) times px_per_m.
struct BoardImage {
    cv::Mat image;
    double px_per_m = 0;
};

// 9x6 inner corners: 10x7 squares of 0.03 m, half a square of white around.
BoardImage chessboard_image()
{
    const int m = kSquarePx / 2;
    cv::Mat img(7 * kSquarePx + 2 * m, 10 * kSquarePx + 2 * m, CV_8U, cv::Scalar(255));
    for (int r = 0; r < 7; r++)
        for (int c = 0; c < 10; c++)
            if ((r + c) % 2 == 0) img(cv::Rect(m + c * kSquarePx, m + r * kSquarePx, kSquarePx, kSquarePx)).setTo(0);
    return {img, kSquarePx / 0.03};
}

// 9x7 squares of 0.03 m with 0.015 m markers (the OpenCV tutorial's proportions), half a square of white around.
BoardImage charuco_image()
{
    const cv::Ptr<cv::aruco::CharucoBoard> board =
        cv::aruco::CharucoBoard::create(9, 7, 0.03f, 0.015f, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
    BoardImage b{cv::Mat(), kSquarePx / 0.03};
    board->draw(cv::Size(10 * kSquarePx, 8 * kSquarePx), b.image, kSquarePx / 2, 1);
    return b;
}

// Board image pixel -> ideal image pixel, the board's centre at cam_T_centre. Pixel centres are at
// integers: board metres x are at pixel x px_per_m - 0.5.
cv::Matx33d board_to_ideal(const BoardImage &b, const Eigen::Isometry3d &cam_T_centre)
{
    const Eigen::Matrix3d R = cam_T_centre.linear();
    const Eigen::Vector3d centre(0.5 * b.image.cols / b.px_per_m, 0.5 * b.image.rows / b.px_per_m, 0);
    const Eigen::Vector3d t = cam_T_centre.translation() - R * centre;
    const cv::Matx33d Rt(R(0, 0), R(0, 1), t.x(), R(1, 0), R(1, 1), t.y(), R(2, 0), R(2, 1), t.z());
    const double m = 1.0 / b.px_per_m;
    return kK * Rt * cv::Matx33d(m, 0, 0.5 * m, 0, m, 0.5 * m, 0, 0, 1);
}

// The whole board image, white border included, at least 3 px inside the ideal image (barrel
// distortion only moves it inwards).
bool in_view(const BoardImage &b, const Eigen::Isometry3d &cam_T_centre)
{
    const float w = float(b.image.cols) - 0.5f, h = float(b.image.rows) - 0.5f;
    std::vector<cv::Point2f> outline{{-0.5f, -0.5f}, {w, -0.5f}, {w, h}, {-0.5f, h}};
    cv::perspectiveTransform(outline, outline, board_to_ideal(b, cam_T_centre));
    const cv::Rect2f inside(3, 3, float(kSize.width - 6), float(kSize.height - 6));
    return std::all_of(outline.begin(), outline.end(), [&](const cv::Point2f &p) { return inside.contains(p); });
}

// View i: the board tilted 20, 30 or 40 degrees about an axis that turns 30 degrees a view, turned
// in its plane by up to 30 degrees, its centre 0.55 to 0.8 m away, then moved towards an edge or a
// corner of the image (turning 135 degrees a view) as far as it stays in view: the views cover the
// image, as the distortion needs.
Eigen::Isometry3d view_pose(const BoardImage &b, int i)
{
    const double phi = i * M_PI / 6, tilt = (20 + 10 * (i % 3)) * M_PI / 180, roll = ((i * 7) % 13 - 6) * 5 * M_PI / 180;
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = (Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(phi), std::sin(phi), 0)) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                     .toRotationMatrix();
    const double z = 0.55 + 0.25 * ((i * 5) % 12) / 11.0, psi = i * 3 * M_PI / 4;
    const Eigen::Vector3d to_edge(z * std::cos(psi) * kK(0, 2) / kK(0, 0), z * std::sin(psi) * kK(1, 2) / kK(1, 1), 0);  // centre to the edge
    p.translation() = Eigen::Vector3d(0, 0, z);
    assert_true(in_view(b, p));
    double lo = 0, hi = 1;  // bisection: the farthest fraction of to_edge still in view
    for (int k = 0; k < 20; k++) {
        const double mid = 0.5 * (lo + hi);
        p.translation() = Eigen::Vector3d(0, 0, z) + mid * to_edge;
        (in_view(b, p) ? lo : hi) = mid;
    }
    p.translation() = Eigen::Vector3d(0, 0, z) + lo * to_edge;
    return p;
}

// Distorted pixel -> its ideal (undistorted) pixel, for cv::remap.
void distortion_maps(cv::Mat &map_x, cv::Mat &map_y)
{
    std::vector<cv::Point2f> px, ideal;
    for (int v = 0; v < kSize.height; v++)
        for (int u = 0; u < kSize.width; u++) px.emplace_back(float(u), float(v));
    cv::undistortPoints(px, ideal, kK, kDist, cv::noArray(), kK, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-12));
    cv::Mat xy[2];
    cv::split(cv::Mat(ideal).reshape(2, kSize.height), xy);
    map_x = xy[0];
    map_y = xy[1];
}

cv::Mat camera_image(const BoardImage &b, const Eigen::Isometry3d &pose, cv::RNG &rng)
{
    static cv::Mat map_x, map_y;
    if (map_x.empty()) distortion_maps(map_x, map_y);
    const cv::Matx33d H = board_to_ideal(b, pose);
    const cv::Matx33d up(kSuper, 0, 0.5 * (kSuper - 1), 0, kSuper, 0.5 * (kSuper - 1), 0, 0, 1);  // 1x pixel -> 4x pixel
    cv::Mat fine, ideal, img;
    cv::warpPerspective(b.image, fine, up * H, kSize * kSuper, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(kBackground));
    cv::resize(fine, ideal, kSize, 0, 0, cv::INTER_AREA);
    cv::remap(ideal, img, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::Mat noise(kSize, CV_16S);
    rng.fill(noise, cv::RNG::NORMAL, 0, kNoise);
    cv::add(img, noise, img, cv::noArray(), CV_8U);
    return img;
}

std::string render_views(const std::string &name, const BoardImage &b)
{
    const std::string dir = g_dir + "/" + name;
    assert_int_equal(mkdir(dir.c_str(), 0755), 0);
    cv::RNG rng(7);
    for (int i = 0; i < kViews; i++) {
        char file[32];
        std::snprintf(file, sizeof file, "/view_%02d.png", i);
        assert_true(cv::imwrite(dir + file, camera_image(b, view_pose(b, i), rng)));
    }
    return dir;
}

int setup(void **)
{
    g_chess = render_views("chess", chessboard_image());
    g_charuco = render_views("charuco", charuco_image());
    const cv::Mat blank(kSize, CV_8U, cv::Scalar(kBackground));  // no board: "not found"
    assert_true(cv::imwrite(g_chess + "/blank.png", blank) && cv::imwrite(g_charuco + "/blank.png", blank));
    std::ofstream(g_charuco + "/broken.png") << "not a PNG\n";
    return 0;
}

struct Run {
    int status = -1;
    std::string out, err;
};

std::string slurp(const std::string &path)
{
    std::ostringstream s;
    s << std::ifstream(path).rdbuf();
    return s.str();
}

// calibrate_main on args, its stdout and stderr caught in files.
Run run_cli(std::vector<std::string> args)
{
    args.insert(args.begin(), "calibrate");
    std::vector<char *> argv;
    for (std::string &a : args) argv.push_back(a.data());
    const std::string out = g_dir + "/stdout.txt", err = g_dir + "/stderr.txt";
    std::fflush(stdout);
    std::fflush(stderr);
    const int saved_out = dup(1), saved_err = dup(2);
    const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), fe = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fo, 1);
    dup2(fe, 2);
    close(fo);
    close(fe);
    Run r;
    r.status = calibrate_main(int(argv.size()), argv.data());
    std::fflush(stdout);
    std::fflush(stderr);
    dup2(saved_out, 1);
    dup2(saved_err, 2);
    close(saved_out);
    close(saved_err);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

bool has(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

std::string first_line(const std::string &s) { return s.substr(0, s.find('\n')); }

void assert_recovered(const char *what, const Calibration &c)
{
    const cv::Matx33d &K = c.camera.K;
    std::printf("%s: fx %.3f fy %.3f (truth 600, %+.3f %%, %+.3f %%) cx %.3f cy %.3f (truth 320, 240) k1 %.4f k2 %.4f (truth -0.05, 0.01) "
                "RMS %.4f px over %d views\n",
                what, K(0, 0), K(1, 1), 100 * (K(0, 0) / 600 - 1), 100 * (K(1, 1) / 600 - 1), K(0, 2), K(1, 2), c.camera.dist.at<double>(0),
                c.camera.dist.at<double>(1), c.info.rms_px, c.info.n_images);
    assert_true(std::fabs(K(0, 0) / kK(0, 0) - 1) < 0.005);
    assert_true(std::fabs(K(1, 1) / kK(1, 1) - 1) < 0.005);
    assert_true(std::fabs(K(0, 2) - kK(0, 2)) < 2);
    assert_true(std::fabs(K(1, 2) - kK(1, 2)) < 2);
    assert_true(c.info.rms_px < 0.5);
    assert_true(c.camera.size == kSize);
    assert_int_equal(c.camera.dist.total(), 5);
}

void assert_same_camera(const CameraModel &a, const CameraModel &b)
{
    assert_true(a.size == b.size);
    assert_true(cv::norm(cv::Mat(a.K), cv::Mat(b.K), cv::NORM_INF) == 0);
    assert_true(cv::norm(a.dist, b.dist, cv::NORM_INF) == 0);
}

void chessboard(void **)
{
    const Calibration c = calibrate_images(parse_board(kChessSpec), g_chess, stdout);
    assert_recovered("chessboard", c);
    assert_int_equal(c.info.n_images, kViews);
    assert_string_equal(c.info.board.c_str(), "chessboard 9x6 0.03 m");
    const std::string path = g_dir + "/chess.yaml";
    const Run r = run_cli({"--board", kChessSpec, "--images", g_chess, "--out", path});
    std::fputs(r.out.c_str(), stdout);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err.c_str(), "");
    assert_true(has(r.out, "  blank.png: not found: no chessboard of 9x6 inner corners (the whole board in the image, sharp, without glare?)\n"));
    assert_true(has(r.out, "  view_00.png: found 54 corners\n"));
    assert_true(has(r.out, "12 of 13 images used; RMS reprojection error"));
    assert_true(has(r.out, "kinsync-vision calibrate: wrote " + path + ", without camera_pose: add the camera's pose in the robot base frame "
                           "(docs/vision.md#camera-pose)"));
    const CameraModel loaded = load_camera(path, false);
    assert_same_camera(loaded, c.camera);
    assert_false(loaded.has_pose);
    cv::FileStorage fs(path, cv::FileStorage::READ);
    assert_int_equal(int(fs["nframes"]), kViews);
    assert_string_equal(std::string(fs["board"]).c_str(), "chessboard 9x6 0.03 m");
    assert_true(double(fs["avg_reprojection_error"]) == c.info.rms_px);
}

void charuco(void **)
{
    const Calibration c = calibrate_images(parse_board(kCharucoSpec), g_charuco, stdout);
    assert_recovered("charuco", c);
    assert_int_equal(c.info.n_images, kViews);
    assert_string_equal(c.info.board.c_str(), "charuco 9x7 0.03 m marker 0.015 m DICT_4X4_50");
    const std::string path = g_dir + "/charuco.yaml";
    const Run r = run_cli({"--images", g_charuco, "--board", kCharucoSpec, "--out", path, "--camera-pose", "0.1,-0.6,0.4,-2.5,0,0.1"});
    std::fputs(r.out.c_str(), stdout);
    assert_int_equal(r.status, 0);
    assert_true(has(r.out, "  blank.png: not found: no DICT_4X4_50 markers (the right DICT? the board in the image, sharp?)\n"));
    assert_true(has(r.out, "  broken.png: not a PNG, JPEG, BMP or TIFF image (by its first bytes, whatever its name); skipped\n"));
    assert_true(has(r.out, "  view_00.png: found 48 corners from 31 markers\n"));
    assert_true(has(r.out, "12 of 14 images used; RMS reprojection error"));
    assert_true(has(r.out, "kinsync-vision calibrate: wrote " + path + ", with camera_pose\n"));
    const CameraModel loaded = load_camera(path, true);
    assert_same_camera(loaded, c.camera);
    assert_true((loaded.base_T_cam.translation() - Eigen::Vector3d(0.1, -0.6, 0.4)).norm() < 1e-12);
    const Eigen::AngleAxisd rot(loaded.base_T_cam.linear());
    assert_true((rot.angle() * rot.axis() - Eigen::Vector3d(-2.5, 0, 0.1)).norm() < 1e-12);
}

// The chessboard views at twice the size (1280x960): found on a smaller copy, refined on the image.
void large_images(void **)
{
    const std::string dir = g_dir + "/large";
    assert_int_equal(mkdir(dir.c_str(), 0755), 0);
    for (int i = 0; i < kViews; i++) {
        char file[32];
        std::snprintf(file, sizeof file, "/view_%02d.png", i);
        cv::Mat big;
        cv::resize(cv::imread(g_chess + file, cv::IMREAD_GRAYSCALE), big, kSize * 2, 0, 0, cv::INTER_CUBIC);
        assert_true(cv::imwrite(dir + file, big));
    }
    const Calibration c = calibrate_images(parse_board(kChessSpec), dir, stdout);
    const cv::Matx33d &K = c.camera.K;
    std::printf("large: fx %.3f fy %.3f (truth 1200) cx %.3f cy %.3f (truth 640.5, 480.5) RMS %.4f px\n", K(0, 0), K(1, 1), K(0, 2), K(1, 2),
                c.info.rms_px);
    assert_true(std::fabs(K(0, 0) / 1200 - 1) < 0.005 && std::fabs(K(1, 1) / 1200 - 1) < 0.005);
    assert_true(std::fabs(K(0, 2) - 640.5) < 4 && std::fabs(K(1, 2) - 480.5) < 4);  // 2 px of the original image
    assert_true(c.info.rms_px < 1.0);
}

// A folder under g_dir with the given images of the chessboard views (and extra files).
std::string folder(const std::string &name, const std::vector<int> &views)
{
    const std::string dir = g_dir + "/" + name;
    assert_int_equal(mkdir(dir.c_str(), 0755), 0);
    for (int v : views) {
        char file[32];
        std::snprintf(file, sizeof file, "/view_%02d.png", v);
        assert_true(cv::imwrite(dir + file, cv::imread(g_chess + file)));
    }
    return dir;
}

// Bad input: status 2 (1: FILE cannot be written), the message's first line; usage: the usage follows.
void expect(const std::vector<std::string> &args, int status, const std::string &message, bool usage)
{
    const Run r = run_cli(args);
    if (r.status != status || first_line(r.err) != "kinsync-vision calibrate: " + message || has(r.err, "usage:") != usage) {
        std::printf("status %d (want %d)\n  want kinsync-vision calibrate: %s\n  got  %s\n", r.status, status, message.c_str(), r.err.c_str());
        fail();
    }
}

void bad_input(void **)
{
    const std::string out = g_dir + "/bad.yaml";
    const std::string few = folder("few", {0, 1, 2, 3});
    assert_true(cv::imwrite(few + "/blank.png", cv::Mat(kSize, CV_8U, cv::Scalar(kBackground))));
    expect({"--board", kChessSpec, "--images", few, "--out", out}, 2,
           "--images " + few + ": the board is in only 4 of 5 images; calibration needs at least 5 (15-25 is better): take more views, the "
           "whole board in each, tilted and at different distances (docs/vision.md#calibrating-a-camera)", false);
    expect({"--board", "chessboard:8x6:0.03", "--images", few, "--out", out}, 2,
           "--images " + few + ": the board is in only 0 of 5 images; calibration needs at least 5 (15-25 is better): take more views, the "
           "whole board in each, tilted and at different distances; or is --board wrong? (a chessboard's COLSxROWS counts inner corners) "
           "(docs/vision.md#calibrating-a-camera)", false);

    const std::string forms = "chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT (e.g. chessboard:9x6:0.025)";
    expect({"--board", "chessboard:9x6", "--images", few, "--out", out}, 2, "--board takes " + forms + ", not 'chessboard:9x6'", true);
    expect({"--board", "checker:9x6:0.03", "--images", few, "--out", out}, 2, "--board takes " + forms + ", not 'checker:9x6:0.03'", true);
    expect({"--board", "chessboard:9:0.03", "--images", few, "--out", out}, 2,
           "--board chessboard:9:0.03: COLSxROWS is the number of inner corners across and down, each at least 3 (e.g. 9x6), not '9'", true);
    expect({"--board", "chessboard:9x6:25", "--images", few, "--out", out}, 2,
           "--board chessboard:9x6:25: SQUARE is a side in metres (0.025 for 25 mm), not '25'", true);
    expect({"--board", "charuco:7x5:0.04:0.05:DICT_4X4_50", "--images", few, "--out", out}, 2,
           "--board charuco:7x5:0.04:0.05:DICT_4X4_50: MARKER, the marker's side, must be smaller than SQUARE, the square's", true);
    expect({"--board", "charuco:12x12:0.02:0.015:DICT_4X4_50", "--images", few, "--out", out}, 2,
           "--board charuco:12x12:0.02:0.015:DICT_4X4_50: a 12x12 ChArUco board has 72 markers but DICT_4X4_50 only 50: a larger "
           "dictionary (e.g. DICT_4X4_1000)", true);
    const Run dict = run_cli({"--board", "charuco:7x5:0.04:0.03:DICT_4x4_50", "--images", few, "--out", out});
    assert_int_equal(dict.status, 2);
    assert_true(has(first_line(dict.err), ": DICT is one of OpenCV's ArUco dictionaries (DICT_4X4_50, DICT_4X4_100, "));
    assert_true(has(first_line(dict.err), "DICT_APRILTAG_36h11), not 'DICT_4x4_50'"));

    const std::string empty = folder("empty", {});
    const std::string no_images = "--images " + empty + ": no images in this folder (.png .jpg .jpeg .bmp .tif .tiff)";
    expect({"--board", kChessSpec, "--images", empty, "--out", out}, 2, no_images, false);
    std::ofstream(empty + "/notes.txt") << "not an image\n";
    expect({"--board", kChessSpec, "--images", empty, "--out", out}, 2, no_images, false);
    expect({"--board", kChessSpec, "--images", g_dir + "/none", "--out", out}, 2,
           "--images " + g_dir + "/none: no such folder; give the folder of the board's images", false);

    // a file of 57 bytes claiming 100000x100000 px: skipped unread (cv::imread's exception aborted calibrate)
    const std::string hostile = folder("hostile", {0, 1, 2, 3, 4});
    vt::write_bytes(hostile + "/huge.png", vt::small_png(100000, 100000));
    const Run huge = run_cli({"--board", kChessSpec, "--images", hostile, "--out", g_dir + "/hostile.yaml"});
    assert_int_equal(huge.status, 0);
    assert_true(has(huge.out, "\n  huge.png: image of 100000x100000 px: more than 16384 px a side, not read; skipped\n"));
    assert_true(has(huge.out, "kinsync-vision calibrate: 5 of 6 images used"));

    const std::string mixed = folder("mixed", {0, 1, 2, 3, 4, 5});
    cv::Mat small;
    cv::resize(cv::imread(mixed + "/view_03.png"), small, kSize / 2);
    assert_true(cv::imwrite(mixed + "/view_03.png", small));
    expect({"--board", kChessSpec, "--images", mixed, "--out", out}, 2,
           "--images " + mixed + ": view_03.png is 320x240 but view_00.png is 640x480: every image must be from this camera at the resolution "
           "it will run at", false);

    expect({"--board", kChessSpec, "--images", folder("five", {0, 1, 2, 3, 4}), "--out", g_dir + "/no/such/cam.yaml"}, 1,
           g_dir + "/no/such/cam.yaml: cannot write the camera calibration file (does its folder exist?)", false);
}

void bad_options(void **)
{
    const std::string out = g_dir + "/bad.yaml";
    expect({"--images", g_chess, "--out", out}, 2, "--board SPEC is missing: the calibration board, e.g. --board chessboard:9x6:0.025", true);
    expect({"--board", kChessSpec, "--out", out}, 2, "--images DIR is missing: the folder of the board's images", true);
    expect({"--board", kChessSpec, "--images", g_chess}, 2, "--out FILE is missing: the calibration file to write, e.g. --out cam.yaml", true);
    expect({"--board", kChessSpec, "--images", g_chess, "--out", out, "--size", "9x6"}, 2, "unknown option '--size'", true);
    expect({"--board", kChessSpec, "--images", g_chess, "--out"}, 2, "--out needs a value", true);
    expect({"--board", kChessSpec, g_chess}, 2, "unexpected argument '" + g_chess + "'", true);
    expect({"--board", kChessSpec, "--images", g_chess, "--out", out, "--camera-pose", "0.1,0.2,0.3"}, 2,
           "--camera-pose takes X,Y,Z,RX,RY,RZ: the position (m) and rotation vector (rad) in the robot base frame, not '0.1,0.2,0.3'", true);
    expect({"--board", kChessSpec, "--images", g_chess, "--out", out, "--camera-pose", "0,0,0.5,180,0,0"}, 2,
           "--camera-pose 0,0,0.5,180,0,0: RX,RY,RZ is a rotation vector in radians (angle <= pi), not degrees", true);
    const Run help = run_cli({"--help"});
    assert_int_equal(help.status, 0);
    assert_true(help.out.rfind("usage: kinsync-vision calibrate --board SPEC --images DIR --out FILE [--camera-pose X,Y,Z,RX,RY,RZ]\n", 0) == 0);
    assert_string_equal(help.err.c_str(), "");
}

}  // namespace

int main()
{
    char tmpl[] = "/tmp/kinsync-calibrate-XXXXXX";
    g_dir = mkdtemp(tmpl);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chessboard),
        cmocka_unit_test(charuco),
        cmocka_unit_test(large_images),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(bad_options),
    };
    const int r = cmocka_run_group_tests(tests, setup, nullptr);
    std::system(("rm -rf " + g_dir).c_str());
    return r;
}
