// Detector (a) of kinsync-vision: ArUco markers, one pose per object frame from all of its
// markers seen (solvePnP over their corners), with a tracking mode that looks only near each
// frame's last detection and falls back to the whole image when a marker goes missing there.
#pragma once

#include <opencv2/aruco.hpp>
#include <vector>

#include "camera_model.hpp"
#include "detection.hpp"
#include "task_file.hpp"

namespace ks::vision {

class MarkerDetector : public Detector {
public:
    // Throws Error for a task without markers or with ids outside its dictionary.
    MarkerDetector(const TaskFile &task, const CameraModel &cam, bool tracking);

    // The object frames seen in frame.image (grey or BGR, the calibration's size).
    std::vector<Detection> detect(const Frame &frame, DetectStats *stats) override;

private:
    struct Found {  // one marker in the image
        size_t spec;                       // index into the task's markers
        std::vector<cv::Point2f> corners;  // TL, TR, BR, BL (OpenCV's order)
    };
    std::vector<Found> find(const cv::Mat &grey, const cv::Rect &roi) const;
    bool solve(int frame, const std::vector<Found> &found, Detection &out) const;
    std::vector<cv::Rect> search_boxes(cv::Size image) const;

    const TaskFile &task_;
    CameraModel cam_;
    bool tracking_;
    cv::Ptr<cv::aruco::Dictionary> dict_;
    cv::Ptr<cv::aruco::DetectorParameters> params_;
    std::vector<int> spec_of_id_;               // marker id -> index into the task's markers, -1: not the task's
    std::vector<int> markers_of_frame_;         // per object frame: how many markers it carries
    std::vector<std::vector<cv::Point2f>> last_;  // per object frame: its markers' corners at the last detection
    std::vector<int> last_count_;               // per object frame: markers seen then
    std::vector<Eigen::Isometry3d> last_pose_;  // per object frame: cam_T_obj then (valid if last_count_ > 0)
    int since_full_ = 0;                        // tracked detections since the last whole-image search
};

}  // namespace ks::vision
