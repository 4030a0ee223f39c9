/* The bxCAN driver (firmware/port/stm32f4/ks_bxcan.c) against a register model in RAM: the
 * initialisation sequence and register values worked out by hand from RM0090, the acceptance filters
 * evaluated the way the hardware matches them for every standard id, mailbox use in request order,
 * FIFO 0 reads, overruns, the bus-off recovery sequence, a step per poll that never waits, and the
 * past periods' SYNC and RPDOs dropped at a period start (aborted in their mailboxes). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_bxcan.h"

/* The model: INAK follows INRQ when the controller "works"; every new MCR value is logged. */
typedef struct {
    ks_bxcan_regs r;
    int inak_follows;
    uint32_t mcr_log[16];
    int n_mcr;
    int pended;
    int settles; /* calls of settle: the driver waiting for the controller */
} model;

static void settle(void *ctx)
{
    model *m = ctx;
    m->settles++;
    if (m->n_mcr < 16 && (m->n_mcr == 0 || m->mcr_log[m->n_mcr - 1] != m->r.MCR)) m->mcr_log[m->n_mcr++] = m->r.MCR;
    if (!m->inak_follows) return;
    if (m->r.MCR & 1u) m->r.MSR |= 1u;
    else m->r.MSR &= ~1u;
}

static void pend(void *ctx) { ((model *)ctx)->pended++; }

static int start(model *m, ks_bxcan *d)
{
    memset(m, 0, sizeof *m);
    m->inak_follows = 1;
    m->r.MCR = 0x00010002u; /* reset value: sleep, debug freeze */
    m->r.MSR = 0x00000C02u;
    memset(d, 0, sizeof *d);
    d->settle = settle;
    d->pend_tx = pend;
    d->ctx = m;
    ks_bxcan_timing t;
    assert_int_equal(ks_bxcan_timing_for(42000000u, 1000000u, &t), 0);
    return ks_bxcan_init(d, &m->r, &t, ks_bxcan_firmware_ids, ks_bxcan_firmware_ids_n);
}

static void test_register_block_layout(void **state)
{
    (void)state;
    assert_int_equal(offsetof(ks_bxcan_regs, BTR), 0x01C);
    assert_int_equal(offsetof(ks_bxcan_regs, tx[0].TIR), 0x180);
    assert_int_equal(offsetof(ks_bxcan_regs, tx[2].TDHR), 0x1AC);
    assert_int_equal(offsetof(ks_bxcan_regs, rx[0].RIR), 0x1B0);
    assert_int_equal(offsetof(ks_bxcan_regs, rx[1].RDHR), 0x1CC);
    assert_int_equal(offsetof(ks_bxcan_regs, FMR), 0x200);
    assert_int_equal(offsetof(ks_bxcan_regs, FS1R), 0x20C);
    assert_int_equal(offsetof(ks_bxcan_regs, FFA1R), 0x214);
    assert_int_equal(offsetof(ks_bxcan_regs, FA1R), 0x21C);
    assert_int_equal(offsetof(ks_bxcan_regs, filter[0].FR1), 0x240);
    assert_int_equal(offsetof(ks_bxcan_regs, filter[27].FR2), 0x31C);
}

static void test_init_values(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    /* what the controller saw while the driver waited: init requested (sleep cleared), then normal
     * mode with TXFP */
    assert_int_equal(m.n_mcr, 2);
    assert_int_equal(m.mcr_log[0], 0x1u);
    assert_int_equal(m.mcr_log[1], 0x4u);
    assert_int_equal(m.r.MCR, 0x4u);          /* TXFP only: no ABOM, NART, sleep, debug freeze */
    assert_int_equal(m.r.BTR, 0x011A0002u);   /* 1 Mbit/s at 42 MHz: BRP 3, TS1 11, TS2 2, SJW 1 */
    assert_int_equal(m.r.IER, 0x840Bu);       /* TMEIE, FMPIE0, FOVIE0, BOFIE, ERRIE */
    assert_int_equal(m.r.FMR & 1u, 0);        /* filters out of init */
    assert_int_equal(m.r.FA1R, 0x7u);         /* 5 rules: 3 banks */
    assert_int_equal(m.r.FM1R & 0x7u, 0);     /* mask mode */
    assert_int_equal(m.r.FS1R & 0x7u, 0);     /* 16-bit scale */
    assert_int_equal(m.r.FFA1R & 0x7u, 0);    /* FIFO 0 */
    /* STID << 5, mask << 5 with RTR and IDE (0x18) in the mask: data frames with 11-bit ids only */
    assert_int_equal(m.r.filter[0].FR1, 0xF0181000u); /* 0x080 / 0x780 */
    assert_int_equal(m.r.filter[0].FR2, 0xF0183000u); /* 0x180 / 0x780 */
    assert_int_equal(m.r.filter[1].FR1, 0xF018B000u); /* 0x580 / 0x780 */
    assert_int_equal(m.r.filter[1].FR2, 0xF018E000u); /* 0x700 / 0x780 */
    assert_int_equal(m.r.filter[2].FR1, 0xFC18D000u); /* 0x680 / 0x7E0 */
    assert_int_equal(m.r.filter[2].FR2, 0xFC18D000u); /* repeated: 5 rules fill 3 banks */
}

