#include "period_timing.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace ks_bench {

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

double ns_per_period(Clock::time_point t0)
{
    return std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / kPeriods;
}

ks::Scenario paper_scenario(const char *name)
{
    for (const auto &s : ks::paper_scenarios())
        if (s.name == name) return s;
    throw std::runtime_error(std::string("no paper scenario ") + name);
}

std::vector<std::vector<ks_target>> targets_of(const ks::Scenario &sc, int n_ees)
{
    std::vector<std::vector<ks_target>> all(kPeriods, std::vector<ks_target>(n_ees));
    double dt = sc.params.dt;
    for (int k = 0; k < kPeriods; k++)
        for (int i = 0; i < n_ees; i++) {
            for (int which = 0; which < 2; which++) {
                Eigen::Isometry3d f = sc.task.target(i, (k + which) * dt);
                Eigen::Vector3d rv = ks::rotvec_of(f.linear());
                ks_pose &p = which ? all[k][i].next : all[k][i].now;
                for (int c = 0; c < 3; c++) {
                    p.p[c] = static_cast<float>(f.translation()[c]);
                    p.rv[c] = static_cast<float>(rv[c]);
                }
            }
        }
    return all;
}

double time_ours(const ks_model *m, const ks_params &p, const std::vector<float> &start,
                 const std::vector<std::vector<ks_target>> &tg, ks_planner *pl)
{
    std::vector<float> q = start, cmd(m->n_joints);
    ks_planner_init(pl, m, &p, q.data());
    auto t0 = Clock::now();
    for (int k = 0; k < kPeriods; k++) {
        ks_planner_step(pl, q.data(), tg[k].data(), cmd.data());
        q.swap(cmd);
    }
    return ns_per_period(t0);
}

int run_bench(const char *who, int (*body)())
{
    try {
        return body();
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s: %s\n", who, e.what());
        return 1;
    }
}

}  // namespace ks_bench
