/* A USART driven by its interrupt: received bytes into one ring, a TX ring into the data register
 * while TXEIE is on. The main loop writes whole messages or nothing, never waits for the line.
 * A write also pends the interrupt: QEMU 7.2's USART raises none for TXE (its transmit is
 * synchronous, TXE always set), and the handler then moves bytes while the USART takes them. */
#ifndef KS_SERIAL_H
#define KS_SERIAL_H

#include <stdint.h>

#include "ks_ring.h"
#include "ks_shared_count.h"
#include "ks_usart.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_SERIAL_RING 2048u /* bytes each way, a power of two */

typedef struct {
    ks_usart_regs *u;
    ks_ring rx;            /* interrupt -> main loop */
    ks_ring tx;            /* main loop -> interrupt */
    uint8_t rx_buf[KS_SERIAL_RING], tx_buf[KS_SERIAL_RING];
    ks_shared_count rx_overruns; /* counted by the interrupt: bytes the USART lost (ORE) */
    ks_shared_count rx_dropped;  /* counted by the interrupt: bytes refused by a full RX ring */
    void (*pend)(void *ctx); /* makes the USART interrupt run (NVIC set-pending); NULL in a test */
    void *ctx;
} ks_serial;

/* Starts the USART at baud, 8N1, with its receive interrupt. */
void ks_serial_init(ks_serial *s, ks_usart_regs *u, uint32_t pclk_hz, uint32_t baud, void (*pend)(void *ctx), void *ctx);

/* Main loop: is there room for n more bytes to send? */
int ks_serial_room(const ks_serial *s, unsigned n);

/* Main loop: queues n bytes to send, all or none: 0 or -1. */
int ks_serial_write(ks_serial *s, const void *p, unsigned n);

/* Main loop: 1 and the next received byte, 0 if none. */
int ks_serial_getc(ks_serial *s, uint8_t *c);

/* The USART interrupt, one step: 1 when it moved a byte (call it again: the USART may take or hold
 * another), 0 when there is nothing to do. */
int ks_serial_isr(ks_serial *s);

#ifdef __cplusplus
}
#endif

#endif
