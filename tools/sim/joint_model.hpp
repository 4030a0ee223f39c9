// How simulated joints follow the planner's commands.
#pragma once

#include <string>
#include <vector>

extern "C" {
#include "ks_model.h"
}

namespace ks {

struct JointModel {
    enum Kind {
        Ideal,  // every joint is where it was commanded
        Lag,    // first-order lag tau, then the joint's speed limit
        Csp,    // kinsync-jointsim's CSP drive: the command applied one period late, followed at the speed
                // limit while far and with lag tau when near (not first order: the compensation's hard case)
    } kind = Ideal;
    double tau = 0.05;      // lag time constant (s)
    bool slow_arm = false;  // the last EE's own joints (its arm) lag 2 tau: one arm's drives twice as slow

    // The model's name in the simulator's options and output folders: ideal, lag, csp (+ "-slow-arm").
    std::string name() const;

    // Back to rest (before a run): nothing pending.
    void reset(const ks_model &m, const std::vector<float> &q);

    // Advances joint positions q by one period dt towards cmd.
    void advance(const ks_model &m, double dt, const float *cmd, std::vector<float> &q);

private:
    std::vector<float> pending_;        // Csp: the command received last period
    std::vector<double> tau_of_joint_;  // per joint, slow_arm applied
};

// Parses a joint model name (JointModel::name()); false when it is not one.
bool parse_joint_model(const std::string &name, JointModel &jm);

}  // namespace ks
