/* A lock-free ring of fixed-size items for one producer and one consumer (an interrupt and the
 * main loop): CAN frames between bxCAN and the loop, bytes between a USART and the loop. Indices
 * only ever grow (free-running uint32, wrap-safe), each side writes only its own, as a C11 atomic:
 * a side publishes with a release store after its item copies, the other reads it with an acquire
 * load before touching the items (tests/stm32f4/test_ring_threads.c runs both sides under TSan).
 * A full ring refuses what does not fit and counts it. The storage belongs to the caller. */
#ifndef KS_RING_H
#define KS_RING_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint8_t *items;
    uint32_t item_size;
    uint32_t capacity;      /* items, a power of two */
    _Atomic uint32_t head;  /* written by the producer only: items put */
    _Atomic uint32_t tail;  /* written by the consumer only: items taken */
    uint32_t dropped;       /* producer: items refused because they did not fit */
} ks_ring;

/* Starts ring r on the array storage of capacity items, checked when compiled: capacity is a power
 * of two (the indices are masked, not divided) and storage holds exactly that many items. */
#define KS_RING_INIT(r, storage, capacity)                                                                          \
    do {                                                                                                            \
        _Static_assert((capacity) > 0u && ((capacity) & ((capacity) - 1u)) == 0u, "ring capacity: a power of two"); \
        _Static_assert(sizeof(storage) == (capacity) * sizeof (storage)[0], "ring storage: capacity items");        \
        ks_ring_init((r), (storage), sizeof (storage)[0], (capacity));                                              \
    } while (0)

/* Use KS_RING_INIT: it checks the capacity. */
void ks_ring_init(ks_ring *r, void *storage, uint32_t item_size, uint32_t capacity);

/* Items waiting (either side may ask; a count only, nothing is read on the strength of it). */
uint32_t ks_ring_count(const ks_ring *r);

/* Producer: room for n more items? */
int ks_ring_room(const ks_ring *r, uint32_t n);

/* Producer: queues n items, all or none: 0, or -1 (and dropped + n) when they do not fit. */
int ks_ring_put(ks_ring *r, const void *items, uint32_t n);

/* Consumer: 1 and the next item copied to *item, 0 when empty. */
int ks_ring_take(ks_ring *r, void *item);

/* Consumer: drops every waiting item for which stale(item, ctx) holds, keeping the others in order;
 * returns how many it dropped. The kept items move up towards the newest, within the slots that only
 * the consumer touches until its tail passes them. */
uint32_t ks_ring_discard(ks_ring *r, bool (*stale)(const void *item, void *ctx), void *ctx);

#endif
