#include "ks_co_drive.h"
#include "ks_cia402.h"

#include <string.h>

void ks_co_drive_init(ks_co_drive *d, uint8_t node)
{
    memset(d, 0, sizeof *d);
    d->node = node;
    d->nmt_state = KS_CO_NMT_UNKNOWN;
}

int ks_co_drive_heartbeat(ks_co_drive *d, uint8_t state, uint32_t now_us)
{
    if (state != KS_NMT_STATE_BOOTUP && state != KS_NMT_STATE_STOPPED && state != KS_NMT_STATE_OPERATIONAL &&
        state != KS_NMT_STATE_PREOP)
        return -1;
    d->nmt_state = state;
    d->heartbeat_seen = true;
    d->heartbeat_lost = false;
    d->last_heartbeat_us = now_us;
    ks_age_restart(&d->heartbeat_age, now_us, 0);
    if (state == KS_NMT_STATE_BOOTUP) {
        d->bootup_seen = true;
        d->bootups++;
        if (d->watched) d->rebooted = true;
    }
    if (state == KS_NMT_STATE_OPERATIONAL && d->watched) d->operational_seen = true;
    return 0;
}

void ks_co_drive_emcy(ks_co_drive *d, const ks_emcy *e)
{
    d->last_emcy = *e;
    d->emcy_count++;
    if (e->code != 0) d->emcy_pending = true;
}

void ks_co_drive_tpdo(ks_co_drive *d, const ks_pdo *p, uint32_t now_us)
{
    d->statusword = p->word;
    d->position = p->position;
    d->tpdo_seen = true;
    d->tpdo_fresh = true;
    d->tpdo_count++;
    d->last_tpdo_us = now_us;
}

void ks_co_drive_watch(ks_co_drive *d, uint32_t now_us)
{
    d->watched = true;
    d->heartbeat_lost = false;
    d->operational_seen = false;
    d->rebooted = false;
    ks_age_restart(&d->heartbeat_age, now_us, 0);
}

int ks_co_drive_check(ks_co_drive *d, uint32_t timeout_us, uint32_t now_us)
{
    if (!d->watched || d->heartbeat_lost) return 0; /* latched until the next heartbeat */
    if (ks_age_update(&d->heartbeat_age, now_us) <= timeout_us) return 0;
    d->heartbeat_lost = true;
    d->heartbeat_losses++;
    return 1;
}

ks_co_fault ks_co_drive_fault(const ks_co_drive *d)
{
    if (d->heartbeat_lost) return KS_CO_FAULT_HEARTBEAT_LOST;
    if (d->watched && (d->rebooted || (d->operational_seen && d->nmt_state != KS_NMT_STATE_OPERATIONAL)))
        return KS_CO_FAULT_NOT_OPERATIONAL;
    if (d->tpdo_seen && (d->statusword & KS_402_SW_FAULT)) return KS_CO_FAULT_DRIVE_FAULT;
    if (d->emcy_pending) return KS_CO_FAULT_EMCY;
    return KS_CO_FAULT_NONE;
}