/* The hardware's 16-bit mask-mode match (RM0090 32.7.4) over the active banks. */
static int hardware_accepts(const ks_bxcan_regs *r, uint32_t id, int ide, int rtr)
{
    uint32_t word = id << 5 | (uint32_t)rtr << 4 | (uint32_t)ide << 3;
    for (unsigned b = 0; b < 14; b++) {
        if (!(r->FA1R & (1u << b))) continue;
        uint32_t regs[2] = {r->filter[b].FR1, r->filter[b].FR2};
        for (int k = 0; k < 2; k++) {
            uint32_t fid = regs[k] & 0xFFFFu, mask = regs[k] >> 16;
            if (((word ^ fid) & mask) == 0) return 1;
        }
    }
    return 0;
}

/* The test's own list of what the firmware must hear (kinsync.dbc), 24 nodes at most. */
static int firmware_wants(uint32_t id)
{
    uint32_t node = id & 0x7Fu, base = id & 0x780u;
    if ((base == 0x080u || base == 0x180u || base == 0x580u || base == 0x700u) && node >= 1 && node <= 24) return 1;
    return id == 0x680u || id == 0x681u || (id >= 0x690u && id <= 0x693u);
}

static void test_filters_pass_what_the_firmware_hears(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    int passed = 0;
    for (uint32_t id = 0; id < 0x800u; id++) {
        if (firmware_wants(id)) assert_true(hardware_accepts(&m.r, id, 0, 0));
        passed += hardware_accepts(&m.r, id, 0, 0);
        assert_false(hardware_accepts(&m.r, id, 0, 1)); /* remote frames never */
    }
    assert_false(hardware_accepts(&m.r, 0x181, 1, 0)); /* nor extended ids */
    /* RPDO1, SDO requests and NMT, which the firmware sends, do not come back in */
    assert_false(hardware_accepts(&m.r, 0x201, 0, 0));
    assert_false(hardware_accepts(&m.r, 0x601, 0, 0));
    assert_false(hardware_accepts(&m.r, 0x000, 0, 0));
    assert_true(passed <= 4 * 128 + 32); /* the four node ranges and 0x680..0x69F */
}

static void test_init_fails_when_the_controller_never_answers(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    memset(&m, 0, sizeof m);
    memset(&d, 0, sizeof d);
    d.settle = settle;
    d.ctx = &m; /* inak_follows 0: no clock, or no recessive bus on RX */
    ks_bxcan_timing t;
    assert_int_equal(ks_bxcan_timing_for(42000000u, 1000000u, &t), 0);
    assert_int_equal(ks_bxcan_init(&d, &m.r, &t, ks_bxcan_firmware_ids, ks_bxcan_firmware_ids_n), -1);
    m.inak_follows = 1;
    assert_int_equal(ks_bxcan_init(&d, &m.r, &t, ks_bxcan_firmware_ids, 0), -1);
    assert_int_equal(ks_bxcan_init(&d, &m.r, &t, ks_bxcan_firmware_ids, KS_BXCAN_MAX_ACCEPT + 1), -1);
}

static ks_can_frame frame(uint32_t id, uint8_t dlc)
{
    ks_can_frame f = {id, dlc, {0}};
    for (int i = 0; i < 8; i++) f.data[i] = (uint8_t)(id + (uint32_t)i);
    return f;
}

#define TME_ALL (7u << 26)

