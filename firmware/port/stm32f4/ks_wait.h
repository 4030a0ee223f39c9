/* A bounded busy-wait on a peripheral register, shared by the drivers of this port. */
#ifndef KS_WAIT_H
#define KS_WAIT_H

#include <stdint.h>

/* Reads *reg until (*reg & mask) == want, at most loops times, calling settle(ctx) between reads (a
 * register model's step in the tests, NULL on hardware): 0, or -1 when it never came. */
static inline int ks_wait_bits(volatile uint32_t *reg, uint32_t mask, uint32_t want, uint32_t loops,
                               void (*settle)(void *), void *ctx)
{
    for (uint32_t i = 0; i < loops; i++) {
        if ((*reg & mask) == want) return 0;
        if (settle) settle(ctx);
    }
    return -1;
}

#endif
