/* Clock tree and reset cause (firmware/port/stm32f4/ks_rcc.c) on an RCC model in RAM: ready bits
 * follow their enable bits only for the oscillators the model says work, SWS follows SW. Register
 * values worked out by hand from RM0090 7.3; an RCC reading all zero (QEMU's) is reported as such. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_rcc.h"

typedef struct {
    ks_rcc_regs r;
    uint32_t acr;
    int hse_works, pll_works, switch_works;
} model;

static void settle(void *ctx)
{
    model *m = ctx;
    uint32_t cr = m->r.CR;
    cr = (m->hse_works && (cr & (1u << 16))) ? cr | (1u << 17) : cr & ~(1u << 17);
    cr = (m->pll_works && (cr & (1u << 24))) ? cr | (1u << 25) : cr & ~(1u << 25);
    m->r.CR = cr;
    if (m->switch_works) m->r.CFGR = (m->r.CFGR & ~0xCu) | (m->r.CFGR & 3u) << 2;
}

static ks_clocks run(model *m, uint32_t hse_hz, int hse, int pll, int sw)
{
    memset(m, 0, sizeof *m);
    m->r.CR = 0x83u; /* reset: HSION, HSIRDY, trim 16 */
    m->hse_works = hse;
    m->pll_works = pll;
    m->switch_works = sw;
    ks_rcc_wait w = {settle, m};
    return ks_rcc_clock_init(&m->r, &m->acr, hse_hz, &w);
}

static void assert_clocks(ks_clocks c, ks_clock_source source, uint32_t sys, uint32_t apb1, uint32_t apb2, uint32_t tim)
{
    assert_int_equal(c.source, source);
    assert_int_equal(c.sysclk_hz, sys);
    assert_int_equal(c.apb1_hz, apb1);
    assert_int_equal(c.apb2_hz, apb2);
    assert_int_equal(c.apb1_timer_hz, tim); /* RM0090 6.2: x2 when the APB1 prescaler is not 1 */
}

static void test_register_layout(void **state)
{
    (void)state;
    assert_int_equal(offsetof(ks_rcc_regs, CFGR), 0x08);
    assert_int_equal(offsetof(ks_rcc_regs, AHB1ENR), 0x30);
    assert_int_equal(offsetof(ks_rcc_regs, APB1ENR), 0x40);
    assert_int_equal(offsetof(ks_rcc_regs, APB2ENR), 0x44);
    assert_int_equal(offsetof(ks_rcc_regs, CSR), 0x74);
}

static void test_pll_from_an_8_mhz_crystal(void **state)
{
    (void)state;
    static model m;
    assert_clocks(run(&m, 8000000u, 1, 1, 1), KS_CLOCK_PLL_HSE, 168000000u, 42000000u, 84000000u, 84000000u);
    /* PLLM 8, PLLN 336, PLLP /2 (00), PLLSRC HSE, PLLQ 7 */
    assert_int_equal(m.r.PLLCFGR, 0x07405408u);
    /* PPRE2 /2 (100), PPRE1 /4 (101), HPRE /1, SW PLL, SWS PLL (set by the model) */
    assert_int_equal(m.r.CFGR, 0x940Au);
    assert_int_equal(m.acr, 0x705u); /* 5 wait states, prefetch, I cache, D cache */
    assert_int_equal(m.r.CR & ((1u << 16) | (1u << 24)), (1u << 16) | (1u << 24));
}

static void test_pll_from_a_25_mhz_crystal(void **state)
{
    (void)state;
    static model m;
    ks_clocks c = run(&m, 25000000u, 1, 1, 1);
    assert_int_equal(c.source, KS_CLOCK_PLL_HSE);
    assert_int_equal(m.r.PLLCFGR & 0x3Fu, 25u);
}

static void test_dead_crystal_falls_back_to_hsi_pll(void **state)
{
    (void)state;
    static model m;
    assert_clocks(run(&m, 8000000u, 0, 1, 1), KS_CLOCK_PLL_HSI, 168000000u, 42000000u, 84000000u, 84000000u);
    assert_int_equal(m.r.PLLCFGR, 0x07005410u); /* PLLM 16, PLLSRC HSI */
    assert_int_equal(m.r.CR & (1u << 16), 0);   /* HSE switched off again */
    /* no crystal configured, or one the PLL cannot divide to 1 MHz: HSI, HSE never touched */
    const uint32_t bad[] = {0, 3000000u, 27000000u, 8500000u};
    for (unsigned i = 0; i < 4; i++) {
        assert_int_equal(run(&m, bad[i], 1, 1, 1).source, KS_CLOCK_PLL_HSI);
        assert_int_equal(m.r.CR & (1u << 16), 0);
    }
}

static void test_nothing_ready_is_hsi_alone(void **state)
{
    (void)state;
    static model m;
    assert_clocks(run(&m, 8000000u, 0, 0, 0), KS_CLOCK_HSI, 16000000u, 16000000u, 16000000u, 16000000u);
    assert_int_equal(m.r.CR & ((1u << 16) | (1u << 24)), 0); /* HSE and PLL off */
    assert_int_equal(m.r.CFGR, 0);                          /* still on HSI, no prescalers */
    assert_int_equal(m.acr, 0);                             /* wait states untouched */
    /* a PLL that locks but a switch that never shows: back on HSI */
    assert_clocks(run(&m, 8000000u, 1, 1, 0), KS_CLOCK_HSI, 16000000u, 16000000u, 16000000u, 16000000u);
    assert_int_equal(m.r.CFGR, 0);
}

static void test_an_rcc_reading_zero_is_an_emulator(void **state)
{
    (void)state;
    static model m;
    memset(&m, 0, sizeof m); /* CR 0: HSI neither on nor ready, which a running chip cannot be */
    ks_rcc_wait w = {settle, &m};
    assert_clocks(ks_rcc_clock_init(&m.r, &m.acr, 8000000u, &w), KS_CLOCK_NO_RCC, 168000000u, 42000000u, 84000000u, 1000000000u);
    assert_int_equal(m.r.CR, 0); /* nothing switched on */
    assert_int_equal(m.r.CFGR, 0);
}

static void test_reset_cause(void **state)
{
    (void)state;
    static const struct {
        uint32_t csr;
        const char *cause;
    } cases[] = {
        {0, "none recorded"},
        {1u << 26, "pin"},
        {(1u << 27) | (1u << 26) | (1u << 25), "power-on"},
        {(1u << 25) | (1u << 26), "brown-out"},
        {(1u << 29) | (1u << 26), "watchdog"},
        {(1u << 28) | (1u << 26), "software"},
        {(1u << 30) | (1u << 26), "window watchdog"},
        {(1u << 31) | (1u << 26), "low-power"},
    };
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ks_rcc_regs r;
        memset(&r, 0, sizeof r);
        r.CSR = cases[i].csr;
        assert_string_equal(ks_rcc_reset_cause(&r), cases[i].cause);
        assert_true(r.CSR & (1u << 24)); /* RMVF written: flags cleared for the next reset */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_register_layout),
        cmocka_unit_test(test_pll_from_an_8_mhz_crystal),
        cmocka_unit_test(test_pll_from_a_25_mhz_crystal),
        cmocka_unit_test(test_dead_crystal_falls_back_to_hsi_pll),
        cmocka_unit_test(test_nothing_ready_is_hsi_alone),
        cmocka_unit_test(test_an_rcc_reading_zero_is_an_emulator),
        cmocka_unit_test(test_reset_cause),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
