#include "ks_ring.h"

#include <string.h>

void ks_ring_init(ks_ring *r, void *storage, uint32_t item_size, uint32_t capacity)
{
    r->items = storage;
    r->item_size = item_size;
    r->capacity = capacity;
    atomic_init(&r->head, 0u);
    atomic_init(&r->tail, 0u);
    r->dropped = 0;
}

static uint8_t *slot(const ks_ring *r, uint32_t index)
{
    return r->items + (index & (r->capacity - 1u)) * r->item_size;
}

uint32_t ks_ring_count(const ks_ring *r)
{
    return atomic_load_explicit(&r->head, memory_order_relaxed) - atomic_load_explicit(&r->tail, memory_order_relaxed);
}

/* Producer: the free items; acquire: the consumer is done with the slots it has given back. */
static uint32_t free_items(const ks_ring *r, uint32_t head)
{
    return r->capacity - (head - atomic_load_explicit(&r->tail, memory_order_acquire));
}

int ks_ring_room(const ks_ring *r, uint32_t n)
{
    return free_items(r, atomic_load_explicit(&r->head, memory_order_relaxed)) >= n;
}

int ks_ring_put(ks_ring *r, const void *items, uint32_t n)
{
    uint32_t h = atomic_load_explicit(&r->head, memory_order_relaxed);
    if (free_items(r, h) < n) {
        r->dropped += n;
        return -1;
    }
    for (uint32_t k = 0; k < n; k++) memcpy(slot(r, h + k), (const uint8_t *)items + k * r->item_size, r->item_size);
    atomic_store_explicit(&r->head, h + n, memory_order_release); /* after the copies: publishes them */
    return 0;
}

int ks_ring_take(ks_ring *r, void *item)
{
    uint32_t t = atomic_load_explicit(&r->tail, memory_order_relaxed);
    if (atomic_load_explicit(&r->head, memory_order_acquire) == t) return 0;
    memcpy(item, slot(r, t), r->item_size);
    atomic_store_explicit(&r->tail, t + 1u, memory_order_release); /* after the copy: the slot is free */
    return 1;
}

uint32_t ks_ring_discard(ks_ring *r, bool (*stale)(const void *item, void *ctx), void *ctx)
{
    uint32_t t = atomic_load_explicit(&r->tail, memory_order_relaxed);
    uint32_t h = atomic_load_explicit(&r->head, memory_order_acquire);
    uint32_t kept = h; /* the kept items end up in [kept, h) */
    for (uint32_t i = h; i != t;) {
        i--;
        if (stale(slot(r, i), ctx)) continue;
        kept--;
        if (kept != i) memcpy(slot(r, kept), slot(r, i), r->item_size);
    }
    atomic_store_explicit(&r->tail, kept, memory_order_release); /* after the moves: the dropped slots are free */
    return kept - t;
}
