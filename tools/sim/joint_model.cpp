#include "joint_model.hpp"

#include <algorithm>
#include <cmath>

namespace ks {

void JointModel::advance(const ks_model &m, double dt, const float *cmd, std::vector<float> &q) const
{
    for (int j = 0; j < m.n_joints; j++) {
        if (kind == Ideal) {
            q[j] = cmd[j];
            continue;
        }
        // first-order lag, then the drive's own speed limit
        double reach = m.joints[j].max_velocity * dt;
        double dq = (cmd[j] - q[j]) * (1.0 - std::exp(-dt / tau));
        q[j] = static_cast<float>(q[j] + std::clamp(dq, -reach, reach));
    }
}

}  // namespace ks
