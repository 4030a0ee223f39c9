// How simulated joints follow the planner's commands.
#pragma once

#include <vector>

extern "C" {
#include "ks_model.h"
}

namespace ks {

struct JointModel {
    enum Kind { Ideal, Lag } kind = Ideal;
    double tau = 0.05;  // lag time constant (s)

    // Advances joint positions q by one period dt towards cmd.
    void advance(const ks_model &m, double dt, const float *cmd, std::vector<float> &q) const;
};

}  // namespace ks
