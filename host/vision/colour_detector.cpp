// Colour balls -> object frame poses. Each ball: its HSV range thresholded, cleaned (open, close),
// the largest outline that is round enough; its area and centroid with each edge pixel counted by
// the share of it the ball covers (against the background around it, not where the threshold fell);
// its centre from them (the projection of a sphere inverted) and, where there is a depth image, its
// range from the depth. A frame's pose: the rigid fit of its balls' centres, three or more not in a line.
#include "colour_detector.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "vision_error.hpp"

namespace ks::vision {

namespace {

constexpr double kMinAreaPx = 10;     // smaller blobs are noise, not balls
constexpr double kMaxElongation = 1.5;  // a ball's outline: 1 / cos(off-axis angle), 1.22 at 35 degrees
constexpr double kMinSolidity = 0.9;  // area / convex hull area: not a ball partly hidden, not a ragged patch
constexpr int kKernelPx = 3;
constexpr int kEdgePx = 3;            // the edge band (anti-aliasing and blur) either side of the thresholded outline
constexpr int kRingPx = 2;            // the background: a ring this wide beyond the band
constexpr int kSolveIterations = 5;   // fixed point of the outline's inversion: converged after 3
constexpr double kMinSpread = 0.1;    // second / first singular value of the balls' layout: below, a line
constexpr double kMaxFitRms = 0.5;    // rigid fit residual, share of the ball diameter: worse has a wrong ball

cv::Scalar hsv(const Eigen::Vector3d &c) { return cv::Scalar(c.x(), c.y(), c.z()); }

void check_frame(const Frame &frame, const CameraModel &cam)
{
    const cv::Mat &image = frame.image;
    if (image.channels() != 3)
        throw Error("the colour detector needs a colour (BGR) image, got " + std::to_string(image.channels()) + " channel(s)");
    check_image_size(image.size(), cam.size);
    if (!frame.depth.empty() && (frame.depth.size() != image.size() || frame.depth.type() != CV_32F))
        throw Error("the depth image must be CV_32F (m) and registered to the colour image, of its size");
}

// A ball's outline is an ellipse, a little elongated off-axis.
bool round_enough(const cv::Moments &m, const std::vector<cv::Point> &contour)
{
    const double a = m.mu20 / m.m00, b = m.mu02 / m.m00, c = m.mu11 / m.m00;
    const double d = std::sqrt(4 * c * c + (a - b) * (a - b));
    const double major = 0.5 * (a + b + d), minor = 0.5 * (a + b - d);  // variances along the principal axes
    if (!(minor > 0) || std::sqrt(major / minor) > kMaxElongation) return false;
    std::vector<cv::Point> hull;
    cv::convexHull(contour, hull);
    return cv::contourArea(contour) >= kMinSolidity * cv::contourArea(hull);
}

// The background's colour around a ball: a plane per channel fitted to the ring's pixels, the
// colour behind the ball's edge where it changes across the ball.
cv::Matx33d background(const cv::Mat &bgr, const cv::Mat &ring)
{
    std::vector<cv::Point> px;
    cv::findNonZero(ring, px);
    cv::Mat a(int(px.size()), 3, CV_64F), c(int(px.size()), 3, CV_64F);
    for (int i = 0; i < a.rows; i++) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(px[size_t(i)]);
        a.at<cv::Vec3d>(i) = cv::Vec3d(1, px[size_t(i)].x, px[size_t(i)].y);
        c.at<cv::Vec3d>(i) = cv::Vec3d(p[0], p[1], p[2]);
    }
    cv::Mat plane;
    cv::solve(a, c, plane, cv::DECOMP_SVD);
    return cv::Matx33d(cv::Mat(plane.t()));  // colour at (u, v) = this * (1, u, v)
}

// How much of each pixel the ball covers, 0..1, from its colour against the background around it:
// pixels of the blurred, anti-aliased edge count in part, wherever the threshold cut through them.
cv::Mat coverage(const cv::Mat &bgr, const cv::Mat &blob)
{
    const auto disc = [](int r) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)); };
    cv::Mat inner, band, beyond;
    cv::erode(blob, inner, disc(kEdgePx));
    cv::dilate(blob, band, disc(kEdgePx));
    cv::dilate(blob, beyond, disc(kEdgePx + kRingPx));
    const cv::Mat ring = beyond - band;
    cv::Mat w;
    blob.convertTo(w, CV_32F, 1.0 / 255);
    if (cv::countNonZero(inner) == 0 || cv::countNonZero(ring) < 3) return w;  // too small, or no background: the outline alone
    const cv::Vec3d ball(cv::mean(bgr, inner).val);
    const cv::Matx33d bg = background(bgr, ring);
    for (int v = 0; v < w.rows; v++)
        for (int u = 0; u < w.cols; u++) {
            if (inner.at<uchar>(v, u) || !band.at<uchar>(v, u)) {
                w.at<float>(v, u) = inner.at<uchar>(v, u) ? 1.0f : 0.0f;
                continue;
            }
            const cv::Vec3d b = bg * cv::Vec3d(1, u, v), p = bgr.at<cv::Vec3b>(v, u), d = ball - b;
            w.at<float>(v, u) = float(std::clamp((p - b).dot(d) / std::max(d.dot(d), 1.0), 0.0, 1.0));
        }
    return w;
}

