// Rendering by planar homographies into an ideal pinhole image, then the lens distortion as one
// remap, then blur, brightness and noise: each marker plate is warped into its bounding box only.
#include "synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "dictionary.hpp"
#include "poses.hpp"

namespace ks::vision {

namespace {

constexpr int kQuietModules = 1;      // white border around the marker, in modules
constexpr int kPlatePx = 128;         // largest plate image (pixels per side)
constexpr double kBrightnessPeriod = 4.0;  // s
constexpr double kNear = 0.05;        // m: nearer than this to the camera is not drawn
const cv::Scalar kOccluder(45, 45, 45);
constexpr int kNoiseMargin = 97;      // px: the noise image is this much larger than a frame

cv::Point2f project(const cv::Matx33d &K, const Eigen::Vector3d &p)
{
    return {float(K(0, 0) * p.x() / p.z() + K(0, 2)), float(K(1, 1) * p.y() / p.z() + K(1, 2))};
}

// A quad of the marker plane (marker coordinates, z = 0) in the ideal image; false if any corner
// is behind the near plane or the plane faces away from the camera.
bool project_quad(const cv::Matx33d &K, const Eigen::Isometry3d &cam_T_m, const double x[2], const double y[2], cv::Point2f out[4])
{
    const Eigen::Vector3d n = cam_T_m.linear().col(2), c = cam_T_m.translation();
    if (n.dot(c) >= 0) return false;  // seen from behind
    const double xs[4] = {x[0], x[1], x[1], x[0]}, ys[4] = {y[1], y[1], y[0], y[0]};  // TL, TR, BR, BL
    for (int k = 0; k < 4; k++) {
        const Eigen::Vector3d p = cam_T_m * Eigen::Vector3d(xs[k], ys[k], 0);
        if (p.z() < kNear) return false;
        out[k] = project(K, p);
    }
    return true;
}

cv::Mat make_background(cv::Size size, bool colour, cv::RNG &rng)
{
    cv::Mat coarse(12, 16, CV_8UC3);
    rng.fill(coarse, cv::RNG::UNIFORM, cv::Scalar(70, 70, 70), cv::Scalar(150, 150, 150));
    cv::Mat bg;
    cv::resize(coarse, bg, size, 0, 0, cv::INTER_CUBIC);
    if (!colour) cv::cvtColor(bg, bg, cv::COLOR_BGR2GRAY);
    return bg;
}

cv::Scalar bgr_of_hsv(const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
{
    const Eigen::Vector3d mid = 0.5 * (lo + hi);
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(mid.x(), mid.y(), mid.z())), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    return cv::Scalar(c[0], c[1], c[2]);
}

// A ball's outline in the ideal image (normalised coordinates): the cone of rays tangent to the
// sphere cut by the image plane, an ellipse stretched away from the principal point. With theta the
// centre's angle off the optical axis and alpha the cone's half-angle (sin alpha = r / distance),
// it is centred at sin theta cos theta / q from the principal point, semi-axes sin alpha cos alpha / q
// (radial) and sin alpha / sqrt(q) (across), q = cos^2 theta - sin^2 alpha.
struct BallOutline {
    Eigen::Vector2d centre;
    double radial, across;
};

BallOutline ball_outline(const Eigen::Vector3d &c, double r)
{
    const double d2 = c.squaredNorm(), sin2_a = r * r / d2, cos2_t = c.z() * c.z() / d2;
    const double q = cos2_t - sin2_a;  // > 0: the whole ball in front of the camera
    const Eigen::Vector2d off(c.x() / c.z(), c.y() / c.z());  // tan theta along the centre's azimuth
    return {off * cos2_t / q, std::sqrt(sin2_a * (1 - sin2_a)) / q, std::sqrt(sin2_a / q)};
}

// An ellipse (px; semi-axes a >= b, a along angle), each pixel blended by the share of it inside,
// from its signed distance to the outline; depth z where it is mostly inside. (cv::ellipse fills
// about half a pixel beyond its axes, a polygon of 5 to 18 degree steps: 1 to 2 % of area, which
// the colour detector would read as millimetres of range.)
void fill_ellipse(cv::Mat &img, cv::Mat &depth, cv::Point2d c, double a, double b, double angle, const cv::Scalar &colour, float z)
{
    const cv::Rect box = cv::Rect(cvFloor(c.x - a) - 1, cvFloor(c.y - a) - 1, cvCeil(2 * a) + 3, cvCeil(2 * a) + 3) & cv::Rect(cv::Point(), img.size());
    const double ca = std::cos(angle), sa = std::sin(angle);
    for (int v = box.y; v < box.y + box.height; v++)
        for (int u = box.x; u < box.x + box.width; u++) {
            const double x = ca * (u - c.x) + sa * (v - c.y), y = ca * (v - c.y) - sa * (u - c.x);  // along the axes
            const double g = std::sqrt(x * x / (a * a) + y * y / (b * b));  // 1 on the outline
            const double grad = std::sqrt(x * x / (a * a * a * a) + y * y / (b * b * b * b)) / g;
            const double w = g < 0.5 ? 1.0 : std::clamp(0.5 - (g - 1) / grad, 0.0, 1.0);
            if (w == 0) continue;
            cv::Vec3b &p = img.at<cv::Vec3b>(v, u);
            for (int k = 0; k < 3; k++) p[k] = cv::saturate_cast<uchar>((1 - w) * p[k] + w * colour[k]);
            if (w >= 0.5) depth.at<float>(v, u) = z;
        }
}

}  // namespace

SyntheticCamera::SyntheticCamera(const TaskFile &task, const CameraModel &cam, const SyntheticOptions &opt)
    : task_(task), cam_(cam), opt_(opt), rng_(opt.seed)
{
    background_ = make_background(cam.size, opt.colour, rng_);
    first_marker_.assign(task.task.frames.size(), -1);
    for (size_t m = task.vision.markers.size(); m-- > 0;) first_marker_[size_t(task.vision.markers[m].frame)] = int(m);
    if (!task.vision.markers.empty()) {
        cv::Ptr<cv::aruco::Dictionary> dict = task_dictionary(task);
        const int modules = dict->markerSize + 2 + 2 * kQuietModules;
        plate_scale_ = double(modules) / double(dict->markerSize + 2);
        for (const MarkerSpec &m : task.vision.markers) {
            std::vector<cv::Mat> levels;
            for (int px = kPlatePx; px >= 16; px /= 2) {
                const int per = std::max(1, px / modules), quiet = per * kQuietModules;
                cv::Mat marker, plate(per * modules, per * modules, CV_8U, cv::Scalar(255));
                dict->drawMarker(m.id, per * (modules - 2 * kQuietModules), marker, 1);
                marker.copyTo(plate(cv::Rect(quiet, quiet, marker.cols, marker.rows)));
                if (opt.colour) cv::cvtColor(plate, plate, cv::COLOR_GRAY2BGR);
                levels.push_back(plate);
            }
            plates_.push_back(levels);
        }
    }
    if (cv::countNonZero(cam.dist) > 0) {  // distorted pixel -> where it is in the ideal image
        std::vector<cv::Point2f> px;
        px.reserve(static_cast<size_t>(cam.size.area()));
        for (int v = 0; v < cam.size.height; v++)
            for (int u = 0; u < cam.size.width; u++) px.emplace_back(float(u), float(v));
        std::vector<cv::Point2f> ideal;
        cv::undistortPoints(px, ideal, cam.K, cam.dist, cv::noArray(), cam.K);
        // fixed point (1/32 px): remap's fast path, a third of a frame's render with float maps
        cv::convertMaps(cv::Mat(ideal).reshape(2, cam.size.height), cv::noArray(), map_px_, map_frac_, CV_16SC2);
    }
}

std::vector<Eigen::Isometry3d> SyntheticCamera::truth(double t) const
{
    const double tau = task_time(t, opt_.hold_s);
    std::vector<Eigen::Isometry3d> out;
    for (const FrameMotion &f : task_.task.frames) out.push_back(f.at(tau));
    return out;
}

void SyntheticCamera::draw_marker(size_t m, const Eigen::Isometry3d &cam_T_obj, cv::Mat &img) const
{
    const MarkerSpec &spec = task_.vision.markers[m];
    const double hp = 0.5 * spec.size * plate_scale_;
    const double xs[2] = {-hp, hp}, ys[2] = {-hp, hp};
    cv::Point2f q[4];
    if (!project_quad(cam_.K, cam_T_obj * spec.at, xs, ys, q)) return;
    const cv::Rect roi = cv::boundingRect(std::vector<cv::Point2f>(q, q + 4)) & cv::Rect(cv::Point(), img.size());
    if (roi.empty()) return;
    // the smallest plate image still larger than the plate appears: no aliasing from minifying
    const std::vector<cv::Mat> &levels = plates_[m];
    const double side = std::max(cv::norm(q[0] - q[2]), cv::norm(q[1] - q[3])) / std::sqrt(2.0);
    size_t level = 0;
    while (level + 1 < levels.size() && levels[level + 1].cols >= side) level++;
    const cv::Mat &plate = levels[level];
    const float e = float(plate.cols) - 0.5f;  // pixel centres are at integers: edges at -0.5 and n - 0.5
    const cv::Point2f src[4] = {{-0.5f, -0.5f}, {e, -0.5f}, {e, e}, {-0.5f, e}};
    cv::Point2f dst[4];
    for (int k = 0; k < 4; k++) dst[k] = q[k] - cv::Point2f(float(roi.x), float(roi.y));
    cv::Mat roi_img = img(roi);
    cv::warpPerspective(plate, roi_img, cv::getPerspectiveTransform(src, dst), roi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
}

void SyntheticCamera::draw_occluder(size_t m, const Eigen::Isometry3d &cam_T_obj, cv::Mat &img) const
{
    const MarkerSpec &spec = task_.vision.markers[m];
    const double h = 0.5 * spec.size;
    const double xs[2] = {-h * plate_scale_, -h + 2 * h * opt_.occlusion}, ys[2] = {-h * plate_scale_, h * plate_scale_};
    cv::Point2f q[4];
    if (!project_quad(cam_.K, cam_T_obj * spec.at, xs, ys, q)) return;
    std::vector<cv::Point> poly;
    for (const cv::Point2f &p : q) poly.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::fillConvexPoly(img, poly, kOccluder, cv::LINE_AA);
}

void SyntheticCamera::draw_ball(const BlobSpec &b, const Eigen::Isometry3d &cam_T_obj, cv::Mat &img, cv::Mat &depth) const
{
    const Eigen::Vector3d c = cam_T_obj * b.at;
    const double r = 0.5 * b.diameter;
    if (c.z() - r < kNear) return;
    const BallOutline o = ball_outline(c, r);
    const cv::Point2d centre(cam_.K(0, 2) + cam_.K(0, 0) * o.centre.x(), cam_.K(1, 2) + cam_.K(1, 1) * o.centre.y());
    const double f = cam_.K(0, 0);  // square pixels
    fill_ellipse(img, depth, centre, f * o.radial, f * o.across, std::atan2(c.y(), c.x()), bgr_of_hsv(b.hsv_low, b.hsv_high), float(c.z() - r));
}

void SyntheticCamera::render(double t, Frame &out)
{
    out.truth = truth(t);
    const Eigen::Isometry3d cam_T_base = cam_.base_T_cam.inverse();
    // what to draw, far to near (painter's order): markers (index) and balls (-1 - index)
    std::vector<std::pair<double, int>> items;
    const TaskVision &v = task_.vision;
    for (size_t m = 0; m < v.markers.size(); m++)
        items.emplace_back((cam_T_base * out.truth[size_t(v.markers[m].frame)] * v.markers[m].at).translation().z(), int(m));
    if (opt_.colour)
        for (size_t b = 0; b < v.blobs.size(); b++)
            items.emplace_back((cam_T_base * out.truth[size_t(v.blobs[b].frame)] * v.blobs[b].at).z(), -1 - int(b));
    std::sort(items.begin(), items.end(), [](const auto &a, const auto &b) { return a.first > b.first; });
    cv::Mat ideal = background_.clone(), depth;
    if (opt_.colour) depth = cv::Mat::zeros(cam_.size, CV_32F);
    for (const auto &[z, k] : items) {
        (void)z;
        if (k < 0) {
            const BlobSpec &b = v.blobs[size_t(-1 - k)];
            draw_ball(b, cam_T_base * out.truth[size_t(b.frame)], ideal, depth);
            continue;
        }
        const Eigen::Isometry3d cam_T_obj = cam_T_base * out.truth[size_t(v.markers[size_t(k)].frame)];
        draw_marker(size_t(k), cam_T_obj, ideal);
        if (opt_.occlusion > 0 && first_marker_[size_t(v.markers[size_t(k)].frame)] == k) draw_occluder(size_t(k), cam_T_obj, ideal);
    }
    cv::Mat img;
    if (map_px_.empty()) img = ideal;
    else cv::remap(ideal, img, map_px_, map_frac_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    if (!depth.empty() && !map_px_.empty()) {
        cv::Mat ideal_depth = depth;
        cv::remap(ideal_depth, depth, map_px_, map_frac_, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
    }
    if (opt_.blur > 0) cv::GaussianBlur(img, img, cv::Size(), opt_.blur);
    if (opt_.brightness != 0) img.convertTo(img, -1, 1.0 + opt_.brightness * std::sin(2 * M_PI * t / kBrightnessPeriod));
    if (opt_.noise > 0) {
        // a window at a random offset into a larger noise image made once: drawing 300 000
        // normal numbers per frame took longer than all the rest of the rendering
        if (noise_.empty()) {
            noise_.create(img.rows + kNoiseMargin, img.cols + kNoiseMargin, CV_16SC(img.channels()));
            rng_.fill(noise_, cv::RNG::NORMAL, 0, opt_.noise);
        }
        const cv::Rect win(rng_.uniform(0, kNoiseMargin), rng_.uniform(0, kNoiseMargin), img.cols, img.rows);
        cv::add(img, noise_(win), img, cv::noArray(), CV_8U);
    }
    out.image = img;
    out.depth = depth;
}

CameraModel camera_at(const CameraModel &cam, const Eigen::Vector3d &target, double distance)
{
    CameraModel c = cam;
    c.base_T_cam.translation() = target - distance * cam.base_T_cam.linear().col(2);
    return c;
}

}  // namespace ks::vision
