#include "dls_systems.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "scenarios.hpp"
#include "task_file.hpp"

extern "C" {
#include "ks_kin.h"
#include "ks_robots.h"
#include "ks_segments.h"
}

namespace ks {

namespace {

// splitmix64: a fixed sequence without the C++ library's distributions (which differ between libraries)
struct Rng {
    uint64_t s;
    double uniform()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }
    double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

Eigen::VectorXf random_vector(Rng &g, int m, double scale)
{
    Eigen::VectorXf v(m);
    for (int r = 0; r < m; r++) v(r) = (float)(scale * g.range(-1.0, 1.0));
    return v;
}

// Joint positions of pose number c: random, all 0, near 0, half at 0.
void pose(const ks_model *m, int c, Rng &g, float *theta)
{
    const int kind = c % 4;
    const double near_scale = std::pow(10.0, -2.0 - (double)((c / 4) % 5));  // 1e-2 .. 1e-6
    for (int j = 0; j < m->n_joints; j++) {
        double q = g.range((double)m->joints[j].lower, (double)m->joints[j].upper);
        if (kind == 1) q = 0.0;
        if (kind == 2) q = near_scale * g.range(-1.0, 1.0);
        if (kind == 3 && g.uniform() < 0.5) q = 0.0;
        theta[j] = (float)q;
    }
}

}  // namespace

std::vector<DlsWeights> shipped_dls_weights(const std::string &robot)
{
    std::vector<DlsWeights> out;
    auto add = [&](float lambda, float l, const std::string &from) {
        for (auto &w : out)
            if (w.lambda == lambda && w.char_length == l) return;
        out.push_back({lambda, l, from});
    };
    ks_params fw;
    ks_params_default(&fw);
    for (const Scenario &sc : all_scenarios()) {
        if (sc.robot != robot) continue;
        add(sc.params.lambda, sc.params.char_length, sc.name + " simulator");
        if (!sc.path.empty()) add(load_task_file(sc.path).firmware.lambda, fw.char_length, sc.name + " firmware");
    }
    add(fw.lambda, fw.char_length, "firmware default");
    return out;
}

void dls_reference(DlsSystem &s)
{
    using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
    const int m = (int)s.j.rows(), n = (int)s.j.cols();
    const MatL jl = s.j.cast<long double>();
    const MatL gl = jl * jl.transpose() + (long double)s.lambda * MatL::Identity(m, m);
    s.x_ref = (jl.transpose() * gl.ldlt().solve(VecL(s.v.cast<long double>()))).cast<double>();
    Eigen::MatrixXd aug(m + n, n);
    aug << s.j.cast<double>(), std::sqrt((double)s.lambda) * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd baug = Eigen::VectorXd::Zero(m + n);
    baug.head(m) = s.v.cast<double>();
    const Eigen::VectorXd x_qr = aug.colPivHouseholderQr().solve(baug);
    s.ref_diff = (x_qr - s.x_ref).norm() / s.x_ref.norm();
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(s.j.cast<double>()).singularValues();
    s.near_singular = sv(sv.size() - 1) < 10.0 * std::sqrt((double)s.lambda);
}

double dls_error(const DlsSystem &s, const float *x)
{
    double e = 0.0;
    for (int c = 0; c < s.x_ref.size(); c++) e += ((double)x[c] - s.x_ref(c)) * ((double)x[c] - s.x_ref(c));
    return std::sqrt(e) / s.x_ref.norm();
}

void for_each_dls_system(const std::string &robot, const DlsWeights &wt, int poses,
                         const std::function<void(const DlsSystem &)> &fn)
{
    const ks_model *m = ks_robot_find(robot.c_str());
    ks_segments seg;
    if (!m || ks_segments_find(m, &seg) != 0) throw std::runtime_error("no robot " + robot);
    static const int ROWS_PLANAR[3] = {0, 1, 5}, ROWS_SPATIAL[6] = {0, 1, 2, 3, 4, 5};
    const int b = m->task_dim, n = m->n_joints, ne = m->n_ees;
    const int *rows = b == 3 ? ROWS_PLANAR : ROWS_SPATIAL;
    Rng g{0x5EEDull + (uint64_t)n};
    ks_kin k;
    float jac[6][KS_MAX_JOINTS], theta[KS_MAX_JOINTS];
    for (int c = 0; c < poses; c++) {
        pose(m, c, g, theta);
        ks_fk(m, theta, &k);
        DlsSystem s;
        s.lambda = wt.lambda;
        s.segment = false;
        s.pose_kind = c % 4;
        s.j.resize(b * ne, n);
        for (int i = 0; i < ne; i++) {
            ks_jacobian(m, &k, i, jac);
            for (int r = 0; r < b; r++)
                for (int j = 0; j < n; j++)
                    s.j(i * b + r, j) = rows[r] < 3 ? jac[rows[r]][j] / wt.char_length : jac[rows[r]][j];
        }
        const bool in_range = (c / 4) % 2;
        const Eigen::MatrixXf stacked = s.j;
        s.v = in_range ? Eigen::VectorXf(stacked * random_vector(g, n, 0.01)) : random_vector(g, b * ne, 1.0);
        dls_reference(s);
        fn(s);
        // sub-base: each segment's columns summed over its downstream EEs, as ks_planner's step_subbase
        for (int sgi = 0; sgi < seg.count; sgi++) {
            const ks_segment &sg = seg.s[sgi];
            if (sg.n_ees == 0) continue;
            s.segment = true;
            s.j = Eigen::MatrixXf::Zero(b, sg.n_joints);
            for (int i = 0; i < ne; i++)
                if (sg.ee_mask & (1u << i))
                    for (int cc = 0; cc < sg.n_joints; cc++) s.j.col(cc) += stacked.block(i * b, sg.joints[cc], b, 1);
            s.v = in_range ? Eigen::VectorXf(s.j * random_vector(g, sg.n_joints, 0.01)) : random_vector(g, b, 1.0);
            dls_reference(s);
            fn(s);
        }
    }
}

}  // namespace ks