// The median depth over the ball's pixels that have one; 0 if none do.
double median_depth(const cv::Mat &depth, const cv::Mat &blob)
{
    std::vector<float> z;
    for (int v = 0; v < blob.rows; v++)
        for (int u = 0; u < blob.cols; u++)
            if (blob.at<uchar>(v, u) && depth.at<float>(v, u) > 0) z.push_back(depth.at<float>(v, u));
    if (z.empty()) return 0;
    std::nth_element(z.begin(), z.begin() + long(z.size() / 2), z.end());
    return z[z.size() / 2];
}

// RMS (px) between the centroids and the fitted balls' projections.
double reproj_rms(const CameraModel &cam, const Eigen::Matrix3Xd &in_cam, const std::vector<cv::Point2d> &centroids)
{
    std::vector<cv::Point3d> pts;
    for (Eigen::Index i = 0; i < in_cam.cols(); i++) pts.emplace_back(in_cam(0, i), in_cam(1, i), in_cam(2, i));
    std::vector<cv::Point2d> proj;
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.K, cam.dist, proj);
    double sq = 0;
    for (size_t i = 0; i < proj.size(); i++) sq += std::pow(cv::norm(proj[i] - centroids[i]), 2);
    return std::sqrt(sq / double(proj.size()));
}

}  // namespace

ColourDetector::ColourDetector(const TaskFile &task, const CameraModel &cam)
    : task_(task), cam_(cam), kernel_(cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(kKernelPx, kKernelPx)))
{
    if (task.vision.blobs.empty())
        throw Error(task.path + ": vision.blobs: none; the colour detector needs colour balls (or use --detector markers)");
    balls_of_frame_.assign(task.task.frames.size(), 0);
    for (const BlobSpec &b : task.vision.blobs) balls_of_frame_[size_t(b.frame)]++;
}

// The centre in camera coordinates. The outline of a ball (ball_outline in synthetic.cpp) with
// its centre theta off the optical axis, seen under the half-angle alpha, is an ellipse of area
// pi sin^2 alpha cos alpha / q^1.5 centred at tan theta cos^2 theta / q, q = cos^2 theta - sin^2 alpha
// (normalised image coordinates): solved for alpha and theta by fixed point from its area and centroid.
Eigen::Vector3d ColourDetector::locate(const cv::Point2d &centroid, double area_px, double radius, double depth) const
{
    // the centroid and a pixel step either way, undistorted and normalised: the area of a pixel there
    const std::vector<cv::Point2d> px = {centroid, centroid + cv::Point2d(1, 0), centroid + cv::Point2d(0, 1)};
    std::vector<cv::Point2d> n;
    cv::undistortPoints(px, n, cam_.K, cam_.dist);
    const double area = area_px * std::abs((n[1] - n[0]).cross(n[2] - n[0]));
    const double t = std::hypot(n[0].x, n[0].y);
    double tan_t = t, sin2_a = 0;
    for (int i = 0; i < kSolveIterations; i++) {
        const double cos2_t = 1 / (1 + tan_t * tan_t);
        sin2_a = area * std::pow(cos2_t - sin2_a, 1.5) / (M_PI * std::sqrt(1 - sin2_a));
        tan_t = t * (cos2_t - sin2_a) / cos2_t;
    }
    const double k = t > 0 ? tan_t / t : 1;  // the centroid lies a little outward of the centre's image
    const Eigen::Vector3d ray(k * n[0].x, k * n[0].y, 1);
    if (depth > 0) return ray * (depth + radius);  // the depth camera sees the ball's near surface
    return ray.normalized() * radius / std::sqrt(sin2_a);
}

std::vector<cv::Point> ColourDetector::outline(const BlobSpec &b)
{
    cv::inRange(hsv_, hsv(b.hsv_low), hsv(b.hsv_high), mask_);
    cv::morphologyEx(mask_, mask_, cv::MORPH_OPEN, kernel_);   // specks of noise
    cv::morphologyEx(mask_, mask_, cv::MORPH_CLOSE, kernel_);  // pinholes
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask_, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    const auto largest = std::max_element(contours.begin(), contours.end(),
                                          [](const auto &x, const auto &y) { return cv::contourArea(x) < cv::contourArea(y); });
    return largest == contours.end() ? std::vector<cv::Point>() : std::move(*largest);
}

