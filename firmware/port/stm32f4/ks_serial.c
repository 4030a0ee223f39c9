#include "ks_serial.h"

#define SR_ORE (1u << 3)
#define SR_RXNE (1u << 5)
#define SR_TXE (1u << 7)
#define CR1_RXNEIE (1u << 5)
#define CR1_TXEIE (1u << 7)

void ks_serial_init(ks_serial *s, ks_usart_regs *u, uint32_t pclk_hz, uint32_t baud, void (*pend)(void *ctx), void *ctx)
{
    s->u = u;
    s->pend = pend;
    s->ctx = ctx;
    KS_RING_INIT(&s->rx, s->rx_buf, KS_SERIAL_RING);
    KS_RING_INIT(&s->tx, s->tx_buf, KS_SERIAL_RING);
    atomic_init(&s->rx_overruns, 0u);
    atomic_init(&s->rx_dropped, 0u);
    ks_usart_init(u, pclk_hz, baud);
    u->CR1 |= CR1_RXNEIE;
}

int ks_serial_room(const ks_serial *s, unsigned n) { return ks_ring_room(&s->tx, n); }

int ks_serial_write(ks_serial *s, const void *p, unsigned n)
{
    if (ks_ring_put(&s->tx, p, n) != 0) return -1;
    /* the interrupt clears TXEIE only with the ring empty, never between the put and this */
    s->u->CR1 |= CR1_TXEIE;
    if (s->pend) s->pend(s->ctx);
    return 0;
}

int ks_serial_getc(ks_serial *s, uint8_t *c) { return ks_ring_take(&s->rx, c); }

int ks_serial_isr(ks_serial *s)
{
    ks_usart_regs *u = s->u;
    uint32_t sr = u->SR;
    int moved = 0;
    if (sr & (SR_RXNE | SR_ORE)) { /* reading DR clears both */
        uint8_t c = (uint8_t)u->DR;
        if (sr & SR_ORE) ks_shared_count_add(&s->rx_overruns, 1u);
        if (ks_ring_put(&s->rx, &c, 1u) != 0) ks_shared_count_add(&s->rx_dropped, 1u);
        moved = 1;
    }
    if ((u->CR1 & CR1_TXEIE) && (sr & SR_TXE)) {
        uint8_t c;
        if (ks_ring_take(&s->tx, &c)) {
            u->DR = c;
            moved = 1;
        } else {
            u->CR1 &= ~CR1_TXEIE;
        }
    }
    return moved;
}
