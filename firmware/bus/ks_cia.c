#include "ks_cia.h"

#include <string.h>

static void start(ks_can_frame *f, uint32_t id, uint8_t dlc)
{
    memset(f, 0, sizeof *f);
    f->id = id;
    f->dlc = dlc;
}

uint8_t ks_node_of(uint32_t id, uint32_t base)
{
    return (id > base && id <= base + KS_BUS_MAX_NODE) ? (uint8_t)(id - base) : 0;
}

void ks_enc_nmt(ks_can_frame *f, uint8_t command, uint8_t node)
{
    start(f, KS_ID_NMT, 2);
    f->data[0] = command;
    f->data[1] = node;
}

int ks_dec_nmt(const ks_can_frame *f, uint8_t *command, uint8_t *node)
{
    if (f->id != KS_ID_NMT || f->dlc != 2) return -1;
    *command = f->data[0];
    *node = f->data[1];
    return 0;
}

void ks_enc_sync(ks_can_frame *f) { start(f, KS_ID_SYNC, 0); }

void ks_enc_heartbeat(ks_can_frame *f, uint8_t node, uint8_t state)
{
    start(f, KS_ID_HEARTBEAT + node, 1);
    f->data[0] = state;
}

int ks_dec_heartbeat(const ks_can_frame *f, uint8_t *node, uint8_t *state)
{
    *node = ks_node_of(f->id, KS_ID_HEARTBEAT);
    if (*node == 0 || f->dlc != 1) return -1;
    *state = f->data[0];
    return 0;
}

void ks_enc_emcy(ks_can_frame *f, uint8_t node, const ks_emcy *e)
{
    start(f, KS_ID_EMCY + node, 8);
    ks_put_u16(f->data, e->code);
    f->data[2] = e->reg;
    memcpy(f->data + 3, e->vendor, 5);
}

int ks_dec_emcy(const ks_can_frame *f, uint8_t *node, ks_emcy *e)
{
    *node = ks_node_of(f->id, KS_ID_EMCY);
    if (*node == 0 || f->dlc != 8) return -1;
    e->code = ks_get_u16(f->data);
    e->reg = f->data[2];
    memcpy(e->vendor, f->data + 3, 5);
    return 0;
}

void ks_enc_sdo(ks_can_frame *f, uint32_t base, uint8_t node, const ks_sdo *s)
{
    start(f, base + node, 8);
    f->data[0] = s->command;
    ks_put_u16(f->data + 1, s->index);
    f->data[3] = s->subindex;
    ks_put_u32(f->data + 4, s->data);
}

int ks_dec_sdo(const ks_can_frame *f, uint32_t base, uint8_t *node, ks_sdo *s)
{
    *node = ks_node_of(f->id, base);
    if (*node == 0 || f->dlc != 8) return -1;
    s->command = f->data[0];
    s->index = ks_get_u16(f->data + 1);
    s->subindex = f->data[3];
    s->data = ks_get_u32(f->data + 4);
    return 0;
}

void ks_enc_pdo(ks_can_frame *f, uint32_t base, uint8_t node, const ks_pdo *p)
{
    start(f, base + node, 6);
    ks_put_u16(f->data, p->word);
    ks_put_u32(f->data + 2, (uint32_t)p->position);
}

int ks_dec_pdo(const ks_can_frame *f, uint32_t base, uint8_t *node, ks_pdo *p)
{
    *node = ks_node_of(f->id, base);
    if (*node == 0 || f->dlc != 6) return -1;
    p->word = ks_get_u16(f->data);
    p->position = (int32_t)ks_get_u32(f->data + 2);
    return 0;
}
