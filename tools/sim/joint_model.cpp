#include "joint_model.hpp"

#include <algorithm>
#include <cmath>

extern "C" {
#include "ks_segments.h"
}

namespace ks {

std::string JointModel::name() const
{
    const char *base = kind == Ideal ? "ideal" : kind == Lag ? "lag" : "csp";
    return std::string(base) + (slow_arm ? "-slow-arm" : "");
}

bool parse_joint_model(const std::string &name, JointModel &jm)
{
    const std::string suffix = "-slow-arm";
    std::string base = name;
    jm.slow_arm = base.size() > suffix.size() && base.compare(base.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (jm.slow_arm) base.resize(base.size() - suffix.size());
    if (base == "ideal") jm.kind = JointModel::Ideal;
    else if (base == "lag") jm.kind = JointModel::Lag;
    else if (base == "csp") jm.kind = JointModel::Csp;
    else return false;
    return !(jm.slow_arm && jm.kind == JointModel::Ideal);  // an ideal arm is not slower
}

void JointModel::reset(const ks_model &m, const std::vector<float> &q)
{
    pending_ = q;
    uint8_t down[KS_MAX_JOINTS];
    ks_downstream_ees(&m, down);
    const uint8_t last_ee = static_cast<uint8_t>(1u << (m.n_ees - 1));
    tau_of_joint_.assign(m.n_joints, tau);
    for (int j = 0; j < m.n_joints; j++)
        if (slow_arm && down[j] == last_ee) tau_of_joint_[j] = 2.0 * tau;
}

// The exact solution over dt of dx/dt = clamp((demand - x) / tau, -vmax, vmax): at vmax while the
// error exceeds vmax tau, then exponential (kinsync-jointsim's drive).
static double follow(double x, double demand, double vmax, double tau, double dt)
{
    double e = demand - x;
    const double band = vmax * tau, s = e < 0.0 ? -1.0 : 1.0;
    if (std::fabs(e) > band) {
        const double t_ramp = (std::fabs(e) - band) / vmax;
        if (t_ramp >= dt) return x + s * vmax * dt;
        x += s * (std::fabs(e) - band);
        dt -= t_ramp;
        e = demand - x;
    }
    return demand - e * std::exp(-dt / tau);
}

void JointModel::advance(const ks_model &m, double dt, const float *cmd, std::vector<float> &q)
{
    for (int j = 0; j < m.n_joints; j++) {
        const double vmax = m.joints[j].max_velocity, tj = tau_of_joint_[j];
        if (kind == Ideal) {
            q[j] = cmd[j];
        } else if (kind == Lag) {
            // first-order lag, then the drive's own speed limit
            const double reach = vmax * dt, dq = (cmd[j] - q[j]) * (1.0 - std::exp(-dt / tj));
            q[j] = static_cast<float>(q[j] + std::clamp(dq, -reach, reach));
        } else {
            q[j] = static_cast<float>(follow(q[j], pending_[j], vmax, tj, dt));
            pending_[j] = cmd[j];
        }
    }
}

}  // namespace ks
