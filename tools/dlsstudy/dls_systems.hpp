// The DLS systems the planner solves, for the solver's accuracy test (tests/unit/test_dls.cpp) and the
// study that chose the solver (kinsync-dls-study, docs/planner.md "The DLS solve"): the weighted
// Jacobians of a robot, stacked (traditional) and per sub-base segment, at poses random within the
// limits, exactly singular (every joint 0), near it (0 +- 1e-6..1e-2) and with half the joints at 0;
// each with its double reference and class (near singular or regular).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ks {

// A (lambda, L) the planner runs with, and where it comes from.
struct DlsWeights {
    float lambda, char_length;
    std::string from;
};

struct DlsSystem {
    Eigen::MatrixXf j;       // weighted Jacobian (float, as the planner builds it)
    Eigen::VectorXf v;       // right side: half arbitrary, half J dtheta
    float lambda;
    bool segment;            // a sub-base segment's system (else the stacked one)
    int pose_kind;           // 0 random, 1 every joint 0, 2 near 0, 3 half the joints at 0
    bool near_singular;      // J's smallest of min(m, n) singular values < 10 sqrt(lambda)
    Eigen::VectorXd x_ref;   // J^T (J J^T + lambda I)^-1 v, LDLT in long double
    double ref_diff;         // |x_qr - x_ref| / |x_ref|, x_qr: double column-pivoting QR of [J; sqrt(lambda) I]
};

// Every (lambda, L) robot `robot` runs with: its shipped scenarios' (simulator), their task files'
// (firmware: the gateway sets lambda, L stays the default) and the firmware's defaults.
std::vector<DlsWeights> shipped_dls_weights(const std::string &robot);

// Calls fn on every system at `poses` poses of robot `robot` under weights wt (seeded: the same each run).
void for_each_dls_system(const std::string &robot, const DlsWeights &wt, int poses,
                         const std::function<void(const DlsSystem &)> &fn);

// The double reference and class of (j, v, lambda) into s (s.j, s.v, s.lambda set).
void dls_reference(DlsSystem &s);

// |x - s.x_ref| / |s.x_ref|
double dls_error(const DlsSystem &s, const float *x);

}  // namespace ks
