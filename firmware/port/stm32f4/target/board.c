/* What both images' boards share: USART1's pins. */
#include "board.h"

#define GPIOA_MODER (*(volatile uint32_t *)0x40020000u)
#define GPIOA_AFRH (*(volatile uint32_t *)0x40020024u)

void ks_board_usart1_pins(void)
{
    KS_RCC->AHB1ENR |= 1u << 0; /* GPIOA */
    KS_RCC->APB2ENR |= 1u << 4; /* USART1 */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18); /* PA9, PA10: alternate function */
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);   /* AF7: USART1 */
}
