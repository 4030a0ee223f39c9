/* kinsync-stm32f405: for now the clock tree, the boot banner on USART1 (PA9 TX, PA10 RX, 115200 8N1:
 * reset cause and the clock reached) and the 100 Hz period from SysTick, reported every 100 periods.
 * The control loop on bxCAN (and on SLCAN in the QEMU build) comes next. */
#include <stdint.h>

#include "ks_rcc.h"
#include "ks_systick.h"
#include "ks_usart.h"

#ifndef KS_HSE_HZ
#define KS_HSE_HZ 8000000u /* the board's crystal; make firmware HSE_HZ=... for another */
#endif

#define RCC ((ks_rcc_regs *)0x40023800u)
#define FLASH_ACR ((volatile uint32_t *)0x40023C00u)
#define GPIOA_MODER (*(volatile uint32_t *)0x40020000u)
#define GPIOA_AFRH (*(volatile uint32_t *)0x40020024u)
#define USART1 ((ks_usart_regs *)0x40011000u)
#define SYSTICK ((ks_systick_regs *)0xE000E010u)
#define PERIOD_US 10000u

static ks_systick period;
static volatile uint32_t periods; /* written by the interrupt only */

void ks_systick_handler(void);
void ks_systick_handler(void)
{
    if (ks_systick_isr(&period)) periods = periods + 1u;
}

static void usart1_pins(void)
{
    RCC->AHB1ENR |= 1u << 0; /* GPIOA */
    RCC->APB2ENR |= 1u << 4; /* USART1 */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18); /* PA9, PA10: alternate function */
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);   /* AF7: USART1 */
}

static void put(const char *s)
{
    unsigned n = 0;
    while (s[n]) n++;
    ks_usart_write(USART1, s, n);
}

static void put_uint(uint32_t v)
{
    char b[11];
    unsigned i = sizeof b;
    do {
        b[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v && i);
    ks_usart_write(USART1, &b[i], (unsigned)(sizeof b - i));
}

int main(void)
{
    const char *reset = ks_rcc_reset_cause(RCC);
    ks_clocks clk = ks_rcc_clock_init(RCC, FLASH_ACR, KS_HSE_HZ, 0);
    usart1_pins();
    ks_usart_init(USART1, clk.apb2_hz, 115200u);
    put("kinsync-stm32f405: boot (reset: ");
    put(reset);
    put("; clock: ");
    put(ks_clock_source_name(clk.source));
    put(", ");
    put_uint(clk.sysclk_hz / 1000000u);
    put(" MHz)\r\n");
    if (ks_systick_plan(&period, clk.sysclk_hz, PERIOD_US) != 0) {
        put("kinsync-stm32f405: no SysTick period for this clock\r\n");
        for (;;) {
        }
    }
    ks_systick_start(SYSTICK, &period);
    for (uint32_t reported = 0;;) {
        if (periods - reported < 100u) continue;
        reported += 100u;
        put("kinsync-stm32f405: periods ");
        put_uint(reported);
        put("\r\n");
    }
}
