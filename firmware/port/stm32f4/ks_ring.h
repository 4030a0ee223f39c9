/* A lock-free ring of fixed-size items for one producer and one consumer (an interrupt and the
 * main loop): CAN frames between bxCAN and the loop, bytes between a USART and the loop. Indices
 * only ever grow (free-running uint32, wrap-safe), each side writes only its own; a full ring
 * refuses what does not fit and counts it. The storage belongs to the caller. */
#ifndef KS_RING_H
#define KS_RING_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint8_t *items;
    uint32_t item_size;
    uint32_t capacity;       /* items, a power of two */
    volatile uint32_t head;  /* written by the producer only: items put */
    volatile uint32_t tail;  /* written by the consumer only: items taken */
    uint32_t dropped;        /* producer: items refused because they did not fit */
} ks_ring;

/* storage holds capacity items of item_size bytes; capacity is a power of two. */
void ks_ring_init(ks_ring *r, void *storage, uint32_t item_size, uint32_t capacity);

/* Items waiting (either side may ask). */
uint32_t ks_ring_count(const ks_ring *r);

/* Producer: room for n more items? */
int ks_ring_room(const ks_ring *r, uint32_t n);

/* Producer: queues n items, all or none: 0, or -1 (and dropped + n) when they do not fit. */
int ks_ring_put(ks_ring *r, const void *items, uint32_t n);

/* Consumer: 1 and the next item copied to *item, 0 when empty. */
int ks_ring_take(ks_ring *r, void *item);

#ifdef __cplusplus
}
#endif

#endif
