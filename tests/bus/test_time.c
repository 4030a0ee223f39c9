/* firmware/bus/ks_time.h: elapsed and offset across the 2^32 us wrap, ages that count up, saturate
 * and never go back, for spans of 2^31 - 1, 2^31 and 2^32 + 5 us. Truth: the same spans in 64-bit
 * arithmetic on an unwrapped clock. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_time.h"

#define WRAP 4294967296ull /* 2^32 */

/* the 32-bit clock reading of an unwrapped 64-bit instant */
static uint32_t clk(uint64_t t) { return (uint32_t)(t % WRAP); }

/* starts just before the wrap, so the spans below cross it */
static const uint64_t T0 = WRAP - 1000u;

static void test_elapsed_across_wrap(void **state)
{
    (void)state;
    const uint64_t spans[] = {0, 1, 999, 1000, 1001, 0x7FFFFFFFull, 0x80000000ull, WRAP - 1};
    for (unsigned i = 0; i < sizeof spans / sizeof spans[0]; i++)
        assert_int_equal(ks_time_elapsed(clk(T0), clk(T0 + spans[i])), spans[i]);
}

static void test_offset_signed(void **state)
{
    (void)state;
    const int64_t offs[] = {0, 1, -1, 1000, -1000, 1001, -1001, INT32_MAX, -(int64_t)INT32_MAX, INT32_MIN};
    for (unsigned i = 0; i < sizeof offs / sizeof offs[0]; i++) {
        uint64_t b = T0 + 0x90000000ull, a = (uint64_t)((int64_t)b + offs[i]);
        assert_int_equal(ks_time_offset(clk(a), clk(b)), offs[i]);
    }
}

/* An age updated every step_us over span_us equals the span (or saturates), at every step. */
static void age_over(uint64_t span_us, uint64_t step_us)
{
    ks_age a;
    ks_age_restart(&a, clk(T0), 0);
    uint32_t last = 0;
    for (uint64_t t = 0; t <= span_us; t += step_us) {
        uint32_t got = ks_age_update(&a, clk(T0 + t));
        uint64_t want = t > KS_AGE_MAX ? KS_AGE_MAX : t;
        assert_int_equal(got, want);
        assert_true(got >= last);
        last = got;
    }
}

static void test_age_counts_past_the_wrap(void **state)
{
    (void)state;
    age_over(0x7FFFFFFFull, 0x7FFFFFFFull);      /* 2^31 - 1 in one step */
    age_over(0x80000000ull, 0x40000000ull);      /* 2^31 in two */
    age_over(WRAP + 5u, 100000000ull);           /* 2^32 + 5 in 100 s steps: saturates, stays there */
    age_over(3u * WRAP, 1000000000ull);          /* several wraps */
}

/* The failure the helpers exist for: (int32_t)(now - stamp) turns negative after 2^31 us, so a
 * pose that old looked fresh. An age that reached a limit stays over it however long one waits. */
static void test_age_never_fresh_again(void **state)
{
    (void)state;
    const uint32_t limit = 200000u;
    const uint64_t waits[] = {0x7FFFFFFFull, 0x80000000ull, WRAP, WRAP + 5u, 5u * WRAP + 123u};
    for (unsigned i = 0; i < sizeof waits / sizeof waits[0]; i++) {
        ks_age a;
        ks_age_restart(&a, clk(T0), 0);
        assert_false(ks_age_reached(&a, clk(T0 + limit - 1u), limit));
        for (uint64_t t = limit; t <= waits[i]; t += 10000000u)  /* a poll every 10 s */
            assert_true(ks_age_reached(&a, clk(T0 + t), limit));
        assert_true(ks_age_reached(&a, clk(T0 + waits[i]), limit));
        /* the hand-written check it replaces says fresh at some of these waits */
        if (waits[i] == 0x80000000ull) assert_true((int32_t)(clk(T0 + waits[i]) - clk(T0)) <= (int32_t)limit);
    }
}

static void test_age_instant_before_update_adds_nothing(void **state)
{
    (void)state;
    ks_age a;
    ks_age_restart(&a, clk(T0 + 5000u), 300u);
    assert_int_equal(ks_age_at(&a, clk(T0 + 4000u)), 300u);   /* a frame stamped before the last poll */
    assert_int_equal(ks_age_update(&a, clk(T0 + 4000u)), 300u);
    assert_int_equal(a.at_us, clk(T0 + 5000u));               /* the update instant did not move back */
    assert_int_equal(ks_age_update(&a, clk(T0 + 6000u)), 1300u);
    ks_age_restart(&a, clk(T0), KS_AGE_MAX - 5u);
    assert_int_equal(ks_age_at(&a, clk(T0 + 10u)), KS_AGE_MAX);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_elapsed_across_wrap),
        cmocka_unit_test(test_offset_signed),
        cmocka_unit_test(test_age_counts_past_the_wrap),
        cmocka_unit_test(test_age_never_fresh_again),
        cmocka_unit_test(test_age_instant_before_update_adds_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
