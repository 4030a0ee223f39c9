/* The pose gate (host/vision/pose_gate.cpp): steps within max_speed * dt + the noise allowance
 * pass, a jump is flagged (quality 0) and the track keeps its last good pose, kReacquire agreeing
 * flagged poses become the new track, a rotation jump is flagged as a position jump is, and a
 * longer gap allows a longer step. */
#include <vector>

#include "pose_gate.hpp"

#include <csetjmp>
#include <cstdarg>
#include <cstddef>

extern "C" {
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

using ks::vision::Detection;
using ks::vision::PoseGate;

ks::TaskVision limits()
{
    ks::TaskVision v;
    v.max_speed = {0.1};       // m/s
    v.max_rot_speed = {0.5};   // rad/s
    return v;
}

Detection at(double x, double angle = 0)
{
    Detection d;
    d.frame = 0;
    d.quality = 0.8f;
    d.pose = Eigen::Isometry3d::Identity();
    d.pose.translation() = Eigen::Vector3d(x, 0, 0);
    d.pose.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return d;
}

bool pass(PoseGate &g, Detection d, int64_t t_us)
{
    const bool ok = g.check(d, t_us);
    assert_true(ok ? d.quality == 0.8f : d.quality == 0.0f);
    return ok;
}

void steps_and_jumps(void **)
{
    const ks::TaskVision v = limits();
    PoseGate g(v, 1);
    const int64_t dt = 33333;  // 30 Hz: 3.3 mm + 5 mm allowed per step
    assert_true(pass(g, at(0.0), 0));
    assert_true(pass(g, at(0.008), dt));             // 8 mm in one frame: within 8.3 mm
    assert_false(pass(g, at(0.018), 2 * dt));        // 10 mm: flagged
    assert_true(pass(g, at(0.016), 3 * dt));         // from the last good pose (8 mm): 8 mm in 2 frames, within 11.7
    assert_false(pass(g, at(0.016, 0.1), 4 * dt));   // 0.1 rad in one frame: beyond 0.067 rad
    assert_true(pass(g, at(0.016, 0.06), 5 * dt));   // 0.06 rad in two frames: within 0.083
    // after a 1 s gap (the object out of view) 10 cm is fine: 0.1 m/s * 1 s + 5 mm
    assert_true(pass(g, at(0.116, 0.06), 5 * dt + 1000000));
}

void reacquire(void **)
{
    const ks::TaskVision v = limits();
    PoseGate g(v, 1);
    assert_true(pass(g, at(0.0), 0));  // a wrong first pose, say
    const int64_t dt = 33333;
    for (int k = 1; k < PoseGate::kReacquire; k++) assert_false(pass(g, at(0.3 + 0.001 * k), k * dt));
    assert_true(pass(g, at(0.3 + 0.001 * PoseGate::kReacquire), PoseGate::kReacquire * dt));  // a consistent new track
    assert_true(pass(g, at(0.304), (PoseGate::kReacquire + 1) * dt));
    // flagged poses that disagree with each other never make a track
    PoseGate h(v, 1);
    assert_true(pass(h, at(0.0), 0));
    for (int k = 1; k < 10; k++) assert_false(pass(h, at(k % 2 ? 0.3 : -0.3), k * dt));
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(steps_and_jumps),
        cmocka_unit_test(reacquire),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
