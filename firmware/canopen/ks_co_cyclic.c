/* The cyclic part: SYNC, TPDO freshness, RPDO1 with the CiA 402 walk, fault summary. */
#include "ks_canopen.h"

#include "ks_co_internal.h"

int ks_co_sync(ks_canopen *co, uint32_t now_us)
{
    ks_can_frame f;
    ks_enc_sync(&f);
    for (int j = 0; j < co->n_drives; j++) co->drive[j].tpdo_fresh = false;
    co->sync_count++;
    co->last_sync_us = now_us;
    return ks_co_send(co, &f);
}

uint32_t ks_co_fresh_mask(const ks_canopen *co)
{
    uint32_t m = 0;
    for (int j = 0; j < co->n_drives; j++)
        if (co->drive[j].tpdo_fresh) m |= 1u << j;
    return m;
}

int ks_co_all_fresh(const ks_canopen *co)
{
    uint32_t all = (co->n_drives >= 32) ? 0xFFFFFFFFu : ((1u << co->n_drives) - 1u);
    return ks_co_fresh_mask(co) == all;
}

ks_402_state ks_co_drive_state(const ks_canopen *co, int j)
{
    if (j < 0 || j >= co->n_drives) return KS_402_UNKNOWN;
    return ks_402_decode(co->drive[j].statusword);
}

int ks_co_send_rpdo(ks_canopen *co, const int32_t *target, bool enable, bool fault_reset)
{
    if (co->cfg != KS_CO_CFG_DONE) return -1;
    int rc = 0;
    for (int j = 0; j < co->n_drives; j++) {
        ks_co_drive *d = &co->drive[j];
        ks_pdo p;
        ks_can_frame f;
        p.word = ks_402_controlword(ks_402_decode(d->statusword), enable, fault_reset, d->controlword);
        p.position = target[j];
        ks_enc_pdo(&f, KS_ID_RPDO1, d->node, &p);
        d->controlword = p.word;
        if (ks_co_send(co, &f) != 0) rc = -1;
    }
    return rc;
}

ks_co_fault ks_co_fault_of(const ks_canopen *co, int j)
{
    if (j < 0 || j >= co->n_drives) return KS_CO_FAULT_NONE;
    return ks_co_drive_fault(&co->drive[j]);
}

ks_co_fault ks_co_first_fault(const ks_canopen *co, int *j)
{
    for (int k = 0; k < co->n_drives; k++) {
        ks_co_fault f = ks_co_drive_fault(&co->drive[k]);
        if (f != KS_CO_FAULT_NONE) {
            *j = k;
            return f;
        }
    }
    *j = -1;
    return KS_CO_FAULT_NONE;
}

void ks_co_clear_emcy(ks_canopen *co)
{
    for (int j = 0; j < co->n_drives; j++) co->drive[j].emcy_pending = false;
}
