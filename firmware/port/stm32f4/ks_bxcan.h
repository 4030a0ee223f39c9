/* bxCAN driver for the STM32F405's CAN1 (RM0090 chapter 32): initialisation with bit timing and
 * acceptance filters, three TX mailboxes fed in request order from a frame ring, FIFO 0 into a frame
 * ring, error counters, software bus-off recovery, and the period-bound frames (SYNC, RPDO1) of past
 * periods dropped when a period starts. Pure C on a register block given by pointer, so a RAM model
 * tests it on the host (tests/stm32f4/test_bxcan.c). */
#ifndef KS_BXCAN_H
#define KS_BXCAN_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "ks_bxcan_timing.h"
#include "ks_can.h"
#include "ks_ring.h"
#include "ks_shared_count.h"
#include "ks_time.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The register block, as laid out from the base address (CAN1 0x40006400). */
typedef struct {
    volatile uint32_t MCR, MSR, TSR, RF0R, RF1R, IER, ESR, BTR; /* 0x000 */
    uint32_t reserved0[88];
    struct {
        volatile uint32_t TIR, TDTR, TDLR, TDHR;
    } tx[3]; /* 0x180 */
    struct {
        volatile uint32_t RIR, RDTR, RDLR, RDHR;
    } rx[2]; /* 0x1B0 */
    uint32_t reserved1[12];
    volatile uint32_t FMR, FM1R; /* 0x200 */
    uint32_t reserved2;
    volatile uint32_t FS1R; /* 0x20C */
    uint32_t reserved3;
    volatile uint32_t FFA1R; /* 0x214 */
    uint32_t reserved4;
    volatile uint32_t FA1R; /* 0x21C */
    uint32_t reserved5[8];
    struct {
        volatile uint32_t FR1, FR2;
    } filter[28]; /* 0x240 */
} ks_bxcan_regs;

/* A standard-id acceptance rule: a data frame passes when (id & mask) == (this id & mask). */
typedef struct {
    uint16_t id, mask;
} ks_bxcan_accept;

/* What the firmware listens for (kinsync.dbc): EMCY, TPDO1, SDO responses, heartbeats and the host
 * link's commands, task setup and poses. */
extern const ks_bxcan_accept ks_bxcan_firmware_ids[];
extern const unsigned ks_bxcan_firmware_ids_n;

#define KS_BXCAN_MAX_ACCEPT 28u /* two 16-bit rules per filter bank, CAN1's 14 banks */
#define KS_BXCAN_BUS_OFF_HOLDOFF_US 100000u
#define KS_BXCAN_RECOVERY_TIMEOUT_US 100000u /* from INRQ set to back on the bus; then another hold-off */
#define KS_BXCAN_RING 64u /* frames each way between the interrupts and the loop, a power of two */

typedef struct {
    /* counted by the interrupts, read by the loop */
    ks_shared_count tx_ok, tx_failed; /* mailboxes that completed with TXOK, or with an error or lost arbitration */
    ks_shared_count tx_stale;    /* period-bound frames of an ended epoch: taken out of the ring, or aborted */
    ks_shared_count rx, rx_dropped; /* frames taken from FIFO 0; of those, refused by a full RX ring */
    ks_shared_count rx_ignored;  /* extended or remote frames (the filters pass none, so: a fault) */
    ks_shared_count rx_overruns; /* FIFO 0 overruns (frames the hardware lost) */
    /* the loop's own */
    uint32_t tx_refused;         /* ks_bxcan_send with the TX ring full */
    uint32_t bus_off, recoveries, recovery_failed;
    uint8_t tec, rec, lec;       /* last read of CAN_ESR: error counters and last error code */
    bool error_passive;
} ks_bxcan_counters;

/* Where the controller stands, for ks_bxcan_poll's recovery: one step per call, no waiting. */
typedef enum {
    KS_BXCAN_ON_BUS,     /* error active or passive */
    KS_BXCAN_BUS_OFF,    /* the hold-off */
    KS_BXCAN_INIT_ENTER, /* INRQ set: waiting for INAK */
    KS_BXCAN_INIT_LEAVE, /* INRQ cleared: waiting for INAK to clear and BOFF with it (128 x 11 recessive bits) */
} ks_bxcan_bus;

