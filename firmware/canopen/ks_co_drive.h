/* One drive as the manager sees it: heartbeat/NMT state, EMCY, TPDO1 feedback, and its fault summary. */
#ifndef KS_CO_DRIVE_H
#define KS_CO_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_cia.h"
#include "ks_time.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_CO_NMT_UNKNOWN 0xFFu /* nmt_state before any heartbeat */

typedef enum {
    KS_CO_FAULT_NONE,
    KS_CO_FAULT_HEARTBEAT_LOST,   /* no heartbeat for heartbeat_timeout_ms (or none since start) */
    KS_CO_FAULT_NOT_OPERATIONAL,  /* rebooted since start, or left Operational after reaching it */
    KS_CO_FAULT_DRIVE_FAULT,      /* last statusword has bit 3 set (fault or fault reaction) */
    KS_CO_FAULT_EMCY              /* an EMCY with a non-zero code is pending */
} ks_co_fault;

typedef struct {
    uint8_t node;
    /* NMT and heartbeat */
    uint8_t nmt_state;          /* of the last heartbeat (KS_NMT_STATE_*), KS_CO_NMT_UNKNOWN before one */
    bool bootup_seen;           /* a boot-up arrived since the last ks_co_configure */
    bool heartbeat_seen;        /* any heartbeat (boot-up included) since init */
    bool heartbeat_lost;        /* supervised and silent too long; cleared by the next heartbeat */
    bool watched;               /* supervision on (from NMT start) */
    bool operational_seen;      /* a heartbeat said Operational since supervision started */
    bool rebooted;              /* a boot-up arrived while supervised (configuration lost) */
    uint32_t last_heartbeat_us;
    ks_age heartbeat_age;       /* supervision: since its start or the last heartbeat, whichever is later */
    uint32_t heartbeat_losses;  /* times heartbeat_lost was raised */
    uint32_t bootups;
    /* TPDO1: statusword + position actual */
    uint16_t statusword;
    int32_t position;           /* counts */
    bool tpdo_seen;
    bool tpdo_fresh;            /* TPDO1 arrived since the last SYNC */
    uint32_t tpdo_count;
    uint32_t last_tpdo_us;
    /* EMCY */
    bool emcy_pending;          /* non-zero EMCY code received; cleared only by ks_co_clear_emcy */
    ks_emcy last_emcy;          /* last EMCY received, code 0 (error reset) included */
    uint32_t emcy_count;
    /* RPDO1 */
    uint16_t controlword;       /* last one sent */
} ks_co_drive;

/* Fresh record of drive `node`: nothing seen, not supervised. */
void ks_co_drive_init(ks_co_drive *d, uint8_t node);

/* Takes a heartbeat/boot-up with NMT state; -1 (ignored) if state is not a CiA 301 NMT state. */
int ks_co_drive_heartbeat(ks_co_drive *d, uint8_t state, uint32_t now_us);

/* Takes an EMCY: recorded and counted; a non-zero code sets emcy_pending. */
void ks_co_drive_emcy(ks_co_drive *d, const ks_emcy *e);

/* Takes a TPDO1: statusword and position actual, marks it fresh. */
void ks_co_drive_tpdo(ks_co_drive *d, const ks_pdo *p, uint32_t now_us);

/* Starts heartbeat supervision at now_us (the first heartbeat is due within the timeout). */
void ks_co_drive_watch(ks_co_drive *d, uint32_t now_us);

/* Supervision step: raises heartbeat_lost when silent longer than timeout_us; 1 on a new loss. */
int ks_co_drive_check(ks_co_drive *d, uint32_t timeout_us, uint32_t now_us);

/* The drive's most urgent fault condition now, KS_CO_FAULT_NONE if none. */
ks_co_fault ks_co_drive_fault(const ks_co_drive *d);

#ifdef __cplusplus
}
#endif

#endif
