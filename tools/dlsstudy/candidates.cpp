#include "candidates.hpp"

#include <cmath>

namespace ks {

namespace {

// lower Cholesky factor of the SPD matrix a, in place; pivots below `floor` raised to it
void cholesky(MatF &a, float floor)
{
    const int n = (int)a.rows();
    for (int j = 0; j < n; j++) {
        float d = a(j, j);
        for (int k = 0; k < j; k++) d -= a(j, k) * a(j, k);
        d = std::sqrt(d >= floor ? d : floor);
        a(j, j) = d;
        for (int i = j + 1; i < n; i++) {
            float s = a(i, j);
            for (int k = 0; k < j; k++) s -= a(i, k) * a(j, k);
            a(i, j) = s / d;
        }
    }
}

void solve_factored(const MatF &l, VecF &b)
{
    const int n = (int)l.rows();
    for (int i = 0; i < n; i++) {
        float s = b(i);
        for (int k = 0; k < i; k++) s -= l(i, k) * b(k);
        b(i) = s / l(i, i);
    }
    for (int i = n - 1; i >= 0; i--) {
        float s = b(i);
        for (int k = i + 1; k < n; k++) s -= l(k, i) * b(k);
        b(i) = s / l(i, i);
    }
}

// a b, summed in float in index order (Eigen's products may reorder and vectorise)
VecF mul(const MatF &a, const VecF &b)
{
    VecF out(a.rows());
    for (int i = 0; i < a.rows(); i++) {
        float s = 0.0f;
        for (int k = 0; k < a.cols(); k++) s += a(i, k) * b(k);
        out(i) = s;
    }
    return out;
}

MatF gram(const MatF &a, float lambda)  // a a^T + lambda I, summed in float
{
    MatF g(a.rows(), a.rows());
    for (int i = 0; i < a.rows(); i++)
        for (int k = 0; k <= i; k++) {
            float s = i == k ? lambda : 0.0f;
            for (int t = 0; t < a.cols(); t++) s += a(i, t) * a(k, t);
            g(i, k) = g(k, i) = s;
        }
    return g;
}

// a b + c with the sum compensated (Ogita, Rump and Oishi's Dot2: TwoProduct by fma, TwoSum): the
// result as if summed in about twice float's precision, then rounded once
VecF mul_exact(const MatF &a, const VecF &b, const VecF &c)
{
    VecF out(a.rows());
    for (int i = 0; i < a.rows(); i++) {
        float s = c(i), e = 0.0f;
        for (int k = 0; k < a.cols(); k++) {
            const float p = a(i, k) * b(k), pe = std::fma(a(i, k), b(k), -p);
            const float t = s + p, z = t - s;
            e += ((s - (t - z)) + (p - z)) + pe;
            s = t;
        }
        out(i) = s + e;
    }
    return out;
}

}  // namespace

VecF dls_cholesky_rows(const MatF &j, const VecF &v, float lambda, int refine)
{
    const MatF jt = j.transpose();
    MatF l = gram(j, lambda);
    cholesky(l, lambda);
    VecF y = v;
    solve_factored(l, y);
    for (int step = 0; step < refine; step++) {
        VecF r = v - mul(j, mul(jt, y)) - lambda * y;
        solve_factored(l, r);
        y += r;
    }
    return mul(jt, y);
}

VecF dls_cholesky_cols(const MatF &j, const VecF &v, float lambda, int refine)
{
    const MatF jt = j.transpose();
    MatF l = gram(jt, lambda);
    cholesky(l, lambda);
    VecF x = mul(jt, v);
    solve_factored(l, x);
    for (int step = 0; step < refine; step++) {
        VecF r = mul(jt, VecF(v - mul(j, x))) - lambda * x;
        solve_factored(l, r);
        x += r;
    }
    return x;
}

VecF dls_cholesky_exact_residual(const MatF &j, const VecF &v, float lambda, int refine)
{
    const MatF jt = j.transpose();
    const bool rows = j.rows() <= j.cols();
    MatF l = rows ? gram(j, lambda) : gram(jt, lambda);
    cholesky(l, lambda);
    if (rows) {  // y: (J J^T + lambda I) y = v, x = J^T y; residual v - J (J^T y) - lambda y
        VecF y = v;
        solve_factored(l, y);
        for (int step = 0; step < refine; step++) {
            VecF r = mul_exact(j, mul_exact(jt, y, VecF::Zero(jt.rows())), VecF(lambda * y - v));
            solve_factored(l, r);
            y -= r;
        }
        return mul_exact(jt, y, VecF::Zero(jt.rows()));
    }
    VecF x = mul_exact(jt, v, VecF::Zero(jt.rows()));
    solve_factored(l, x);
    for (int step = 0; step < refine; step++) {  // residual J^T (v - J x) - lambda x
        const VecF s = mul_exact(j, VecF(-x), v);
        VecF r = mul_exact(jt, s, VecF(-lambda * x));
        solve_factored(l, r);
        x += r;
    }
    return x;
}

VecF dls_cholesky_smaller(const MatF &j, const VecF &v, float lambda, int refine)
{
    return j.rows() <= j.cols() ? dls_cholesky_rows(j, v, lambda, refine) : dls_cholesky_cols(j, v, lambda, refine);
}

}  // namespace ks
