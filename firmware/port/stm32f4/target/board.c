/* What both images' boards share: USART1 on PA9 (TX) and PA10 (RX), AF7, as an interrupt-driven
 * serial line (the console, or in the QEMU build the SLCAN bus too). */
#include "board.h"

#define GPIOA_MODER (*(volatile uint32_t *)0x40020000u)
#define GPIOA_AFRH (*(volatile uint32_t *)0x40020024u)
#define USART1_IRQ 37u

ks_serial ks_board_usart1;

void ks_usart1_handler(void);
void ks_usart1_handler(void)
{
    while (ks_serial_isr(&ks_board_usart1)) {
    }
}

static void pend_usart1(void *ctx)
{
    (void)ctx;
    ks_nvic_pend(USART1_IRQ);
}

ks_serial *ks_board_usart1_start(const ks_clocks *clk, uint32_t baud)
{
    KS_RCC->AHB1ENR |= 1u << 0; /* GPIOA */
    KS_RCC->APB2ENR |= 1u << 4; /* USART1 */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18); /* PA9, PA10: alternate function */
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);   /* AF7: USART1 */
    ks_serial_init(&ks_board_usart1, KS_USART1, clk->apb2_hz, baud, pend_usart1, 0);
    ks_nvic_enable(USART1_IRQ);
    return &ks_board_usart1;
}