static void test_mailboxes_in_request_order(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    for (uint32_t k = 0; k < 5; k++) {
        ks_can_frame f = frame(0x201 + k, (uint8_t)(8 - k));
        assert_int_equal(ks_bxcan_send(&d, &f), 0);
    }
    assert_int_equal(m.pended, 5);
    m.r.TSR = TME_ALL;
    ks_bxcan_tx_isr(&d);
    for (unsigned b = 0; b < 3; b++) {
        assert_int_equal(m.r.tx[b].TIR, (0x201u + b) << 21 | 1u); /* STID, TXRQ */
        assert_int_equal(m.r.tx[b].TDTR, 8u - b);
        ks_can_frame g = frame(0x201u + b, 0);
        assert_int_equal(m.r.tx[b].TDLR, (uint32_t)g.data[0] | (uint32_t)g.data[1] << 8 | (uint32_t)g.data[2] << 16 | (uint32_t)g.data[3] << 24);
        assert_int_equal(m.r.tx[b].TDHR, (uint32_t)g.data[4] | (uint32_t)g.data[5] << 8 | (uint32_t)g.data[6] << 16 | (uint32_t)g.data[7] << 24);
    }
    /* mailbox 1 completes: RQCP1 cleared by writing it, frame 4 goes into mailbox 1 */
    m.r.TSR = (1u << 27) | (1u << 8) | (1u << 9);
    ks_bxcan_tx_isr(&d);
    assert_int_equal(d.n.tx_ok, 1);
    assert_int_equal(m.r.tx[1].TIR, 0x204u << 21 | 1u);
    /* mailbox 0 fails (RQCP without TXOK): counted, frame 5 follows */
    m.r.TSR = (1u << 26) | (1u << 0) | (1u << 3);
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.TSR, 1u); /* wrote RQCP0 */
    assert_int_equal(d.n.tx_failed, 1);
    assert_int_equal(m.r.tx[0].TIR, 0x205u << 21 | 1u);
    /* nothing queued: an empty mailbox stays empty */
    m.r.tx[2].TIR = 0;
    m.r.TSR = 1u << 28;
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.tx[2].TIR, 0);
}

static void test_tx_ring_full_refuses(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    ks_can_frame f = frame(0x201, 8);
    for (unsigned k = 0; k < KS_BXCAN_RING; k++) assert_int_equal(ks_bxcan_send(&d, &f), 0);
    assert_int_equal(ks_bxcan_send(&d, &f), -1);
    assert_int_equal(d.n.tx_refused, 1);
}

static void put_rx(model *m, uint32_t rir, uint32_t dlc, uint32_t lo, uint32_t hi)
{
    m->r.rx[0].RIR = rir;
    m->r.rx[0].RDTR = dlc;
    m->r.rx[0].RDLR = lo;
    m->r.rx[0].RDHR = hi;
    m->r.RF0R = 1u; /* one message pending */
}

static void test_fifo0_reads(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    put_rx(&m, 0x181u << 21, 6, 0x44332211u, 0x00006655u);
    ks_bxcan_rx0_isr(&d);
    assert_int_equal(m.r.RF0R, 1u << 5); /* RFOM0: slot released */
    ks_can_frame f;
    assert_int_equal(ks_bxcan_recv(&d, &f), 1);
    assert_int_equal(f.id, 0x181);
    assert_int_equal(f.dlc, 6);
    const uint8_t want[8] = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0, 0};
    assert_memory_equal(f.data, want, 8);
    assert_int_equal(ks_bxcan_recv(&d, &f), 0);
    /* an extended frame (IDE) is read, released and ignored; an overrun is counted and cleared */
    put_rx(&m, 0x181u << 21 | 1u << 2, 8, 0, 0);
    m.r.RF0R |= 1u << 4;
    ks_bxcan_rx0_isr(&d);
    assert_int_equal(d.n.rx_ignored, 1);
    assert_int_equal(d.n.rx_overruns, 1);
    assert_int_equal(ks_bxcan_recv(&d, &f), 0);
    /* a full ring drops and counts */
    for (unsigned k = 0; k < KS_BXCAN_RING + 2; k++) {
        put_rx(&m, 0x701u << 21, 1, 5, 0);
        ks_bxcan_rx0_isr(&d);
    }
    assert_int_equal(d.n.rx_dropped, 2);
    assert_int_equal(d.n.rx, KS_BXCAN_RING + 4);
}

#define ESR_BOFF 0x4u

