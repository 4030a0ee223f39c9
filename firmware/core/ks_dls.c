#include "ks_dls.h"

#include <math.h>

int ks_dls_solve(ks_dls_work *w, int m, int n, float lambda, float *x)
{
    int rows = m + n;
    if (m < 0 || n <= 0 || n > KS_MAX_JOINTS || rows > KS_DLS_MAX_ROWS || !(lambda > 0.0f)) return -1;
    float sl = sqrtf(lambda);
    for (int i = m; i < rows; i++) {
        for (int j = 0; j < n; j++) w->a[i][j] = (i - m == j) ? sl : 0.0f;
        w->b[i] = 0.0f;
    }
    float u[KS_DLS_MAX_ROWS];
    for (int k = 0; k < n; k++) {
        /* reflect column k below the diagonal onto e_k */
        float norm = 0.0f;
        for (int i = k; i < rows; i++) norm += w->a[i][k] * w->a[i][k];
        norm = sqrtf(norm);
        float alpha = (w->a[k][k] > 0.0f) ? -norm : norm;
        float uu = 0.0f;
        for (int i = k; i < rows; i++) {
            u[i] = w->a[i][k] - ((i == k) ? alpha : 0.0f);
            uu += u[i] * u[i];
        }
        if (uu > 0.0f) {
            float beta = 2.0f / uu;
            for (int j = k + 1; j < n; j++) {
                float s = 0.0f;
                for (int i = k; i < rows; i++) s += u[i] * w->a[i][j];
                s *= beta;
                for (int i = k; i < rows; i++) w->a[i][j] -= s * u[i];
            }
            float s = 0.0f;
            for (int i = k; i < rows; i++) s += u[i] * w->b[i];
            s *= beta;
            for (int i = k; i < rows; i++) w->b[i] -= s * u[i];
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
