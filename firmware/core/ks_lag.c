#include "ks_lag.h"

#include <math.h>
#include <string.h>

/* Gaps below this (rad or m) carry no information: the feedback's own resolution. */
#define KS_LAG_MIN_GAP 1e-6f
/* Sum of squared gaps (forgotten) below which nothing is trusted yet. */
#define KS_LAG_MIN_EXCITATION 1e-8f
/* Share of the motion (r^2) a model must explain: the rest is noise or another response. */
#define KS_LAG_MIN_FIT 0.8f

void ks_lag_reset(ks_lag *l) { memset(l, 0, sizeof *l); }

void ks_lag_break(ks_lag *l)
{
    l->history = 0;
    l->have_q = false;
}

void ks_lag_observe(ks_lag *l, int n, const float *q)
{
    if (l->have_q && l->history >= 1) {
        for (int j = 0; j < n; j++) {
            const float y = q[j] - l->q_prev[j];
            const float x[2] = {l->c1[j] - l->q_prev[j], (l->history >= 2) ? l->c2[j] - l->q_prev[j] : 0.0f};
            if (!(fabsf(x[0]) > KS_LAG_MIN_GAP || fabsf(x[1]) > KS_LAG_MIN_GAP)) continue;
            for (int d = 0; d < 2; d++) {
                l->sxx[d][j] = KS_LAG_FORGET * l->sxx[d][j] + x[d] * x[d];
                l->sxy[d][j] = KS_LAG_FORGET * l->sxy[d][j] + x[d] * y;
            }
            l->syy[j] = KS_LAG_FORGET * l->syy[j] + y * y;
        }
    }
    for (int j = 0; j < n; j++) l->q_prev[j] = q[j];
    l->have_q = true;
}

void ks_lag_sent(ks_lag *l, int n, const float *c)
{
    for (int j = 0; j < n; j++) {
        l->c2[j] = l->c1[j];
        l->c1[j] = c[j];
    }
    if (l->history < 2) l->history++;
}

/* r^2 of y = a x through 0 for model d, or -1 when its a is not a plausible response */
static float fit_quality(const ks_lag *l, int d, int j, float *a)
{
    const float sxx = l->sxx[d][j], sxy = l->sxy[d][j], syy = l->syy[j];
    if (!(sxx > KS_LAG_MIN_EXCITATION) || !(sxy > 0.0f) || !(syy > 0.0f)) return -1.0f; /* frozen or reversed */
    *a = sxy / sxx;
    if (!(*a <= 1.05f)) return -1.0f; /* faster than asked: not a lag */
    return (sxy / sxx) * (sxy / syy);
}

ks_lag_fit ks_lag_fit_of(const ks_lag *l, int j)
{
    ks_lag_fit fit = {1.0f, false};
    float a0 = 1.0f, a1 = 1.0f;
    const float r0 = fit_quality(l, 0, j, &a0), r1 = fit_quality(l, 1, j, &a1);
    const bool late = r1 > r0;
    const float r = late ? r1 : r0, a = late ? a1 : a0;
    if (!(r >= KS_LAG_MIN_FIT)) return fit;
    fit.late = late;
    fit.gain = (a >= 1.0f) ? 1.0f : (1.0f / a < KS_LAG_GAIN_MAX) ? 1.0f / a : KS_LAG_GAIN_MAX;
    return fit;
}

float ks_lag_predict(const ks_lag *l, int j, float q)
{
    const ks_lag_fit fit = ks_lag_fit_of(l, j);
    if (!fit.late || l->history < 1) return q;
    return q + (l->c1[j] - q) / fit.gain; /* the share a = 1 / gain of the last command's gap */
}
