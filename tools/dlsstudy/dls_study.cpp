// kinsync-dls-study: the float DLS solve (ks_dls_solve) and the candidates it was chosen from (candidates.hpp)
// on the planner's systems (dls_systems.hpp: both robots, the lambda and L each runs with, 5000 poses
// per robot) against the double reference: the worst relative error of the step per class of pose.
// docs/planner.md ("The DLS solve") quotes its output.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "candidates.hpp"
#include "dls_systems.hpp"

extern "C" {
#include "ks_dls.h"
}

namespace {

const int kPoses = 5000;
// classes: random poses (regular, near singular), then every joint 0, near 0, half the joints at 0
const char *const kClasses[] = {"random, regular", "random, near sing.", "q = 0", "q = 0 +- 1e-6..1e-2", "half q at 0"};
constexpr int kNC = 5;

int class_of(const ks::DlsSystem &s) { return s.pose_kind == 0 ? (s.near_singular ? 1 : 0) : s.pose_kind + 1; }

ks_dls_work ws;
ks::VecF shipped(const ks::MatF &j, const ks::VecF &v, float lambda)
{
    for (int r = 0; r < j.rows(); r++) {
        for (int c = 0; c < j.cols(); c++) ws.a[r][c] = j(r, c);
        ws.b[r] = v(r);
    }
    ks::VecF x(j.cols());
    if (ks_dls_solve(&ws, (int)j.rows(), (int)j.cols(), lambda, x.data()) != 0) x.setConstant(NAN);
    return x;
}

struct Candidate {
    const char *name;
    ks::VecF (*solve)(const ks::MatF &, const ks::VecF &, float);
};

const Candidate kCandidates[] = {
    {"ks_dls_solve", shipped},
    {"QR sorted, pivoted", ks::dls_qr_pivoted},
    {"chol JJ^T", [](const ks::MatF &j, const ks::VecF &v, float l) { return ks::dls_cholesky_rows(j, v, l, 0); }},
    {"chol J^TJ", [](const ks::MatF &j, const ks::VecF &v, float l) { return ks::dls_cholesky_cols(j, v, l, 0); }},
    {"chol smaller", [](const ks::MatF &j, const ks::VecF &v, float l) { return ks::dls_cholesky_smaller(j, v, l, 0); }},
    {"smaller, 2 refine", [](const ks::MatF &j, const ks::VecF &v, float l) { return ks::dls_cholesky_smaller(j, v, l, 2); }},
};
constexpr int kN = sizeof kCandidates / sizeof kCandidates[0];

}  // namespace

int main()
{
    std::printf("kinsync-dls-study: worst relative error |x - x_ref| / |x_ref| of the float DLS step on the planner's\n"
                "systems (stacked and sub-base segments) at %d poses per robot, by class of pose; near sing.: J's\n"
                "smallest singular value below 10 sqrt(lambda); the count of systems under each class\n",
                kPoses);
    for (const char *robot : {"dual_arm_13", "three_arm_15"})
        for (const ks::DlsWeights &wt : ks::shipped_dls_weights(robot)) {
            double worst[kNC][kN] = {};
            int count[kNC] = {};
            ks::for_each_dls_system(robot, wt, kPoses, [&](const ks::DlsSystem &s) {
                const ks::MatF j = s.j;
                const int c = class_of(s);
                count[c]++;
                for (int k = 0; k < kN; k++) {
                    const double e = ks::dls_error(s, kCandidates[k].solve(j, s.v, s.lambda).data());
                    worst[c][k] = std::isfinite(e) ? std::fmax(worst[c][k], e) : INFINITY;
                }
            });
            std::printf("\n%s, lambda %g, L %g m (%s)\n  %-18s", robot, (double)wt.lambda, (double)wt.char_length,
                        wt.from.c_str(), "");
            for (int c = 0; c < kNC; c++) std::printf(" %19s", kClasses[c]);
            std::printf("\n  %-18s", "systems");
            for (int c = 0; c < kNC; c++) std::printf(" %19d", count[c]);
            for (int k = 0; k < kN; k++) {
                std::printf("\n  %-18s", kCandidates[k].name);
                for (int c = 0; c < kNC; c++) std::printf(" %19.1e", count[c] ? worst[c][k] : 0.0);
            }
            std::printf("\n");
        }
    return 0;
}
