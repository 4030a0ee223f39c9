// The synthetic camera: renders the task's markers and colour balls on their object frames,
// moving as kinsync-taskgen moves them (host/common/task_motion, host/taskgen/poses), seen by the
// pinhole camera of a calibration file (with its distortion), with noise, blur, a slow change of
// brightness and a partial occlusion. It knows the true poses of what it shows.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "camera_model.hpp"
#include "frame.hpp"
#include "task_file.hpp"

namespace ks::vision {

struct SyntheticOptions {
    double hold_s = 0.0;       // the start poses for this long first (the reach phase), as taskgen --hold
    double noise = 2.0;        // per-pixel Gaussian noise, standard deviation in grey levels
    double blur = 0.6;         // Gaussian blur sigma (px), 0: none
    double brightness = 0.0;   // slow brightness change: gain 1 + brightness * sin(2 pi t / 4 s)
    double occlusion = 0.0;    // fraction 0..1 of the first marker of each object frame hidden
    bool colour = false;       // BGR image and a depth image (the colour detector); else grey
    unsigned seed = 1;
};

class SyntheticCamera {
public:
    SyntheticCamera(const TaskFile &task, const CameraModel &cam, const SyntheticOptions &opt);

    // The view at run time t (s since the camera started): image (and depth), and truth.
    void render(double t, Frame &out);
    // Every object frame's pose at run time t (base frame).
    std::vector<Eigen::Isometry3d> truth(double t) const;
    const CameraModel &camera() const { return cam_; }

private:
    void draw_marker(size_t m, const Eigen::Isometry3d &cam_T_obj, cv::Mat &img) const;
    void draw_occluder(size_t m, const Eigen::Isometry3d &cam_T_obj, cv::Mat &img) const;
    void draw_ball(const BlobSpec &b, const Eigen::Isometry3d &cam_T_obj, cv::Mat &img, cv::Mat &depth) const;

    const TaskFile &task_;
    CameraModel cam_;
    SyntheticOptions opt_;
    cv::Mat background_;             // ideal (undistorted) view without the objects
    std::vector<std::vector<cv::Mat>> plates_;  // per marker: its image on a white plate, 128 .. 16 px
    double plate_scale_ = 1.0;       // plate side / black square side
    std::vector<int> first_marker_;  // per object frame: its first marker (the one occlusion covers), -1 none
    cv::Mat map_px_, map_frac_;      // distortion: output pixel -> ideal image pixel (cv::convertMaps' CV_16SC2; empty: none)
    cv::RNG rng_;
    cv::Mat noise_;                  // per-pixel noise, CV_16S, larger than a frame (render() takes a window)
};

// cam moved along its optical axis so that target (base frame) lies distance m in front of it
// (same orientation; for the bench and the tests at 0.3, 0.5 and 1 m).
CameraModel camera_at(const CameraModel &cam, const Eigen::Vector3d &target, double distance);

}  // namespace ks::vision
