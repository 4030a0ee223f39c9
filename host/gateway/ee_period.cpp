#include "ee_period.hpp"

#include <cmath>

extern "C" {
#include "ks_kin.h"
#include "ks_targets.h"
}

namespace ks::gw {

namespace {

Eigen::Isometry3d iso_of(const ks_frame &f)
{
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = Eigen::Map<const Eigen::Matrix<float, 3, 3, Eigen::RowMajor>>(f.r).cast<double>();
    x.translation() = Eigen::Map<const Eigen::Vector3f>(f.p).cast<double>();
    return x;
}

void put3(std::vector<std::vector<double>> &rows, size_t i, const Eigen::Vector3d &v)
{
    rows[i] = {v.x(), v.y(), v.z()};
}

ks_frame frame_of(const Eigen::Isometry3d &x)
{
    ks_frame f;
    Eigen::Map<Eigen::Matrix<float, 3, 3, Eigen::RowMajor>>(f.r) = x.linear().cast<float>();
    Eigen::Map<Eigen::Vector3f>(f.p) = x.translation().cast<float>();
    return f;
}

ks_stamped_pose stamped_of(const StampedPose &s)
{
    ks_stamped_pose p;
    const Eigen::Vector3d rv = rotvec_of(s.pose.linear());
    for (int i = 0; i < 3; i++) {
        p.pose.p[i] = static_cast<float>(s.pose.translation()[i]);
        p.pose.rv[i] = static_cast<float>(rv[i]);
    }
    p.stamp_us = static_cast<uint32_t>(s.stamp_us);  // the firmware's 32-bit clock: differences wrap alike
    return p;
}

// The track's two poses give a velocity (distinct stamps).
bool moving_track(const FrameTrack &tr) { return tr.n == 2 && tr.newest.stamp_us > tr.before.stamp_us; }

// The EE's target at host time t by the firmware's own rule (ks_targets_at: its frame's two newest
// poses extrapolated at constant velocity, times the grasp), so its error is the planner's.
Eigen::Isometry3d target_at(const FrameTrack &tr, const Grasp &g, int64_t t)
{
    ks_task task{};
    task.n_ees = 1;
    task.grasp[0] = frame_of(g.offset);
    ks_frame_track track{};
    track.p[0] = stamped_of(tr.before);
    track.p[1] = stamped_of(tr.newest);
    track.count = moving_track(tr) ? 2 : 1;
    ks_age_restart(&track.age, track.p[1].stamp_us, 0);
    const ks_targets_limits no_limits{INT32_MAX, INFINITY, INFINITY};  // the firmware judges staleness and jumps
    ks_target out;
    uint8_t bad;
    ks_targets_at(&task, &track, &no_limits, static_cast<uint32_t>(t), 0, &out, &bad);
    return pose_from_rotvec(Eigen::Map<const Eigen::Vector3f>(out.now.p).cast<double>(),
                            Eigen::Map<const Eigen::Vector3f>(out.now.rv).cast<double>());
}

}  // namespace

Eigen::Matrix<double, 6, 1> twist_between(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, double dt_s)
{
    Eigen::Matrix<double, 6, 1> v;
    v.head<3>() = (b.translation() - a.translation()) / dt_s;
    v.tail<3>() = rotvec_of(b.linear() * a.linear().transpose()) / dt_s;
    return v;
}

EePeriod::EePeriod(const ks_model *m, std::vector<Grasp> grasps) : m_(m), grasps_(std::move(grasps)) {}

kinsync::ks_ee_state_t EePeriod::update(const std::vector<double> &q, int64_t t, const std::vector<FrameTrack> &frames)
{
    const size_t n = m_->n_ees;
    float theta[KS_MAX_JOINTS] = {};
    for (size_t j = 0; j < q.size() && j < KS_MAX_JOINTS; j++) theta[j] = static_cast<float>(q[j]);
    ks_kin k;
    ks_fk(m_, theta, &k);

    kinsync::ks_ee_state_t s{};
    s.utime = t;
    s.n_ees = static_cast<int16_t>(n);
    const std::vector<double> nan3(3, NAN), nan6(6, NAN);
    s.position.resize(n);
    s.rotvec.resize(n);
    s.target_position.assign(n, nan3);
    s.target_rotvec.assign(n, nan3);
    s.pos_error.assign(n, NAN);
    s.rot_error.assign(n, NAN);
    s.velocity.assign(n, std::vector<double>(6, 0.0));
    s.target_velocity.assign(n, nan6);

    std::vector<Eigen::Isometry3d> ee(n);
    const bool dt_ok = have_prev_ && t > prev_t_;
    for (size_t i = 0; i < n; i++) {
        ee[i] = iso_of(k.ee[i]);
        put3(s.position, i, ee[i].translation());
        put3(s.rotvec, i, rotvec_of(ee[i].linear()));
        if (dt_ok) {
            const auto v = twist_between(prev_[i], ee[i], static_cast<double>(t - prev_t_) * 1e-6);
            s.velocity[i].assign(v.data(), v.data() + 6);
        }
        if (i >= grasps_.size()) continue;
        const Grasp &g = grasps_[i];
        if (g.frame < 0 || static_cast<size_t>(g.frame) >= frames.size()) continue;
        const FrameTrack &tr = frames[static_cast<size_t>(g.frame)];
        if (tr.n == 0) continue;
        const Eigen::Isometry3d target = target_at(tr, g, t);
        put3(s.target_position, i, target.translation());
        put3(s.target_rotvec, i, rotvec_of(target.linear()));
        s.pos_error[i] = (target.translation() - ee[i].translation()).norm();
        s.rot_error[i] = Eigen::AngleAxisd(target.linear().transpose() * ee[i].linear()).angle();
        s.target_velocity[i].assign(6, 0.0);
        if (moving_track(tr)) {
            const auto v = twist_between(tr.before.pose * g.offset, tr.newest.pose * g.offset,
                                         static_cast<double>(tr.newest.stamp_us - tr.before.stamp_us) * 1e-6);
            s.target_velocity[i].assign(v.data(), v.data() + 6);
        }
    }
    have_prev_ = true;
    prev_t_ = t;
    prev_ = ee;
    return s;
}

}  // namespace ks::gw
