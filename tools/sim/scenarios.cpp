#include "scenarios.hpp"

#include <cmath>

namespace ks {

namespace {

constexpr double kDeg = M_PI / 180.0;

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
    s.task.frames.push_back(FrameMotion{});  // the base, fixed: it places the targets, nobody holds it
    s.task.holds = false;
    for (const auto &t : xyphi)
        s.task.grasps.push_back(grasp_at(s.task, 0, pose_from_rotvec({t[0], t[1], 0}, {0, 0, t[2]})));
    s.reach_periods_max = 0;
    s.reach_tol = 0.0f;
    s.static_periods = 400;
    return s;
}

}  // namespace

Scenario task_scenario(const std::string &path)
{
    TaskFile t = load_task_for_robot(path);
    Scenario s;
    s.name = t.name;
    s.path = path;
    s.robot = t.robot;
    s.params = t.sim_params;
    s.start = t.start;
    s.task = t.task;
    s.reach_periods_max = t.reach_periods_max;
    s.reach_tol = t.reach_tol;
    s.static_periods = 0;
    return s;
}

std::vector<Scenario> paper_scenarios()
{
    return {three_arm_reach(), task_scenario(task_path("carry")), task_scenario(task_path("pliers")),
            task_scenario(task_path("rudder"))};
}

std::vector<Scenario> all_scenarios()
{
    std::vector<Scenario> all = paper_scenarios();
    all.push_back(task_scenario(task_path("wrench")));
    return all;
}

const std::vector<Combination> &combinations()
{
    static const std::vector<Combination> all = {
        {"traditional", KS_METHOD_TRADITIONAL, false},
        {"subbase", KS_METHOD_SUBBASE, false},
        {"traditional+network", KS_METHOD_TRADITIONAL, true},
        {"subbase+network", KS_METHOD_SUBBASE, true},
        {"sync", KS_METHOD_SYNC, false},
    };
    return all;
}

}  // namespace ks
