/* Manager set-up, the start-up configuration sequencer, NMT and SDO access. */
#include "ks_canopen.h"

#include <string.h>

#include "ks_co_internal.h"

int ks_co_send(ks_canopen *co, const ks_can_frame *f)
{
    if (co->tx.send(co->tx.ctx, f) == 0) return 0;
    co->tx_errors++;
    return -1;
}

int ks_co_init(ks_canopen *co, const ks_can_tx *tx, uint8_t n_drives, const ks_co_config *cfg)
{
    memset(co, 0, sizeof *co);
    co->tx = *tx; /* even when refused: NMT on shutdown must not call a NULL sender */
    if (n_drives == 0 || n_drives > KS_BUS_MAX_NODE || ks_co_config_check(cfg) != 0) return -1;
    co->conf = *cfg;
    co->n_drives = n_drives;
    ks_sdo_init(&co->sdo, tx, cfg->sdo_timeout_us, cfg->sdo_retries);
    for (uint8_t j = 0; j < KS_BUS_MAX_NODE; j++) ks_co_drive_init(&co->drive[j], (uint8_t)(j + 1));
    co->cfg = KS_CO_CFG_IDLE;
    co->cfg_phase = KS_CO_PH_IDLE;
    return 0;
}

int ks_co_nmt(ks_canopen *co, uint8_t command, uint8_t node)
{
    ks_can_frame f;
    ks_enc_nmt(&f, command, node);
    return ks_co_send(co, &f);
}

/* Ends the configuration as FAILED at the SDO client's object with abort code `abort` (0: timeout). */
static void fail(ks_canopen *co, uint32_t abort)
{
    co->cfg = KS_CO_CFG_FAILED;
    co->cfg_phase = KS_CO_PH_FAILED;
    co->cfg_fail_node = co->sdo.node;
    co->cfg_fail_index = co->sdo.index;
    co->cfg_fail_subindex = co->sdo.subindex;
    co->cfg_fail_abort = abort;
}

static ks_co_write current_write(const ks_canopen *co)
{
    ks_co_write w;
    /* cannot fail: the config was checked by ks_co_init and cfg_step stays inside the table */
    (void)ks_co_cfg_write(co->cfg_step, co->drive[co->cfg_drive].node, &co->conf, &w);
    return w;
}

static void start_write(ks_canopen *co, uint32_t now_us)
{
    ks_co_write w = current_write(co);
    co->cfg_verify = false;
    (void)ks_sdo_download(&co->sdo, co->drive[co->cfg_drive].node, w.index, w.subindex, w.value, w.size, now_us);
}

static void finish(ks_canopen *co, uint32_t now_us)
{
    (void)ks_co_nmt(co, KS_NMT_START, 0);
    co->cfg = KS_CO_CFG_DONE;
    co->cfg_phase = KS_CO_PH_DONE;
    co->supervising = true;
    co->start_us = now_us;
    for (int j = 0; j < co->n_drives; j++) ks_co_drive_watch(&co->drive[j], now_us);
}

static int all_booted(const ks_canopen *co)
{
    for (int j = 0; j < co->n_drives; j++)
        if (!co->drive[j].bootup_seen) return 0;
    return 1;
}

void ks_co_cfg_advance(ks_canopen *co, uint32_t now_us)
{
    if (co->cfg_phase == KS_CO_PH_BOOT) {
        if (!all_booted(co) && !ks_age_reached(&co->cfg_boot_wait, now_us, co->conf.boot_wait_us)) return;
        (void)ks_co_nmt(co, KS_NMT_PREOP, 0);
        co->cfg_phase = KS_CO_PH_SDO;
        co->cfg_drive = 0;
        co->cfg_step = 0;
        start_write(co, now_us);
        return;
    }
    if (co->cfg_phase != KS_CO_PH_SDO || co->sdo.status == KS_SDO_BUSY) return;
    if (co->sdo.status != KS_SDO_DONE) {
        /* a read-only object is fine if it already holds the value: read it back */
        if (!co->cfg_verify && co->sdo.status == KS_SDO_ABORTED && co->sdo.abort_code == KS_SDO_ABORT_READ_ONLY) {
            co->cfg_verify = true;
            (void)ks_sdo_upload(&co->sdo, co->sdo.node, co->sdo.index, co->sdo.subindex, now_us);
            return;
        }
        fail(co, co->sdo.status == KS_SDO_ABORTED ? co->sdo.abort_code : 0u);
        return;
    }
    if (co->cfg_verify && co->sdo.value != current_write(co).value) {
        fail(co, KS_SDO_ABORT_READ_ONLY);
        return;
    }
    if (++co->cfg_step == KS_CO_CFG_WRITES) {
        co->cfg_step = 0;
        if (++co->cfg_drive == co->n_drives) {
            finish(co, now_us);
            return;
        }
    }
    start_write(co, now_us);
}

void ks_co_configure(ks_canopen *co, uint32_t now_us)
{
    ks_sdo_cancel(&co->sdo);
    co->supervising = false;
    for (int j = 0; j < co->n_drives; j++) {
        ks_co_drive *d = &co->drive[j];
        d->watched = false;
        d->heartbeat_lost = false;
        d->bootup_seen = false;
        d->statusword = 0;
        d->tpdo_seen = false;
        d->tpdo_fresh = false;
        d->controlword = 0;
    }
    co->cfg = KS_CO_CFG_RUNNING;
    co->cfg_fail_node = 0;
    co->cfg_fail_index = 0;
    co->cfg_fail_subindex = 0;
    co->cfg_fail_abort = 0;
    co->cfg_phase = KS_CO_PH_BOOT;
    ks_age_restart(&co->cfg_boot_wait, now_us, 0);
    (void)ks_co_nmt(co, KS_NMT_RESET_COMM, 0);
    ks_co_cfg_advance(co, now_us); /* no boot-up wait: straight on */
}

void ks_co_poll(ks_canopen *co, uint32_t now_us)
{
    ks_sdo_poll(&co->sdo, now_us);
    ks_co_cfg_advance(co, now_us);
    if (!co->supervising) return;
    uint32_t timeout_us = (uint32_t)co->conf.heartbeat_timeout_ms * 1000u;
    for (int j = 0; j < co->n_drives; j++)
        if (ks_co_drive_check(&co->drive[j], timeout_us, now_us)) co->heartbeat_losses++;
}

int ks_co_sdo_write(ks_canopen *co, uint8_t node, uint16_t index, uint8_t subindex, uint32_t value,
                    uint8_t size, uint32_t now_us)
{
    if (co->cfg == KS_CO_CFG_RUNNING) return -1;
    return ks_sdo_download(&co->sdo, node, index, subindex, value, size, now_us);
}

int ks_co_sdo_read(ks_canopen *co, uint8_t node, uint16_t index, uint8_t subindex, uint32_t now_us)
{
    if (co->cfg == KS_CO_CFG_RUNNING) return -1;
    return ks_sdo_upload(&co->sdo, node, index, subindex, now_us);
}
