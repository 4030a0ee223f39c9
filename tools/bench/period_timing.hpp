// What the period benches share (kinsync-bench against KDL, kinsync-bench-pinocchio against Pinocchio):
// repetition counts, the median, a scenario's targets of every period, and the timing of our planner.
#pragma once

#include <chrono>
#include <vector>

#include "scenarios.hpp"

extern "C" {
#include "ks_planner.h"
}

namespace ks_bench {

// The note under every table: what "ours" is and which tasks run.
constexpr const char *kOursNote = "Ours: float, with limits; host build -O2. Tasks: three_arm_15 static reach, "
                                  "dual_arm_13 carry.\n";

using Clock = std::chrono::steady_clock;
constexpr int kPeriods = 2000;  // planner periods per repetition
constexpr int kReps = 15;       // repetitions; the median is reported

double median(std::vector<double> v);

// ns per period since t0, for a loop of kPeriods periods.
double ns_per_period(Clock::time_point t0);

// ns per period of kPeriods calls of planner.step(q, targets of the period), from q as it is.
template <typename Planner, typename Q>
double time_steps(Planner &planner, Q &q, const std::vector<std::vector<ks_target>> &tg)
{
    auto t0 = Clock::now();
    for (int k = 0; k < kPeriods; k++) planner.step(q, tg[k]);
    return ns_per_period(t0);
}

// The paper scenario `name` (three_arm_reach, carry, ...); throws std::runtime_error when there is none.
ks::Scenario paper_scenario(const char *name);

// Targets of every period, computed once so no timing includes them.
std::vector<std::vector<ks_target>> targets_of(const ks::Scenario &sc, int n_ees);

// ns per period of ks_planner_step with ideal joints (the command is the next feedback).
double time_ours(const ks_model *m, const ks_params &p, const std::vector<float> &start,
                 const std::vector<std::vector<ks_target>> &tg, ks_planner *pl);

// A bench's main(): body's exit code, or 1 after "who: reason" on stderr when it throws.
int run_bench(const char *who, int (*body)());

}  // namespace ks_bench
