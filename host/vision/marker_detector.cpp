// Markers -> object frame poses. Tracking searches a box around each frame's last markers (grown
// by kMargin of its size), and the whole image when a frame loses a marker there, when a frame
// was not seen last time, or every kFullEvery images (a frame that came into view is found).
#include "marker_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "dictionary.hpp"
#include "vision_error.hpp"

namespace ks::vision {

namespace {

constexpr double kMargin = 0.6;        // search box: the last box grown by this share of its size per side
constexpr int kMarginMinPx = 24;
constexpr int kFullEvery = 30;         // tracking: the whole image at least every this many images
constexpr double kMaxReprojPx = 2.0;   // worse fits are not poses (a mis-read corner, a wrong solution)

// A marker's corners in its object frame, in OpenCV's order: TL, TR, BR, BL.
std::vector<cv::Point3f> object_corners(const MarkerSpec &m)
{
    const double h = 0.5 * m.size;
    const Eigen::Vector3d c[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    std::vector<cv::Point3f> out;
    for (const Eigen::Vector3d &p : c) {
        const Eigen::Vector3d q = m.at * p;
        out.emplace_back(float(q.x()), float(q.y()), float(q.z()));
    }
    return out;
}

Eigen::Isometry3d pose_of(const cv::Mat &rvec, const cv::Mat &tvec)
{
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    cv::cv2eigen(r, R);
    cv::cv2eigen(tvec, t);
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = R;
    p.translation() = t;
    return p;
}

void rvec_tvec(const Eigen::Isometry3d &p, cv::Mat &rvec, cv::Mat &tvec)
{
    cv::Mat R;
    cv::eigen2cv(Eigen::Matrix3d(p.linear()), R);
    cv::Rodrigues(R, rvec);
    cv::eigen2cv(Eigen::Vector3d(p.translation()), tvec);
}

// Root mean square distance (px) of the object points projected by (r, t) to their image points.
double reprojection_rms(const CameraModel &cam, const std::vector<cv::Point3f> &obj, const std::vector<cv::Point2f> &img,
                        const cv::Mat &r, const cv::Mat &t)
{
    std::vector<cv::Point2f> proj;
    cv::projectPoints(obj, r, t, cam.K, cam.dist, proj);
    double sq = 0;
    for (size_t i = 0; i < proj.size(); i++) sq += std::pow(cv::norm(proj[i] - img[i]), 2);
    return std::sqrt(sq / double(proj.size()));
}

}  // namespace

MarkerDetector::MarkerDetector(const TaskFile &task, const CameraModel &cam, bool tracking)
    : task_(task), cam_(cam), tracking_(tracking), dict_(task_dictionary(task)), params_(cv::aruco::DetectorParameters::create())
{
    if (task.vision.markers.empty()) throw Error(task.path + ": vision.markers: none; the marker detector needs markers (or use --detector colour)");
    params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    // a 5 x 5 window (not OpenCV's 11 x 11): on a 24 px marker (4 cm at 1 m) the larger one reached
    // into the code bits and pulled the corners inwards, 16 mm too near at 1 m, 1.8 px off
    params_->cornerRefinementWinSize = 2;
    // threshold windows of 13 and 23 px, not 3, 13 and 23: the 3 px one thresholds the sensor noise
    // into specks, all traced as contours, and its candidates put frames 2 cm off at 1 m
    params_->adaptiveThreshWinSizeMin = 13;
    spec_of_id_.assign(size_t(dict_->bytesList.rows), -1);
    markers_of_frame_.assign(task.task.frames.size(), 0);
    for (size_t i = 0; i < task.vision.markers.size(); i++) {
        spec_of_id_[size_t(task.vision.markers[i].id)] = int(i);
        markers_of_frame_[size_t(task.vision.markers[i].frame)]++;
    }
    last_.resize(task.task.frames.size());
    last_count_.assign(task.task.frames.size(), 0);
    last_pose_.resize(task.task.frames.size());
}

std::vector<MarkerDetector::Found> MarkerDetector::find(const cv::Mat &grey, const cv::Rect &roi) const
{
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(grey(roi), dict_, corners, ids, params_);
    std::vector<Found> out;
    for (size_t i = 0; i < ids.size(); i++) {
        const int spec = ids[i] >= 0 && size_t(ids[i]) < spec_of_id_.size() ? spec_of_id_[size_t(ids[i])] : -1;
        if (spec < 0) continue;  // another marker in view
        for (cv::Point2f &p : corners[i]) p += cv::Point2f(float(roi.x), float(roi.y));
        out.push_back({size_t(spec), corners[i]});
    }
    return out;
}

std::vector<cv::Rect> MarkerDetector::search_boxes(cv::Size image) const
{
    std::vector<cv::Rect> boxes;
    for (const auto &pts : last_) {
        if (pts.empty()) continue;
        cv::Rect b = cv::boundingRect(pts);
        const int mx = std::max(kMarginMinPx, int(kMargin * b.width)), my = std::max(kMarginMinPx, int(kMargin * b.height));
        b = cv::Rect(b.x - mx, b.y - my, b.width + 2 * mx, b.height + 2 * my) & cv::Rect(cv::Point(), image);
        // overlapping boxes become one: a marker on the border of two is searched whole
        for (auto it = boxes.begin(); it != boxes.end();)
            if ((*it & b).area() > 0) {
                b |= *it;
                it = boxes.erase(it);
            } else {
                ++it;
            }
        boxes.push_back(b);
    }
    return boxes;
}

bool MarkerDetector::solve(int frame, const std::vector<Found> &found, Detection &out) const
{
    std::vector<cv::Point3f> obj;
    std::vector<cv::Point2f> img;
    const Found *largest = nullptr;
    double largest_area = 0;
    for (const Found &f : found) {
        if (task_.vision.markers[f.spec].frame != frame) continue;
        const auto oc = object_corners(task_.vision.markers[f.spec]);
        obj.insert(obj.end(), oc.begin(), oc.end());
        img.insert(img.end(), f.corners.begin(), f.corners.end());
        const double a = cv::contourArea(f.corners);
        if (a > largest_area) largest_area = a, largest = &f;
    }
    if (!largest) return false;
    // candidates: both solutions of the largest marker alone (a square is ambiguous when seen
    // nearly face-on), and the last pose when tracking; the one that fits every corner of the
    // frame best is refined on them (refining each of them cost three times as much, same poses)
    std::vector<cv::Mat> rvecs, tvecs;
    const auto oc = object_corners(task_.vision.markers[largest->spec]);
    cv::solvePnPGeneric(oc, largest->corners, cam_.K, cam_.dist, rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
    if (last_count_[size_t(frame)] > 0) {
        cv::Mat r, t;
        rvec_tvec(last_pose_[size_t(frame)], r, t);
        rvecs.push_back(r);
        tvecs.push_back(t);
    }
    if (rvecs.empty()) return false;
    size_t pick = 0;
    double pick_rms = HUGE_VAL;
    for (size_t k = 0; k < rvecs.size(); k++) {
        const double rms = reprojection_rms(cam_, obj, img, rvecs[k], tvecs[k]);
        if (rms < pick_rms) pick_rms = rms, pick = k;
    }
    cv::Mat best_r = rvecs[pick].clone(), best_t = tvecs[pick].clone();
    double best = pick_rms;
    if (obj.size() > 4) {
        cv::solvePnPRefineLM(obj, img, cam_.K, cam_.dist, best_r, best_t);
        best = reprojection_rms(cam_, obj, img, best_r, best_t);
    }
    if (!(best <= kMaxReprojPx)) return false;
    const int n = int(obj.size() / 4);
    out.frame = frame;
    out.pose = cam_.base_T_cam * pose_of(best_r, best_t);
    out.features = n;
    out.reproj_px = best;
    out.quality = float(double(n) / double(markers_of_frame_[size_t(frame)]) / (1.0 + best));
    return true;
}

std::vector<Detection> MarkerDetector::detect(const Frame &frame, DetectStats *stats)
{
    const cv::Mat &image = frame.image;
    check_image_size(image.size(), cam_.size);
    cv::Mat grey = image;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    const size_t n_frames = task_.task.frames.size();
    std::vector<Found> found;
    bool full = true;
    const bool all_seen = std::all_of(last_count_.begin(), last_count_.end(), [](int c) { return c > 0; });
    if (tracking_ && all_seen && since_full_ < kFullEvery) {
        for (const cv::Rect &b : search_boxes(grey.size())) {
            auto f = find(grey, b);
            found.insert(found.end(), f.begin(), f.end());
        }
        std::vector<int> count(n_frames, 0);
        for (const Found &f : found) count[size_t(task_.vision.markers[f.spec].frame)]++;
        full = false;
        for (size_t i = 0; i < n_frames; i++) full = full || count[i] < last_count_[i];
        since_full_++;
    }
    if (full) {
        found = find(grey, cv::Rect(cv::Point(), grey.size()));
        since_full_ = 0;
    }
    std::vector<Detection> out;
    std::vector<int> seen(n_frames, 0);
    for (const Found &f : found) seen[size_t(task_.vision.markers[f.spec].frame)]++;
    int unsolved = 0;
    for (size_t i = 0; i < n_frames; i++) {
        Detection d;
        const bool solved = seen[i] > 0 && solve(int(i), found, d);
        unsolved += seen[i] > 0 && !solved;
        last_[i].clear();
        last_count_[i] = 0;
        if (!solved) continue;
        for (const Found &f : found)
            if (size_t(task_.vision.markers[f.spec].frame) == i) last_[i].insert(last_[i].end(), f.corners.begin(), f.corners.end());
        last_count_[i] = seen[i];
        last_pose_[i] = cam_.base_T_cam.inverse() * d.pose;
        out.push_back(d);
    }
    if (stats) {
        stats->features = int(found.size());
        stats->unsolved = unsolved;
        stats->full_image = full;
    }
    return out;
}

}  // namespace ks::vision
