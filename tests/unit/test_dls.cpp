/* ks_dls_solve (float, Householder QR of [J; sqrt(lambda) I]) against an Eigen reference
 * x = J^T (J J^T + lambda I)^-1 v (LDLT, long double), itself cross-checked against a double
 * column-pivoting QR of the same augmented least-squares problem.
 *
 * Error measure: e = |x - x_ref| / |x_ref|.
 * Bound: Householder QR is backward stable: the float x is the exact damped solution for
 * A + dA, b + db with |dA| <= eps |A|, |db| <= eps |b|, eps = c u (u = 2^-24, c a modest
 * dimension-dependent constant). The first-order least-squares perturbation bound (Wedin; Higham,
 * Accuracy and Stability of Numerical Algorithms, 2nd ed., Thm 20.1) for min |A x - b| with
 * A = [J; sqrt(lambda) I], b = [v; 0] is
 *     e <= eps kappa (2 + (kappa + 1) rho),   rho = |r| / (|A| |x|),  r = b - A x,
 *     kappa = sqrt((s_max^2 + lambda) / (s_min^2 + lambda)),  |A| = sqrt(s_max^2 + lambda),
 * s = singular values of J (s_min = 0 when J has fewer rows than columns). So the error is the
 * float eps times the condition number of the augmented QR (not its square, as forming J J^T
 * would give) as long as v is well inside the range of J (rho small); when v is nearly
 * orthogonal to it, x is small against |v| / |A| and the relative error grows with rho (a 6x1
 * block is just x = j.v / (j.j + lambda), whose dot product cancels). The test asserts
 * e <= C_DLS u kappa (2 + (kappa + 1) rho) with C_DLS = 16; the measured worst e / (u kappa
 * (2 + (kappa + 1) rho)) is printed per class (about 3 at most), as are the worst e, the largest
 * kappa and e / (u kappa) alone. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <Eigen/Dense>

extern "C" {
#include "ks_dls.h"
#include "ks_kin.h"
#include "ks_robots.h"
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

#include "ks_test_util.h"

namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

const double C_DLS = 16.0;
const double U = KS_TEST_U_FLOAT;

/* Worst case of one class of problems. */
struct Stats {
    const char *name;
    int count = 0;
    double max_err = 0.0, max_kappa = 0.0, max_ratio = 0.0, max_ratio_ls = 0.0, max_ref_diff = 0.0, max_rho = 0.0;
    double max_ref_vs_bound = 0.0; /* disagreement of the two double references / the float bound */
    double err_at_max_kappa = 0.0;
    int over = 0; /* cases above the bound (or non-finite) */
};

/* Float problem (rows of j, right side v, lambda) -> relative error of ks_dls_solve vs the double reference. */
void solve_and_compare(const Eigen::MatrixXf &j, const Eigen::VectorXf &v, float lambda, Stats &st)
{
    const int m = (int)j.rows(), n = (int)j.cols();
    static ks_dls_work w;
    for (int r = 0; r < m; r++) {
        for (int c = 0; c < n; c++) w.a[r][c] = j(r, c);
        w.b[r] = v(r);
    }
    float x[KS_MAX_JOINTS];
    const int rc = ks_dls_solve(&w, m, n, lambda, x);

    const Mat jd = j.cast<double>();
    const Vec vd = v.cast<double>();
    const double ld = (double)lambda;
    /* reference: x = J^T (J J^T + lambda I)^-1 v by LDLT, in long double because forming J J^T squares
     * the condition number (up to ~1e9 here); compared in double */
    using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
    const MatL jl = j.cast<long double>();
    const VecL vl = v.cast<long double>();
    const MatL gl = jl * jl.transpose() + (long double)lambda * MatL::Identity(m, m);
    const Vec x_ref = (jl.transpose() * gl.ldlt().solve(vl)).cast<double>();
    Mat aug(m + n, n);
    aug << jd, std::sqrt(ld) * Mat::Identity(n, n);
    Vec baug = Vec::Zero(m + n);
    baug.head(m) = vd;
    const Vec x_qr = aug.colPivHouseholderQr().solve(baug);

    Eigen::JacobiSVD<Mat> svd(jd);
    const Vec s = svd.singularValues();
    const double smax = s.size() ? s(0) : 0.0;
    const double smin = (m >= n && s.size()) ? s(s.size() - 1) : 0.0;
    const double kappa = std::sqrt((smax * smax + ld) / (smin * smin + ld));

    Vec xf(n);
    for (int c = 0; c < n; c++) xf(c) = (double)x[c];
    const double nref = x_ref.norm();
    const double err = rc != 0 ? INFINITY : (nref > 0.0 ? (xf - x_ref).norm() / nref : xf.norm());
    const double ref_diff = nref > 0.0 ? (x_qr - x_ref).norm() / nref : x_qr.norm();
    const double norm_a = std::sqrt(smax * smax + ld);
    const double rnorm = std::sqrt((jd * x_ref - vd).squaredNorm() + ld * x_ref.squaredNorm());
    const double rho = nref > 0.0 ? rnorm / (norm_a * nref) : INFINITY;
    const double ls_factor = kappa * (2.0 + (kappa + 1.0) * rho);
    const double bound = C_DLS * U * ls_factor;

    st.count++;
    if (!(err <= bound)) st.over++;
    st.max_err = std::fmax(st.max_err, err);
    if (kappa > st.max_kappa) {
        st.max_kappa = kappa;
        st.err_at_max_kappa = err;
    }
    st.max_ratio = std::fmax(st.max_ratio, err / (U * kappa));
    st.max_ratio_ls = std::fmax(st.max_ratio_ls, err / (U * ls_factor));
    st.max_rho = std::fmax(st.max_rho, rho);
    st.max_ref_diff = std::fmax(st.max_ref_diff, ref_diff);
    st.max_ref_vs_bound = std::fmax(st.max_ref_vs_bound, ref_diff / bound);
}

