#include "ks_math.h"

#include <math.h>

float ks_dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

float ks_norm(const float *v, int n)
{
    float s = 0.0f;
    for (int i = 0; i < n; i++) s += v[i] * v[i];
    return sqrtf(s);
}

void ks_cross(const float *a, const float *b, float *out)
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

void ks_rot_apply(const float *r, const float *v, float *out)
{
    for (int i = 0; i < 3; i++) out[i] = r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2];
}

void ks_rot_mul(const float *a, const float *b, float *out)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

void ks_rot_mul_bt(const float *a, const float *b, float *out)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[3 * i + j] = a[3 * i] * b[3 * j] + a[3 * i + 1] * b[3 * j + 1] + a[3 * i + 2] * b[3 * j + 2];
}

void ks_frame_identity(ks_frame *f)
{
    for (int i = 0; i < 9; i++) f->r[i] = (i % 4 == 0) ? 1.0f : 0.0f;
    f->p[0] = f->p[1] = f->p[2] = 0.0f;
}

void ks_frame_mul(const ks_frame *a, const ks_frame *b, ks_frame *out)
{
    ks_rot_mul(a->r, b->r, out->r);
    ks_rot_apply(a->r, b->p, out->p);
    for (int i = 0; i < 3; i++) out->p[i] += a->p[i];
}

void ks_rot_exp(const float *rv, float *r)
{
    float th2 = ks_dot3(rv, rv);
    float th = sqrtf(th2);
    float a, b; /* R = I + a K + b K^2, K = [rv]x */
    if (th < 1e-4f) {
        a = 1.0f - th2 / 6.0f;
        b = 0.5f - th2 / 24.0f;
    } else {
        float sh = sinf(0.5f * th) / (0.5f * th);
        a = sinf(th) / th;
        b = 0.5f * sh * sh; /* (1 - cos th) / th^2 without cancellation */
    }
    float x = rv[0], y = rv[1], z = rv[2];
    r[0] = 1.0f - b * (y * y + z * z);
    r[1] = -a * z + b * x * y;
    r[2] = a * y + b * x * z;
    r[3] = a * z + b * x * y;
    r[4] = 1.0f - b * (x * x + z * z);
    r[5] = -a * x + b * y * z;
    r[6] = -a * y + b * x * z;
    r[7] = a * x + b * y * z;
    r[8] = 1.0f - b * (x * x + y * y);
}

void ks_rot_log(const float *r, float *rv)
{
    float v[3] = {0.5f * (r[7] - r[5]), 0.5f * (r[2] - r[6]), 0.5f * (r[3] - r[1])}; /* sin(th) n */
    float c = 0.5f * (r[0] + r[4] + r[8] - 1.0f);
    float s = ks_norm(v, 3);
    float th = atan2f(s, c);
    if (c > -0.5f) { /* th < 2pi/3: v is a well-conditioned axis */
        float k = (th < 1e-4f) ? 1.0f + th * th / 6.0f : th / s;
        for (int i = 0; i < 3; i++) rv[i] = k * v[i];
        return;
    }
    /* near pi: axis from the symmetric part (R + R^T)/2 - c I = (1 - c) n n^T */
    float omc = 1.0f - c;
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (r[4 * i] > r[4 * k]) k = i;
    float n[3];
    n[k] = sqrtf(fmaxf((r[4 * k] - c) / omc, 0.0f));
    for (int j = 0; j < 3; j++)
        if (j != k) n[j] = 0.5f * (r[3 * k + j] + r[3 * j + k]) / (omc * n[k]);
    float sign = (ks_dot3(n, v) < 0.0f) ? -1.0f : 1.0f;
    float nn = ks_norm(n, 3);
    for (int i = 0; i < 3; i++) rv[i] = sign * th * n[i] / nn;
}

/* Apart, so that the common path needs no registers saved for these calls. */
__attribute__((noinline)) static ks_sin_cos libm_sincos(float x) { return (ks_sin_cos){sinf(x), cosf(x)}; }

ks_sin_cos ks_sincos(float x)
{
    if (!(fabsf(x) <= 8192.0f)) return libm_sincos(x);
    const float round = 12582912.0f; /* 1.5 * 2^23: adding and subtracting it rounds to an integer */
    float k = (x * 0.636619772f + round) - round; /* nearest multiple of pi/2 */
    /* x - k pi/2 with pi/2 in three parts (Cephes), the first two exact in products with k <= 2^13 */
    float r = ((x - k * 1.5703125f) - k * 4.837512969970703125e-4f) - k * 7.54978995489188216e-8f;
    float z = r * r; /* |r| <= pi/4: Cephes' sinf and cosf polynomials */
    float sr = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
    float cr = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z - 0.5f * z + 1.0f;
    int q = (int)k;
    ks_sin_cos out = (q & 1) ? (ks_sin_cos){cr, sr} : (ks_sin_cos){sr, cr};
    if (q & 2) out.s = -out.s;
    if ((q + 1) & 2) out.c = -out.c;
    return out;
}

int ks_all_finite(const float *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}
