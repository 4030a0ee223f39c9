#include "ks_can_ring.h"

/* Orders the slot copy before the index store that publishes it (a single core: a compiler barrier;
 * Cortex-M4 memory is not reordered for normal accesses seen by its own interrupts). */
#define PUBLISH() __asm__ volatile("" ::: "memory")

void ks_can_ring_init(ks_can_ring *r)
{
    r->head = r->tail = 0;
    r->dropped = 0;
}

uint32_t ks_can_ring_count(const ks_can_ring *r) { return r->head - r->tail; }

int ks_can_ring_put(ks_can_ring *r, const ks_can_frame *f)
{
    uint32_t h = r->head;
    if (h - r->tail >= KS_CAN_RING_SIZE) {
        r->dropped++;
        return -1;
    }
    r->slot[h % KS_CAN_RING_SIZE] = *f;
    PUBLISH();
    r->head = h + 1u;
    return 0;
}

int ks_can_ring_take(ks_can_ring *r, ks_can_frame *f)
{
    uint32_t t = r->tail;
    if (r->head == t) return 0;
    *f = r->slot[t % KS_CAN_RING_SIZE];
    PUBLISH();
    r->tail = t + 1u;
    return 1;
}
