/* A lock-free ring of CAN frames for one producer and one consumer (bxCAN RX interrupt -> main loop,
 * main loop -> TX mailbox interrupt): indices only ever grow (free-running uint32, wrap-safe), each
 * side writes only its own; a full ring refuses the frame and counts it. */
#ifndef KS_CAN_RING_H
#define KS_CAN_RING_H

#include <stdint.h>

#include "ks_can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_CAN_RING_SIZE 64u /* a power of two */

typedef struct {
    ks_can_frame slot[KS_CAN_RING_SIZE];
    volatile uint32_t head;  /* written by the producer only: frames put */
    volatile uint32_t tail;  /* written by the consumer only: frames taken */
    uint32_t dropped;        /* producer: frames refused because the ring was full */
} ks_can_ring;

void ks_can_ring_init(ks_can_ring *r);

/* Producer: 0 when f was queued, -1 (and dropped + 1) when the ring is full. */
int ks_can_ring_put(ks_can_ring *r, const ks_can_frame *f);

/* Consumer: 1 and *f when a frame was waiting, 0 when empty. */
int ks_can_ring_take(ks_can_ring *r, ks_can_frame *f);

/* Frames waiting (either side may ask). */
uint32_t ks_can_ring_count(const ks_can_ring *r);

#ifdef __cplusplus
}
#endif

#endif
