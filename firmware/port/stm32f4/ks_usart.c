#include "ks_usart.h"

#define CR1_UE (1u << 13)
#define CR1_TE (1u << 3)
#define CR1_RE (1u << 2)

uint32_t ks_usart_brr(uint32_t pclk_hz, uint32_t baud)
{
    return (uint32_t)(((uint64_t)pclk_hz + baud / 2u) / baud); /* pclk / baud = 16 x USARTDIV: its 12.4 form */
}

void ks_usart_init(ks_usart_regs *u, uint32_t pclk_hz, uint32_t baud)
{
    u->CR1 = 0;
    u->BRR = ks_usart_brr(pclk_hz, baud);
    u->CR1 = CR1_UE | CR1_TE | CR1_RE;
}