void report_header()
{
    printf("  %-52s %5s %9s %9s %9s %8s %9s %8s %8s\n", "case", "count", "max err", "max kappa", "err there",
           "max rho", "e/(u k)", "e/bound", "ref dif");
}

void report(const Stats &st)
{
    printf("  %-52s %5d %9.2e %9.2e %9.2e %8.1e %9.2f %8.3f %8.1e%s\n", st.name, st.count, st.max_err, st.max_kappa,
           st.err_at_max_kappa, st.max_rho, st.max_ratio, st.max_ratio_ls * (1.0 / C_DLS), st.max_ref_diff,
           st.over ? "  OVER THE BOUND" : "");
}

void check(const Stats &st)
{
    assert_true(st.count > 0);
    assert_int_equal(st.over, 0);
    /* the two double references agree to 0.1 % of the float tolerance: the reference's own error
     * (LDLT squares the condition number: ~1e-16 kappa^2) cannot decide a verdict */
    assert_true(st.max_ref_vs_bound < 1e-3);
}

double urand(ks_test_rng *g, double lo, double hi) { return ks_test_range(g, lo, hi); }

Eigen::MatrixXf random_matrix(ks_test_rng *g, int m, int n)
{
    Eigen::MatrixXf a(m, n);
    for (int r = 0; r < m; r++)
        for (int c = 0; c < n; c++) a(r, c) = (float)urand(g, -1.0, 1.0);
    return a;
}

Eigen::VectorXf random_vector(ks_test_rng *g, int m, double scale)
{
    Eigen::VectorXf v(m);
    for (int r = 0; r < m; r++) v(r) = (float)(scale * urand(g, -1.0, 1.0));
    return v;
}

/* Orthonormal random matrix (k x k) from the QR of a Gaussian-ish one. */
Mat random_orthonormal(ks_test_rng *g, int k)
{
    Mat a(k, k);
    for (int r = 0; r < k; r++)
        for (int c = 0; c < k; c++) a(r, c) = urand(g, -1.0, 1.0);
    return Eigen::HouseholderQR<Mat>(a).householderQ() * Mat::Identity(k, k);
}

const int SIZES[][2] = {{12, 13}, {9, 15}, {6, 6}, {6, 1}, {3, 4}, {3, 3}};

