/* The microsecond clock on TIM2 (firmware/port/stm32f4/ks_usclock.c) on a register model: the
 * register offsets of RM0090 18.4, the prescaler for the board's 84 MHz, HSI's 16 MHz and QEMU's
 * 1 GHz, the full 32-bit reload, the update event that loads the prescaler, and refused clocks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_usclock.h"

static void test_layout(void **state)
{
    (void)state;
    assert_int_equal(offsetof(ks_tim_regs, EGR), 0x14);
    assert_int_equal(offsetof(ks_tim_regs, CNT), 0x24);
    assert_int_equal(offsetof(ks_tim_regs, PSC), 0x28);
    assert_int_equal(offsetof(ks_tim_regs, ARR), 0x2C);
}

static void test_start(void **state)
{
    (void)state;
    static const struct {
        uint32_t hz, psc;
    } cases[] = {{84000000u, 83u}, {16000000u, 15u}, {1000000000u, 999u}, {1000000u, 0u}};
    for (unsigned i = 0; i < 4; i++) {
        ks_tim_regs t = {.CNT = 1234u};
        assert_int_equal(ks_usclock_start(&t, cases[i].hz), 0);
        assert_int_equal(t.PSC, cases[i].psc);
        assert_int_equal(t.ARR, 0xFFFFFFFFu);
        assert_int_equal(t.CNT, 0u);
        assert_int_equal(t.EGR, 1u);
        assert_int_equal(t.CR1, 1u);
        t.CNT = 777u;
        assert_int_equal(ks_usclock_now(&t), 777u);
    }
    ks_tim_regs t = {0};
    assert_int_equal(ks_usclock_start(&t, 84500000u), -1); /* not a whole number of MHz */
    assert_int_equal(ks_usclock_start(&t, 999999u), -1);
    assert_int_equal(t.CR1, 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_start),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