/* One ks_bxcan_poll, which must not wait for the controller: no settle call during it. */
static void poll(model *m, ks_bxcan *d, uint32_t now_us)
{
    int settles = m->settles;
    ks_bxcan_poll(d, now_us);
    assert_int_equal(m->settles, settles);
}

/* From INRQ set (at t): the controller answers every step between two passes and rejoins. */
static void rejoin(model *m, ks_bxcan *d, uint32_t t)
{
    settle(m);
    poll(m, d, t + 1000);
    settle(m);
    m->r.ESR = 0;
    poll(m, d, t + 2000);
}

static void test_bus_off_recovery(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    m.r.ESR = 0xFF000000u | 0x00F80000u | (3u << 4) | 0x7u; /* REC 255, TEC 248, stuff error, BOFF EPVF EWGF */
    poll(&m, &d, 1000);
    assert_int_equal(d.n.bus_off, 1);
    assert_int_equal(d.n.tec, 248);
    assert_int_equal(d.n.rec, 255);
    assert_int_equal(d.n.lec, 3);
    assert_true(d.n.error_passive);
    /* in bus-off the TX interrupt leaves the mailboxes alone */
    ks_can_frame f = frame(0x601, 8); /* an SDO request: not period-bound, it survives the recovery */
    ks_bxcan_send(&d, &f);
    m.r.TSR = TME_ALL;
    m.r.tx[0].TIR = 0;
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.tx[0].TIR, 0);
    /* before the holdoff: nothing; after: INRQ set (TXFP kept), and the poll returns at once */
    int pended = m.pended;
    m.n_mcr = 0;
    poll(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US - 1);
    assert_int_equal(m.r.MCR, 0x4u);
    poll(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US);
    assert_int_equal(m.r.MCR, 0x5u);
    assert_int_equal(d.n.recoveries, 0);
    assert_int_equal(m.pended, ++pended); /* the recovery's start ends the epoch: the interrupt drops the cut period */
    ks_bxcan_tx_isr(&d);
    /* the controller answers between passes: INAK, then INRQ cleared; INAK clears, but BOFF stays
     * set until 128 x 11 recessive bits: not back yet, and not a second bus-off */
    settle(&m);
    poll(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US + 1000);
    assert_int_equal(m.r.MCR, 0x4u);
    settle(&m);
    poll(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US + 2000);
    assert_int_equal(d.n.recoveries, 0);
    assert_int_equal(d.n.bus_off, 1);
    assert_int_equal(m.pended, pended);
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.tx[0].TIR, 0);
    /* BOFF clears: back on the bus, transmitting again */
    m.r.ESR = 0;
    poll(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US + 3000);
    assert_int_equal(d.n.recoveries, 1);
    assert_int_equal(d.n.bus_off, 1);
    assert_int_equal(m.mcr_log[0], 0x5u);
    assert_int_equal(m.mcr_log[1], 0x4u);
    assert_int_equal(m.pended, pended + 1);
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.tx[0].TIR, 0x601u << 21 | 1u);
    assert_int_equal(d.n.tx_stale, 0);
    /* a recovery the controller does not answer: no waiting in any pass; counted after the timeout,
     * INRQ cleared, and tried again after another holdoff */
    m.r.ESR = ESR_BOFF;
    poll(&m, &d, 500000);
    assert_int_equal(d.n.bus_off, 2);
    m.inak_follows = 0;
    poll(&m, &d, 500000 + KS_BXCAN_BUS_OFF_HOLDOFF_US);
    assert_int_equal(m.r.MCR, 0x5u);
    settle(&m);
    poll(&m, &d, 500000 + KS_BXCAN_BUS_OFF_HOLDOFF_US + KS_BXCAN_RECOVERY_TIMEOUT_US - 1);
    assert_int_equal(d.n.recovery_failed, 0);
    poll(&m, &d, 500000 + KS_BXCAN_BUS_OFF_HOLDOFF_US + KS_BXCAN_RECOVERY_TIMEOUT_US);
    assert_int_equal(d.n.recovery_failed, 1);
    assert_int_equal(m.r.MCR, 0x4u);
    m.inak_follows = 1;
    uint32_t again = 500000 + 2 * KS_BXCAN_BUS_OFF_HOLDOFF_US + KS_BXCAN_RECOVERY_TIMEOUT_US;
    poll(&m, &d, again - 1);
    assert_int_equal(m.r.MCR, 0x4u);
    poll(&m, &d, again);
    rejoin(&m, &d, again);
    assert_int_equal(d.n.recoveries, 2);
    assert_int_equal(d.n.bus_off, 2);
}

