#include "ks_dls.h"

#include <math.h>

/* Householder QR of [J; sqrt(lambda) I] into w->qr, [v; 0] into w->qb: R in qr[0..n)[0..n). */
static void factor(ks_dls_work *w, int m, int n, float lambda)
{
    const float sl = sqrtf(lambda);
    for (int i = 0; i < m; i++) {
        for (int j = 0; j < n; j++) w->qr[i][j] = w->a[i][j];
        w->qb[i] = w->b[i];
    }
    for (int i = m; i < m + n; i++) {
        for (int j = 0; j < n; j++) w->qr[i][j] = (i - m == j) ? sl : 0.0f;
        w->qb[i] = 0.0f;
    }
    float u[KS_DLS_MAX_ROWS + KS_MAX_JOINTS];
    for (int k = 0; k < n; k++) {
        /* reflect column k below the diagonal onto e_k; damping rows m + j, j > k, are still
         * sqrt(lambda) e_j, zero in column k, so rows past m + k take no part */
        const int end = m + k + 1;
        float norm = 0.0f;
        for (int i = k; i < end; i++) norm += w->qr[i][k] * w->qr[i][k];
        norm = sqrtf(norm);
        const float alpha = (w->qr[k][k] > 0.0f) ? -norm : norm;
        float uu = 0.0f;
        for (int i = k; i < end; i++) {
            u[i] = w->qr[i][k] - ((i == k) ? alpha : 0.0f);
            uu += u[i] * u[i];
        }
        if (uu > 0.0f) {
            const float beta = 2.0f / uu;
            for (int j = k + 1; j < n; j++) {
                float s = 0.0f;
                for (int i = k; i < end; i++) s += u[i] * w->qr[i][j];
                s *= beta;
                for (int i = k; i < end; i++) w->qr[i][j] -= s * u[i];
            }
            float s = 0.0f;
            for (int i = k; i < end; i++) s += u[i] * w->qb[i];
            s *= beta;
            for (int i = k; i < end; i++) w->qb[i] -= s * u[i];
        }
        w->qr[k][k] = alpha; /* |R_kk| >= sqrt(lambda) > 0 */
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

/* z <- R^-1 z (upper triangular R in qr) */
static void solve_r(const ks_dls_work *w, int n, float *z)
{
    for (int k = n - 1; k >= 0; k--) {
        float s = z[k];
        for (int j = k + 1; j < n; j++) s -= w->qr[k][j] * z[j];
        z[k] = s / w->qr[k][k];
    }
}

/* z <- R^-T z */
static void solve_rt(const ks_dls_work *w, int n, float *z)
{
    for (int k = 0; k < n; k++) {
        float s = z[k];
        for (int i = 0; i < k; i++) s -= w->qr[i][k] * z[i];
        z[k] = s / w->qr[k][k];
    }
}

int ks_dls_solve(ks_dls_work *w, int m, int n, float lambda, float *x)
{
    if (m < 0 || m > KS_DLS_MAX_ROWS || n <= 0 || n > KS_MAX_JOINTS || !(lambda > 0.0f)) return -1;
    factor(w, m, n, lambda);
    for (int k = 0; k < n; k++) x[k] = w->qb[k];
    solve_r(w, n, x);
    /* one step of the corrected semi-normal equations: R^T R = J^T J + lambda I */
    float d[KS_MAX_JOINTS];
    normal_residual(w, m, n, lambda, x, d);
    solve_rt(w, n, d);
    solve_r(w, n, d);
    for (int k = 0; k < n; k++) x[k] += d[k];
    return 0;
}
