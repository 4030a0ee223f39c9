/* bxCAN bit timing (firmware/port/stm32f4/ks_bxcan_timing.c): the CAN_BTR values worked out by hand
 * from RM0090's formula for the F405's 42 MHz APB1, and for every rate against an exhaustive search. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_bxcan_timing.h"

/* 1 Mbit/s at 42 MHz: 14 tq of 1/14 us (BRP 3), sync 1 + TS1 11 + TS2 2: sample point 12/14 = 85.7 %.
 * BTR = SJW-1 (1) << 24 | TS2-1 (1) << 20 | TS1-1 (10) << 16 | BRP-1 (2) = 0x011A0002. */
static void test_one_megabit_at_42_mhz(void **state)
{
    (void)state;
    ks_bxcan_timing t;
    assert_int_equal(ks_bxcan_timing_for(42000000u, 1000000u, &t), 0);
    assert_int_equal(t.brp, 3);
    assert_int_equal(t.ts1, 11);
    assert_int_equal(t.ts2, 2);
    assert_int_equal(t.sjw, 2);
    assert_int_equal(ks_bxcan_btr(&t), 0x011A0002u);
    assert_int_equal(ks_bxcan_sample_permille(&t), 857);
}

static void test_against_exhaustive_search(void **state)
{
    (void)state;
    static const uint32_t clocks[] = {42000000u, 36000000u, 16000000u, 8000000u};
    static const uint32_t rates[] = {1000000u, 800000u, 500000u, 250000u, 125000u, 100000u, 50000u, 20000u, 10000u};
    for (size_t c = 0; c < sizeof clocks / sizeof clocks[0]; c++)
        for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++) {
            /* every BRP, TS1, TS2 the hardware allows; the best distance of the sample point to 87.5 % */
            long best = -1;
            for (long brp = 1; brp <= 1024; brp++)
                for (long ts1 = 1; ts1 <= 16; ts1++)
                    for (long ts2 = 1; ts2 <= 8; ts2++) {
                        long n = 1 + ts1 + ts2;
                        if (n < 8 || (long)clocks[c] != brp * n * (long)rates[r]) continue;
                        long d = labs((2000 * (1 + ts1) + n) / (2 * n) - 875);
                        if (best < 0 || d < best) best = d;
                    }
            ks_bxcan_timing t;
            int rc = ks_bxcan_timing_for(clocks[c], rates[r], &t);
            print_message("%u Hz at %u Hz: %s\n", rates[r], clocks[c], best < 0 ? "none" : "found");
            if (best < 0) {
                assert_int_equal(rc, -1);
                continue;
            }
            assert_int_equal(rc, 0);
            uint32_t n = 1u + t.ts1 + t.ts2;
            assert_int_equal((uint64_t)t.brp * n * rates[r], clocks[c]); /* the exact bit rate */
            assert_int_equal(labs((long)ks_bxcan_sample_permille(&t) - 875), best);
            assert_true(t.ts1 >= 1 && t.ts1 <= 16 && t.ts2 >= 1 && t.ts2 <= 8 && t.sjw <= t.ts2);
        }
}

static void test_impossible_rate(void **state)
{
    (void)state;
    ks_bxcan_timing t;
    assert_int_equal(ks_bxcan_timing_for(42000000u, 999999u, &t), -1);
    assert_int_equal(ks_bxcan_timing_for(42000000u, 0u, &t), -1);
    assert_int_equal(ks_bxcan_timing_for(42000000u, 6000000u, &t), -1); /* under 8 tq per bit */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_megabit_at_42_mhz),
        cmocka_unit_test(test_against_exhaustive_search),
        cmocka_unit_test(test_impossible_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
