#include "soak_bus.h"

#include <stdlib.h>
#include <string.h>

#include "ks_counts.h"

static void enqueue(soak_bus *b, const ks_can_frame *f, uint8_t from)
{
    unsigned next = (b->tail + 1) % SOAK_QUEUE;
    if (next == b->head) {
        b->lost++;
        return;
    }
    b->q[b->tail] = (bus_frame){*f, from};
    b->tail = next;
}

static int app_send(void *ctx, const ks_can_frame *f)
{
    soak_bus *b = ctx;
    if (b->bus_off) return -1;
    if (b->n_sent < SOAK_SENT) {
        b->sent_state[b->n_sent] = b->app.state;
        b->sent[b->n_sent++] = *f;
    }
    enqueue(b, f, BUS_FROM_APP);
    return 0;
}

/* the drives' context is the drive; its node finds the sender, the one bus is static */
static soak_bus *the_bus;
static int drive_send(void *ctx, const ks_can_frame *f)
{
    enqueue(the_bus, f, ((ks_drive *)ctx)->cfg.node);
    return 0;
}

static uint32_t now32(const soak_bus *b) { return (uint32_t)b->now; }

static uint32_t app_clock(void *ctx) { return now32(ctx); }

void soak_init(soak_bus *b, const ks_model *m, const float *q0, uint32_t period_us, uint32_t timeout_us, uint64_t t0)
{
    memset(b, 0, sizeof *b);
    the_bus = b;
    b->m = m;
    b->now = t0;
    b->period_us = period_us;
    for (int j = 0; j < m->n_joints; j++) {
        ks_drive_config c;
        ks_drive_config_joint(&c, m, j, 0.02, (uint32_t)j + 1u);
        if (ks_to_counts(q0[j], m->joints[j].type == KS_JOINT_PRISMATIC, &c.start_counts) != 0) abort();
        ks_drive_init(&b->drive[j], &c, (ks_can_tx){drive_send, &b->drive[j]}, now32(b));
    }
    ks_app_config cfg;
    ks_app_config_default(&cfg, m, period_us);
    cfg.targets.timeout_us = timeout_us;
    cfg.clock = app_clock;
    cfg.clock_ctx = b;
    ks_app_init(&b->app, &cfg, &(ks_can_tx){app_send, b}, now32(b));
}

/* Everything queued reaches everyone but its sender (the firmware hears nothing while off the bus). */
static void deliver(soak_bus *b)
{
    while (b->head != b->tail) {
        bus_frame sf = b->q[b->head];
        b->head = (b->head + 1) % SOAK_QUEUE;
        if (sf.from != BUS_FROM_APP && !b->bus_off) ks_app_on_frame(&b->app, &sf.f, now32(b));
        for (int j = 0; j < b->m->n_joints; j++)
            if (sf.from != b->drive[j].cfg.node) ks_drive_on_frame(&b->drive[j], &sf.f, now32(b));
    }
}

static void advance_to(soak_bus *b, uint64_t t)
{
    b->now = t;
    for (int j = 0; j < b->m->n_joints; j++) ks_drive_advance(&b->drive[j], now32(b));
    deliver(b);
}

void soak_period(soak_bus *b)
{
    uint64_t start = b->now;
    b->n_sent = 0;
    ks_app_period(&b->app, now32(b), 0);
    advance_to(b, start + 200u); /* SYNC, TPDOs, the plan and its RPDOs, 200 us of bus time */
    /* SDO exchanges of a configuration step every ms; otherwise the feedback deadline and half a period */
    uint64_t t = start + 200u;
    while (t < start + b->period_us) {
        uint32_t wake = ks_app_next_wakeup(&b->app, now32(b));
        t += wake < 1000u ? 1000u : wake;
        if (t >= start + b->period_us) break;
        advance_to(b, t);
        ks_app_poll(&b->app, now32(b));
        deliver(b);
    }
    advance_to(b, start + b->period_us);
}

void soak_host_send(soak_bus *b, const ks_can_frame *f) { enqueue(b, f, BUS_FROM_HOST); }
