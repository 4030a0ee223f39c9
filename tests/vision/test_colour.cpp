/* The colour detector on the synthetic camera in colour mode, against the poses the camera
 * rendered: a fixed sequence of the carry task (its three balls on frame 0) at 0.3 and 0.5 m
 * (noise 2 levels, blur 0.6 px, the shipped camera's distortion), with the depth image and from
 * the balls' apparent size alone; then a grey image, a view without the balls and a ball hidden
 * (no pose at all, never a guess). Bounds are the measured worst cases with a margin. */
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "colour_detector.hpp"
#include "synthetic.hpp"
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

SyntheticOptions colour_options()
{
    SyntheticOptions opt;
    opt.colour = true;
    opt.noise = 2;
    opt.blur = 0.6;
    opt.seed = 5;
    return opt;
}

using vt::Errors;

Errors run(const ks::TaskFile &task, const CameraModel &cam, bool depth)
{
    SyntheticCamera sc(task, cam, colour_options());
    ColourDetector det(task, cam);
    Errors e;
    for (int k = 0; k < 20; k++) {  // 10 s of the carry motion, 2 frames a second
        Frame f;
        sc.render(k / 2.0, f);
        if (!depth) f.depth.release();
        DetectStats st;
        const std::vector<Detection> d = det.detect(f, &st);
        e.add(d, f);
    }
    std::printf("  %s: %d of %d detected, max error %.2f mm, %.3f deg, min quality %.2f\n", depth ? "depth" : "size ", e.detected,
                e.frames, e.pos_max * 1e3, e.rot_max * 180 / M_PI, e.quality_min);
    return e;
}

// Measured worst cases (mm, degrees) over this sequence, seed 5 here and over seeds 1..10:
//   0.3 m, depth: 0.03, 0.02 (0.03, 0.04)    0.3 m, size: 1.46, 1.55 (1.46, 2.48)
//   0.5 m, depth: 0.01, 0.05 (0.05, 0.07)    0.5 m, size: 0.33, 1.02 (3.40, 5.66)
// The depth image is exact here (z - r on each ball): the errors are the centroids'. From size,
// the range is only as good as the ball's area (0.1 px of radius is 2 mm at 0.5 m), and the turn
// about the line of the carry task's two outer balls rests on the third, 3 cm off that line.
void accuracy_at_distances(void **)
{
    const ks::TaskFile task = vt::carry();
    const CameraModel base = vt::synthetic_camera();
    const Eigen::Vector3d centre = task.task.frames[0].start.translation();
    struct Bound {
        double distance;
        bool depth;
        double pos_m, rot_deg, quality;
    } bounds[] = {{0.3, true, 0.0002, 0.2, 0.7}, {0.3, false, 0.003, 4, 0.3}, {0.5, true, 0.0002, 0.2, 0.7}, {0.5, false, 0.006, 9, 0.3}};
    for (const Bound &b : bounds) {
        std::printf("at %.1f m:\n", b.distance);
        const Errors e = run(task, camera_at(base, centre, b.distance), b.depth);
        assert_int_equal(e.detected, e.frames);
        assert_true(e.pos_max < b.pos_m);
        assert_true(e.rot_max < b.rot_deg * M_PI / 180);
        assert_true(e.quality_min > b.quality);  // all three balls, sub-pixel centroids
    }
}

void grey_image_is_an_error(void **)
{
    const ks::TaskFile task = vt::carry();
    const CameraModel cam = vt::synthetic_camera();
    SyntheticOptions opt = colour_options();
    opt.colour = false;
    SyntheticCamera sc(task, cam, opt);
    Frame f;
    sc.render(0, f);
    ColourDetector det(task, cam);
    std::string what;
    try {
        det.detect(f, nullptr);
    } catch (const Error &e) {
        what = e.what();
    }
    assert_string_equal(what.c_str(), "the colour detector needs a colour (BGR) image, got 1 channel(s)");
}

void task_without_balls_is_an_error(void **)
{
    ks::TaskFile task = vt::carry();
    task.vision.blobs.clear();
    std::string what;
    try {
        ColourDetector det(task, vt::synthetic_camera());
    } catch (const Error &e) {
        what = e.what();
    }
    assert_string_equal(what.c_str(), (task.path + ": vision.blobs: none; the colour detector needs colour balls (or use --detector markers)").c_str());
}

void no_balls_no_pose(void **)
{
    const ks::TaskFile task = vt::carry();
    CameraModel cam = vt::synthetic_camera();
    cam.base_T_cam.linear() = cam.base_T_cam.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    SyntheticCamera sc(task, cam, colour_options());
    ColourDetector det(task, cam);
    Frame f;
    sc.render(0, f);
    DetectStats st;
    assert_true(det.detect(f, &st).empty());  // looking 90 degrees away
    assert_int_equal(st.features, 0);
    assert_int_equal(st.unsolved, 0);
}

// Two balls of three: a position for each, but no pose for the frame.
void hidden_ball_no_pose(void **)
{
    const ks::TaskFile task = vt::carry();
    const CameraModel cam = vt::synthetic_camera();
    SyntheticCamera sc(task, cam, colour_options());
    ColourDetector det(task, cam);
    Frame f;
    sc.render(0, f);
    const ks::BlobSpec &ball = task.vision.blobs[2];
    const Eigen::Vector3d c = cam.base_T_cam.inverse() * f.truth[0] * ball.at;
    std::vector<cv::Point2d> px;
    cv::projectPoints(std::vector<cv::Point3d>{{c.x(), c.y(), c.z()}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.K, cam.dist, px);
    const double radius_px = cam.K(0, 0) * 0.5 * ball.diameter / c.z();
    cv::circle(f.image, px[0], int(1.5 * radius_px + 3), cv::Scalar(110, 110, 110), cv::FILLED);
    DetectStats st;
    assert_true(det.detect(f, &st).empty());
    assert_int_equal(st.features, 2);
    assert_int_equal(st.unsolved, 1);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(accuracy_at_distances), cmocka_unit_test(grey_image_is_an_error), cmocka_unit_test(task_without_balls_is_an_error),
        cmocka_unit_test(no_balls_no_pose),      cmocka_unit_test(hidden_ball_no_pose),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