void test_random_matrices(void **state)
{
    (void)state;
    ks_test_rng g = {0xD15ull};
    char names[4][6][64];
    bool ok = true;
    report_header();
    for (int kind = 0; kind < 4; kind++)
        for (int si = 0; si < 6; si++) {
            const int m = SIZES[si][0], n = SIZES[si][1];
            static const char *const kinds[4] = {"uniform [-1,1], lambda 0.01", "graded s 1e3..1e-3, lambda 0.01",
                                                 "rows x1000 / x1 (mm-like), lambda 0.01", "uniform, lambda 1e-6..1"};
            snprintf(names[kind][si], sizeof names[kind][si], "%dx%d %s", m, n, kinds[kind]);
            Stats st;
            st.name = names[kind][si];
            for (int t = 0; t < 300; t++) {
                Eigen::MatrixXf j;
                float lambda = 0.01f;
                if (kind == 0 || kind == 3) {
                    j = random_matrix(&g, m, n);
                    if (kind == 3) lambda = (float)std::pow(10.0, urand(&g, -6.0, 0.0));
                } else if (kind == 1) {
                    const int k = std::min(m, n);
                    Mat s = Mat::Zero(m, n);
                    for (int i = 0; i < k; i++) s(i, i) = std::pow(10.0, 3.0 - 6.0 * (k > 1 ? (double)i / (k - 1) : 0.5));
                    j = (random_orthonormal(&g, m) * s * random_orthonormal(&g, n).transpose()).cast<float>();
                } else {
                    j = random_matrix(&g, m, n);
                    for (int r = 0; r < m; r++)
                        if ((r / 3) % 2 == 0) j.row(r) *= 1000.0f; /* position rows in mm, rotation rows in rad */
                }
                solve_and_compare(j, random_vector(&g, m, 1.0), lambda, st);
            }
            report(st);
            ok = ok && st.over == 0 && st.max_ref_vs_bound < 1e-3;
            check(st);
        }
    assert_true(ok);
}

/* Weighted Jacobians of the real robots: traditional (stacked) and sub-base blocks. */
struct RobotCase {
    const char *robot;
    float char_length; /* L (m): position rows divided by L */
    float lambda;
};

/* Joint j -> bit mask of the EEs downstream of it. */
unsigned downstream_mask(const ks_model *m, int j)
{
    unsigned mask = 0;
    for (int i = 0; i < m->n_ees; i++)
        for (int k = m->ees[i].parent; k >= 0; k = m->joints[k].parent)
            if (k == j) mask |= 1u << i;
    return mask;
}

/* st[kind][rhs]: kind 0 stacked (traditional), 1 sub-base blocks; rhs 0 arbitrary v, 1 v = J dtheta. */
void run_robot(const RobotCase &rc, int mode, Stats (&st)[2][2])
{
    const ks_model *m = ks_robot_find(rc.robot);
    assert_non_null(m);
    static const int ROWS_PLANAR[3] = {0, 1, 5}, ROWS_SPATIAL[6] = {0, 1, 2, 3, 4, 5};
    const int b = m->task_dim, n = m->n_joints;
    const int *rows = b == 3 ? ROWS_PLANAR : ROWS_SPATIAL;
    ks_test_rng g = {0x5EEDull + (uint64_t)mode * 7919u + (uint64_t)n};
    static ks_kin k;
    static float jac[KS_MAX_EES][6][KS_MAX_JOINTS];
    float theta[KS_MAX_JOINTS];
    const int n_configs = 300;
    for (int c = 0; c < n_configs; c++) {
        for (int j = 0; j < n; j++) {
            const double lo = (double)m->joints[j].lower, hi = (double)m->joints[j].upper;
            double q = urand(&g, lo, hi);
            if (mode == 1) q = c == 0 ? 0.0 : urand(&g, -1e-3, 1e-3); /* fully stretched and nearby */
            if (mode == 2 && ks_test_uniform(&g) < 0.5) q = 0.0;     /* aligned axes: wrist/elbow singular */
            theta[j] = (float)q;
        }
        ks_fk(m, theta, &k);
        for (int i = 0; i < m->n_ees; i++) ks_jacobian(m, &k, i, jac[i]);
        auto wj = [&](int i, int r, int j) { /* weighted Jacobian entry, task row r of EE i */
            const int rr = rows[r];
            return rr < 3 ? jac[i][rr][j] / rc.char_length : jac[i][rr][j];
        };
        /* traditional: stacked b*N x n */
        Eigen::MatrixXf js(b * m->n_ees, n);
        for (int i = 0; i < m->n_ees; i++)
            for (int r = 0; r < b; r++)
                for (int j = 0; j < n; j++) js(i * b + r, j) = wj(i, r, j);
        const int in_range = c % 2; /* half the right sides are J dtheta, half arbitrary */
        Eigen::VectorXf dth = random_vector(&g, n, 0.01);
        Eigen::VectorXf v = in_range ? Eigen::VectorXf(js * dth) : random_vector(&g, b * m->n_ees, 1.0);
        solve_and_compare(js, v, rc.lambda, st[0][in_range]);

        /* sub-base: one block per set of joints with the same downstream EEs, column = sum over those EEs */
        unsigned done = 0;
        for (int j0 = 0; j0 < n; j0++) {
            const unsigned mask = downstream_mask(m, j0);
            if (mask == 0 || (done & (1u << j0))) continue;
            int cols[KS_MAX_JOINTS], nc = 0;
            for (int j = 0; j < n; j++)
                if (downstream_mask(m, j) == mask) {
                    cols[nc++] = j;
                    done |= 1u << j;
                }
            Eigen::MatrixXf jb = Eigen::MatrixXf::Zero(b, nc);
            for (int i = 0; i < m->n_ees; i++)
                if (mask & (1u << i))
                    for (int r = 0; r < b; r++)
                        for (int cc = 0; cc < nc; cc++) jb(r, cc) += wj(i, r, cols[cc]);
            Eigen::VectorXf vb = in_range ? Eigen::VectorXf(jb * random_vector(&g, nc, 0.01)) : random_vector(&g, b, 1.0);
            solve_and_compare(jb, vb, rc.lambda, st[1][in_range]);
        }
    }
}

