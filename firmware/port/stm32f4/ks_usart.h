/* USART set-up for the STM32F405 (RM0090 chapter 30): baud divider and enable; ks_serial.c drives
 * it. Register block by pointer: host-testable. */
#ifndef KS_USART_H
#define KS_USART_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    volatile uint32_t SR, DR, BRR, CR1, CR2, CR3, GTPR;
} ks_usart_regs;

/* BRR for baud from the bus clock pclk_hz, oversampling by 16: the divider pclk / baud rounded to
 * 1/16 (mantissa in bits 15:4, fraction in 3:0). */
uint32_t ks_usart_brr(uint32_t pclk_hz, uint32_t baud);

/* Enables transmitter and receiver at baud, 8N1. */
void ks_usart_init(ks_usart_regs *u, uint32_t pclk_hz, uint32_t baud);

#ifdef __cplusplus
}
#endif

#endif
