// make bench: median time of one planner period per robot and combination, and, in the same run,
// the traditional DLS step built on Orocos KDL (TreeFkSolverPos + TreeJntToJacSolver + Eigen LDLT,
// double) as the baseline. Repetitions of ours and KDL's are interleaved so machine noise hits both.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include "period_timing.hpp"
#include "urdf_kdl.hpp"

extern "C" {
#include "ks_robots.h"
}

namespace {

using namespace ks_bench;

// The traditional step on KDL: FK and Jacobian of every EE, errors as KDL twists, weighted rows
// stacked, dtheta = J^T (J J^T + lambda I)^-1 vbar with Eigen's LDLT, integrated (no limits, no network).
struct KdlPlanner {
    const ks_kdl::RobotTree &rt;
    const ks_params &p;
    KDL::TreeFkSolverPos_recursive fk;
    KDL::TreeJntToJacSolver jac;
    std::vector<int> rows;
    Eigen::MatrixXd J;
    Eigen::VectorXd v;
    KDL::Jacobian kj;

    KdlPlanner(const ks_kdl::RobotTree &r, const ks_params &params)
        : rt(r), p(params), fk(r.tree), jac(r.tree), kj(r.m->n_joints)
    {
        rows = r.m->task_dim == 3 ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
        J.resize(static_cast<int>(rows.size()) * r.m->n_ees, r.m->n_joints);
        v.resize(J.rows());
    }

    static KDL::Frame frame(const ks_pose &x)
    {
        KDL::Vector rv(x.rv[0], x.rv[1], x.rv[2]);
        return KDL::Frame(KDL::Rotation::Rot(rv, rv.Norm()), KDL::Vector(x.p[0], x.p[1], x.p[2]));
    }

    void step(KDL::JntArray &q, const std::vector<ks_target> &tg)
    {
        const int b = static_cast<int>(rows.size());
        for (int i = 0; i < rt.m->n_ees; i++) {
            KDL::Frame s;
            fk.JntToCart(q, s, rt.ee_seg[i]);
            jac.JntToJac(q, kj, rt.ee_seg[i]);
            KDL::Frame t = frame(tg[i].now), tn = frame(tg[i].next);
            KDL::Twist e = KDL::diff(s, t), dt = KDL::diff(t, tn);
            for (int r = 0; r < b; r++) {
                int row = rows[r];
                double w = row < 3 ? 1.0 / p.char_length : 1.0;
                v(i * b + r) = w * (p.mu * e[row] + dt[row]);
                for (int j = 0; j < rt.m->n_joints; j++) J(i * b + r, j) = w * kj(row, rt.q_nr[j]);
            }
        }
        Eigen::MatrixXd A = J * J.transpose();
        A.diagonal().array() += p.lambda;
        Eigen::VectorXd dth = J.transpose() * A.ldlt().solve(v);
        for (int j = 0; j < rt.m->n_joints; j++) q(rt.q_nr[j]) += dth(j);
    }
};

double time_kdl(KdlPlanner &kp, const std::vector<float> &start, const std::vector<std::vector<ks_target>> &tg)
{
    KDL::JntArray q(kp.rt.m->n_joints);
    for (int j = 0; j < kp.rt.m->n_joints; j++) q(kp.rt.q_nr[j]) = start[j];
    return time_steps(kp, q, tg);
}

int bench()
{
    std::printf("kinsync bench: one planner period (FK, Jacobians, network, DLS step, limits), median of %d "
                "repetitions x %d periods\n\n",
                kReps, kPeriods);
    std::printf("%-13s %-20s %12s %12s %8s\n", "robot", "combination", "ours ns", "KDL ns", "ours/KDL");
    auto pl = std::make_unique<ks_planner>();
    for (const char *scenario : {"three_arm_reach", "carry"}) {
        ks::Scenario sc = paper_scenario(scenario);
        const ks_model *m = ks_robot_find(sc.robot.c_str());
        ks_kdl::RobotTree rt;
        std::string why;
        if (!m || !ks_kdl::load_robot_tree(sc.robot.c_str(), rt, why)) {
            std::fprintf(stderr, "bench: %s: %s\n", sc.robot.c_str(), why.c_str());
            return 1;
        }
        auto tg = targets_of(sc, m->n_ees);
        for (const auto &c : ks::combinations()) {
            ks_params p = sc.params;
            p.method = c.method;
            p.network = c.network;
            const std::vector<int> groups = sc.task.ee_groups();  // the sync method's held objects
            for (size_t i = 0; i < groups.size() && i < KS_MAX_EES; i++) p.sync.group[i] = static_cast<uint8_t>(groups[i]);
            bool baseline = c.method == KS_METHOD_TRADITIONAL && !c.network;
            KdlPlanner kp(rt, p);
            std::vector<double> ours, kdl;
            for (int r = 0; r < kReps; r++) {
                ours.push_back(time_ours(m, p, sc.start, tg, pl.get()));
                if (baseline) kdl.push_back(time_kdl(kp, sc.start, tg));
            }
            if (baseline)
                std::printf("%-13s %-20s %12.0f %12.0f %8.2f\n", sc.robot.c_str(), c.name.c_str(), median(ours),
                            median(kdl), median(ours) / median(kdl));
            else
                std::printf("%-13s %-20s %12.0f %12s %8s\n", sc.robot.c_str(), c.name.c_str(), median(ours), "", "");
        }
    }
    std::printf("\nKDL: the traditional step (network off) on TreeFkSolverPos_recursive + TreeJntToJacSolver per EE "
                "and an Eigen LDLT solve of (J J^T + lambda I), double, no limits.\n"
                "%s", kOursNote);
    return 0;
}

}  // namespace

int main() { return ks_bench::run_bench("bench", bench); }
