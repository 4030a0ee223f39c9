#include "ks_dls.h"

#include <math.h>

int ks_dls_solve(ks_dls_work *w, int m, int n, float lambda, float *x)
{
    if (m < 0 || n <= 0 || n > KS_MAX_JOINTS || m + n > KS_DLS_MAX_ROWS || !(lambda > 0.0f)) return -1;
    float sl = sqrtf(lambda);
    for (int i = m; i < m + n; i++) {
        for (int j = 0; j < n; j++) w->a[i][j] = (i - m == j) ? sl : 0.0f;
        w->b[i] = 0.0f;
    }
    float u[KS_DLS_MAX_ROWS];
    for (int k = 0; k < n; k++) {
        /* reflect column k below the diagonal onto e_k; damping rows m + j, j > k, are still
         * sqrt(lambda) e_j, zero in column k, so rows past m + k take no part */
        const int end = m + k + 1;
        float norm = 0.0f;
        for (int i = k; i < end; i++) norm += w->a[i][k] * w->a[i][k];
        norm = sqrtf(norm);
        float alpha = (w->a[k][k] > 0.0f) ? -norm : norm;
        float uu = 0.0f;
        for (int i = k; i < end; i++) {
            u[i] = w->a[i][k] - ((i == k) ? alpha : 0.0f);
            uu += u[i] * u[i];
        }
        if (uu > 0.0f) {
            float beta = 2.0f / uu;
            for (int j = k + 1; j < n; j++) {
                float s = 0.0f;
                for (int i = k; i < end; i++) s += u[i] * w->a[i][j];
                s *= beta;
                for (int i = k; i < end; i++) w->a[i][j] -= s * u[i];
            }
            float s = 0.0f;
            for (int i = k; i < end; i++) s += u[i] * w->b[i];
            s *= beta;
            for (int i = k; i < end; i++) w->b[i] -= s * u[i];
        }
        w->a[k][k] = alpha;
    }
    /* back substitution R x = (Q^T b)[0..n); |R_kk| >= sqrt(lambda) > 0 */
    for (int k = n - 1; k >= 0; k--) {
        float s = w->b[k];
        for (int j = k + 1; j < n; j++) s -= w->a[k][j] * x[j];
        x[k] = s / w->a[k][k];
    }
    return 0;
}
