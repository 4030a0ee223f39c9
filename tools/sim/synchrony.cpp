#include "synchrony.hpp"

#include <algorithm>
#include <cmath>

namespace ks {

SynchronyMeter::SynchronyMeter(std::vector<int> groups, double dt)
    : groups_(std::move(groups)), dt_(dt), last_bad_(groups_.size(), -1)
{
}

void SynchronyMeter::period(bool in_task, const std::vector<float> &q, const std::vector<float> &err_norm,
                            const std::vector<Eigen::Isometry3d> &ee, const std::vector<Eigen::Isometry3d> &target)
{
    if (q_.size() >= 1)
        for (size_t j = 0; j < q.size(); j++) peak_speed_ = std::max(peak_speed_, std::fabs(double(q[j]) - q_.back()[j]) / dt_);
    if (q_.size() >= 2)
        for (size_t j = 0; j < q.size(); j++)
            peak_accel_ = std::max(peak_accel_, std::fabs(double(q[j]) - 2.0 * q_.back()[j] + q_.front()[j]) / (dt_ * dt_));
    q_.push_back(q);
    if (q_.size() > 2) q_.erase(q_.begin());
    if (!in_task) {
        for (size_t i = 0; i < err_norm.size(); i++)
            if (err_norm[i] >= 1e-3f) last_bad_[i] = reach_periods_;
        reach_periods_++;
        return;
    }
    // internal error: EE j seen from EE i against the same of their targets, for every member j of i's object
    double worst_mm = -1, worst_mrad = 0;
    for (size_t i = 0; i < groups_.size(); i++)
        for (size_t j = i + 1; j < groups_.size(); j++) {
            if (groups_[i] == 0 || groups_[i] != groups_[j]) continue;
            const Eigen::Isometry3d rel = ee[i].inverse() * ee[j], want = target[i].inverse() * target[j];
            const double mm = (rel.translation() - want.translation()).norm() * 1e3;
            const double mrad = Eigen::AngleAxisd(rel.linear() * want.linear().transpose()).angle() * 1e3;
            worst_mm = std::max(worst_mm, mm);
            worst_mrad = std::max(worst_mrad, mrad);
        }
    if (worst_mm < 0) return;
    internal_n_++;
    max_mm_ = std::max(max_mm_, worst_mm);
    max_mrad_ = std::max(max_mrad_, worst_mrad);
    sum_mm2_ += worst_mm * worst_mm;
    sum_mrad2_ += worst_mrad * worst_mrad;
}

SynchronyMetrics SynchronyMeter::result() const
{
    SynchronyMetrics r;
    for (int bad : last_bad_)  // an EE still at 1e-3 or more in the reach's last period has not arrived
        r.arrival.push_back(bad == reach_periods_ - 1 ? std::nullopt : std::optional<int>(bad + 1));
    if (!r.arrival.empty() && std::all_of(r.arrival.begin(), r.arrival.end(), [](auto a) { return a.has_value(); })) {
        const auto [lo, hi] = std::minmax_element(r.arrival.begin(), r.arrival.end());
        r.arrival_spread = **hi - **lo;
    }
    r.peak_joint_speed = peak_speed_;
    r.peak_joint_accel = peak_accel_;
    if (internal_n_ > 0)
        r.internal = InternalError{max_mm_, std::sqrt(sum_mm2_ / double(internal_n_)), max_mrad_,
                                   std::sqrt(sum_mrad2_ / double(internal_n_))};
    return r;
}

}  // namespace ks
