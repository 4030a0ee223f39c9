/* The pose filter (host/vision/pose_filter.cpp) against closed forms: exact on a pose moving and
 * turning at constant velocity, the alpha-beta filter's steady-state noise ratios on a still pose
 * with Gaussian noise, a restart after a gap, flagged poses left alone. */
#include <cmath>
#include <random>

#include "pose_filter.hpp"
#include "task_motion.hpp"

#include <csetjmp>
#include <cstdarg>
#include <cstddef>

extern "C" {
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

using ks::vision::Detection;
using ks::vision::PoseFilter;

constexpr int64_t kDt = 200000;  // 5 Hz

Detection detection(const Eigen::Vector3d &p, const Eigen::Vector3d &rv)
{
    Detection d;
    d.pose = ks::pose_from_rotvec(p, rv);
    d.quality = 1.0f;
    return d;
}

double angle_between(const Eigen::Matrix3d &a, const Eigen::Matrix3d &b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

// Constant velocity and angular velocity: the filter's error decays to 0 (no lag on a ramp).
void exact_on_constant_velocity(void **)
{
    PoseFilter f(1, 1000000);
    const Eigen::Vector3d p0(0.1, -0.3, 0.2), v(0.003, -0.002, 0.001), w(0.0, 0.05, -0.1), r0(0.3, 0.2, -0.1);
    double first = 0, last = 0;
    for (int k = 0; k < 120; k++) {
        const double t = double(k * kDt) * 1e-6;
        const Eigen::Matrix3d r = ks::pose_from_rotvec(Eigen::Vector3d::Zero(), w * t).linear() * ks::pose_from_rotvec(Eigen::Vector3d::Zero(), r0).linear();
        Detection d = detection(p0 + v * t, ks::rotvec_of(r));
        const Eigen::Isometry3d truth = d.pose;
        f.update(d, k * kDt);
        const double err = (d.pose.translation() - truth.translation()).norm() + angle_between(d.pose.linear(), truth.linear());
        if (k == 2) first = err;
        last = err;
    }
    assert_true(first > 1e-4);  // it started at rest: a lag first
    assert_true(last < 1e-9);
}

// Gaussian noise sigma on a still pose: position and rotation std of the output near the
// alpha-beta filter's steady-state ratio sqrt((2 a^2 + 2 b - 3 a b) / (a (4 - 2 a - b))).
void noise_ratio(void **)
{
    PoseFilter f(1, 1000000);
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1e-3);
    const double a = PoseFilter::kAlpha, b = PoseFilter::kBeta;
    const double want = std::sqrt((2 * a * a + 2 * b - 3 * a * b) / (a * (4 - 2 * a - b)));
    double sp = 0, sr = 0;
    int count = 0;
    for (int k = 0; k < 20000; k++) {
        Detection d = detection(Eigen::Vector3d(n(rng), n(rng), n(rng)), Eigen::Vector3d(n(rng), n(rng), n(rng)));
        f.update(d, k * kDt);
        if (k < 100) continue;
        sp += d.pose.translation().squaredNorm();
        sr += ks::rotvec_of(d.pose.linear()).squaredNorm();
        count++;
    }
    const double rp = std::sqrt(sp / (3 * count)) / 1e-3, rr = std::sqrt(sr / (3 * count)) / 1e-3;
    assert_true(std::fabs(rp - want) < 0.03 * want);
    assert_true(std::fabs(rr - want) < 0.03 * want);
    assert_true(want < 0.75);
}

// After a gap longer than the restart time the first pose passes unchanged; a flagged pose
// (quality 0) passes unchanged and does not move the state.
void restart_and_flagged(void **)
{
    PoseFilter f(2, 500000);
    for (int k = 0; k < 10; k++) {
        Detection d = detection(Eigen::Vector3d(0.001 * k, 0, 0), Eigen::Vector3d::Zero());
        f.update(d, k * kDt);
    }
    Detection flagged = detection(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 0, 1));
    flagged.quality = 0.0f;
    const Eigen::Isometry3d raw = flagged.pose;
    f.update(flagged, 10 * kDt);
    assert_true((flagged.pose.matrix() - raw.matrix()).norm() == 0.0);
    Detection next = detection(Eigen::Vector3d(0.010, 0, 0), Eigen::Vector3d::Zero());
    f.update(next, 10 * kDt);
    assert_true(std::fabs(next.pose.translation().x() - 0.010) < 1e-4);  // the ramp goes on
    Detection late = detection(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0.2, 0));
    const Eigen::Isometry3d late_raw = late.pose;
    f.update(late, 10 * kDt + 600000);
    assert_true((late.pose.matrix() - late_raw.matrix()).norm() == 0.0);
    Detection other = detection(Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d::Zero());
    other.frame = 1;  // a frame's first pose: as it is
    f.update(other, 0);
    assert_true(other.pose.translation().x() == 0.3);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_on_constant_velocity),
        cmocka_unit_test(noise_ratio),
        cmocka_unit_test(restart_and_flagged),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