/* A frame in the TX ring, with the epoch it was queued in. */
typedef struct {
    ks_can_frame frame;
    uint32_t epoch;
} ks_bxcan_tx_item;

typedef struct {
    ks_bxcan_regs *r;
    ks_ring tx;                  /* main loop -> TX interrupt */
    ks_ring rx;                  /* RX interrupt -> main loop */
    ks_bxcan_tx_item tx_slot[KS_BXCAN_RING];
    ks_can_frame rx_slot[KS_BXCAN_RING];
    /* main loop -> TX interrupt: ends at each period start and when a bus-off recovery starts;
     * the period-bound frames of an ended epoch are dropped */
    _Atomic uint32_t epoch;
    struct {                     /* the TX interrupt's own */
        uint32_t epoch;          /* the epoch it last dropped frames for */
        uint32_t mailbox_epoch[3];
        uint8_t bound;           /* mailboxes holding a period-bound frame */
        uint8_t aborting;        /* mailboxes it asked to abort */
    } isr;
    void (*pend_tx)(void *ctx);  /* makes the TX interrupt run (NVIC set-pending); the only mailbox writer */
    void (*settle)(void *ctx);   /* ks_bxcan_init's waits call it: a model's step, NULL on hardware */
    void *ctx;
    atomic_bool in_bus_off;      /* main loop -> TX interrupt: from bus-off until back on the bus, fill no mailbox */
    ks_bxcan_bus bus;            /* main loop only */
    ks_age since;                /* main loop only: since the bus-off (hold-off), or the recovery's start (timeout) */
    ks_bxcan_counters n;
} ks_bxcan;

/* Resets and configures the controller: normal mode, transmit in request order (TXFP), automatic
 * retransmission, software bus-off recovery, bit timing t, the n acceptance rules into FIFO 0, the
 * interrupts (mailbox empty, FIFO 0 pending and overrun, errors). 0, or -1 when the controller does not
 * enter or leave initialisation (no clock, or the RX pin never sees a recessive bus) or n is too large. */
int ks_bxcan_init(ks_bxcan *d, ks_bxcan_regs *r, const ks_bxcan_timing *t, const ks_bxcan_accept *acc, unsigned n);

/* Main loop: queues f and pends the TX interrupt; 0, or -1 when the ring is full (counted). */
int ks_bxcan_send(ks_bxcan *d, const ks_can_frame *f);

/* Main loop, as a period starts, before its frames are sent: ends the epoch, so the TX interrupt
 * drops the period-bound frames (ks_can_period_bound) of earlier ones still waiting, aborting their
 * mailboxes and taking them out of the ring, and counts them in tx_stale; other frames stay queued. */
void ks_bxcan_new_period(ks_bxcan *d);

/* Main loop: 1 and the next received frame, 0 if none. */
int ks_bxcan_recv(ks_bxcan *d, ks_can_frame *f);

/* TX interrupt: accounts for finished mailboxes, at a new epoch drops the stale period-bound frames,
 * fills the empty mailboxes from the ring. */
void ks_bxcan_tx_isr(ks_bxcan *d);

/* FIFO 0 interrupt: moves every pending frame into the ring, counts overruns. */
void ks_bxcan_rx0_isr(ks_bxcan *d);

/* Main loop: reads the error counters; in bus-off, recovers KS_BXCAN_BUS_OFF_HOLDOFF_US later by
 * entering and leaving initialisation (RM0090 32.7.6 with ABOM = 0), one step per call (it never waits
 * for the controller), and once BOFF has cleared restarts transmission. The period the bus-off cut
 * ends with the recovery's start: its SYNC and RPDOs would come late. A recovery not through within
 * KS_BXCAN_RECOVERY_TIMEOUT_US is counted and tried again after another hold-off. */
void ks_bxcan_poll(ks_bxcan *d, uint32_t now_us);

#ifdef __cplusplus
}
#endif

#endif
