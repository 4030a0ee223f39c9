/* Joint bus -> JOINT_STATE and EE_STATE, from scripted SYNC / TPDO1 / RPDO1 / FW_STATUS periods on
 * dual_arm_13. Truth is computed here: positions from counts (2^20 per revolution), velocities from
 * the firmware-time period, EE poses by an Eigen forward kinematics of the model tables (double, not
 * ks_fk), EE velocities from the geometric Jacobian at the mid configuration, targets from the object
 * poses and grasps the test built. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>

#include "gw_fixture.hpp"
#include "ks_test_util.h"

extern "C" {
#include <cmocka.h>
}

namespace {

const int64_t H = 30000000;     // host time of the first SYNC
const uint32_t T = 500000;      // firmware time of the first SYNC
const int64_t P = 10000;        // period, us
const double kCountsPerRad = 1048576.0 / (2.0 * M_PI);

struct Fk {
    std::vector<Eigen::Isometry3d> joint, ee;
};

Eigen::Isometry3d iso(const ks_frame &f)
{
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) x.linear()(r, c) = f.r[3 * r + c];
        x.translation()[r] = f.p[r];
    }
    return x;
}

// Forward kinematics of the model tables in double: parent * origin * rotation about the joint axis.
Fk fk(const ks_model *m, const std::vector<double> &q)
{
    Fk k;
    for (int j = 0; j < m->n_joints; j++) {
        const ks_joint &jt = m->joints[j];
        const Eigen::Isometry3d parent = jt.parent < 0 ? Eigen::Isometry3d::Identity() : k.joint[static_cast<size_t>(jt.parent)];
        const Eigen::Vector3d axis(jt.axis[0], jt.axis[1], jt.axis[2]);
        k.joint.push_back(parent * iso(jt.origin) * Eigen::AngleAxisd(q[static_cast<size_t>(j)], axis));
    }
    for (int i = 0; i < m->n_ees; i++) {
        const ks_ee &e = m->ees[i];
        const Eigen::Isometry3d parent = e.parent < 0 ? Eigen::Isometry3d::Identity() : k.joint[static_cast<size_t>(e.parent)];
        k.ee.push_back(parent * iso(e.offset));
    }
    return k;
}

// EE i's twist (linear, angular) for joint rates qd at q: the geometric Jacobian of the revolute chain.
Eigen::Matrix<double, 6, 1> jac_twist(const ks_model *m, const std::vector<double> &q, const std::vector<double> &qd, int i)
{
    const Fk k = fk(m, q);
    Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
    for (int j = m->ees[i].parent; j >= 0; j = m->joints[j].parent) {
        const Eigen::Vector3d z = k.joint[static_cast<size_t>(j)].linear() *
                                  Eigen::Vector3d(m->joints[j].axis[0], m->joints[j].axis[1], m->joints[j].axis[2]);
        const Eigen::Vector3d d = k.ee[static_cast<size_t>(i)].translation() - k.joint[static_cast<size_t>(j)].translation();
        v.head<3>() += z.cross(d) * qd[static_cast<size_t>(j)];
        v.tail<3>() += z * qd[static_cast<size_t>(j)];
    }
    return v;
}

int32_t counts(double q) { return static_cast<int32_t>(std::lround(q * kCountsPerRad)); }
double from_counts(int32_t c) { return static_cast<double>(c) / kCountsPerRad; }

// One period k: SYNC (arriving `late` us after its instant), the drives' TPDO1 (status words sw, positions q;
// node `skip` silent), the firmware's RPDO1 (targets cmd), then FW_STATUS.
void period(ks::gw::Gateway &g, int k, int64_t late, const std::vector<double> &q, const std::vector<double> &cmd,
            const std::vector<uint16_t> &sw, int skip = 0, bool status = true)
{
    const int64_t t = H + k * P;
    g.on_can(gwt::sync_frame(), t + late);
    for (size_t j = 0; j < q.size(); j++)
        if (static_cast<int>(j) + 1 != skip) g.on_can(gwt::pdo_frame(KS_ID_TPDO1, static_cast<uint8_t>(j + 1), sw[j], counts(q[j])), t + late + 300);
    for (size_t j = 0; j < cmd.size(); j++)
        if (!std::isnan(cmd[j])) g.on_can(gwt::pdo_frame(KS_ID_RPDO1, static_cast<uint8_t>(j + 1), 0x000F, counts(cmd[j])), t + late + 900);
    if (status) g.on_can(gwt::status_frame(KS_LINK_STATE_RUN, true, static_cast<uint32_t>(T + k * P)), t + late + 1000);
}

struct Script {
    std::vector<double> q[3], qd, cmd;
    std::vector<uint16_t> sw;
    explicit Script(size_t n)
    {
        ks_test_rng g{11};
        qd.resize(n);
        for (size_t p = 0; p < 3; p++) q[p].resize(n);
        for (size_t j = 0; j < n; j++) {
            q[0][j] = ks_test_range(&g, -2.0, 2.0);
            qd[j] = ks_test_range(&g, -0.5, 0.5);  // rad/s
            for (int p = 1; p < 3; p++) q[p][j] = q[0][j] + qd[j] * p * 0.01;
            cmd.push_back(q[0][j] + 0.001 * static_cast<double>(j));
        }
        sw.assign(n, 0x0027);  // operation enabled
    }
};

void test_joint_state(void **)
{
    const ks_model *m = gwt::robot();
    const size_t n = m->n_joints;
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    Script s(n);
    // a period in which drive 13 stays silent: nothing published, since drive 13 never reported
    period(g, -1, 0, s.q[0], std::vector<double>(n, NAN), s.sw, 13);
    assert_int_equal(cap.take<kinsync::ks_joint_state_t>("JOINT_STATE").size(), 0);
    auto cmd0 = s.cmd;
    cmd0[12] = NAN;  // no RPDO1 to drive 13 yet
    period(g, 0, 0, s.q[0], cmd0, s.sw);
    period(g, 1, 3000, s.q[1], s.cmd, s.sw);  // a late SYNC arrival: times come from FW_STATUS.TimeUs
    auto sw2 = s.sw;
    sw2[1] = 0x0008;  // drive 2 in fault
    period(g, 2, 1000, s.q[2], s.cmd, sw2, 5);  // drive 5 silent
    bool decoded;
    const auto js = cap.take<kinsync::ks_joint_state_t>("JOINT_STATE", &decoded);
    assert_true(decoded);
    assert_int_equal(js.size(), 3);
    for (int p = 0; p < 3; p++) {
        const auto &x = js[static_cast<size_t>(p)];
        assert_int_equal(x.seq, p);
        assert_int_equal(x.utime, H + p * P);  // the SYNC instant on the host clock
        assert_int_equal(x.n_joints, static_cast<int>(n));
        for (size_t j = 0; j < n; j++) {
            const bool silent = p == 2 && j == 4;
            const double want_q = from_counts(counts(s.q[silent ? 1 : p][j]));
            assert_true(std::fabs(x.position[j] - want_q) <= 4e-7 * std::fabs(want_q) + 1e-9);
            const double want_v = p == 0 || silent ? 0.0 : (from_counts(counts(s.q[p][j])) - from_counts(counts(s.q[p - 1][j]))) / 0.01;
            assert_true(std::fabs(x.velocity[j] - want_v) < 1e-4);
            if (p == 0 && j == 12) assert_true(std::isnan(x.command[j]));
            else assert_true(std::fabs(x.command[j] - from_counts(counts(s.cmd[j]))) < 1e-6);
            const char *state = silent ? "no_feedback" : (p == 2 && j == 1) ? "fault" : "operation_enabled";
            assert_string_equal(x.drive_state[j].c_str(), state);
            assert_int_equal(x.statusword[j], (p == 2 && j == 1) ? 0x0008 : 0x0027);
        }
    }
    // a period whose FW_STATUS is lost is closed by the next SYNC, at its SYNC's arrival
    period(g, 3, 0, s.q[2], s.cmd, s.sw, 0, false);
    g.on_can(gwt::sync_frame(), H + 4 * P);
    const auto js2 = cap.take<kinsync::ks_joint_state_t>("JOINT_STATE");
    assert_int_equal(js2.size(), 4);
    assert_int_equal(js2[3].utime, H + 3 * P);
}

void test_ee_state(void **)
{
    const ks_model *m = gwt::robot();
    const size_t n = m->n_joints;
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    Script s(n);
    period(g, 0, 0, s.q[0], s.cmd, s.sw);
    // object frame 0 only: EE 1 has a target, EE 0 (on frame 1) not yet
    const Eigen::Vector3d p0(0.3, -0.2, 0.1), v(0.02, -0.01, 0.03), w(0.1, -0.3, 0.2);  // m, m/s, rad/s
    const Eigen::Quaterniond r0(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized()));
    const int64_t s1 = H + 5000, s2 = H + 38333;  // stamps of two poses of frame 1
    const double dt = static_cast<double>(s2 - s1) * 1e-6;
    const Eigen::Quaterniond r1(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 0, 0)));
    const Eigen::Vector3d p1(-0.1, 0.4, 0.2);
    gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(1, {gwt::object_frame(0, H + 5000, p0, r0)}), H + 6000);
    period(g, 1, 0, s.q[1], s.cmd, s.sw);
    // frame 1 twice: moving at v, turning at w
    const Eigen::Quaterniond r1b = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized())) * r1;
    gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(2, {gwt::object_frame(1, s1, p1, r1)}), s1 + 100);
    gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(3, {gwt::object_frame(1, s2, p1 + v * dt, r1b)}), s2 + 100);
    period(g, 2, 0, s.q[2], s.cmd, s.sw);

    bool decoded;
    const auto es = cap.take<kinsync::ks_ee_state_t>("EE_STATE", &decoded);
    assert_true(decoded);
    assert_int_equal(es.size(), 3);
    const auto grasps = gwt::task().task.grasps;
    for (int p = 0; p < 3; p++) {
        const auto &x = es[static_cast<size_t>(p)];
        assert_int_equal(x.seq, p);
        assert_int_equal(x.utime, H + p * P);
        std::vector<double> qc(n);
        for (size_t j = 0; j < n; j++) qc[j] = from_counts(counts(s.q[p][j]));
        const Fk k = fk(m, qc);
        for (size_t i = 0; i < 2; i++) {
            const Eigen::Vector3d pos(x.position[i][0], x.position[i][1], x.position[i][2]);
            const Eigen::Vector3d rv(x.rotvec[i][0], x.rotvec[i][1], x.rotvec[i][2]);
            assert_true((pos - k.ee[i].translation()).norm() < 2e-6);
            const Eigen::Matrix3d r = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
            assert_true(Eigen::AngleAxisd(r.transpose() * k.ee[i].linear()).angle() < 1e-5);
            // target = object frame pose at the period's instant * grasp offset: frame 1 moved on from
            // its newest pose at v and w (the firmware's extrapolation), frame 0 at rest
            const bool has_target = p == 2 || (p == 1 && i == 1);
            if (!has_target) {
                assert_true(std::isnan(x.target_position[i][0]) && std::isnan(x.pos_error[i]) && std::isnan(x.target_velocity[i][3]));
                continue;
            }
            const double ahead = static_cast<double>(x.utime - s2) * 1e-6;
            Eigen::Isometry3d obj = Eigen::Isometry3d::Identity();
            obj.linear() = i == 1 ? r0.toRotationMatrix() : Eigen::AngleAxisd(w.norm() * ahead, w.normalized()) * r1b.toRotationMatrix();
            obj.translation() = i == 1 ? p0 : Eigen::Vector3d(p1 + v * (dt + ahead));
            const Eigen::Isometry3d target = obj * grasps[i].offset;
            // the firmware's rule in float (ks_targets_at)
            const Eigen::Vector3d tp(x.target_position[i][0], x.target_position[i][1], x.target_position[i][2]);
            assert_true((tp - target.translation()).norm() < 1e-6);
            const Eigen::Vector3d trv(x.target_rotvec[i][0], x.target_rotvec[i][1], x.target_rotvec[i][2]);
            assert_true((Eigen::AngleAxisd(trv.norm(), trv.normalized()).toRotationMatrix() - target.linear()).norm() < 2e-6);
            assert_true(std::fabs(x.pos_error[i] - (target.translation() - k.ee[i].translation()).norm()) < 2e-6);
            assert_true(std::fabs(x.rot_error[i] - Eigen::AngleAxisd(target.linear().transpose() * k.ee[i].linear()).angle()) < 1e-5);
            // target velocity: frame 1 moved by v dt and turned by w dt; frame 0 has a single pose
            Eigen::Matrix<double, 6, 1> tv;
            tv << x.target_velocity[i][0], x.target_velocity[i][1], x.target_velocity[i][2], x.target_velocity[i][3],
                x.target_velocity[i][4], x.target_velocity[i][5];
            if (i == 1) {
                assert_true(tv.norm() == 0.0);
            } else {
                const Eigen::Vector3d arm = r1.toRotationMatrix() * grasps[0].offset.translation();
                const Eigen::Vector3d want_lin = v + (Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix() * arm - arm) / dt;
                assert_true((tv.head<3>() - want_lin).norm() < 1e-9);
                assert_true((tv.tail<3>() - w).norm() < 1e-9);
            }
        }
        // EE velocity: the joints move at qd, so it is J(q mid) qd to second order in the period
        for (int i = 0; i < 2; i++) {
            Eigen::Matrix<double, 6, 1> ev;
            for (int c = 0; c < 6; c++) ev[c] = x.velocity[static_cast<size_t>(i)][static_cast<size_t>(c)];
            if (p == 0) {
                assert_true(ev.norm() == 0.0);
                continue;
            }
            std::vector<double> qm(n), qd(n);
            for (size_t j = 0; j < n; j++) {
                const double a = from_counts(counts(s.q[p - 1][j])), b = from_counts(counts(s.q[p][j]));
                qm[j] = 0.5 * (a + b);
                qd[j] = (b - a) / 0.01;
            }
            const auto want = jac_twist(m, qm, qd, i);
            assert_true((ev - want).norm() < 1e-3 * want.norm() + 5e-4);
        }
    }
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_joint_state),
        cmocka_unit_test(test_ee_state),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
