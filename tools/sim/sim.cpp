#include "sim.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

extern "C" {
#include "ks_robots.h"
}

namespace ks {

ks_pose to_pose(const Eigen::Isometry3d &f)
{
    ks_pose p;
    Eigen::Vector3d rv = rotvec_of(f.linear());
    for (int k = 0; k < 3; k++) {
        p.p[k] = static_cast<float>(f.translation()[k]);
        p.rv[k] = static_cast<float>(rv[k]);
    }
    return p;
}

Eigen::Isometry3d to_frame(const ks_pose &p)
{
    return pose_from_rotvec(Eigen::Vector3d(p.p[0], p.p[1], p.p[2]), Eigen::Vector3d(p.rv[0], p.rv[1], p.rv[2]));
}

namespace {

std::string num(double v, int digits)
{
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

void csv_header(std::FILE *f, const ks_model &m)
{
    std::fprintf(f, "k,t,phase,status,vel_scale,clamped");
    for (int i = 1; i <= m.n_ees; i++)
        std::fprintf(f,
                     ",e%d,ep%d,er%d,w%d,g%d,y%d,sx%d,sy%d,sz%d,srx%d,sry%d,srz%d,vx%d,vy%d,vz%d,wx%d,wy%d,wz%d"
                     ",tx%d,ty%d,tz%d,trx%d,try%d,trz%d",
                     i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i, i);
    for (int j = 1; j <= m.n_joints; j++) std::fprintf(f, ",q%d", j);
    std::fprintf(f, "\n");
}

}  // namespace

int task_periods(const Scenario &sc)
{
    if (sc.task.duration <= 0.0) return sc.static_periods;
    // In double: duration / dt may exceed any int (2e8 s at 0.05 s overflowed one, and nothing was simulated).
    const double dt = sc.params.dt, periods = std::round(sc.task.duration / dt) + 1;
    if (!(periods <= kMaxTaskPeriods))
        throw TaskFileError(sc.path + ": duration: expected at most " + std::to_string(kMaxTaskPeriods) + " periods of sim.dt " +
                            num(dt, 7) + " s, got " + num(sc.task.duration, 10) + " s, " + num(periods, 10) + " periods");
    return static_cast<int>(periods);
}

RunMetrics run(const Scenario &sc, const Combination &c, JointModel jm, std::FILE *csv)
{
    const ks_model *m = ks_robot_find(sc.robot.c_str());
    if (!m) throw std::runtime_error("unknown robot '" + sc.robot + "' (not generated from firmware/robots/)");
    if (sc.start.size() != m->n_joints)
        throw std::runtime_error("scenario " + sc.name + ": start has " + std::to_string(sc.start.size()) +
                                 " joints, robot " + sc.robot + " has " + std::to_string(m->n_joints));
    ks_params p = sc.params;
    p.method = c.method;
    p.network = c.network;
    const std::vector<int> groups = sc.task.ee_groups();
    for (size_t i = 0; i < groups.size() && i < KS_MAX_EES; i++) p.sync.group[i] = static_cast<uint8_t>(groups[i]);
    auto pl = std::make_unique<ks_planner>();
    std::vector<float> q = sc.start;
    ks_status st = ks_planner_init(pl.get(), m, &p, q.data());
    if (st != KS_OK) throw std::runtime_error("scenario " + sc.name + ": " + ks_status_str(st));
    pl->full_report = true; // the run's measured poses, velocities and velocity errors go in the report

    const int ne = m->n_ees;
    const double dt = p.dt;
    const bool is_static = sc.task.duration <= 0.0;
    const int n_task = task_periods(sc);
    RunMetrics r;
    r.periods_to_tol.assign(ne, std::nullopt);
    r.max_pos_err.assign(ne, 0.0);
    r.max_rot_err.assign(ne, 0.0);
    std::vector<int> last_bad(ne, -1);
    int task_k0 = is_static ? 0 : -1;
    if (csv) csv_header(csv, *m);
    jm.reset(*m, q);
    SynchronyMeter meter(sc.task.ee_groups(), dt);
    std::vector<float> err_norm(ne);
    std::vector<Eigen::Isometry3d> ee_pose(ne), target_pose(ne);

    std::vector<float> cmd(m->n_joints);
    ks_target tg[KS_MAX_EES];
    for (int k = 0; task_k0 < 0 || k < task_k0 + n_task; k++) {
        bool in_task = task_k0 >= 0;
        double tau = in_task ? (k - task_k0) * dt : 0.0;
        double tau_next = (in_task && !is_static) ? tau + dt : 0.0;
        for (int i = 0; i < ne; i++) {
            tg[i].now = to_pose(sc.task.target(i, tau));
            tg[i].next = to_pose(sc.task.target(i, tau_next));
        }
        st = ks_planner_step(pl.get(), q.data(), tg, cmd.data());
        const ks_report &rep = pl->report;
        if (st != KS_OK) r.rejected++;
        r.min_vel_scale = std::min(r.min_vel_scale, rep.vel_scale);
        if (rep.clamped) r.clamped_periods++;

        bool all_within = true;
        float wmin = rep.vel_err[0], wmax = rep.vel_err[0];
        if (csv) std::fprintf(csv, "%d,%.4f,%d,%d,%.6g,%d", k, k * dt, in_task ? 1 : 0, st, rep.vel_scale, rep.clamped);
        for (int i = 0; i < ne; i++) {
            Eigen::Isometry3d s = to_frame(rep.ee[i]);
            Eigen::Isometry3d t = to_frame(tg[i].now);
            double ep = (t.translation() - s.translation()).norm();
            double er = Eigen::AngleAxisd(t.linear() * s.linear().transpose()).angle();
            if (rep.err_norm[i] >= 1e-3f) last_bad[i] = k;
            err_norm[i] = rep.err_norm[i];
            ee_pose[i] = s;
            target_pose[i] = t;
            if (rep.err_norm[i] >= sc.reach_tol) all_within = false;
            if (in_task) {
                r.max_pos_err[i] = std::max(r.max_pos_err[i], ep);
                r.max_rot_err[i] = std::max(r.max_rot_err[i], er);
            }
            wmin = std::min(wmin, rep.vel_err[i]);
            wmax = std::max(wmax, rep.vel_err[i]);
            if (!csv) continue;
            std::fprintf(csv, ",%.7g,%.7g,%.7g,%.7g,%.7g,%d", rep.err_norm[i], ep, er, rep.vel_err[i], rep.gain[i],
                         rep.winner[i] ? 1 : 0);
            for (float v : rep.ee[i].p) std::fprintf(csv, ",%.7g", v);
            for (float v : rep.ee[i].rv) std::fprintf(csv, ",%.7g", v);
            for (float v : rep.ee_vel[i]) std::fprintf(csv, ",%.7g", v);
            for (float v : tg[i].now.p) std::fprintf(csv, ",%.7g", v);
            for (float v : tg[i].now.rv) std::fprintf(csv, ",%.7g", v);
        }
        if (csv) {
            for (float v : q) std::fprintf(csv, ",%.7g", v);
            std::fprintf(csv, "\n");
        }
        if (in_task) r.max_velocity_error_gap = std::max(r.max_velocity_error_gap, double(wmax - wmin));
        meter.period(in_task && !is_static, q, err_norm, ee_pose, target_pose);
        jm.advance(*m, dt, cmd.data(), q);
        r.periods = k + 1;
        if (!in_task && (all_within || k + 1 >= sc.reach_periods_max)) {
            r.reach_converged = all_within;
            r.reach_periods = k + 1;
            task_k0 = k + 1;
        }
    }
    if (is_static) r.reach_converged = true;
    r.synchrony = meter.result();
    for (int i = 0; i < ne; i++)
        if (last_bad[i] + 1 < r.periods) r.periods_to_tol[i] = last_bad[i] + 1;
    return r;
}

}  // namespace ks
