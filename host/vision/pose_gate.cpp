#include "pose_gate.hpp"

#include <Eigen/Geometry>

namespace ks::vision {

PoseGate::PoseGate(const TaskVision &vision, size_t n_frames) : vision_(vision), tracks_(n_frames) {}

bool PoseGate::within(int frame, const Eigen::Isometry3d &from, int64_t from_us, const Eigen::Isometry3d &to, int64_t to_us) const
{
    const double dt = double(to_us - from_us) * 1e-6;
    const double dp = (to.translation() - from.translation()).norm();
    const double dr = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
    return dp <= vision_.max_speed[size_t(frame)] * dt + kNoisePos && dr <= vision_.max_rot_speed[size_t(frame)] * dt + kNoiseRot;
}

bool PoseGate::check(Detection &d, int64_t stamp_us)
{
    Track &t = tracks_[size_t(d.frame)];
    if (!t.have || within(d.frame, t.pose, t.stamp_us, d.pose, stamp_us)) {
        t.have = true;
        t.pose = d.pose;
        t.stamp_us = stamp_us;
        t.run = 0;
        return true;
    }
    t.run = t.run > 0 && within(d.frame, t.cand, t.cand_stamp_us, d.pose, stamp_us) ? t.run + 1 : 1;
    t.cand = d.pose;
    t.cand_stamp_us = stamp_us;
    if (t.run >= kReacquire) {  // a consistent new track: take it
        t.pose = d.pose;
        t.stamp_us = stamp_us;
        t.run = 0;
        return true;
    }
    d.quality = 0.0f;
    return false;
}

}  // namespace ks::vision
