#include "joint_period.hpp"

#include <cmath>

extern "C" {
#include "ks_cia402.h"
#include "ks_counts.h"
}

namespace ks::gw {

namespace {
bool prismatic(const ks_model *m, size_t j) { return m->joints[j].type == KS_JOINT_PRISMATIC; }
}  // namespace

JointPeriod::JointPeriod(const ks_model *m)
    : m_(m), seen_(m->n_joints, false), fresh_(m->n_joints, false), counts_(m->n_joints, 0), status_(m->n_joints, 0),
      pos_(m->n_joints, 0.0), cmd_(m->n_joints, NAN), pos_at_(m->n_joints, 0)
{
}

void JointPeriod::on_sync(int64_t now)
{
    open_ = true;
    sync_at_ = now;
    fresh_.assign(fresh_.size(), false);
}

void JointPeriod::on_tpdo(uint8_t node, const ks_pdo &p)
{
    const size_t j = node - 1u;
    if (j >= fresh_.size()) return;
    fresh_[j] = true;
    counts_[j] = p.position;
    status_[j] = p.word;
}

void JointPeriod::on_rpdo(uint8_t node, const ks_pdo &p)
{
    const size_t j = node - 1u;
    if (j >= cmd_.size()) return;
    cmd_[j] = ks_from_counts(p.position, prismatic(m_, j));
}

std::optional<kinsync::ks_joint_state_t> JointPeriod::close(int64_t t)
{
    if (!open_) return std::nullopt;
    open_ = false;
    const size_t n = pos_.size();
    kinsync::ks_joint_state_t js{};
    js.utime = t;
    js.n_joints = static_cast<int16_t>(n);
    js.position.resize(n);
    js.velocity.assign(n, 0.0);
    js.command = cmd_;
    js.statusword.resize(n);
    js.drive_state.resize(n);
    bool all = true;
    for (size_t j = 0; j < n; j++) {
        if (fresh_[j]) {
            const double q = ks_from_counts(counts_[j], prismatic(m_, j));
            if (seen_[j] && t > pos_at_[j]) js.velocity[j] = (q - pos_[j]) * 1e6 / static_cast<double>(t - pos_at_[j]);
            pos_[j] = q;
            pos_at_[j] = t;
            seen_[j] = true;
        }
        all = all && seen_[j];
        js.position[j] = pos_[j];
        js.statusword[j] = status_[j];
        js.drive_state[j] = fresh_[j] ? ks_402_name(ks_402_decode(status_[j])) : "no_feedback";
    }
    if (!all) return std::nullopt;
    return js;
}

}  // namespace ks::gw
