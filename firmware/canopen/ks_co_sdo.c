#include "ks_co_sdo.h"

#include <string.h>

/* command specifiers (CiA 301): client -> server */
#define CCS_DOWNLOAD_EXPEDITED 0x23u /* | (4 - size) << 2: 0x2F, 0x2B, 0x27, 0x23 */
#define CCS_UPLOAD 0x40u
#define CS_ABORT 0x80u
/* server -> client */
#define SCS_DOWNLOAD_OK 0x60u
#define SCS_UPLOAD_EXPEDITED 0x42u /* | (4 - size) << 2 | 1 when the size is indicated */

static const uint32_t size_mask[5] = {0u, 0xFFu, 0xFFFFu, 0xFFFFFFu, 0xFFFFFFFFu};

static void send(ks_sdo_client *c, uint8_t command, uint32_t data)
{
    ks_sdo s = {command, c->index, c->subindex, data};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_RX, c->node, &s);
    if (c->tx.send(c->tx.ctx, &f) != 0) c->tx_errors++;
}

static void send_request(ks_sdo_client *c)
{
    if (c->upload)
        send(c, CCS_UPLOAD, 0u);
    else
        send(c, (uint8_t)(CCS_DOWNLOAD_EXPEDITED | ((4u - c->size) << 2)), c->value);
}

void ks_sdo_init(ks_sdo_client *c, const ks_can_tx *tx, uint32_t timeout_us, uint8_t retries)
{
    memset(c, 0, sizeof *c);
    c->tx = *tx;
    c->timeout_us = timeout_us;
    c->retries = retries;
    c->status = KS_SDO_IDLE;
}

static int start(ks_sdo_client *c, bool upload, uint8_t node, uint16_t index, uint8_t subindex,
                 uint32_t value, uint8_t size, uint32_t now_us)
{
    if (c->status == KS_SDO_BUSY || node == 0 || node > 127 || size < 1 || size > 4) return -1;
    c->upload = upload;
    c->node = node;
    c->index = index;
    c->subindex = subindex;
    c->value = value & size_mask[size];
    c->size = size;
    c->abort_code = 0;
    c->retries_left = c->retries;
    ks_age_restart(&c->attempt_age, now_us, 0);
    c->status = KS_SDO_BUSY;
    send_request(c);
    return 0;
}

int ks_sdo_download(ks_sdo_client *c, uint8_t node, uint16_t index, uint8_t subindex, uint32_t value,
                    uint8_t size, uint32_t now_us)
{
    return start(c, false, node, index, subindex, value, size, now_us);
}

int ks_sdo_upload(ks_sdo_client *c, uint8_t node, uint16_t index, uint8_t subindex, uint32_t now_us)
{
    return start(c, true, node, index, subindex, 0u, 4u, now_us);
}

int ks_sdo_on_response(ks_sdo_client *c, uint8_t node, const ks_sdo *s)
{
    if (c->status != KS_SDO_BUSY || node != c->node || s->index != c->index || s->subindex != c->subindex)
        return 0;
    if (s->command == CS_ABORT) {
        c->status = KS_SDO_ABORTED;
        c->abort_code = s->data;
        c->aborts++;
        return 1;
    }
    if (!c->upload && s->command == SCS_DOWNLOAD_OK) {
        c->status = KS_SDO_DONE;
        return 1;
    }
    if (c->upload && (s->command & 0xF2u) == SCS_UPLOAD_EXPEDITED) {
        /* size indicated (bit 0): n = bits 3..2 bytes unused; otherwise all four bytes */
        uint8_t size = (s->command & 0x01u) ? (uint8_t)(4u - ((s->command >> 2) & 3u)) : 4u;
        c->size = size;
        c->value = s->data & size_mask[size];
        c->status = KS_SDO_DONE;
        return 1;
    }
    /* right object, wrong answer (a segmented upload, or a specifier of another service) */
    send(c, CS_ABORT, KS_SDO_ABORT_BAD_COMMAND);
    c->status = KS_SDO_ABORTED;
    c->abort_code = KS_SDO_ABORT_BAD_COMMAND;
    c->aborts++;
    return 1;
}

void ks_sdo_poll(ks_sdo_client *c, uint32_t now_us)
{
    if (c->status != KS_SDO_BUSY || !ks_age_reached(&c->attempt_age, now_us, c->timeout_us)) return;
    if (c->retries_left > 0) {
        c->retries_left--;
        c->retries_used++;
        ks_age_restart(&c->attempt_age, now_us, 0);
        send_request(c);
        return;
    }
    send(c, CS_ABORT, KS_SDO_ABORT_TIMEOUT);
    c->status = KS_SDO_TIMEOUT;
    c->timeouts++;
}

void ks_sdo_cancel(ks_sdo_client *c) { c->status = KS_SDO_IDLE; }
