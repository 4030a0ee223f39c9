/* kinsync CANopen manager of the joint bus: drives are nodes 1..n_drives (joint j = node j + 1).
 * Start-up configuration over SDO, NMT, SYNC producer, RPDO1/TPDO1 in CSP, CiA 402 walk,
 * heartbeat and EMCY consumers. Pure C, no OS: frames out through a ks_can_tx, in through
 * ks_co_on_frame; time is a wrapping uint32_t in microseconds. Fields are read-only for the app. */
#ifndef KS_CANOPEN_H
#define KS_CANOPEN_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_can.h"
#include "ks_cia.h"
#include "ks_cia402.h"
#include "ks_co_cfg.h"
#include "ks_co_drive.h"
#include "ks_co_sdo.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { KS_CO_CFG_IDLE, KS_CO_CFG_RUNNING, KS_CO_CFG_DONE, KS_CO_CFG_FAILED } ks_co_cfg_state;

typedef struct {
    ks_can_tx tx;
    ks_co_config conf;
    ks_sdo_client sdo;               /* the one SDO channel (configuration, then ks_co_sdo_write/read) */
    ks_co_drive drive[KS_BUS_MAX_NODE];
    uint8_t n_drives;
    /* start-up configuration */
    ks_co_cfg_state cfg;
    uint8_t cfg_phase;               /* internal: boot wait, SDO table, done */
    uint8_t cfg_drive;               /* internal: drive index of the current write */
    uint8_t cfg_step;                /* internal: table step of the current write */
    bool cfg_verify;                 /* internal: reading back an object that refused a write as read-only */
    ks_age cfg_boot_wait;            /* internal: since the boot-up wait began */
    uint8_t cfg_fail_node;           /* when FAILED: drive, object and abort code (0 = timeout) */
    uint16_t cfg_fail_index;
    uint8_t cfg_fail_subindex;
    uint32_t cfg_fail_abort;
    /* cyclic */
    bool supervising;                /* heartbeat supervision on (since NMT start) */
    uint32_t start_us;               /* time of NMT start */
    uint32_t sync_count;
    uint32_t last_sync_us;
    /* counters */
    uint32_t malformed;              /* joint-bus ids with a bad length, node or content (returned -1) */
    uint32_t unexpected;             /* well-formed joint-bus frames nobody asked for (returned 1) */
    uint32_t tx_errors;              /* NMT/SYNC/RPDO frames the bus refused (SDO: sdo.tx_errors) */
    uint32_t heartbeat_losses;       /* all drives */
} ks_canopen;

/* Idle manager of drives 1..n_drives (1..KS_BUS_MAX_NODE) sending through tx; -1 if n_drives or cfg is bad. */
int ks_co_init(ks_canopen *co, const ks_can_tx *tx, uint8_t n_drives, const ks_co_config *cfg);

/* (Re)starts configuration: NMT reset communication, boot-up wait, NMT pre-operational, the SDO table
 * per drive (ks_co_cfg.h; a read-only object passes if it already holds the value), NMT start;
 * progress in ks_co_on_frame / ks_co_poll, result in co->cfg. */
void ks_co_configure(ks_canopen *co, uint32_t now_us);

/* Consumes SDO responses, heartbeats, EMCY, TPDO1 (may send the next configuration SDO); 1 handled
 * joint-bus frame, 0 not a joint-bus id (host link...), -1 joint-bus id but malformed (counted). */
int ks_co_on_frame(ks_canopen *co, const ks_can_frame *f, uint32_t now_us);

/* Time step: SDO timeouts and retries, boot-up wait, next configuration step, heartbeat loss. */
void ks_co_poll(ks_canopen *co, uint32_t now_us);

/* Sends SYNC and clears every drive's tpdo_fresh; -1 if the bus refused it. */
int ks_co_sync(ks_canopen *co, uint32_t now_us);

/* 1 if every drive's TPDO1 arrived since the last SYNC, else 0. */
int ks_co_all_fresh(const ks_canopen *co);

/* Bit j set when drive j's TPDO1 arrived since the last SYNC. */
uint32_t ks_co_fresh_mask(const ks_canopen *co);

/* One RPDO1 per drive: target[j] counts and the controlword ks_402_controlword picks from the drive's
 * last statusword; -1 if configuration is not DONE (nothing sent) or the bus refused a frame. */
int ks_co_send_rpdo(ks_canopen *co, const int32_t *target, bool enable, bool fault_reset);

/* CiA 402 state of drive j from its last statusword. */
ks_402_state ks_co_drive_state(const ks_canopen *co, int j);

/* Most urgent fault of drive j (heartbeat, NMT state, statusword fault, EMCY); NONE if j is out of range. */
ks_co_fault ks_co_fault_of(const ks_canopen *co, int j);

/* First drive with a fault: its index in *j and the fault; KS_CO_FAULT_NONE (and *j = -1) if none. */
ks_co_fault ks_co_first_fault(const ks_canopen *co, int *j);

/* Clears every drive's emcy_pending (after the app acknowledged them, e.g. on fault reset). */
void ks_co_clear_emcy(ks_canopen *co);

/* Sends NMT command (KS_NMT_*) to node (0 = all); -1 if the bus refused it. */
int ks_co_nmt(ks_canopen *co, uint8_t command, uint8_t node);

/* Starts an expedited SDO write (size 1, 2, 4 or 3 bytes); -1 while configuring or another SDO is busy. */
int ks_co_sdo_write(ks_canopen *co, uint8_t node, uint16_t index, uint8_t subindex, uint32_t value,
                    uint8_t size, uint32_t now_us);

/* Starts an expedited SDO read; result in co->sdo (status, value, size, abort_code); -1 as for a write. */
int ks_co_sdo_read(ks_canopen *co, uint8_t node, uint16_t index, uint8_t subindex, uint32_t now_us);

#ifdef __cplusplus
}
#endif

#endif
