/* Shared helpers of the unit tests (C11 and C++17): a fixed-seed random generator and the
 * double-precision rotation math the tests use as reference (independent of firmware/core). */
#ifndef KS_TEST_UTIL_H
#define KS_TEST_UTIL_H

#include <math.h>
#include <stdint.h>

/* Unit roundoff of IEEE single precision, 2^-24. */
#define KS_TEST_U_FLOAT 5.9604644775390625e-8

/* splitmix64: small, fixed-seed, same stream on every platform. */
typedef struct {
    uint64_t s;
} ks_test_rng;

/* Next 64 random bits. */
static inline uint64_t ks_test_next(ks_test_rng *g)
{
    uint64_t z = (g->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform double in [0, 1). */
static inline double ks_test_uniform(ks_test_rng *g) { return (double)(ks_test_next(g) >> 11) * 0x1.0p-53; }

/* Uniform double in [lo, hi). */
static inline double ks_test_range(ks_test_rng *g, double lo, double hi) { return lo + (hi - lo) * ks_test_uniform(g); }

/* Random unit 3-vector, uniform on the sphere. */
static inline void ks_test_unit3(ks_test_rng *g, double *n)
{
    for (;;) {
        double s = 0.0;
        for (int i = 0; i < 3; i++) {
            n[i] = ks_test_range(g, -1.0, 1.0);
            s += n[i] * n[i];
        }
        if (s > 1e-4 && s <= 1.0) {
            s = sqrt(s);
            for (int i = 0; i < 3; i++) n[i] /= s;
            return;
        }
    }
}

/* Double Rodrigues formula: r (row-major 3x3) = exp([rv]x); unit axis and angle taken separately
 * so that angle 0 is exact. */
static inline void ks_test_rot_exp_d(const double *rv, double *r)
{
    double th = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
    double n[3] = {0.0, 0.0, 1.0};
    if (th > 0.0)
        for (int i = 0; i < 3; i++) n[i] = rv[i] / th;
    double s = sin(th), c = cos(th), t = 2.0 * sin(0.5 * th) * sin(0.5 * th); /* 1 - cos, no cancellation */
    r[0] = c + t * n[0] * n[0];
    r[1] = t * n[0] * n[1] - s * n[2];
    r[2] = t * n[0] * n[2] + s * n[1];
    r[3] = t * n[1] * n[0] + s * n[2];
    r[4] = c + t * n[1] * n[1];
    r[5] = t * n[1] * n[2] - s * n[0];
    r[6] = t * n[2] * n[0] - s * n[1];
    r[7] = t * n[2] * n[1] + s * n[0];
    r[8] = c + t * n[2] * n[2];
}

/* Angle (rad) between two (nearly) orthonormal rotations, from |Ra - Rb|_F = sqrt(8) sin(angle / 2):
 * well conditioned at small angles, no log map involved. */
static inline double ks_test_rot_dist(const double *ra, const double *rb)
{
    double f = 0.0;
    for (int i = 0; i < 9; i++) f += (ra[i] - rb[i]) * (ra[i] - rb[i]);
    double x = sqrt(f / 8.0);
    return 2.0 * asin(x < 1.0 ? x : 1.0);
}

/* Rotation vector of a rotation by less than 2pi/3 (double; the tests only need small angles). */
static inline void ks_test_rot_log_small_d(const double *r, double *rv)
{
    double v[3] = {0.5 * (r[7] - r[5]), 0.5 * (r[2] - r[6]), 0.5 * (r[3] - r[1])};
    double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double c = 0.5 * (r[0] + r[4] + r[8] - 1.0);
    double k = s > 0.0 ? atan2(s, c) / s : 1.0;
    for (int i = 0; i < 3; i++) rv[i] = k * v[i];
}

#endif
