#include "candidates.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

VecF dls_qr_pivoted(const MatF &j, const VecF &v, float lambda)
{
    const int m = (int)j.rows(), n = (int)j.cols(), rows = m + n;
    MatF a(rows, n);
    VecF b = VecF::Zero(rows);
    a.topRows(m) = j;
    b.head(m) = v;
    a.bottomRows(n).setZero();
    for (int i = 0; i < n; i++) a(m + i, i) = std::sqrt(lambda);
    // rows by decreasing max norm and column pivoting (Cox and Higham: row-wise backward stable)
    std::vector<int> order(rows);
    for (int i = 0; i < rows; i++) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
        return a.row(p).cwiseAbs().maxCoeff() > a.row(q).cwiseAbs().maxCoeff();
    });
    MatF as(rows, n);
    VecF bs(rows);
    for (int i = 0; i < rows; i++) {
        as.row(i) = a.row(order[i]);
        bs(i) = b(order[i]);
    }
    std::vector<int> perm(n);
    for (int c = 0; c < n; c++) perm[c] = c;
    for (int k = 0; k < n; k++) {
        int best = k;
        float bestn = -1.0f;
        for (int c = k; c < n; c++) {
            float s = 0.0f;
            for (int i = k; i < rows; i++) s += as(i, c) * as(i, c);
            if (s > bestn) { bestn = s; best = c; }
        }
        as.col(k).swap(as.col(best));
        std::swap(perm[k], perm[best]);
        float norm = 0.0f;
        for (int i = k; i < rows; i++) norm += as(i, k) * as(i, k);
        norm = std::sqrt(norm);
        const float alpha = as(k, k) > 0.0f ? -norm : norm;
        VecF u = VecF::Zero(rows);
        float uu = 0.0f;
        for (int i = k; i < rows; i++) {
            u(i) = as(i, k) - (i == k ? alpha : 0.0f);
            uu += u(i) * u(i);
        }
        if (uu > 0.0f) {
            const float beta = 2.0f / uu;
            for (int c = k + 1; c < n; c++) {
                float s = 0.0f;
                for (int i = k; i < rows; i++) s += u(i) * as(i, c);
                s *= beta;
                for (int i = k; i < rows; i++) as(i, c) -= s * u(i);
            }
            float s = 0.0f;
            for (int i = k; i < rows; i++) s += u(i) * bs(i);
            s *= beta;
            for (int i = k; i < rows; i++) bs(i) -= s * u(i);
        }
        as(k, k) = alpha;
    }
    VecF z(n), x(n);
    for (int k = n - 1; k >= 0; k--) {
        float s = bs(k);
        for (int c = k + 1; c < n; c++) s -= as(k, c) * z(c);
        z(k) = s / as(k, k);
    }
    for (int c = 0; c < n; c++) x(perm[c]) = z(c);
    return x;
}

VecF dls_cholesky_smaller(const MatF &j, const VecF &v, float lambda, int refine)
{
    return j.rows() <= j.cols() ? dls_cholesky_rows(j, v, lambda, refine) : dls_cholesky_cols(j, v, lambda, refine);
}

}  // namespace ks
