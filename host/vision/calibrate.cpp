// Board corners per image (chessboard: findChessboardCorners + cornerSubPix; ChArUco: markers, then
// the chessboard corners between them), then one cv::calibrateCamera over every view found (ChArUco:
// twice, the corners placed again with the first camera).
#include "calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "dictionary.hpp"
#include "image_files.hpp"
#include "task_motion.hpp"
#include "vision_error.hpp"

namespace ks::vision {

namespace {

namespace fs = std::filesystem;

constexpr const char *kWho = "kinsync-vision calibrate: ";
constexpr int kMinViews = 5;
constexpr int kMinCharucoCorners = 4;  // a homography's worth: calibrateCamera's start needs it per view
constexpr double kMaxSquareM = 1.0;    // larger is a side in mm or cm
constexpr double kHighRmsPx = 1.0;
constexpr int kFindMaxPx = 1000;       // findChessboardCorners on at most this longest side: it takes seconds to fail on more
const char *const kSeeDocs = " (docs/vision.md#calibrating-a-camera)";

const char *const kUsage =
    "usage: kinsync-vision calibrate --board SPEC --images DIR --out FILE [--camera-pose X,Y,Z,RX,RY,RZ]\n"
    "Calibrates a camera from 15-25 images of a flat calibration board: finds the board in each image of\n"
    "DIR (.png .jpg .jpeg .bmp .tif .tiff, in name order), prints the RMS reprojection error and the\n"
    "intrinsics, and writes FILE, OpenCV's calibration YAML for kinsync-vision --calibration.\n"
    "  --board SPEC        chessboard:COLSxROWS:SQUARE  COLSxROWS inner corners (9x6 on a board of\n"
    "                        10x7 squares), SQUARE the square side (m), e.g. chessboard:9x6:0.025\n"
    "                      charuco:COLSxROWS:SQUARE:MARKER:DICT  COLSxROWS squares, square and marker\n"
    "                        side (m), an OpenCV dictionary, e.g. charuco:7x5:0.04:0.03:DICT_4X4_50\n"
    "  --images DIR        the images, all from this camera at one resolution; at least 5 must show the board\n"
    "  --out FILE          the calibration file to write\n"
    "  --camera-pose P     the camera's pose in the robot base frame, written as camera_pose: position X,Y,Z\n"
    "                      (m) and rotation vector RX,RY,RZ (rad) (docs/vision.md#camera-pose)\n"
    "Exit status: 0 written, 1 FILE cannot be written, 2 a bad option, folder or image set.\n";

std::vector<std::string> split(const std::string &s, char sep)
{
    std::vector<std::string> out(1);
    for (char c : s) {
        if (c == sep) out.emplace_back();
        else out.back() += c;
    }
    return out;
}

// A finite number, all of s; false if it is not one.
bool to_number(const std::string &s, double &x)
{
    char *end = nullptr;
    x = std::strtod(s.c_str(), &end);
    return !s.empty() && *end == '\0' && std::isfinite(x);
}

// A count of 1 to 3 digits; -1 if s is not one.
int count_of(const std::string &s)
{
    const bool digits = std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
    return !s.empty() && s.size() <= 3 && digits ? std::stoi(s) : -1;
}

cv::Size board_size(const std::string &spec, const std::string &v, const char *what)
{
    const size_t x = v.find('x');
    const cv::Size n(count_of(v.substr(0, x)), x == std::string::npos ? -1 : count_of(v.substr(x + 1)));
    if (n.width < 3 || n.height < 3)
        throw Error("--board " + spec + ": COLSxROWS is the number of " + what + " across and down, each at least 3 (e.g. 9x6), not '" + v + "'");
    return n;
}

double side_m(const std::string &spec, const std::string &v, const char *what)
{
    double x = 0;
    if (!to_number(v, x) || x <= 0 || x > kMaxSquareM)
        throw Error("--board " + spec + ": " + what + " is a side in metres (0.025 for 25 mm), not '" + v + "'");
    return x;
}

const char *const kBoardForms = "chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT";

// A pose from X,Y,Z,RX,RY,RZ: position (m), rotation vector (rad).
Eigen::Isometry3d parse_pose(const std::string &v)
{
    const std::vector<std::string> f = split(v, ',');
    double x[6];
    bool ok = f.size() == 6;
    for (size_t i = 0; ok && i < 6; i++) ok = to_number(f[i], x[i]);
    if (!ok) throw Error("--camera-pose takes X,Y,Z,RX,RY,RZ: the position (m) and rotation vector (rad) in the robot base frame, not '" + v + "'");
    const Eigen::Vector3d p(x[0], x[1], x[2]), rv(x[3], x[4], x[5]);
    if (rv.norm() > M_PI) throw Error("--camera-pose " + v + ": RX,RY,RZ is a rotation vector in radians (angle <= pi), not degrees");
    return pose_from_rotvec(p, rv);
}

std::vector<fs::path> image_files(const std::string &dir)
{
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw Error("--images " + dir + (fs::exists(dir, ec) ? ": not a folder" : ": no such folder") + "; give the folder of the board's images");
    std::vector<fs::path> files = folder_images(dir);
    if (files.empty()) throw Error("--images " + dir + ": no images in this folder (" + kImageKinds + ")");
    return files;
}

// cornerSubPix's half window: OpenCV's sample's 11 px, but within 0.4 of the corner spacing so that
// no window reaches the next corner (small or far boards).
cv::Size subpix_window(const std::vector<cv::Point2f> &c, int cols)
{
    double d = 1e9;
    for (size_t i = 0; i < c.size(); i++) {
        if ((i + 1) % size_t(cols) != 0) d = std::min(d, double(cv::norm(c[i + 1] - c[i])));
        if (i + size_t(cols) < c.size()) d = std::min(d, double(cv::norm(c[i + size_t(cols)] - c[i])));
    }
    const int h = std::clamp(int(0.4 * d), 2, 11);
    return {h, h};
}

// The board's corners in one image: board points (m, z = 0) and where they are (px).
class BoardFinder {
public:
    explicit BoardFinder(const BoardSpec &b) : spec_(b)
    {
        if (b.charuco) {
            dict_ = dictionary_named(b.dictionary);
            if (!dict_) throw Error("unknown ArUco dictionary '" + b.dictionary + "' (" + dictionary_names() + ")");
            board_ = cv::aruco::CharucoBoard::create(b.size.width, b.size.height, float(b.square_m), float(b.marker_m), dict_);
            return;
        }
        for (int r = 0; r < b.size.height; r++)
            for (int c = 0; c < b.size.width; c++) corners_.emplace_back(float(c * b.square_m), float(r * b.square_m), 0.f);
    }

