/* kinsync-taskgen's poses (host/taskgen/poses.cpp) and the task motions behind them
 * (host/common/task_motion.cpp) against closed forms written here: a frame turning about a fixed
 * axis at rate w along the out-and-back profile is at angle w*u(tau), u the outward time (given per
 * case, worked out by hand), and its quaternion is (cos(a/2), sin(a/2) axis); an EE on it at lever d
 * from the axis point follows R(a) d. Also the message fields, the canonical quaternion sign, the
 * hold timeline and an LCM encode/decode round trip. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "poses.hpp"
#include "task_file.hpp"

extern "C" {
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

struct Case {
    double tau, u;  // task time and outward time of the triangle profile
};

void assert_near(double got, double want, double tol, const char *what)
{
    if (std::fabs(got - want) <= tol) return;
    std::printf("%s: got %.15g, want %.15g\n", what, got, want);
    fail();
}

void assert_frame(const kinsync::ks_object_frame_t &f, const Eigen::Vector3d &p, const Eigen::Vector4d &q_wxyz)
{
    for (int k = 0; k < 3; k++) assert_near(f.position[k], p[k], 1e-12, "position");
    for (int k = 0; k < 4; k++) assert_near(f.orientation[k], q_wxyz[k], 1e-12, "orientation");
}

Eigen::Vector4d quat(double angle, const Eigen::Vector3d &unit_axis)
{
    Eigen::Vector3d v = std::sin(angle / 2) * unit_axis;
    return Eigen::Vector4d(std::cos(angle / 2), v.x(), v.y(), v.z());
}

// carry: the bar frame at c turns about -z at 0.01 rad/s and moves at 3 mm/s along x, period 5 s
void carry_poses(void **)
{
    ks::TaskFile t = ks::load_task_for_robot(ks::task_path("carry"));
    const Eigen::Vector3d c(-0.0015, -0.3427, -0.00085);
    const double dx = 0.115841 - -0.0015;  // EE1's lever along x
    for (Case k : {Case{0.0, 0.0}, Case{1.0, 1.0}, Case{2.5, 2.5}, Case{3.5, 1.5}, Case{6.25, 1.25}, Case{9.0, 1.0}}) {
        double a = 0.01 * k.u;
        Eigen::Vector3d centre = c + Eigen::Vector3d(0.003 * k.u, 0, 0);
        kinsync::ks_object_poses_t m = ks::object_poses(t.task, k.tau, 123456789, 7);
        assert_int_equal(m.n_frames, 1);
        assert_frame(m.frames[0], centre, quat(a, Eigen::Vector3d(0, 0, -1)));
        // the frame the message carries is the one the simulator's targets ride on
        Eigen::Isometry3d x = t.task.frames[0].at(k.tau);
        Eigen::Quaterniond qx(x.linear());
        assert_near(std::fabs(qx.dot(Eigen::Quaterniond(m.frames[0].orientation[0], m.frames[0].orientation[1],
                                                         m.frames[0].orientation[2], m.frames[0].orientation[3]))),
                    1.0, 1e-12, "frames[0].at vs message");
        // EE1 at R_{-z}(a) (dx, 0, 0) from the moving centre
        Eigen::Vector3d ee1 = centre + Eigen::Vector3d(dx * std::cos(a), -dx * std::sin(a), 0);
        assert_true((t.task.target(0, k.tau).translation() - ee1).norm() < 1e-12);
    }
}

// wrench: the bolt frame at b turns about -y at 0.05 rad/s, period 4 s; EE1 on the handle 0.1 m
// along x; EE2 on a fixed frame
void wrench_poses(void **)
{
    ks::TaskFile t = ks::load_task_for_robot(ks::task_path("wrench"));
    const Eigen::Vector3d b(0.03, -0.3427, 0.0), hold(-0.12, -0.3427, 0.0);
    const Eigen::Vector3d rv(1.2092, -1.2092, -1.2092);
    for (Case k : {Case{0.0, 0.0}, Case{1.0, 1.0}, Case{2.0, 2.0}, Case{3.0, 1.0}, Case{5.5, 1.5}, Case{8.0, 0.0}}) {
        double a = 0.05 * k.u;
        kinsync::ks_object_poses_t m = ks::object_poses(t.task, k.tau, 5, 6);
        assert_int_equal(m.n_frames, 2);
        assert_frame(m.frames[0], b, quat(a, Eigen::Vector3d(0, -1, 0)));
        assert_frame(m.frames[1], hold, quat(rv.norm(), rv.normalized()));
        Eigen::Vector3d ee1 = b + Eigen::Vector3d(0.1 * std::cos(a), 0, 0.1 * std::sin(a));
        assert_true((t.task.target(0, k.tau).translation() - ee1).norm() < 1e-12);
        assert_true((t.task.target(1, k.tau).translation() - hold).norm() < 1e-12);
    }
}

void message_fields(void **)
{
    ks::TaskFile t = ks::load_task_for_robot(ks::task_path("pliers"));
    kinsync::ks_object_poses_t m = ks::object_poses(t.task, 1.0, 42000000123LL, 99);
    assert_true(m.utime == 42000000123LL && m.seq == 99 && m.source == "taskgen");
    assert_int_equal(m.n_frames, 2);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(m.frames[size_t(k)].id, k);
        assert_true(m.frames[size_t(k)].stamp_us == 42000000123LL && m.frames[size_t(k)].quality == 1.0f);
    }
    // the two handles turn in opposite senses: conjugate quaternions
    assert_near(m.frames[0].orientation[3], -m.frames[1].orientation[3], 1e-15, "pliers handles");
    assert_near(m.frames[0].orientation[3], -std::sin(0.01 / 2), 1e-12, "pliers handle 0");
    // what goes on the wire decodes to the same message
    std::vector<uint8_t> buf(size_t(m.getEncodedSize()));
    assert_int_equal(m.encode(buf.data(), 0, int(buf.size())), int(buf.size()));
    kinsync::ks_object_poses_t d;
    assert_int_equal(d.decode(buf.data(), 0, int(buf.size())), int(buf.size()));
    assert_true(d.n_frames == 2 && d.frames[1].orientation[3] == m.frames[1].orientation[3] && d.source == "taskgen");
}

// Past pi the same rotation has the quaternion of the other sign: the message keeps w >= 0.
void quaternion_sign(void **)
{
    ks::TaskMotion task;
    ks::FrameMotion f;
    f.start.linear() = Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    f.rot_rate = 1.0;
    f.period = 10.0;
    task.frames.push_back(f);
    kinsync::ks_object_poses_t m = ks::object_poses(task, 0.5, 0, 0);  // angle 3.5 about z = -2.783
    assert_frame(m.frames[0], Eigen::Vector3d::Zero(), quat(3.5 - 2 * M_PI, Eigen::Vector3d::UnitZ()));
    assert_true(m.frames[0].orientation[0] > 0);
}

void hold_timeline(void **)
{
    assert_true(ks::task_time(0.0, 2.0) == 0.0);
    assert_true(ks::task_time(1.999, 2.0) == 0.0);
    assert_near(ks::task_time(2.75, 2.0), 0.75, 1e-15, "after the hold");
    assert_near(ks::task_time(0.4, 0.0), 0.4, 0, "no hold");
}

}  // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(carry_poses),     cmocka_unit_test(wrench_poses),  cmocka_unit_test(message_fields),
        cmocka_unit_test(quaternion_sign), cmocka_unit_test(hold_timeline),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
