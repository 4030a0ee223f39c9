/* The marker detector on the synthetic camera, against the poses the camera rendered: a fixed
 * sequence of the carry task at 0.3, 0.5 and 1 m (noise 2 grey levels, blur 0.6 px, the shipped
 * camera's distortion), whole-image search and tracking; then half of one marker hidden, a
 * brightness change, and a view without the object (no pose at all, never a guess). Bounds are
 * the measured worst cases with a margin (docs/vision.md#accuracy). */
#include <cstdio>
#include <vector>

#include "marker_detector.hpp"
#include "synthetic.hpp"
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

using vt::Errors;

Errors run(const ks::TaskFile &task, const CameraModel &cam, const SyntheticOptions &opt, bool tracking)
{
    SyntheticCamera sc(task, cam, opt);
    MarkerDetector det(task, cam, tracking);
    Errors e;
    for (int k = 0; k < 30; k++) {  // 10 s of the carry motion, 3 frames a second
        Frame f;
        sc.render(k / 3.0, f);
        DetectStats st;
        const std::vector<Detection> d = det.detect(f, &st);
        e.add(d, f);
    }
    std::printf("  %s: %d of %d detected, max error %.2f mm, %.3f deg, min quality %.2f\n", tracking ? "tracking  " : "whole image",
                e.detected, e.frames, e.pos_max * 1e3, e.rot_max * 180 / M_PI, e.quality_min);
    return e;
}

void accuracy_at_distances(void **)
{
    const ks::TaskFile task = vt::carry();
    const CameraModel base = vt::synthetic_camera();
    const Eigen::Vector3d centre = task.task.frames[0].start.translation();
    struct Bound {
        double distance, pos_m, rot_rad;
    } bounds[] = {{0.3, 0.001, 0.0087}, {0.5, 0.003, 0.007}, {1.0, 0.009, 0.0105}};  // measured 0.41 / 1.39 / 4.61 mm, 0.22 / 0.24 / 0.48 deg
    SyntheticOptions opt;
    opt.seed = 7;
    for (const Bound &b : bounds) {
        std::printf("at %.1f m:\n", b.distance);
        const CameraModel cam = camera_at(base, centre, b.distance);
        for (bool tracking : {false, true}) {
            const Errors e = run(task, cam, opt, tracking);
            assert_int_equal(e.detected, e.frames);
            assert_true(e.pos_max < b.pos_m);
            assert_true(e.rot_max < b.rot_rad);
            assert_true(e.quality_min > 0.3);  // both markers, sub-pixel fits
        }
    }
}

void harder_views(void **)
{
    const ks::TaskFile task = vt::carry();
    const CameraModel cam = vt::synthetic_camera();
    SyntheticOptions opt;
    opt.seed = 11;
    opt.occlusion = 0.5;  // half of marker 1 hidden: the pose from marker 2 alone
    std::printf("occlusion 0.5:\n");
    Errors e = run(task, cam, opt, true);
    assert_int_equal(e.detected, e.frames);
    assert_true(e.pos_max < 0.011 && e.rot_max < 0.021);  // measured 5.5 mm, 0.60 deg
    assert_true(e.quality_min < 0.5);  // one marker of two
    opt.occlusion = 0;
    opt.brightness = 0.5;  // gain 0.5 .. 1.5
    std::printf("brightness 0.5:\n");
    e = run(task, cam, opt, false);
    assert_int_equal(e.detected, e.frames);
    assert_true(e.pos_max < 0.005 && e.rot_max < 0.013);  // measured 2.4 mm, 0.36 deg
}

void no_object_no_pose(void **)
{
    const ks::TaskFile task = vt::carry();
    CameraModel cam = vt::synthetic_camera();
    cam.base_T_cam.linear() = cam.base_T_cam.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Errors e = run(task, cam, SyntheticOptions{}, true);  // looking 90 degrees away
    assert_int_equal(e.detected, 0);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(accuracy_at_distances),
        cmocka_unit_test(harder_views),
        cmocka_unit_test(no_object_no_pose),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
