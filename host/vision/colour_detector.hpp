// Detector (b) of kinsync-vision, the paper's approach: colour threshold (HSV) + morphology +
// contour centroid per colour ball of the task, its distance from the depth image where there is
// one (else from the ball's apparent size): a position per ball, and an object frame's pose
// fitted to three or more of its balls (the link carries whole poses).
#pragma once

#include <vector>

#include "camera_model.hpp"
#include "detection.hpp"
#include "task_file.hpp"

namespace ks::vision {

class ColourDetector : public Detector {
public:
    // Throws Error for a task without colour balls.
    ColourDetector(const TaskFile &task, const CameraModel &cam);
    // frame.image must be BGR (Error otherwise); frame.depth is used when present.
    std::vector<Detection> detect(const Frame &frame, DetectStats *stats) override;

private:
    struct Found {                  // one ball in the image
        size_t spec;                // index into the task's blobs
        cv::Point2d centroid;       // image (px)
        Eigen::Vector3d centre;     // the ball's centre in the robot base frame
    };
    std::vector<cv::Point> outline(const BlobSpec &b);  // the largest of the ball's colour, empty if none
    bool find(size_t spec, const Frame &frame, Found &out);
    bool solve(int frame, const std::vector<Found> &found, Detection &out) const;
    Eigen::Vector3d locate(const cv::Point2d &centroid, double area_px, double radius, double depth) const;

    const TaskFile &task_;
    CameraModel cam_;
    std::vector<int> balls_of_frame_;  // per object frame: how many balls it carries
    cv::Mat kernel_;                   // morphology
    cv::Mat hsv_, mask_;               // scratch
};

}  // namespace ks::vision
