/* The SysTick period and clock (firmware/port/stm32f4/ks_systick.c): every rate kinsync-fw accepts,
 * at the board's 168 MHz and HSI's 16 MHz, with and without a 1 ms sub-tick limit, split exactly
 * into the fewest sub-ticks a brute-force search finds; hand-worked values; the start sequence; one
 * period per subticks interrupts; the microsecond clock against a counter model, cycle by cycle
 * around reloads, including a reload whose interrupt is still pending. */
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
    assert_int_equal(t.mhz, 168u);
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

/* A SysTick counting CPU cycles: after c cycles from the start the counter reads reload - (c mod
 * (reload + 1)) and c / (reload + 1) interrupts are due; the model takes them all, or all but the
 * last (left pending, PENDSTSET set). The clock must read c / mhz microseconds. */
static uint32_t clock_at(ks_systick *t, ks_systick_regs *s, uint32_t *icsr, uint64_t c, int leave_pending)
{
    uint64_t span = t->reload + 1u, due = c / span;
    if (leave_pending && due == 0) leave_pending = 0;
    while (t->ticks < due - (uint64_t)leave_pending) ks_systick_isr(t);
    s->CVR = (uint32_t)(t->reload - c % span);
    *icsr = leave_pending ? KS_SYSTICK_ICSR_PENDSTSET : 0u;
    return ks_systick_now_us(t, s, icsr);
}

static void test_clock(void **state)
{
    (void)state;
    /* 100 Hz in 1 ms sub-ticks at both clocks; 1 Hz in twelve sub-ticks of 83 333 1/3 us */
    static const struct {
        uint32_t hz, period_us, max_us, ticks;
    } cases[] = {{168000000u, 10000u, 1000u, 3000u}, {16000000u, 10000u, 1000u, 3000u}, {168000000u, 1000000u, NO_LIMIT, 36u}};
    for (unsigned k = 0; k < 3; k++) {
        ks_systick t;
        assert_int_equal(ks_systick_plan(&t, cases[k].hz, cases[k].period_us, cases[k].max_us), 0);
        ks_systick_regs s = {0};
        uint32_t icsr = 0;
        uint64_t span = t.reload + 1u, mhz = cases[k].hz / 1000000u;
        for (uint64_t tick = 0; tick < cases[k].ticks; tick++) { /* the cycles on both sides of every reload */
            const ks_systick before_reload = t;
            for (uint64_t d = 0; d < 3; d++) {
                uint64_t c = tick * span + span - 1u + d; /* the last cycle, the reload, the first after */
                if (d > 0) { /* the interrupt of this reload still pending */
                    ks_systick pending = before_reload;
                    assert_int_equal(clock_at(&pending, &s, &icsr, c, 1), (uint32_t)(c / mhz));
                }
                assert_int_equal(clock_at(&t, &s, &icsr, c, 0), (uint32_t)(c / mhz));
            }
        }
        for (uint64_t c = cases[k].ticks * span; c < cases[k].ticks * span + span; c += 997) /* inside a sub-tick */
            assert_int_equal(clock_at(&t, &s, &icsr, c, 0), (uint32_t)(c / mhz));
    }
}

/* 2^32 us (71 minutes) and beyond: the clock wraps as a uint32_t, no jump */
static void test_clock_wraps(void **state)
{
    (void)state;
    ks_systick t;
    assert_int_equal(ks_systick_plan(&t, 168000000u, 40000u, 1000u), 0);
    ks_systick_regs s = {0};
    uint32_t icsr = 0;
    t.ticks = 0xFFFFFFF0u; /* the count wraps too: only its change matters */
    t.base_us = 0xFFFFFF00u;
    s.CVR = t.reload; /* just reloaded */
    uint32_t before = ks_systick_now_us(&t, &s, &icsr);
    for (int i = 0; i < 40; i++) ks_systick_isr(&t);
    s.CVR = t.reload;
    assert_int_equal((uint32_t)(ks_systick_now_us(&t, &s, &icsr) - before), 40000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_worked),
        cmocka_unit_test(test_every_rate_splits_exactly),
        cmocka_unit_test(test_start_and_periods),
        cmocka_unit_test(test_clock),
        cmocka_unit_test(test_clock_wraps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
