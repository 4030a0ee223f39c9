/* The soak's world on a virtual clock: the firmware app loop, one simulated CiA 402 drive per joint
 * (tools/jointsim/drive.c) and a host on one in-memory CAN bus, stepped a period at a time. Time is
 * kept unwrapped in 64 bits here; the app and the drives see its low 32 bits, as on a real clock. */
#ifndef SOAK_BUS_H
#define SOAK_BUS_H

#include <stdbool.h>
#include <stdint.h>

#include "bus_frame.h"
#include "drive.h"
#include "ks_app.h"

#define SOAK_QUEUE 1024
#define SOAK_SENT 256 /* the app's frames of one period, for the checks */

typedef struct {
    const ks_model *m;
    ks_app app;
    ks_drive drive[KS_MAX_JOINTS];
    bus_frame q[SOAK_QUEUE];
    unsigned head, tail, lost; /* lost: the queue was full */
    uint64_t now;              /* virtual time, us, never wraps */
    uint32_t period_us;
    bool bus_off;              /* the firmware's controller is off the bus: it sends and hears nothing */
    ks_can_frame sent[SOAK_SENT]; /* what the app put on the bus this period */
    uint8_t sent_state[SOAK_SENT];/* the app's state as it sent each */
    unsigned n_sent;
} soak_bus;

/* Robot m at period_us, drives powered on at q0 (rad), app defaults but pose timeout timeout_us,
 * clock starting at t0 (choose it near 2^32 to cross the wrap early). */
void soak_init(soak_bus *b, const ks_model *m, const float *q0, uint32_t period_us, uint32_t timeout_us, uint64_t t0);

/* One period: SYNC at b->now, the drives' answers, the plan, the deadline poll; then b->now moves
 * on by a period. b->sent holds what the app sent in it. */
void soak_period(soak_bus *b);

/* Host side: a frame onto the bus now (the firmware does not hear it while off the bus). */
void soak_host_send(soak_bus *b, const ks_can_frame *f);

#endif
