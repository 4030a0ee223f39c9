/* ks_co_on_frame: sorts a received frame by CiA 301 function code and hands it to its consumer. */
#include "ks_canopen.h"

#include <stddef.h>

#include "ks_co_internal.h"

#define FC_MASK 0x780u  /* function code: id bits 10..7 */

/* Drive record of a frame in range base, or NULL if its node is 0 or not one of ours. */
static ks_co_drive *drive_of(ks_canopen *co, uint32_t id, uint32_t base)
{
    uint8_t node = ks_node_of(id, base);
    if (node == 0 || node > co->n_drives) return NULL;
    return &co->drive[node - 1];
}

static int malformed(ks_canopen *co)
{
    co->malformed++;
    return -1;
}

static int unexpected(ks_canopen *co)
{
    co->unexpected++;
    return 1;
}

static int on_emcy(ks_canopen *co, const ks_can_frame *f)
{
    ks_co_drive *d = drive_of(co, f->id, KS_ID_EMCY);
    uint8_t node;
    ks_emcy e;
    if (d == NULL || ks_dec_emcy(f, &node, &e) != 0) return malformed(co);
    ks_co_drive_emcy(d, &e);
    return 1;
}

static int on_tpdo1(ks_canopen *co, const ks_can_frame *f, uint32_t now_us)
{
    ks_co_drive *d = drive_of(co, f->id, KS_ID_TPDO1);
    uint8_t node;
    ks_pdo p;
    if (d == NULL || ks_dec_pdo(f, KS_ID_TPDO1, &node, &p) != 0) return malformed(co);
    ks_co_drive_tpdo(d, &p, now_us);
    return 1;
}

static int on_sdo(ks_canopen *co, const ks_can_frame *f, uint32_t now_us)
{
    ks_co_drive *d = drive_of(co, f->id, KS_ID_SDO_TX);
    uint8_t node;
    ks_sdo s;
    if (d == NULL || ks_dec_sdo(f, KS_ID_SDO_TX, &node, &s) != 0) return malformed(co);
    if (!ks_sdo_on_response(&co->sdo, node, &s)) return unexpected(co);
    ks_co_cfg_advance(co, now_us);
    return 1;
}

static int on_heartbeat(ks_canopen *co, const ks_can_frame *f, uint32_t now_us)
{
    ks_co_drive *d = drive_of(co, f->id, KS_ID_HEARTBEAT);
    uint8_t node, state;
    if (d == NULL || ks_dec_heartbeat(f, &node, &state) != 0) return malformed(co);
    if (ks_co_drive_heartbeat(d, state, now_us) != 0) return malformed(co);
    if (co->cfg_phase == KS_CO_PH_BOOT) ks_co_cfg_advance(co, now_us);
    return 1;
}

int ks_co_on_frame(ks_canopen *co, const ks_can_frame *f, uint32_t now_us)
{
    uint32_t id = f->id;
    if (id > 0x7FFu) return 0;
    switch (id & FC_MASK) {
    case 0x000u: return id == KS_ID_NMT ? unexpected(co) : 0;       /* another NMT master */
    case 0x080u: return id == KS_ID_SYNC ? unexpected(co) : on_emcy(co, f); /* another SYNC producer */
    case 0x180u: return on_tpdo1(co, f, now_us);
    case 0x200u: case 0x280u: case 0x300u: case 0x380u:                /* RPDO1, PDO2..4: not ours to take */
    case 0x400u: case 0x480u: case 0x500u: return unexpected(co);
    case 0x580u: return on_sdo(co, f, now_us);
    case 0x600u: return unexpected(co);                                /* another SDO client's requests */
    case 0x700u: return on_heartbeat(co, f, now_us);
    default: return 0; /* 0x100..0x17F (TIME, unused), 0x680..0x6FF (host link), 0x780..0x7FF (LSS) */
    }
}
