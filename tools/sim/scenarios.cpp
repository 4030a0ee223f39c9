#include "scenarios.hpp"

#include <cmath>

namespace ks {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kMm = 1e-3;

ks_params dual_arm_params()
{
    ks_params p;
    ks_params_default(&p);
    p.mu = 0.005f;             // Table 5
    p.lambda = 0.01f;
    p.dt = 0.05f;
    p.char_length = 1e-3f;     // the experiment works in mm and rad
    for (float &g : p.subbase_gain) g = 5.0f;  // eta_{1,1}
    return p;                  // network: Table 6 (the defaults)
}

// Table 2 start, Table 3 gains, the three static targets of Section 4.
Scenario three_arm_reach()
{
    Scenario s;
    s.name = "three_arm_reach";
    s.robot = "three_arm_15";
    ks_params_default(&s.params);  // Table 3: mu 0.08, eta_{1,1} 1/6, lambda 0.01, dt 0.05
    const double deg[15] = {-5, 5, 5, 30, 20, 20, 20, -70, 20, 20, 20, 10, 10, 20, 20};
    for (double d : deg) s.start.push_back(static_cast<float>(d * kDeg));
    const double xyphi[3][3] = {{2.49, 2.79, 1.536}, {5.0, -0.70, 1.536}, {4.49, 1.50, 1.536}};
    s.task.frames.push_back(FrameMotion{});  // the object, fixed at the base origin
    for (const auto &t : xyphi)
        s.task.grasps.push_back(grasp_at(s.task, 0, pose_from_rotvec({t[0], t[1], 0}, {0, 0, t[2]})));
    s.reach_periods_max = 0;
    s.reach_tol = 0.0f;
    s.static_periods = 400;
    return s;
}

// Start of a dual-arm task: a pre-grasp posture, 0.1 rad from a grasp posture on every joint.
// The paper gives none; the grasp postures are double-precision IK solutions for the task's t_init
// (rounded to 0.01 rad), picked where each arm's own 6x6 Jacobian is well conditioned (smallest
// singular value >= 0.2 in mm/rad units), since the sub-base method moves each arm with its own joints.
std::vector<float> pre_grasp(const std::vector<float> &grasp)
{
    std::vector<float> q = grasp;
    for (size_t j = 0; j < q.size(); j++) q[j] += (j % 2) ? -0.1f : 0.1f;
    return q;
}

// Grasp orientation of every dual-arm task (paper: f psi = (1.2092, -1.2092, -1.2092)).
const Eigen::Vector3d kGraspRv(1.2092, -1.2092, -1.2092);

Scenario dual_arm_task(const std::string &name, double period, const Eigen::Vector3d &centre_mm,
                       const Eigen::Vector3d &t1_mm, const Eigen::Vector3d &t2_mm, const std::vector<float> &grasp)
{
    Scenario s;
    s.name = name;
    s.robot = "dual_arm_13";
    s.params = dual_arm_params();
    s.start = pre_grasp(grasp);
    s.task.duration = 2.0 * period;
    FrameMotion f;
    f.start.translation() = centre_mm * kMm;
    f.period = period;
    f.rot_rate = 0.0005 / 0.05;  // 0.0005 rad per period
    f.axis = -Eigen::Vector3d::UnitZ();
    s.task.frames.push_back(f);
    s.task.grasps.push_back(grasp_at(s.task, 0, pose_from_rotvec(t1_mm * kMm, kGraspRv)));
    s.task.grasps.push_back(grasp_at(s.task, 0, pose_from_rotvec(t2_mm * kMm, kGraspRv)));
    s.reach_periods_max = 20000;
    s.reach_tol = 1e-3f;  // the paper's criterion: 1 um and 1 mrad at L = 1 mm
    s.static_periods = 0;
    return s;
}

Scenario carry()
{
    Scenario s = dual_arm_task("carry", 5.0, {-1.5, -342.7, -0.85}, {115.841, -342.7, -0.85}, {-118.841, -342.7, -0.85},
                               {-2.0f, 1.97f, 0.0f, -1.76f, -0.01f, 0.22f, 0.01f, -0.33f, 0.01f, 0.47f, 0.0f, 2.58f, -3.14f});
    s.task.frames[0].lin_vel = Eigen::Vector3d(0.15 * kMm / 0.05, 0, 0);  // 0.15 mm per period along x
    return s;
}

Scenario pliers()
{
    Scenario s = dual_arm_task("pliers", 3.0, {-50.0, -347.55, 0.85}, {86.841, -212.7, 0.85}, {-186.841, -212.7, 0.85},
                               {-2.64f, -2.92f, 0.0f, -2.31f, 0.01f, 0.01f, -0.01f, -1.13f, -0.03f, 1.48f, 0.0f, 1.72f, 3.12f});
    FrameMotion second = s.task.frames[0];  // the other handle turns the other way about the pivot
    second.axis = Eigen::Vector3d::UnitZ();
    s.task.frames.push_back(second);
    s.task.grasps[1].frame = 1;
    return s;
}

Scenario rudder()
{
    return dual_arm_task("rudder", 2.5, {0.0, -342.7, -0.85}, {136.84, -342.7, -0.85}, {-136.84, -342.7, 0.85},
                         {-1.68f, 0.94f, -0.89f, -0.69f, 1.68f, -0.62f, -1.02f, 0.22f, -0.01f, 0.18f, 0.0f, 2.64f, 3.14f});
}

}  // namespace

std::vector<Scenario> paper_scenarios() { return {three_arm_reach(), carry(), pliers(), rudder()}; }

const std::vector<Combination> &combinations()
{
    static const std::vector<Combination> all = {
        {"traditional", KS_METHOD_TRADITIONAL, false},
        {"subbase", KS_METHOD_SUBBASE, false},
        {"traditional+network", KS_METHOD_TRADITIONAL, true},
        {"subbase+network", KS_METHOD_SUBBASE, true},
    };
    return all;
}

}  // namespace ks
