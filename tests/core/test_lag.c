/* The drive response estimate of the sync method's lag compensation (ks_lag.h): it finds a first-order
 * drive's and a late (dead-time) drive's share a within 2 % and which model it is, trusts nothing from
 * frozen, reversed or noisy feedback, and its gain stays within [1, KS_LAG_GAIN_MAX] and its prediction
 * between the feedback and the last command on any finite input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_lag.h"

static uint32_t rng = 777u;
static float uniform(float lo, float hi)
{
    rng = rng * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(rng >> 8) / 16777216.0f;
}

enum drive { FIRST_ORDER, LATE, FROZEN, REVERSED, NOISE };

/* n periods of a drive of share a on joint 0 under random commands around the feedback */
static void run(ks_lag *l, enum drive d, float a, int n)
{
    float q = 0.3f, c_prev = 0.3f, c_prev2 = 0.3f;
    for (int k = 0; k < n; k++) {
        ks_lag_observe(l, 1, &q);
        const float c = q + uniform(-0.01f, 0.01f);
        ks_lag_sent(l, 1, &c);
        c_prev2 = c_prev;
        c_prev = c;
        switch (d) {
        case FIRST_ORDER: q += a * (c - q); break;
        case LATE: q += a * (c_prev2 - q); break;
        case FROZEN: break;
        case REVERSED: q -= a * (c - q); break;
        case NOISE: q = 0.3f + uniform(-0.1f, 0.1f); break;
        }
    }
}

static void test_finds_the_share_and_the_model(void **state)
{
    (void)state;
    for (int i = 0; i < 200; i++) {
        const float a = uniform(0.3f, 1.0f);
        for (int late = 0; late < 2; late++) {
            ks_lag l;
            ks_lag_reset(&l);
            run(&l, late ? LATE : FIRST_ORDER, a, 60);
            const ks_lag_fit f = ks_lag_fit_of(&l, 0);
            if (a < 0.99f) assert_int_equal(f.late, late);
            const float want = 1.0f / a;
            if (!(fabsf(f.gain - want) <= 0.02f * want)) fail_msg("a %g late %d: gain %g, want %g", (double)a, late, (double)f.gain, (double)want);
        }
    }
}

static void test_untrusted_feedback_is_not_compensated(void **state)
{
    (void)state;
    const enum drive bad[] = {FROZEN, REVERSED, NOISE};
    for (int b = 0; b < 3; b++) {
        ks_lag l;
        ks_lag_reset(&l);
        run(&l, FIRST_ORDER, 0.5f, 60); /* first a good estimate, then the feedback goes bad */
        run(&l, bad[b], 0.5f, 200);
        const ks_lag_fit f = ks_lag_fit_of(&l, 0);
        if (!(f.gain == 1.0f)) fail_msg("drive %d: gain %g after bad feedback", b, (double)f.gain);
        assert_float_equal(ks_lag_predict(&l, 0, 0.25f), 0.25f, 0.0f);
    }
}

static void test_bounded_on_any_input(void **state)
{
    (void)state;
    ks_lag l;
    ks_lag_reset(&l);
    for (int k = 0; k < 100000; k++) {
        const float q = uniform(-3.0f, 3.0f) * ((k % 7 == 0) ? 1e-4f : 1.0f);
        ks_lag_observe(&l, 1, &q);
        const ks_lag_fit f = ks_lag_fit_of(&l, 0);
        assert_true(f.gain >= 1.0f && f.gain <= KS_LAG_GAIN_MAX);
        const float p = ks_lag_predict(&l, 0, q), c1 = l.c1[0];
        assert_true(isfinite(p) && p >= fminf(q, c1) - 1e-6f && p <= fmaxf(q, c1) + 1e-6f);
        const float c = q + uniform(-0.5f, 0.5f);
        ks_lag_sent(&l, 1, &c);
        if (k % 1000 == 999) ks_lag_break(&l);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_finds_the_share_and_the_model),
        cmocka_unit_test(test_untrusted_feedback_is_not_compensated),
        cmocka_unit_test(test_bounded_on_any_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