/* The clock wraps during the holdoff: it still lasts KS_BXCAN_BUS_OFF_HOLDOFF_US. */
static void test_bus_off_holdoff_across_the_wrap(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    uint32_t t0 = 0xFFFFFFFFu - 40000u;
    m.r.ESR = ESR_BOFF;
    poll(&m, &d, t0);
    poll(&m, &d, t0 + KS_BXCAN_BUS_OFF_HOLDOFF_US - 1u);
    assert_int_equal(m.r.MCR, 0x4u);
    poll(&m, &d, t0 + KS_BXCAN_BUS_OFF_HOLDOFF_US);
    assert_int_equal(m.r.MCR, 0x5u);
}

#define SYNC 0x080u
#define SDO_REQUEST 0x601u
#define RPDO(node) (0x200u + (node))
#define FW_STATUS 0x6A0u
#define TSR_ABRQ(m) (0x80u << (8u * (m)))
#define TSR_TME(m) (1u << (26u + (m)))
#define TSR_DONE(m, ok) ((1u << (8u * (m))) | ((ok) ? 2u << (8u * (m)) : 0u) | TSR_TME(m)) /* RQCP, TXOK, TME */

static void send(ks_bxcan *d, uint32_t id, uint8_t tag)
{
    ks_can_frame f = {id, 1, {tag}};
    assert_int_equal(ks_bxcan_send(d, &f), 0);
}

/* what mailbox b holds: id, and the first data byte */
static void assert_mailbox(const model *m, unsigned b, uint32_t id, uint8_t tag)
{
    assert_int_equal(m->r.tx[b].TIR, id << 21 | 1u);
    assert_int_equal(m->r.tx[b].TDLR & 0xFFu, tag);
}

/* A period's frames as the app sends them: SYNC, the RPDO1s, its status. */
static void send_period(ks_bxcan *d, uint8_t period)
{
    send(d, SYNC, period);
    for (uint32_t node = 1; node <= 3; node++) send(d, RPDO(node), period);
    send(d, FW_STATUS, period);
}

/* Issue 11: in bus-off the ring kept filling with SYNC and RPDOs, and after the recovery the old
 * targets went out in a burst. Now each period start drops the past periods' SYNC and RPDOs, in the
 * ring and in pending mailboxes (aborted), and only the other frames wait for the bus. */
static void test_bus_off_drops_past_periods(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    /* period 0: SYNC, RPDO 1 and an SDO request in the mailboxes, then bus-off: they stay pending */
    ks_bxcan_new_period(&d);
    send(&d, SYNC, 0);
    send(&d, RPDO(1), 0);
    send(&d, SDO_REQUEST, 0);
    m.r.TSR = TME_ALL;
    ks_bxcan_tx_isr(&d);
    m.r.TSR = 0;
    m.r.ESR = ESR_BOFF;
    poll(&m, &d, 1000);
    assert_int_equal(d.n.bus_off, 1);
    /* period 1 starts: the interrupt aborts the SYNC's and the RPDO's mailboxes, not the SDO's */
    ks_bxcan_new_period(&d);
    send_period(&d, 1);
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.TSR, TSR_ABRQ(0) | TSR_ABRQ(1));
    m.r.TSR = TSR_DONE(0, 0) | TSR_DONE(1, 0); /* aborted: RQCP without TXOK, empty */
    ks_bxcan_tx_isr(&d);
    assert_int_equal(d.n.tx_stale, 2);
    assert_int_equal(d.n.tx_failed, 0);
    assert_int_equal(m.r.TSR, 0x0101u); /* wrote RQCP0, RQCP1 */
    /* periods 2, 3, 4 (an SDO request queued in 3): each drops the SYNC and RPDOs of the one before */
    for (uint8_t p = 2; p <= 4; p++) {
        ks_bxcan_new_period(&d);
        if (p == 3) send(&d, SDO_REQUEST + 1u, 3);
        send_period(&d, p);
        m.r.TSR = TSR_TME(0) | TSR_TME(1);
        ks_bxcan_tx_isr(&d);
        assert_int_equal(d.n.tx_stale, 2u + 4u * (p - 1u));
    }
    assert_int_equal(ks_ring_count(&d.tx), 4u + 1u + 4u); /* four statuses, the SDO, period 4's SYNC and RPDOs */
    /* the recovery starts: period 4's SYNC and RPDOs go too (they would be late) */
    poll(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US);
    ks_bxcan_tx_isr(&d);
    assert_int_equal(d.n.tx_stale, 18);
    rejoin(&m, &d, 1000 + KS_BXCAN_BUS_OFF_HOLDOFF_US);
    assert_int_equal(d.n.recoveries, 1);
    /* back on the bus: only what is not period-bound goes out, in order */
    m.r.TSR = TSR_TME(0) | TSR_TME(1);
    ks_bxcan_tx_isr(&d);
    assert_mailbox(&m, 0, FW_STATUS, 1);
    assert_mailbox(&m, 1, FW_STATUS, 2);
    assert_mailbox(&m, 2, SDO_REQUEST, 0); /* pending since before the bus-off */
    m.r.TSR = TSR_DONE(0, 1) | TSR_DONE(1, 1) | TSR_DONE(2, 1);
    ks_bxcan_tx_isr(&d);
    assert_mailbox(&m, 0, SDO_REQUEST + 1u, 3);
    assert_mailbox(&m, 1, FW_STATUS, 3);
    assert_mailbox(&m, 2, FW_STATUS, 4);
    assert_int_equal(ks_ring_count(&d.tx), 0);
    assert_int_equal(d.n.tx_ok, 3);
    assert_int_equal(d.n.tx_stale, 18);
}

