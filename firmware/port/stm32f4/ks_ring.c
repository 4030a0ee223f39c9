#include "ks_ring.h"

#include <string.h>

/* Orders the item copy before the index store that publishes it (a single core: a compiler
 * barrier; Cortex-M4 memory is not reordered for normal accesses seen by its own interrupts). */
#define PUBLISH() __asm__ volatile("" ::: "memory")

void ks_ring_init(ks_ring *r, void *storage, uint32_t item_size, uint32_t capacity)
{
    *r = (ks_ring){.items = storage, .item_size = item_size, .capacity = capacity};
}

uint32_t ks_ring_count(const ks_ring *r) { return r->head - r->tail; }

int ks_ring_room(const ks_ring *r, uint32_t n) { return r->capacity - (r->head - r->tail) >= n; }

int ks_ring_put(ks_ring *r, const void *items, uint32_t n)
{
    if (!ks_ring_room(r, n)) {
        r->dropped += n;
        return -1;
    }
    uint32_t h = r->head;
    for (uint32_t k = 0; k < n; k++)
        memcpy(r->items + ((h + k) & (r->capacity - 1u)) * r->item_size, (const uint8_t *)items + k * r->item_size,
               r->item_size);
    PUBLISH();
    r->head = h + n;
    return 0;
}

int ks_ring_take(ks_ring *r, void *item)
{
    uint32_t t = r->tail;
    if (r->head == t) return 0;
    memcpy(item, r->items + (t & (r->capacity - 1u)) * r->item_size, r->item_size);
    PUBLISH();
    r->tail = t + 1u;
    return 1;
}
