#include "annotate.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace ks::vision {

cv::Mat annotate(const cv::Mat &image, const CameraModel &cam, const std::vector<Detection> &dets, double axis_m, const std::string &caption)
{
    cv::Mat out;
    if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
    else out = image.clone();
    for (const Detection &d : dets) {
        const Eigen::Isometry3d cam_T_obj = cam.base_T_cam.inverse() * d.pose;
        cv::Mat R, rvec, tvec;
        cv::eigen2cv(Eigen::Matrix3d(cam_T_obj.linear()), R);
        cv::Rodrigues(R, rvec);
        cv::eigen2cv(Eigen::Vector3d(cam_T_obj.translation()), tvec);
        cv::drawFrameAxes(out, cam.K, cam.dist, rvec, tvec, float(axis_m), d.quality > 0 ? 2 : 1);
    }
    cv::putText(out, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    return out;
}

}  // namespace ks::vision