/* Without a bus-off: the bus (or the loop) fell behind, and a period starts with frames of the last
 * one still queued. Those SYNC and RPDOs are dropped; what the new period sends, from its start on,
 * goes. An abort that comes too late (the mailbox was already on the bus) counts as sent. The epoch
 * wraps past 2^32 here. */
static void test_new_period_drops_what_the_last_one_left(void **state)
{
    (void)state;
    static model m;
    static ks_bxcan d;
    assert_int_equal(start(&m, &d), 0);
    d.epoch = d.isr.epoch = 0xFFFFFFFFu;
    send_period(&d, 1);
    m.r.TSR = TME_ALL;
    ks_bxcan_tx_isr(&d); /* SYNC, RPDO 1, RPDO 2 in the mailboxes; RPDO 3 and the status wait */
    m.r.TSR = 0;
    ks_bxcan_new_period(&d);
    send_period(&d, 2); /* the late plan of period 1 would go here too: after the new period's start */
    ks_bxcan_tx_isr(&d);
    assert_int_equal(m.r.TSR, TSR_ABRQ(0) | TSR_ABRQ(1) | TSR_ABRQ(2));
    assert_int_equal(d.n.tx_stale, 1); /* RPDO 3 of period 1, out of the ring */
    ks_bxcan_tx_isr(&d); /* again, with no new epoch: nothing more */
    assert_int_equal(d.n.tx_stale, 1);
    m.r.TSR = TSR_DONE(0, 1) | TSR_DONE(1, 0) | TSR_DONE(2, 0); /* the SYNC was already on the bus */
    ks_bxcan_tx_isr(&d);
    assert_int_equal(d.n.tx_ok, 1);
    assert_int_equal(d.n.tx_stale, 3);
    assert_int_equal(d.n.tx_failed, 0);
    assert_mailbox(&m, 0, FW_STATUS, 1);
    assert_mailbox(&m, 1, SYNC, 2);
    assert_mailbox(&m, 2, RPDO(1), 2);
    assert_int_equal(ks_ring_count(&d.tx), 3); /* period 2's RPDO 2, RPDO 3, status */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_register_block_layout),
        cmocka_unit_test(test_init_values),
        cmocka_unit_test(test_filters_pass_what_the_firmware_hears),
        cmocka_unit_test(test_init_fails_when_the_controller_never_answers),
        cmocka_unit_test(test_mailboxes_in_request_order),
        cmocka_unit_test(test_tx_ring_full_refuses),
        cmocka_unit_test(test_fifo0_reads),
        cmocka_unit_test(test_bus_off_recovery),
        cmocka_unit_test(test_bus_off_holdoff_across_the_wrap),
        cmocka_unit_test(test_bus_off_drops_past_periods),
        cmocka_unit_test(test_new_period_drops_what_the_last_one_left),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
