#include "ks_profile.h"

#include <math.h>
#include <stdbool.h>

#define KS_PI 3.14159265f
#define KS_MINJERK_CURVE_AT 0.21132487f /* (3 - sqrt 3) / 6: where |s''| peaks, and 1 minus it */

float ks_profile_at(ks_profile p, float u)
{
    if (!(u > 0.0f)) return 0.0f;
    if (u >= 1.0f) return 1.0f;
    if (p == KS_PROFILE_COSINE) return 0.5f - 0.5f * cosf(KS_PI * u);
    return u * u * u * (10.0f + u * (-15.0f + 6.0f * u));
}

float ks_profile_slope(ks_profile p, float u)
{
    if (!(u > 0.0f) || u >= 1.0f) return 0.0f;
    if (p == KS_PROFILE_COSINE) return 0.5f * KS_PI * sinf(KS_PI * u);
    const float v = u * (1.0f - u);
    return 30.0f * v * v;
}

static float curve(ks_profile p, float u)
{
    if (p == KS_PROFILE_COSINE) return 0.5f * KS_PI * KS_PI * cosf(KS_PI * u);
    return 60.0f * u * (1.0f - u) * (1.0f - 2.0f * u);
}

float ks_profile_peak_slope(ks_profile p, float from)
{
    return (from <= 0.5f) ? ks_profile_slope(p, 0.5f) : ks_profile_slope(p, from); /* s' falls after 0.5 */
}

float ks_profile_peak_curve(ks_profile p, float from)
{
    if (p == KS_PROFILE_COSINE) return 0.5f * KS_PI * KS_PI; /* |s''| is largest at u = 1 */
    const float last = 1.0f - KS_MINJERK_CURVE_AT;
    return fabsf(curve(p, (from <= last) ? last : from));
}

static float joint_speed(const ks_model *m, int j, float speed_limit)
{
    const float v = m->joints[j].max_velocity;
    return (speed_limit > 0.0f && speed_limit < v) ? speed_limit : v;
}

bool ks_profile_fits(const ks_model *m, const float *dq, float speed_limit, float accel_limit, float dt)
{
    for (int j = 0; j < m->n_joints; j++)
        if (!(fabsf(dq[j]) <= accel_limit * dt * dt && fabsf(dq[j]) <= joint_speed(m, j, speed_limit) * dt)) return false;
    return true;
}

float ks_profile_span(ks_profile p, float u, float du)
{
    const float v = u + du;
    if (p == KS_PROFILE_COSINE) return sinf(0.5f * KS_PI * (u + v)) * sinf(0.5f * KS_PI * du);
    /* (v^k - u^k) / (v - u) for k = 3, 4, 5, summed without cancellation */
    const float u2 = u * u, v2 = v * v, uv = u * v;
    const float d3 = u2 + uv + v2, d4 = (u + v) * (u2 + v2), d5 = u2 * u2 + uv * (u2 + uv + v2) + v2 * v2;
    return du * (10.0f * d3 - 15.0f * d4 + 6.0f * d5);
}

float ks_profile_advance(ks_profile p, const ks_model *m, const float *dq_left, float speed_limit,
                         float accel_limit, float dt, ks_phase *ph)
{
    const float u0 = ph->u + ph->u_lo, left0 = ks_profile_at(p, 1.0f - u0); /* 1 - s(u0), accurate near the end */
    if (!(left0 > 0.0f)) {
        ph->u = 1.0f;
        ph->u_lo = 0.0f;
        return 1.0f;
    }
    const float cs = ks_profile_peak_slope(p, u0), cc = ks_profile_peak_curve(p, u0), slope = ks_profile_slope(p, u0);
    float r = 1.0f / dt, grow = INFINITY;
    /* the rest in this one period once every joint's is within a fifth of the acceleration budget of a
     * period and its speed: the jump to it and the stop after it stay within the limits, and a last step
     * that small lands every EE within its arrival error at once (half the budget left some 2-5x above it
     * on the dual arm, to arrive a period or two after the others) */
    const bool finish = ks_profile_fits(m, dq_left, speed_limit, KS_PROFILE_FINISH_SHARE * accel_limit, dt);
    for (int j = 0; j < m->n_joints; j++) {
        const float v = joint_speed(m, j, speed_limit), left = fabsf(dq_left[j]);
        const float d = left / left0; /* the joint's whole way along this profile */
        if (!(d > 0.0f)) continue;
        const float rv = v / (cs * d), ra = sqrtf(0.5f * accel_limit / (cc * d));
        if (rv < r) r = rv;
        if (ra < r) r = ra;
        if (slope > 0.0f) {
            const float g = 0.5f * accel_limit * dt / (d * slope); /* the rate's change per period */
            if (g < grow) grow = g;
        }
    }
    /* the rate changes by grow at the most, either way: a way estimate that jumps between periods (the
     * linearization far from the target) must not jerk the joints; ks_limit_step still bounds the speed */
    if (r > ph->rate + grow) r = ph->rate + grow;
    if (r < ph->rate - grow) r = ph->rate - grow;
    ph->rate = r;
    const float du = r * dt;
    if (finish || !(u0 + du < 1.0f)) {
        ph->u = 1.0f;
        ph->u_lo = 0.0f;
        return 1.0f;
    }
    const float covered = ks_profile_span(p, u0, du), sum = ph->u_lo + du, u1 = ph->u + sum;
    if (!(covered < left0)) { /* the rest, to rounding */
        ph->u = 1.0f;
        ph->u_lo = 0.0f;
        return 1.0f;
    }
    ph->u_lo = sum - (u1 - ph->u);
    ph->u = u1;
    return covered / left0;
}
