// kinsync-graspik: finds a task's grasp posture with the planner core's own IK and says how well
// conditioned it is, at the grasp and along the task's motion (how the wrench task was made).
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

#include "sim.hpp"

extern "C" {
#include "ks_math.h"
#include "ks_robots.h"
}

namespace {

constexpr double kTol = 2e-4;  // weighted error norm that ends an IK solve

struct Ik {
    const ks_model *m;
    ks_params p;
    const ks::TaskMotion *task;
    std::unique_ptr<ks_planner> pl = std::make_unique<ks_planner>();

    // Static targets of task time tau; joints follow their commands exactly. False: no convergence.
    bool solve(std::vector<float> &q, double tau)
    {
        ks_target tg[KS_MAX_EES];
        for (int i = 0; i < m->n_ees; i++) tg[i].now = tg[i].next = ks::to_pose(task->target(i, tau));
        if (ks_planner_init(pl.get(), m, &p, q.data()) != KS_OK) return false;
        std::vector<float> cmd(m->n_joints);
        for (int k = 0; k < 5000; k++) {
            if (ks_planner_step(pl.get(), q.data(), tg, cmd.data()) != KS_OK) return false;
            float worst = 0;
            for (int i = 0; i < m->n_ees; i++) worst = std::max(worst, pl->report.err_norm[i]);
            if (worst < kTol) return true;
            q = cmd;
        }
        return false;
    }

    // Smallest singular value of EE i's own-segment Jacobian, position rows in units of L.
    double sigma_min(const std::vector<float> &q, int i) const
    {
        ks_kin kin;
        ks_fk(m, q.data(), &kin);
        float jac[6][KS_MAX_JOINTS];
        ks_jacobian(m, &kin, i, jac);
        for (int s = 0; s < pl->seg.count; s++) {
            const ks_segment &sg = pl->seg.s[s];
            if (sg.n_ees != 1 || !(sg.ee_mask & (1u << i))) continue;
            Eigen::MatrixXd j(6, sg.n_joints);
            for (int r = 0; r < 6; r++)
                for (int c = 0; c < sg.n_joints; c++) j(r, c) = jac[r][sg.joints[c]] / (r < 3 ? p.char_length : 1.0f);
            return Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues().minCoeff();
        }
        return 0.0;
    }
};

std::string list(const std::vector<float> &q, const char *fmt)
{
    std::string s;
    char b[32];
    for (size_t j = 0; j < q.size(); j++) {
        std::snprintf(b, sizeof b, fmt, double(q[j]));
        s += (j ? ", " : "") + std::string(b);
    }
    return s;
}

int usage(int rc)
{
    std::fprintf(rc ? stderr : stdout,
                 "usage: kinsync-graspik --task FILE [--seed Q1,Q2,...]\n"
                 "Solves the task's EE targets at task time 0 from the seed (default: the file's start) with\n"
                 "the planner core (traditional DLS, mu 0.5, the file's lambda and L), rounds the posture to\n"
                 "0.01 rad, prints its residual error, the smallest singular value of each arm's own Jacobian\n"
                 "(mm/rad when L = 1 mm) at the grasp and along the motion (IK every 0.1 s of task time), and\n"
                 "the pre-grasp start (0.1 rad from the grasp, alternating sign) to write in the file.\n");
    return rc;
}

}  // namespace

int main(int argc, char **argv)
{
    std::string file, seed;
    for (int a = 1; a < argc; a++) {
        std::string o = argv[a];
        if ((o == "--task" || o == "--seed") && a + 1 < argc) (o == "--task" ? file : seed) = argv[++a];
        else return usage(o == "--help" ? 0 : 2);
    }
    if (file.empty()) return usage(2);
    ks::TaskFile t;
    try {
        t = ks::load_task_for_robot(file);
    } catch (const ks::TaskFileError &e) {
        std::fprintf(stderr, "kinsync-graspik: %s\n", e.what());
        return 2;
    }
    Ik ik{ks_robot_find(t.robot.c_str()), t.sim_params, &t.task};
    ik.p.method = KS_METHOD_TRADITIONAL;
    ik.p.network = false;
    ik.p.mu = 0.5f;
    std::vector<float> q = t.start;
    if (!seed.empty()) {
        q.clear();
        std::stringstream ss(seed);
        for (std::string v; std::getline(ss, v, ',');) q.push_back(std::strtof(v.c_str(), nullptr));
        if (q.size() != t.start.size()) return usage(2);
    }
    if (!ik.solve(q, 0.0)) {
        std::fprintf(stderr, "kinsync-graspik: no IK solution from this seed (try another --seed)\n");
        return 1;
    }
    std::vector<float> g = q;
    for (float &v : g) v = std::round(v * 100.0f) / 100.0f;
    std::printf("grasp posture:   %s\nrounded (0.01):  %s\n", list(q, "%.4f").c_str(), list(g, "%.2f").c_str());
    ks_kin kin;
    ks_fk(ik.m, g.data(), &kin);
    for (int i = 0; i < ik.m->n_ees; i++) {
        ks_pose s;
        ks_rot_log(kin.ee[i].r, s.rv);
        for (int k = 0; k < 3; k++) s.p[k] = kin.ee[i].p[k];
        Eigen::Isometry3d e = t.task.target(i, 0.0).inverse() * ks::to_frame(s);
        std::printf("EE%d at the rounded posture: %.3f mm, %.4f rad from the grasp; sigma_min %.3f\n", i + 1,
                    e.translation().norm() * 1e3, Eigen::AngleAxisd(e.linear()).angle(), ik.sigma_min(g, i));
    }
    std::vector<double> worst(ik.m->n_ees, 1e9);
    std::vector<float> qt = q;
    for (double tau = 0.0; tau <= t.task.duration + 1e-9; tau += 0.1) {
        if (!ik.solve(qt, tau)) {
            std::printf("along the motion: no IK solution at task time %.1f s\n", tau);
            return 1;
        }
        for (int i = 0; i < ik.m->n_ees; i++) worst[i] = std::min(worst[i], ik.sigma_min(qt, i));
    }
    for (int i = 0; i < ik.m->n_ees; i++) std::printf("EE%d sigma_min along the motion: %.3f\n", i + 1, worst[i]);
    std::vector<float> start = g;
    for (size_t j = 0; j < start.size(); j++) start[j] += (j % 2) ? -0.1f : 0.1f;
    std::printf("start (pre-grasp): [%s]\n", list(start, "%.2f").c_str());
    return 0;
}
