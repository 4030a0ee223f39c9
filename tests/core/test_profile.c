/* The sync method's shared progress profile (ks_profile.h): on 10^4 random plans (joint counts, speed and
 * acceleration limits, periods, both profiles) no joint ever exceeds its speed or the acceleration limit,
 * from rest to rest, and the plan takes at most sqrt(2) (its documented acceleration budget split) times
 * the shortest duration of the profile, measured independently from the profile's sampled derivatives. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_profile.h"

static uint32_t rng = 12345u;
static float uniform(float lo, float hi)
{
    rng = rng * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(rng >> 8) / 16777216.0f;
}

/* max |s'| and |s''| of the profile, from finite differences on a fine grid */
static void sampled_peaks(ks_profile p, double *slope, double *curve)
{
    const int n = 20000;
    const double h = 1.0 / n;
    *slope = *curve = 0.0;
    for (int i = 1; i < n; i++) {
        const double u = i * h;
        const double s0 = (double)ks_profile_at(p, (float)(u - h)), s1 = (double)ks_profile_at(p, (float)u),
                     s2 = (double)ks_profile_at(p, (float)(u + h));
        *slope = fmax(*slope, fabs(s2 - s0) / (2 * h));
        *curve = fmax(*curve, fabs(s2 - 2 * s1 + s0) / (h * h));
    }
}

static void test_limits_and_duration(void **state)
{
    (void)state;
    double peak_slope[2], peak_curve[2];
    for (int p = 0; p < 2; p++) sampled_peaks((ks_profile)p, &peak_slope[p], &peak_curve[p]);
    static ks_model m;
    for (int trial = 0; trial < 10000; trial++) {
        const ks_profile prof = (ks_profile)(trial % 2);
        m.n_joints = (uint8_t)(1 + trial % KS_MAX_JOINTS);
        float dq[KS_MAX_JOINTS];
        double t_min = 0.0;
        const float accel = uniform(1.0f, 50.0f), dt = uniform(0.002f, 0.1f);
        const float speed_cap = (trial % 3 == 0) ? uniform(0.05f, 3.0f) : 0.0f;
        const double cap = speed_cap, acc = accel, per = dt;
        for (int j = 0; j < m.n_joints; j++) {
            m.joints[j].max_velocity = uniform(0.1f, 5.0f);
            dq[j] = uniform(-3.0f, 3.0f);
            double v = m.joints[j].max_velocity;
            if (cap > 0.0 && cap < v) v = cap;
            const double d = fabs((double)dq[j]);
            t_min = fmax(t_min, fmax(peak_slope[prof] * d / v, sqrt(peak_curve[prof] * d / acc)));
        }
        /* a linear plant: what is left is always the profile's rest of the way */
        ks_phase ph = {0.0f, 0.0f, 0.0f};
        float last[KS_MAX_JOINTS] = {0};
        int periods = 0;
        while (ph.u < 1.0f) {
            float left[KS_MAX_JOINTS];
            const float left0 = ks_profile_at(prof, 1.0f - (ph.u + ph.u_lo));
            for (int j = 0; j < m.n_joints; j++) left[j] = dq[j] * left0;
            const float k = ks_profile_advance(prof, &m, left, speed_cap, accel, dt, &ph);
            if (!(k > 0.0f && k <= 1.0f)) fail_msg("trial %d period %d: k %g u %.9g lo %g rate %g", trial, periods, (double)k, (double)ph.u, (double)ph.u_lo, (double)ph.rate);
            for (int j = 0; j < m.n_joints; j++) {
                const float step = k * left[j];
                double v = m.joints[j].max_velocity;
                if (cap > 0.0 && cap < v) v = cap;
                const double speed = fabs((double)step) / per, a = fabs((double)(step - last[j])) / (per * per);
                if (!(speed <= v * 1.0001 + 1e-6))
                    fail_msg("trial %d joint %d period %d: speed %g > %g (u %g rate %g k %g dt %g)", trial, j, periods, speed, v, (double)ph.u, (double)ph.rate, (double)k, per);
                if (!(a <= acc * 1.0001 + 1e-3)) fail_msg("trial %d joint %d period %d: accel %g > %g", trial, j, periods, a, acc);
                last[j] = step;
            }
            periods++;
            assert_true(periods <= 10000000);
        }
        for (int j = 0; j < m.n_joints; j++) { /* and to rest after the last period */
            const double a = fabs((double)last[j]) / (per * per);
            if (!(a <= acc * 1.0001 + 1e-3)) fail_msg("trial %d joint %d: stopping accel %g > %g", trial, j, a, acc);
        }
        const double t = periods * per;
        if (!(t <= sqrt(2.0) * t_min * 1.02 + 2.0 * per)) fail_msg("trial %d: %d periods = %g s, shortest %g s", trial, periods, t, t_min);
    }
}

static void test_symmetric_and_at_rest(void **state)
{
    (void)state;
    for (int p = 0; p < 2; p++)
        for (int i = 0; i <= 1000; i++) {
            const float u = (float)i / 1000.0f;
            assert_float_equal(ks_profile_at((ks_profile)p, u) + ks_profile_at((ks_profile)p, 1.0f - u), 1.0f, 1e-6f);
        }
    for (int p = 0; p < 2; p++) {
        assert_float_equal(ks_profile_slope((ks_profile)p, 0.0f), 0.0f, 0.0f);
        assert_float_equal(ks_profile_slope((ks_profile)p, 1.0f), 0.0f, 0.0f);
    }
}

/* the span against the same difference in double, for steps from 1e-9 to 0.5 of the phase */
static void test_span(void **state)
{
    (void)state;
    for (int p = 0; p < 2; p++)
        for (int i = 0; i < 10000; i++) {
            const float u = uniform(0.0f, 0.5f), du = powf(10.0f, uniform(-9.0f, -0.3f));
            double a = u, b = (double)u + (double)du, sa, sb;
            if (p == KS_PROFILE_COSINE) { /* (1 - cos(pi u)) / 2 as sin^2(pi u / 2): no cancellation near 0 */
                sa = pow(sin(0.5 * 3.14159265358979323846 * a), 2);
                sb = pow(sin(0.5 * 3.14159265358979323846 * b), 2);
            } else {
                sa = a * a * a * (10 + a * (-15 + 6 * a));
                sb = b * b * b * (10 + b * (-15 + 6 * b));
            }
            const double want = sb - sa, got = (double)ks_profile_span((ks_profile)p, u, du);
            if (!(fabs(got - want) <= 4e-6 * fabs(want) + 1e-30)) fail_msg("span(%g, %g): %g, want %g", (double)u, (double)du, got, want);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limits_and_duration),
        cmocka_unit_test(test_symmetric_and_at_rest),
        cmocka_unit_test(test_span),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
