/* USART baud divider (firmware/port/stm32f4/ks_usart.c) against RM0090's table 136 (oversampling by
 * 16), and the enable bits. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_usart.h"

static void test_brr_matches_rm0090(void **state)
{
    (void)state;
    /* USARTDIV from the table as mantissa.fraction/16: 84 MHz 115.2 kbps 45.5625 (45, 9); 9.6 kbps
     * 546.875 (546, 14); 42 MHz 115.2 kbps 22.8125 (22, 13); 16 MHz (HSI) 115.2 kbps 8.6875 (8, 11) */
    assert_int_equal(ks_usart_brr(84000000u, 115200u), 45u << 4 | 9u);
    assert_int_equal(ks_usart_brr(84000000u, 9600u), 546u << 4 | 14u);
    assert_int_equal(ks_usart_brr(42000000u, 115200u), 22u << 4 | 13u);
    assert_int_equal(ks_usart_brr(16000000u, 115200u), 8u << 4 | 11u);
}

static void test_init(void **state)
{
    (void)state;
    ks_usart_regs u = {.SR = 0xC0u}; /* reset: TXE, TC */
    ks_usart_init(&u, 16000000u, 115200u);
    assert_int_equal(u.CR1, (1u << 13) | (1u << 3) | (1u << 2)); /* UE, TE, RE; 8N1 */
    assert_int_equal(u.BRR, 0x8Bu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_brr_matches_rm0090),
        cmocka_unit_test(test_init),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
