/* kinsync-stm32f405: for now the boot banner on USART1 (PA9 TX, PA10 RX, 115200 8N1) from the reset
 * clock; the control loop on bxCAN (and on SLCAN in the QEMU build) comes next. */
#include <stdint.h>

#include "ks_usart.h"

#define RCC_AHB1ENR (*(volatile uint32_t *)0x40023830u)
#define RCC_APB2ENR (*(volatile uint32_t *)0x40023844u)
#define GPIOA_MODER (*(volatile uint32_t *)0x40020000u)
#define GPIOA_AFRH (*(volatile uint32_t *)0x40020024u)
#define USART1 ((ks_usart_regs *)0x40011000u)
#define HSI_HZ 16000000u /* the clock after reset: APB2 = HSI */

static void usart1_pins(void)
{
    RCC_AHB1ENR |= 1u << 0; /* GPIOA */
    RCC_APB2ENR |= 1u << 4; /* USART1 */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18);   /* PA9, PA10: alternate function */
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);     /* AF7: USART1 */
}

int main(void)
{
    usart1_pins();
    ks_usart_init(USART1, HSI_HZ, 115200u);
    static const char banner[] = "kinsync-stm32f405: boot\r\n";
    ks_usart_write(USART1, banner, sizeof banner - 1);
    for (;;) {
    }
}