    // What was found, for the image's line; obj and img are filled when the view is usable. cam:
    // ChArUco corners placed from the board's pose in this camera, else from each marker's homography.
    std::string find(const cv::Mat &grey, std::vector<cv::Point3f> &obj, std::vector<cv::Point2f> &img, const CameraModel *cam = nullptr) const
    {
        return spec_.charuco ? find_charuco(grey, obj, img, cam) : find_chessboard(grey, obj, img);
    }

private:
    std::string find_chessboard(const cv::Mat &grey, std::vector<cv::Point3f> &obj, std::vector<cv::Point2f> &img) const
    {
        // no CALIB_CB_NORMALIZE_IMAGE either: it makes a failed search (a wrong COLSxROWS) 20 times slower
        const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK;
        const double scale = std::min(1.0, double(kFindMaxPx) / std::max(grey.cols, grey.rows));
        cv::Mat small = grey;
        if (scale < 1) cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
        if (!cv::findChessboardCorners(small, spec_.size, img, flags)) {
            img.clear();  // it leaves what it did find there
            return "not found: no chessboard of " + std::to_string(spec_.size.width) + "x" + std::to_string(spec_.size.height) +
                   " inner corners (the whole board in the image, sharp, without glare?)";
        }
        for (cv::Point2f &p : img) p = (p + cv::Point2f(0.5f, 0.5f)) / scale - cv::Point2f(0.5f, 0.5f);  // pixel centres are at integers
        cv::cornerSubPix(grey, img, subpix_window(img, spec_.size.width), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
        obj = corners_;
        return "found " + std::to_string(img.size()) + " corners";
    }

    std::string find_charuco(const cv::Mat &grey, std::vector<cv::Point3f> &obj, std::vector<cv::Point2f> &img, const CameraModel *cam) const
    {
        std::vector<std::vector<cv::Point2f>> markers, rejected;
        std::vector<int> ids, corner_ids;
        cv::aruco::detectMarkers(grey, dict_, markers, ids, cv::aruco::DetectorParameters::create(), rejected);
        if (ids.empty()) return "not found: no " + spec_.dictionary + " markers (the right DICT? the board in the image, sharp?)";
        cv::aruco::refineDetectedMarkers(grey, board_, markers, ids, rejected);  // the board's layout recovers missed markers
        std::vector<cv::Point2f> corners;
        if (cam) cv::aruco::interpolateCornersCharuco(markers, ids, grey, board_, corners, corner_ids, cam->K, cam->dist);
        else cv::aruco::interpolateCornersCharuco(markers, ids, grey, board_, corners, corner_ids);
        const std::string seen = std::to_string(corners.size()) + " corners from " + std::to_string(ids.size()) + " markers";
        if (int(corners.size()) < kMinCharucoCorners)
            return "not used: only " + seen + ", need " + std::to_string(kMinCharucoCorners) + " (more of the board in view)";
        if (cv::aruco::testCharucoCornersCollinear(board_, corner_ids))
            return "not used: the " + seen + " lie on one line (more of the board in view)";
        for (int id : corner_ids) obj.push_back(board_->chessboardCorners[size_t(id)]);
        img = corners;
        return "found " + seen;
    }

    BoardSpec spec_;
    std::vector<cv::Point3f> corners_;  // chessboard: its inner corners, row by row
    cv::Ptr<cv::aruco::Dictionary> dict_;
    cv::Ptr<cv::aruco::CharucoBoard> board_;
};

struct Views {
    cv::Size size;
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    std::vector<fs::path> files;  // each view's image
};

// The board in each image, one line each on log; throws Error if they differ in size.
Views find_views(const BoardFinder &finder, const std::vector<fs::path> &files, const std::string &dir, std::FILE *log)
{
    Views views;
    std::string first;
    for (const fs::path &f : files) {
        const std::string name = f.filename().string();
        cv::Mat grey;
        try {
            grey = read_image(f.string(), cv::IMREAD_GRAYSCALE);
        } catch (const Error &e) {
            std::fprintf(log, "  %s: %s; skipped\n", name.c_str(), e.what());
            continue;
        }
        if (first.empty()) {
            views.size = grey.size();
            first = name;
        } else if (grey.size() != views.size) {
            throw Error("--images " + dir + ": " + name + " is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) + " but " + first +
                        " is " + std::to_string(views.size.width) + "x" + std::to_string(views.size.height) +
                        ": every image must be from this camera at the resolution it will run at");
        }
        std::vector<cv::Point3f> obj;
        std::vector<cv::Point2f> img;
        std::fprintf(log, "  %s: %s\n", name.c_str(), finder.find(grey, obj, img).c_str());
        if (img.empty()) continue;
        views.obj.push_back(std::move(obj));
        views.img.push_back(std::move(img));
        views.files.push_back(f);
    }
    return views;
}

std::string few_views_message(const std::string &dir, size_t found, size_t images)
{
    std::string m = "--images " + dir + ": the board is in only " + std::to_string(found) + " of " + std::to_string(images) +
                    " images; calibration needs at least " + std::to_string(kMinViews) +
                    " (15-25 is better): take more views, the whole board in each, tilted and at different distances";
    if (found == 0) m += "; or is --board wrong? (a chessboard's COLSxROWS counts inner corners)";
    return m + kSeeDocs;
}

Calibration solve(const Views &v, const BoardSpec &board)
{
    const cv::Size size = v.size;
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    double rms = 0;
    try {
        rms = cv::calibrateCamera(v.obj, v.img, size, K, dist, rvecs, tvecs, 0,
                                  cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    } catch (const cv::Exception &e) {
        throw Error("calibration failed (" + e.err + "): take views tilted 20-40 degrees in different directions" + kSeeDocs);
    }
    Calibration c;
    c.camera.size = size;
    c.camera.K = cv::Matx33d(K);
    c.camera.dist = dist.reshape(1, 1).clone();
    c.info = {int(v.img.size()), rms, board_text(board)};
    const cv::Matx33d &k = c.camera.K;
    if (!cv::checkRange(K) || !cv::checkRange(dist) || !(k(0, 0) > 0 && k(1, 1) > 0) || k(0, 2) < 0 || k(0, 2) > size.width || k(1, 2) < 0 ||
        k(1, 2) > size.height)
        throw Error("calibration gave no plausible camera (focal lengths <= 0 or the principal point outside the image): take views tilted "
                    "20-40 degrees in different directions, the board filling a good part of the image" + std::string(kSeeDocs));
    return c;
}

// The ChArUco corners again, placed from the board's pose in the first calibration's camera: a
// marker's homography can put a corner next to a small or steep marker px off, then calibrated again.
Calibration charuco_again(const BoardFinder &finder, Views views, const Calibration &first, const BoardSpec &board, std::FILE *log)
{
    for (size_t i = 0; i < views.files.size(); i++) {
        std::vector<cv::Point3f> obj;
        std::vector<cv::Point2f> img;
        finder.find(read_image(views.files[i].string(), cv::IMREAD_GRAYSCALE), obj, img, &first.camera);
        if (img.empty()) continue;  // keeps the first corners
        views.obj[i] = std::move(obj);
        views.img[i] = std::move(img);
    }
    const Calibration c = solve(views, board);
    std::fprintf(log, "  ChArUco corners placed again with this first calibration (RMS %.3f px): RMS %.3f px\n", first.info.rms_px, c.info.rms_px);
    return c;
}

struct Args {
    std::string board, images, out, pose;
    bool help = false;
};

Args parse_args(int argc, char **argv)
{
    Args a;
    for (int i = 1; i < argc; i++) {
        const std::string opt = argv[i];
        if (opt == "--help" || opt == "-h") {
            a.help = true;
            return a;
        }
        if (opt.rfind("--", 0) != 0) throw Error("unexpected argument '" + opt + "'");
        std::string *to = opt == "--board"         ? &a.board
                          : opt == "--images"      ? &a.images
                          : opt == "--out"         ? &a.out
                          : opt == "--camera-pose" ? &a.pose
                                                   : nullptr;
        if (!to) throw Error("unknown option '" + opt + "'");
        if (i + 1 >= argc) throw Error(opt + " needs a value");
        *to = argv[++i];
    }
    if (a.board.empty()) throw Error("--board SPEC is missing: the calibration board, e.g. --board chessboard:9x6:0.025");
    if (a.images.empty()) throw Error("--images DIR is missing: the folder of the board's images");
    if (a.out.empty()) throw Error("--out FILE is missing: the calibration file to write, e.g. --out cam.yaml");
    return a;
}

int fail(int status, const std::string &why, bool usage)
{
    std::fflush(stdout);  // after the image lines, in a terminal or a log
    std::fprintf(stderr, "%s%s\n%s", kWho, why.c_str(), usage ? kUsage : "");
    return status;
}

void print_result(const Calibration &c)
{
    const cv::Matx33d &K = c.camera.K;
    const double *d = c.camera.dist.ptr<double>();
    std::printf("%s%d of %zu images used; RMS reprojection error %.3f px\n", kWho, c.info.n_images, c.n_files, c.info.rms_px);
    std::printf("  image %dx%d px: fx %.2f  fy %.2f  cx %.2f  cy %.2f (px)\n", c.camera.size.width, c.camera.size.height, K(0, 0), K(1, 1),
                K(0, 2), K(1, 2));
    std::printf("  distortion k1 %.5f  k2 %.5f  p1 %.5f  p2 %.5f  k3 %.5f\n", d[0], d[1], d[2], d[3], d[4]);
    if (c.info.rms_px > kHighRmsPx)
        std::printf("%sRMS above %.0f px: check for blurred images, a board that is not flat, or a wrong --board%s\n", kWho, kHighRmsPx, kSeeDocs);
}

}  // namespace

BoardSpec parse_board(const std::string &spec)
{
    const std::vector<std::string> f = split(spec, ':');
    BoardSpec b;
    b.charuco = f[0] == "charuco";
    if (!((f[0] == "chessboard" && f.size() == 3) || (b.charuco && f.size() == 5)))
        throw Error("--board takes " + std::string(kBoardForms) + " (e.g. chessboard:9x6:0.025), not '" + spec + "'");
    b.size = board_size(spec, f[1], b.charuco ? "squares" : "inner corners");
    b.square_m = side_m(spec, f[2], "SQUARE");
    if (!b.charuco) return b;
    b.marker_m = side_m(spec, f[3], "MARKER");
    if (b.marker_m >= b.square_m) throw Error("--board " + spec + ": MARKER, the marker's side, must be smaller than SQUARE, the square's");
    b.dictionary = f[4];
    const cv::Ptr<cv::aruco::Dictionary> dict = dictionary_named(b.dictionary);
    if (!dict)
        throw Error("--board " + spec + ": DICT is one of OpenCV's ArUco dictionaries (" + dictionary_names() + "), not '" + b.dictionary + "'");
    const int markers = b.size.area() / 2, codes = dict->bytesList.rows;
    if (markers > codes)
        throw Error("--board " + spec + ": a " + f[1] + " ChArUco board has " + std::to_string(markers) + " markers but " + b.dictionary + " only " +
                    std::to_string(codes) + ": a larger dictionary (e.g. DICT_4X4_1000)");
    return b;
}

std::string board_text(const BoardSpec &b)
{
    char s[160];
    if (b.charuco)
        std::snprintf(s, sizeof s, "charuco %dx%d %g m marker %g m %s", b.size.width, b.size.height, b.square_m, b.marker_m, b.dictionary.c_str());
    else
        std::snprintf(s, sizeof s, "chessboard %dx%d %g m", b.size.width, b.size.height, b.square_m);
    return s;
}

Calibration calibrate_images(const BoardSpec &board, const std::string &dir, std::FILE *log)
{
    const std::vector<fs::path> files = image_files(dir);
    const BoardFinder finder(board);
    Views views = find_views(finder, files, dir, log);
    if (views.img.size() < size_t(kMinViews)) throw Error(few_views_message(dir, views.img.size(), files.size()));
    Calibration c = solve(views, board);
    if (board.charuco) c = charuco_again(finder, views, c, board, log);
    c.n_files = files.size();
    return c;
}

int calibrate_main(int argc, char **argv)
{
    Args a;
    BoardSpec board;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // our messages say it, with the fix
    try {
        a = parse_args(argc, argv);
        if (a.help) {
            std::fputs(kUsage, stdout);
            return 0;
        }
        board = parse_board(a.board);
        if (!a.pose.empty()) pose = parse_pose(a.pose);
    } catch (const Error &e) {
        return fail(2, e.what(), true);
    }
    Calibration c;
    try {
        std::printf("%sfinding the %s in %s\n", kWho, board_text(board).c_str(), a.images.c_str());
        c = calibrate_images(board, a.images, stdout);
    } catch (const Error &e) {
        return fail(2, e.what(), false);
    }
    print_result(c);
    c.camera.has_pose = !a.pose.empty();
    c.camera.base_T_cam = pose;
    try {
        save_camera(a.out, c.camera, &c.info);
    } catch (const Error &e) {
        return fail(1, e.what(), false);
    }
    if (c.camera.has_pose) std::printf("%swrote %s, with camera_pose\n", kWho, a.out.c_str());
    else
        std::printf("%swrote %s, without camera_pose: add the camera's pose in the robot base frame (docs/vision.md#camera-pose), "
                    "or run again with --camera-pose X,Y,Z,RX,RY,RZ, before kinsync-vision --calibration %s\n",
                    kWho, a.out.c_str(), a.out.c_str());
    return 0;
}

}  // namespace ks::vision
