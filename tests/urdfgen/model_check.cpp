// Test helper for test_urdfgen.sh, linked with generated robot tables and their registry.
//   model_check NAME [q1 q2 ...]  prints the model's structure and its EE poses at q (default 0)
//   model_check --paper           compares three_arm_15 and dual_arm_13 with the paper's own
//                                 kinematics (planar chain of Table 1, DH product of Table 4) at
//                                 zero and at random configurations; exit 1 on a mismatch.
#include "ks_robots.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

Eigen::Isometry3d frame(const ks_frame &f)
{
    Eigen::Matrix3d r;
    for (int i = 0; i < 9; i++) r(i / 3, i % 3) = f.r[i];
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = Eigen::Vector3d(f.p[0], f.p[1], f.p[2]);
    return t;
}

// World pose of every EE at joint positions q, from the generated tables only.
std::vector<Eigen::Isometry3d> ee_poses(const ks_model &m, const std::vector<double> &q)
{
    std::vector<Eigen::Isometry3d> joint(m.n_joints);
    for (int i = 0; i < m.n_joints; i++) {
        const ks_joint &j = m.joints[i];
        Eigen::Vector3d axis(j.axis[0], j.axis[1], j.axis[2]);
        Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
        if (j.type == KS_JOINT_REVOLUTE) motion.linear() = Eigen::AngleAxisd(q[i], axis).toRotationMatrix();
        else motion.translation() = q[i] * axis;
        Eigen::Isometry3d parent = j.parent < 0 ? Eigen::Isometry3d::Identity() : joint[j.parent];
        joint[i] = parent * frame(j.origin) * motion;
    }
    std::vector<Eigen::Isometry3d> out;
    for (int e = 0; e < m.n_ees; e++) {
        const ks_ee &ee = m.ees[e];
        out.push_back((ee.parent < 0 ? Eigen::Isometry3d::Identity() : joint[ee.parent]) * frame(ee.offset));
    }
    return out;
}

int describe(const char *name, int argc, char **argv)
{
    const ks_model *m = ks_robot_find(name);
    if (!m) {
        std::printf("no robot '%s'\n", name);
        return 1;
    }
    std::vector<double> q(m->n_joints, 0.0);
    for (int i = 0; i < argc && i < m->n_joints; i++) q[i] = std::atof(argv[i]);
    std::printf("name %s\nn_joints %d\nn_ees %d\ntask_dim %d\nparents", m->name, m->n_joints, m->n_ees, m->task_dim);
    for (int i = 0; i < m->n_joints; i++) std::printf(" %d", m->joints[i].parent);
    std::printf("\njoint_names");
    for (int i = 0; i < m->n_joints; i++) std::printf(" %s", m->joint_names[i]);
    std::printf("\n");
    for (int i = 0; i < m->n_joints; i++)
        std::printf("axis %s %.6f %.6f %.6f\n", m->joint_names[i], m->joints[i].axis[0], m->joints[i].axis[1],
                    m->joints[i].axis[2]);
    std::vector<Eigen::Isometry3d> ees = ee_poses(*m, q);
    for (int e = 0; e < m->n_ees; e++) {
        const Eigen::Vector3d p = ees[e].translation();
        const Eigen::AngleAxisd r(ees[e].linear());
        const Eigen::Vector3d rv = r.angle() * r.axis();
        std::printf("ee %s parent %d p %.6f %.6f %.6f rotvec %.6f %.6f %.6f\n", m->ee_names[e], m->ees[e].parent,
                    p.x() + 0.0, p.y() + 0.0, p.z() + 0.0, rv.x() + 0.0, rv.y() + 0.0, rv.z() + 0.0);
    }
    return 0;
}

// Table 4 standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha), d = 0, a = h_i (mm -> m).
Eigen::Isometry3d dh(double theta, double a, double alpha)
{
    return Eigen::Isometry3d(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())) *
           Eigen::Translation3d(a, 0, 0) * Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX());
}

double pose_error(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b)
{
    return std::max((a.translation() - b.translation()).norm(), (a.linear() - b.linear()).norm());
}

int paper()
{
    const double pi = std::acos(-1.0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> angle(-pi, pi);
    double worst_dual = 0, worst_three = 0;

    const ks_model *dual = ks_robot_find("dual_arm_13");
    const double h[7] = {42, 84, 84, 84, 78, 71, 71};
    const double alpha[2][7] = {{0, pi / 2, -pi / 2, pi / 2, -pi / 2, pi / 2, 0},
                                {pi, pi / 2, -pi / 2, pi / 2, -pi / 2, pi / 2, 0}};
    const ks_model *three = ks_robot_find("three_arm_15");
    const double l[15] = {1.18, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88, 0.88};
    if (!dual || !three) {
        std::printf("dual_arm_13 or three_arm_15 not registered\n");
        return 1;
    }
    for (int trial = 0; trial < 1000; trial++) {
        std::vector<double> q(15, 0.0);
        if (trial > 0)
            for (double &v : q) v = angle(rng);
        // dual arm: arm k's DH rows are theta_1 then j2..j7 (left) or j8..j13 (right)
        std::vector<Eigen::Isometry3d> ee = ee_poses(*dual, q);
        for (int arm = 0; arm < 2; arm++) {
            Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
            for (int row = 0; row < 7; row++) {
                double theta = row == 0 ? q[0] : q[static_cast<size_t>(1 + 6 * arm + row - 1)];
                t = t * dh(theta, h[row] / 1000.0, alpha[arm][row]);
            }
            worst_dual = std::max(worst_dual, pose_error(t, ee[static_cast<size_t>(arm)]));
            if (trial == 0)
                std::printf("paper dual_arm_13 ee%d at 0: %.6f %.6f %.6f\n", arm + 1, t.translation().x() + 0.0,
                            t.translation().y() + 0.0, t.translation().z() + 0.0);
        }
        // three arm: a planar chain; trunk joints 0..2 then arm k's joints 3+4k..6+4k, then the EE
        ee = ee_poses(*three, q);
        for (int arm = 0; arm < 3; arm++) {
            int chain[7] = {0, 1, 2, 3 + 4 * arm, 4 + 4 * arm, 5 + 4 * arm, 6 + 4 * arm};
            double x = 0, y = 0, phi = 0;
            for (int c = 0; c < 7; c++) {
                phi += q[static_cast<size_t>(chain[c])];
                x += l[chain[c]] * std::cos(phi);
                y += l[chain[c]] * std::sin(phi);
            }
            Eigen::Isometry3d t = Eigen::Translation3d(x, y, 0) * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ());
            worst_three = std::max(worst_three, pose_error(t, ee[static_cast<size_t>(arm)]));
        }
    }
    std::printf("paper dual_arm_13 worst pose error %.3g\npaper three_arm_15 worst pose error %.3g\n", worst_dual,
                worst_three);
    // float tables: ~1e-7 relative; the arms are < 7 m long
    bool ok = worst_dual < 1e-5 && worst_three < 1e-5;
    std::printf("paper %s\n", ok ? "ok" : "MISMATCH");
    return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv)
{
    if (argc >= 2 && std::string(argv[1]) == "--paper") return paper();
    if (argc >= 2) return describe(argv[1], argc - 2, argv + 2);
    std::printf("usage: model_check NAME [q...] | --paper\n");
    return 2;
}
