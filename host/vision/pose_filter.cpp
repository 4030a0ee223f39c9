#include "pose_filter.hpp"

#include "task_motion.hpp"

namespace ks::vision {

namespace {

Eigen::Matrix3d exp_of(const Eigen::Vector3d &rv) { return ks::pose_from_rotvec(Eigen::Vector3d::Zero(), rv).linear(); }

}  // namespace

PoseFilter::PoseFilter(size_t n_frames, int64_t restart_us) : states_(n_frames), restart_us_(restart_us) {}

void PoseFilter::update(Detection &d, int64_t stamp_us)
{
    if (d.quality <= 0.0f || d.frame < 0 || size_t(d.frame) >= states_.size()) return;
    State &s = states_[size_t(d.frame)];
    const Eigen::Vector3d zp = d.pose.translation();
    const Eigen::Matrix3d zr = d.pose.linear();
    const double dt = double(stamp_us - s.stamp_us) * 1e-6;
    if (!s.have || dt <= 0 || stamp_us - s.stamp_us > restart_us_) {
        s = {true, stamp_us, zp, Eigen::Vector3d::Zero(), zr, Eigen::Vector3d::Zero()};
        return;
    }
    // predict to this capture, then correct by the measurement's residual
    const Eigen::Vector3d pp = s.p + s.v * dt;
    const Eigen::Matrix3d rp = exp_of(s.w * dt) * s.r;
    const Eigen::Vector3d ep = zp - pp, er = ks::rotvec_of(zr * rp.transpose());
    s.p = pp + kAlpha * ep;
    s.v += kBeta / dt * ep;
    s.r = exp_of(kAlpha * er) * rp;
    s.w += kBeta / dt * er;
    s.stamp_us = stamp_us;
    d.pose.translation() = s.p;
    d.pose.linear() = s.r;
}

}  // namespace ks::vision
