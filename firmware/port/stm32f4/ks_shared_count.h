/* A count an interrupt and the main loop share: one side adds to it, the other only reads it (for a
 * status line). A relaxed C11 atomic: every read sees a whole value, and nothing else is published
 * with it, so it needs no barrier (on the Cortex-M4 a plain ldr, add, str). */
#ifndef KS_SHARED_COUNT_H
#define KS_SHARED_COUNT_H

#include <stdatomic.h>
#include <stdint.h>

typedef _Atomic uint32_t ks_shared_count;

/* The writing side only: a read-add-store the other side never writes in between. */
static inline void ks_shared_count_add(ks_shared_count *c, uint32_t n)
{
    atomic_store_explicit(c, atomic_load_explicit(c, memory_order_relaxed) + n, memory_order_relaxed);
}

static inline uint32_t ks_shared_count_get(ks_shared_count *c) { return atomic_load_explicit(c, memory_order_relaxed); }

#endif
