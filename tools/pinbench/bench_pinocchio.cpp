// make bench's Pinocchio anchor: the median time of our planner period (traditional, network off)
// against the same traditional DLS step written on Pinocchio (pin_planner.hpp), in double and in float,
// repetitions interleaved so machine noise hits all three. Apart from kinsync-bench: Pinocchio's urdfdom
// and the system's one (KDL's) share their sonames, so one process loads Pinocchio's for both, under
// urdf_kdl.cpp compiled against the system's headers: KDL's anchor would not read its URDF as make test does.
// Before timing, Pinocchio's EE poses and Jacobians at the start pose are checked against ours.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "period_timing.hpp"
#include "pin_planner.hpp"
#include "pin_robot.hpp"

namespace {

using namespace ks_bench;
using ks_pin::PinPlanner;

constexpr double kTol = 1e-5;  // float rounding over a ~1 m chain is ~1e-6; a wrong frame or joint is ~1e-1

template <typename S>
double time_pin(PinPlanner<S> &pp, const std::vector<float> &start, const std::vector<std::vector<ks_target>> &tg)
{
    typename PinPlanner<S>::Vec q = pp.config(start);
    return time_steps(pp, q, tg);
}

int bench()
{
    std::printf("kinsync bench, Pinocchio %s anchor: the traditional period (network off), median of %d "
                "repetitions x %d periods\n\n",
                PINOCCHIO_VERSION, kReps, kPeriods);
    std::printf("%-13s %9s %13s %12s %11s %11s %10s\n", "robot", "ours ns", "Pin double ns", "Pin float ns",
                "ours/Pin-d", "ours/Pin-f", "max |diff|");
    auto pl = std::make_unique<ks_planner>();
    for (const char *scenario : {"three_arm_reach", "carry"}) {
        const ks::Scenario sc = paper_scenario(scenario);
        ks_pin::PinRobot r;
        std::string why;
        if (!ks_pin::load_pin_robot(sc.robot.c_str(), r, why)) {
            std::fprintf(stderr, "bench-pinocchio: %s\n", why.c_str());
            return 1;
        }
        ks_params p = sc.params;
        p.method = KS_METHOD_TRADITIONAL;
        p.network = false;
        const pinocchio::ModelTpl<float> model_f = r.model.cast<float>();
        PinPlanner<double> pd(r.model, r, p);
        PinPlanner<float> pf(model_f, r, p);
        const double dd = pd.max_diff_from_ours(sc.start), df = pf.max_diff_from_ours(sc.start);
        if (!(dd <= kTol && df <= kTol)) {
            std::fprintf(stderr,
                         "bench-pinocchio: %s: Pinocchio's EE poses or Jacobians at the start pose differ from "
                         "ks_fk/ks_jacobian by %.3g (double), %.3g (float), more than %g: not timing it\n",
                         sc.robot.c_str(), dd, df, kTol);
            return 1;
        }
        const auto tg = targets_of(sc, r.m->n_ees);
        std::vector<double> ours, pin_d, pin_f;
        for (int k = 0; k < kReps; k++) {
            ours.push_back(time_ours(r.m, p, sc.start, tg, pl.get()));
            pin_d.push_back(time_pin(pd, sc.start, tg));
            pin_f.push_back(time_pin(pf, sc.start, tg));
        }
        const double o = median(ours), d = median(pin_d), f = median(pin_f);
        std::printf("%-13s %9.0f %13.0f %12.0f %11.2f %11.2f %10.1e\n", sc.robot.c_str(), o, d, f, o / d, o / f,
                    std::max(dd, df));
    }
    std::printf("\nPinocchio: computeJointJacobians, updateFramePlacement and getFrameJacobian (LOCAL_WORLD_ALIGNED) "
                "per EE, an Eigen LDLT solve of (J J^T + lambda I), integrate; no limits; -O2 -DNDEBUG.\n"
                "max |diff|: its EE poses and Jacobians at the start pose against ks_fk/ks_jacobian, the larger of "
                "double and float.\n"
                "%s", kOursNote);
    return 0;
}

}  // namespace

int main() { return ks_bench::run_bench("bench-pinocchio", bench); }