bool ColourDetector::find(size_t spec, const Frame &frame, Found &out)
{
    const BlobSpec &b = task_.vision.blobs[spec];
    const std::vector<std::vector<cv::Point>> contour = {outline(b)};
    if (contour[0].empty()) return false;
    const cv::Rect bounds = cv::boundingRect(contour[0]), inside(1, 1, mask_.cols - 2, mask_.rows - 2);
    if ((bounds & inside) != bounds) return false;  // cut by the image border: wrong size and centroid
    // the ball's pixels, holes (a highlight) filled, in a box with room for the background around
    const int room = kEdgePx + kRingPx;
    const cv::Rect box = (bounds + cv::Point(-room, -room) + cv::Size(2 * room, 2 * room)) & cv::Rect(cv::Point(), mask_.size());
    cv::Mat blob = cv::Mat::zeros(box.size(), CV_8U);
    cv::drawContours(blob, contour, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), INT_MAX, -box.tl());
    const cv::Moments shape = cv::moments(blob, true);
    if (shape.m00 < kMinAreaPx || !round_enough(shape, contour[0])) return false;
    const cv::Moments m = cv::moments(coverage(frame.image(box), blob));
    out.spec = spec;
    out.centroid = cv::Point2d(box.x + m.m10 / m.m00, box.y + m.m01 / m.m00);
    const double z = frame.depth.empty() ? 0 : median_depth(frame.depth(box), blob);
    out.centre = cam_.base_T_cam * locate(out.centroid, m.m00, 0.5 * b.diameter, z);
    return true;
}

bool ColourDetector::solve(int frame, const std::vector<Found> &found, Detection &out) const
{
    std::vector<const Found *> balls;
    for (const Found &f : found)
        if (task_.vision.blobs[f.spec].frame == frame) balls.push_back(&f);
    const Eigen::Index n = Eigen::Index(balls.size());
    if (n < 3) return false;  // no orientation from fewer, and never a guessed one
    Eigen::Matrix3Xd obj(3, n), base(3, n);
    std::vector<cv::Point2d> centroids;
    double diameter = 0;
    for (Eigen::Index i = 0; i < n; i++) {
        const BlobSpec &b = task_.vision.blobs[balls[size_t(i)]->spec];
        obj.col(i) = b.at;
        base.col(i) = balls[size_t(i)]->centre;
        centroids.push_back(balls[size_t(i)]->centroid);
        diameter += b.diameter / double(n);
    }
    const Eigen::Matrix3Xd spread = obj.colwise() - obj.rowwise().mean();
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(spread).singularValues();
    if (sv(1) < kMinSpread * sv(0)) return false;  // in a line: the turn about it is unknown
    Eigen::Isometry3d pose;
    pose.matrix() = Eigen::umeyama(obj, base, false);
    const double fit_rms = std::sqrt((pose * obj - base).colwise().squaredNorm().mean());
    if (!(fit_rms <= kMaxFitRms * diameter)) return false;
    out.frame = frame;
    out.pose = pose;
    out.features = int(n);
    out.reproj_px = reproj_rms(cam_, cam_.base_T_cam.inverse() * pose * obj, centroids);
    out.quality = float(double(n) / double(balls_of_frame_[size_t(frame)]) / (1.0 + out.reproj_px));
    return true;
}

std::vector<Detection> ColourDetector::detect(const Frame &frame, DetectStats *stats)
{
    check_frame(frame, cam_);
    cv::cvtColor(frame.image, hsv_, cv::COLOR_BGR2HSV);
    std::vector<Found> found;
    for (size_t b = 0; b < task_.vision.blobs.size(); b++) {
        Found f{};
        if (find(b, frame, f)) found.push_back(f);
    }
    std::vector<int> seen(task_.task.frames.size(), 0);
    for (const Found &f : found) seen[size_t(task_.vision.blobs[f.spec].frame)]++;
    std::vector<Detection> out;
    int unsolved = 0;
    for (size_t i = 0; i < seen.size(); i++) {
        Detection d;
        if (seen[i] == 0) continue;
        if (solve(int(i), found, d)) out.push_back(d);
        else unsolved++;
    }
    if (stats) {
        stats->features = int(found.size());
        stats->unsolved = unsolved;
        stats->full_image = true;
    }
    return out;
}

}  // namespace ks::vision
