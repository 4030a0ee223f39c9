#include "ks_dls.h"

#include <math.h>

/* Householder QR of [J v (v2); sqrt(lambda) I 0 (0)] (rhs right sides: 1 or 2), stored by columns so
 * each reflection runs down contiguous memory: R in the upper triangle of columns 0..n), Q^T [v; 0] in
 * column n (and Q^T [v2; 0] in n + 1). Damping rows m + j, j > k, are still sqrt(lambda) e_j when column
 * k is reflected, zero in column k: rows past m + k take no part, so every reflection is over rows
 * k..m+k. */
static void factor(ks_dls_work *w, int m, int n, float lambda, int rhs)
{
    const float sl = sqrtf(lambda);
    const int last = n + rhs - 1;
    for (int j = 0; j <= last; j++) {
        float *col = w->qr[j];
        const float *v = (j == n) ? w->b : w->b2;
        for (int i = 0; i < m; i++) col[i] = (j < n) ? w->a[i][j] : v[i];
        for (int i = m; i < m + n; i++) col[i] = 0.0f;
        if (j < n) col[m + j] = sl;
    }
    const int len = m + 1;
    for (int k = 0; k < n; k++) {
        float *u = &w->qr[k][k]; /* becomes the reflector u = x - alpha e_0, then R_kk is put back */
        float norm2 = 0.0f;
        for (int i = 0; i < len; i++) norm2 = fmaf(u[i], u[i], norm2);
        const float norm = sqrtf(norm2); /* >= sqrt(lambda) > 0: column k's damping row */
        const float x0 = u[0], alpha = (x0 > 0.0f) ? -norm : norm;
        const float beta = 1.0f / (norm * (norm + fabsf(x0))); /* 2 / |u|^2 */
        u[0] = x0 - alpha;
        for (int j = k + 1; j <= last; j++) {
            float *col = &w->qr[j][k];
            float s = 0.0f;
            for (int i = 0; i < len; i++) s = fmaf(u[i], col[i], s);
            s *= -beta;
            for (int i = 0; i < len; i++) col[i] = fmaf(s, u[i], col[i]);
        }
        u[0] = alpha;
    }
}

/* A float sum carried with its rounding error (Ogita, Rump, Oishi: Dot2): s + e is the sum of the
 * terms added as if in about twice float precision. Exact only without -ffast-math reassociation. */
typedef struct {
    float s, e;
} ks_sum2;

static void add_product(ks_sum2 *acc, float a, float b)
{
    const float p = a * b, pe = fmaf(a, b, -p); /* a b = p + pe exactly */
    const float t = acc->s + p, z = t - acc->s;
    acc->e += ((acc->s - (t - z)) + (p - z)) + pe; /* acc->s + p = t + that exactly */
    acc->s = t;
}

/* g = J^T (v - J x) - lambda x, v - J x kept as hi + lo; the refinement's residual */
static void normal_residual(const ks_dls_work *w, int m, int n, float lambda, const float *x, float *g)
{
    float hi[KS_DLS_MAX_ROWS], lo[KS_DLS_MAX_ROWS];
    for (int i = 0; i < m; i++) {
        ks_sum2 r = {w->b[i], 0.0f};
        for (int j = 0; j < n; j++) add_product(&r, -w->a[i][j], x[j]);
        hi[i] = r.s + r.e;
        lo[i] = r.e - (hi[i] - r.s);
    }
    for (int j = 0; j < n; j++) {
        ks_sum2 r = {0.0f, 0.0f};
        add_product(&r, -lambda, x[j]);
        for (int i = 0; i < m; i++) {
            add_product(&r, w->a[i][j], hi[i]);
            r.e += w->a[i][j] * lo[i]; /* lo is below hi's last bit: its own rounding is negligible */
        }
        g[j] = r.s + r.e;
    }
}

/* z <- R^-1 z (R: upper triangle of qr's columns), by columns */
static void solve_r(const ks_dls_work *w, int n, float *z)
{
    for (int k = n - 1; k >= 0; k--) {
        const float *col = w->qr[k];
        z[k] /= col[k];
        for (int i = 0; i < k; i++) z[i] = fmaf(-col[i], z[k], z[i]);
    }
}

/* z <- R^-T z, by columns of R (rows of R^T) */
static void solve_rt(const ks_dls_work *w, int n, float *z)
{
    for (int k = 0; k < n; k++) {
        const float *col = w->qr[k];
        float s = z[k];
        for (int i = 0; i < k; i++) s = fmaf(-col[i], z[i], s);
        z[k] = s / col[k];
    }
}

static int sizes_ok(int m, int n, float lambda)
{
    return m >= 0 && m <= KS_DLS_MAX_ROWS && n > 0 && n <= KS_MAX_JOINTS && lambda > 0.0f;
}

/* x = R^-1 (Q^T v), v the right side in column col */
static void back_solve(const ks_dls_work *w, int n, int col, float *x)
{
    for (int k = 0; k < n; k++) x[k] = w->qr[col][k];
    solve_r(w, n, x);
}

void ks_dls_refine(ks_dls_work *w, int m, int n, float lambda, float *x)
{
    /* one step of the corrected semi-normal equations: R^T R = J^T J + lambda I */
    float d[KS_MAX_JOINTS];
    normal_residual(w, m, n, lambda, x, d);
    solve_rt(w, n, d);
    solve_r(w, n, d);
    for (int k = 0; k < n; k++) x[k] += d[k];
}

int ks_dls_solve(ks_dls_work *w, int m, int n, float lambda, float *x)
{
    if (!sizes_ok(m, n, lambda)) return -1;
    factor(w, m, n, lambda, 1);
    back_solve(w, n, n, x);
    ks_dls_refine(w, m, n, lambda, x);
    return 0;
}

int ks_dls_solve_pair(ks_dls_work *w, int m, int n, float lambda, float *x, float *x2)
{
    if (!sizes_ok(m, n, lambda)) return -1;
    factor(w, m, n, lambda, 2);
    back_solve(w, n, n, x);
    back_solve(w, n, n + 1, x2);
    return 0;
}
