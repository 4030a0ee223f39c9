/* The SysTick period and clock (firmware/port/stm32f4/ks_systick.c): every rate kinsync-fw accepts,
 * at the board's 168 MHz and HSI's 16 MHz, with and without a 1 ms sub-tick limit, split exactly
 * into the fewest sub-ticks a brute-force search finds; hand-worked values; the start sequence; one
 * period per subticks interrupts. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_systick.h"

#define NO_LIMIT 0xFFFFFFFFu

static void test_hand_worked(void **state)
{
    (void)state;
    ks_systick t;
    assert_int_equal(ks_systick_plan(&t, 168000000u, 10000u, NO_LIMIT), 0); /* 100 Hz: 1 680 000 cycles, one interrupt */
    assert_int_equal(t.reload, 1679999u);
    assert_int_equal(t.subticks, 1u);
    assert_int_equal(ks_systick_plan(&t, 168000000u, 10000u, 1000u), 0); /* ten of 1 ms */
    assert_int_equal(t.reload, 167999u);
    assert_int_equal(t.subticks, 10u);
    assert_int_equal(ks_systick_plan(&t, 168000000u, 1000000u, NO_LIMIT), 0); /* 1 Hz: 168e6 > 2^24; 11 does not divide, 12 does */
    assert_int_equal(t.subticks, 12u);
    assert_int_equal(t.reload, 13999999u);
    assert_int_equal(ks_systick_plan(&t, 168000000u, 1000000u, 1000u), 0);
    assert_int_equal(t.subticks, 1000u);
    assert_int_equal(ks_systick_plan(&t, 168000000u, 0u, NO_LIMIT), -1);
    assert_int_equal(ks_systick_plan(&t, 1u, 1u, NO_LIMIT), -1);           /* not a whole number of MHz */
    assert_int_equal(ks_systick_plan(&t, 16000000u, 1000u, 0u), -1);       /* no sub-tick at all */
    assert_int_equal(ks_systick_plan(&t, 1000000u, 4099u, 1u), -1);        /* 4099 sub-ticks of 1 cycle */
}

/* the test's own search: smallest k with cycles / k <= both limits and no remainder */
static uint32_t fewest(uint64_t cycles, uint64_t longest)
{
    for (uint64_t k = 1; k <= cycles; k++)
        if (cycles % k == 0 && cycles / k <= (1u << 24) && cycles / k <= longest) return (uint32_t)k;
    return 0;
}

static void test_every_rate_splits_exactly(void **state)
{
    (void)state;
    static const uint32_t rates[] = {1, 2, 4, 5, 8, 10, 20, 25, 40, 50, 80, 100, 125, 200, 250, 400, 500, 625, 800, 1000};
    static const uint32_t clocks[] = {168000000u, 16000000u};
    static const uint32_t limits_us[] = {NO_LIMIT, 1000u};
    for (unsigned c = 0; c < 2; c++)
        for (unsigned l = 0; l < 2; l++)
            for (unsigned i = 0; i < sizeof rates / sizeof rates[0]; i++) {
                uint32_t period = 1000000u / rates[i];
                uint64_t cycles = (uint64_t)clocks[c] * period / 1000000u;
                ks_systick t;
                assert_int_equal(ks_systick_plan(&t, clocks[c], period, limits_us[l]), 0);
                assert_true(t.reload + 1u <= (1u << 24));
                assert_int_equal((uint64_t)t.subticks * (t.reload + 1u), cycles);
                assert_int_equal(t.subticks, fewest(cycles, (uint64_t)limits_us[l] * (clocks[c] / 1000000u)));
            }
}

static void test_start_and_periods(void **state)
{
    (void)state;
    ks_systick t;
    assert_int_equal(ks_systick_plan(&t, 168000000u, 1000000u, NO_LIMIT), 0);
    ks_systick_regs s = {.CSR = 0, .RVR = 0, .CVR = 123, .CALIB = 0};
    ks_systick_start(&s, &t);
    assert_int_equal(s.RVR, 13999999u);
    assert_int_equal(s.CVR, 0u);
    assert_int_equal(s.CSR, 7u); /* processor clock, interrupt, enable */
    int periods = 0;
    for (int i = 0; i < 36; i++) periods += ks_systick_isr(&t);
    assert_int_equal(periods, 3); /* 36 interrupts of 1/12 s */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_worked),
        cmocka_unit_test(test_every_rate_splits_exactly),
        cmocka_unit_test(test_start_and_periods),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