void test_robot_jacobians(void **state)
{
    (void)state;
    static const RobotCase cases[2] = {{"dual_arm_13", 1e-3f, 0.01f}, {"three_arm_15", 1.0f, 0.01f}};
    /* dual_arm_13 in mm (L = 1e-3 m), three_arm_15 planar rows x, y, wz in m (L = 1 m); lambda 0.01 */
    static const char *const modes[3] = {"random q", "stretched q=0+-1e-3", "half q at 0"};
    static const char *const kinds[2] = {"stacked", "blocks"}, *const rhs[2] = {"v any", "v = J dq"};
    char names[2][3][2][2][96];
    bool ok = true;
    report_header();
    for (int ci = 0; ci < 2; ci++)
        for (int mode = 0; mode < 3; mode++) {
            Stats st[2][2];
            for (int kd = 0; kd < 2; kd++)
                for (int rh = 0; rh < 2; rh++) {
                    char *nm = names[ci][mode][kd][rh];
                    snprintf(nm, sizeof names[ci][mode][kd][rh], "%s %s, %s, %s", cases[ci].robot, kinds[kd],
                             modes[mode], rhs[rh]);
                    st[kd][rh].name = nm;
                }
            run_robot(cases[ci], mode, st);
            for (int kd = 0; kd < 2; kd++)
                for (int rh = 0; rh < 2; rh++) {
                    report(st[kd][rh]);
                    ok = ok && st[kd][rh].over == 0 && st[kd][rh].max_ref_vs_bound < 1e-3;
                }
            for (int kd = 0; kd < 2; kd++)
                for (int rh = 0; rh < 2; rh++) check(st[kd][rh]);
        }
    assert_true(ok);
}

/* The documented contract: -1 on bad sizes or lambda <= 0; no rows gives x = 0. */
void test_contract(void **state)
{
    (void)state;
    static ks_dls_work w;
    float x[KS_MAX_JOINTS];
    assert_int_equal(ks_dls_solve(&w, 6, 6, 0.0f, x), -1);
    assert_int_equal(ks_dls_solve(&w, 6, 6, -1.0f, x), -1);
    assert_int_equal(ks_dls_solve(&w, 6, 6, NAN, x), -1);
    assert_int_equal(ks_dls_solve(&w, 6, 0, 0.01f, x), -1);
    assert_int_equal(ks_dls_solve(&w, 6, KS_MAX_JOINTS + 1, 0.01f, x), -1);
    assert_int_equal(ks_dls_solve(&w, -1, 6, 0.01f, x), -1);
    assert_int_equal(ks_dls_solve(&w, KS_DLS_MAX_ROWS - KS_MAX_JOINTS + 1, KS_MAX_JOINTS, 0.01f, x), -1);
    for (int j = 0; j < 6; j++) x[j] = 1.0f;
    assert_int_equal(ks_dls_solve(&w, 0, 6, 0.01f, x), 0);
    for (int j = 0; j < 6; j++) assert_true(x[j] == 0.0f);
    /* largest allowed problem */
    ks_test_rng g = {77};
    Stats st;
    st.name = "24x24 (largest workspace), lambda 0.01";
    for (int t = 0; t < 50; t++)
        solve_and_compare(random_matrix(&g, 6 * KS_MAX_EES, KS_MAX_JOINTS), random_vector(&g, 6 * KS_MAX_EES, 1.0),
                          0.01f, st);
    report(st);
    check(st);
}

} // namespace

int main(void)
{
    printf("  bound: |x - x_ref| / |x_ref| <= %.0f u kappa (2 + (kappa + 1) rho), u = 2^-24, kappa = cond([J; sqrt(lambda) I]),\n"
           "  rho = |r| / (|A| |x|); e/(u k) = err / (u kappa), e/bound = err / bound (must be <= 1)\n", C_DLS);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_matrices),
        cmocka_unit_test(test_robot_jacobians),
        cmocka_unit_test(test_contract),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
