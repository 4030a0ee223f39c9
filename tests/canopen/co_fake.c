#include "co_fake.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

static void put32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (uint8_t)(v >> (8 * i));
}

ks_can_frame co_frame(uint32_t id, uint8_t dlc, const uint8_t *data)
{
    ks_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.dlc = dlc;
    if (data) memcpy(f.data, data, dlc > 8 ? 8 : dlc);
    return f;
}

ks_can_frame co_heartbeat(uint8_t node, uint8_t state) { return co_frame(0x700u + node, 1, &state); }

ks_can_frame co_tpdo(uint8_t node, uint16_t statusword, int32_t position)
{
    uint8_t d[6] = {(uint8_t)statusword, (uint8_t)(statusword >> 8)};
    put32(d + 2, (uint32_t)position);
    return co_frame(0x180u + node, 6, d);
}

void co_bus_push(co_bus *b, const ks_can_frame *f)
{
    assert_true(b->q_tail - b->q_head < CO_FAKE_QUEUE);
    b->queue[b->q_tail++ % CO_FAKE_QUEUE] = *f;
}

static void sdo_reply(co_bus *b, uint8_t node, uint8_t cmd, uint16_t index, uint8_t sub, uint32_t data)
{
    uint8_t d[8] = {cmd, (uint8_t)index, (uint8_t)(index >> 8), sub};
    put32(d + 4, data);
    ks_can_frame f = co_frame(0x580u + node, 8, d);
    co_bus_push(b, &f);
}

static co_fake_object *od_find(co_fake_drive *d, uint16_t index, uint8_t sub)
{
    for (int i = 0; i < d->n_od; i++)
        if (d->od[i].index == index && d->od[i].subindex == sub) return &d->od[i];
    return NULL;
}

static void fake_sdo(co_bus *b, co_fake_drive *d, const ks_can_frame *f)
{
    uint8_t cmd = f->data[0];
    uint16_t index = (uint16_t)(f->data[1] | (f->data[2] << 8));
    uint8_t sub = f->data[3];
    uint32_t data = (uint32_t)f->data[4] | ((uint32_t)f->data[5] << 8) | ((uint32_t)f->data[6] << 16) |
                    ((uint32_t)f->data[7] << 24);
    if (cmd == 0x80) return; /* the client aborted */
    d->requests++;
    if (d->silent) return;
    if (index == d->drop_index && sub == d->drop_sub && d->drop_count != 0) {
        if (d->drop_count > 0) d->drop_count--;
        return;
    }
    if (d->abort_code && cmd != 0x40 && index == d->abort_index && sub == d->abort_sub) {
        sdo_reply(b, d->node, 0x80, index, sub, d->abort_code);
        return;
    }
    if (cmd == 0x2F || cmd == 0x2B || cmd == 0x27 || cmd == 0x23) {
        co_fake_object *o = od_find(d, index, sub);
        if (o == NULL) {
            assert_true(d->n_od < CO_FAKE_OD);
            o = &d->od[d->n_od++];
        }
        o->index = index;
        o->subindex = sub;
        o->size = (uint8_t)(4 - ((cmd >> 2) & 3));
        o->value = data;
        sdo_reply(b, d->node, 0x60, index, sub, 0);
    } else if (cmd == 0x40) {
        co_fake_object *o = od_find(d, index, sub);
        if (o == NULL)
            sdo_reply(b, d->node, 0x80, index, sub, 0x06020000u);
        else
            sdo_reply(b, d->node, (uint8_t)(0x43 | ((4 - o->size) << 2)), index, sub, o->value);
    } else {
        sdo_reply(b, d->node, 0x80, index, sub, 0x05040001u);
    }
}

static void fake_nmt(co_bus *b, const ks_can_frame *f)
{
    for (int j = 0; j < b->n_drives; j++) {
        co_fake_drive *d = &b->drive[j];
        if (f->data[1] != 0 && f->data[1] != d->node) continue;
        switch (f->data[0]) {
        case 0x01: d->nmt = 0x05; break;
        case 0x02: d->nmt = 0x04; break;
        case 0x80: d->nmt = 0x7F; break;
        case 0x81:
        case 0x82:
            d->nmt = 0x7F;
            if (!d->no_bootup) {
                ks_can_frame h = co_heartbeat(d->node, 0x00);
                co_bus_push(b, &h);
            }
            break;
        default: break;
        }
    }
}

static int bus_send(void *ctx, const ks_can_frame *f)
{
    co_bus *b = ctx;
    if (b->refuse) {
        b->refused++;
        return -1;
    }
    assert_true(b->n_sent < CO_FAKE_SENT);
    b->sent[b->n_sent++] = *f;
    if (f->id == 0x000 && f->dlc == 2) fake_nmt(b, f);
    if (f->id > 0x600 && f->id <= 0x600u + (uint32_t)b->n_drives && f->dlc == 8)
        fake_sdo(b, &b->drive[f->id - 0x601], f);
    return 0;
}

void co_bus_init(co_bus *b, int n_drives)
{
    memset(b, 0, sizeof *b);
    b->n_drives = n_drives;
    for (int j = 0; j < n_drives; j++) {
        b->drive[j].node = (uint8_t)(j + 1);
        b->drive[j].nmt = 0x7F;
    }
    b->tx.send = bus_send;
    b->tx.ctx = b;
}

int co_bus_pump(co_bus *b, ks_canopen *co, uint32_t now_us)
{
    int n = 0;
    while (b->q_head != b->q_tail) {
        ks_can_frame f = b->queue[b->q_head++ % CO_FAKE_QUEUE];
        (void)ks_co_on_frame(co, &f, now_us);
        n++;
    }
    return n;
}

int co_bus_count(const co_bus *b, uint32_t id)
{
    int n = 0;
    for (int i = 0; i < b->n_sent; i++) n += b->sent[i].id == id;
    return n;
}

void co_fake_set(co_bus *b, uint8_t node, uint16_t index, uint8_t sub, uint8_t size, uint32_t v)
{
    co_fake_drive *d = &b->drive[node - 1];
    assert_true(d->n_od < CO_FAKE_OD);
    co_fake_object o = {index, sub, size, v};
    d->od[d->n_od++] = o;
}

int co_fake_get(const co_bus *b, uint8_t node, uint16_t index, uint8_t sub, uint32_t *v)
{
    const co_fake_drive *d = &b->drive[node - 1];
    for (int i = 0; i < d->n_od; i++)
        if (d->od[i].index == index && d->od[i].subindex == sub) {
            *v = d->od[i].value;
            return 0;
        }
    return -1;
}

ks_co_config co_test_config(void)
{
    ks_co_config c = {.period_us = 10000,
                      .heartbeat_ms = 50,
                      .heartbeat_timeout_ms = 150,
                      .sdo_timeout_us = 20000,
                      .sdo_retries = 2,
                      .boot_wait_us = 100000};
    return c;
}

void co_configured(ks_canopen *co, co_bus *b, int n_drives, uint32_t now_us)
{
    ks_co_config c = co_test_config();
    co_bus_init(b, n_drives);
    assert_int_equal(ks_co_init(co, &b->tx, (uint8_t)n_drives, &c), 0);
    ks_co_configure(co, now_us);
    co_bus_pump(b, co, now_us);
    assert_int_equal(co->cfg, KS_CO_CFG_DONE);
}
