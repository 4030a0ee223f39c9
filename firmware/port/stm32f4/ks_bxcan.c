#include "ks_bxcan.h"

#include <string.h>

#include "ks_wait.h"

/* RM0090 32.9: the bits this driver uses */
#define MCR_INRQ (1u << 0)
#define MCR_TXFP (1u << 2) /* mailboxes leave in request order, not by id: RPDOs before their SYNC */
#define MSR_INAK (1u << 0)
#define TSR_RQCP(m) (1u << (8u * (m)))
#define TSR_TXOK(m) (2u << (8u * (m)))
#define TSR_ABRQ(m) (0x80u << (8u * (m)))
#define TSR_TME(m) (1u << (26u + (m)))
#define RF0R_FMP0 3u
#define RF0R_FOVR0 (1u << 4)
#define RF0R_RFOM0 (1u << 5)
#define IER_TMEIE (1u << 0)
#define IER_FMPIE0 (1u << 1)
#define IER_FOVIE0 (1u << 3)
#define IER_BOFIE (1u << 10)
#define IER_ERRIE (1u << 15)
#define ESR_EPVF (1u << 1)
#define ESR_BOFF (1u << 2)
#define TIR_TXRQ (1u << 0)
#define RIR_RTR (1u << 1)
#define RIR_IDE (1u << 2)
#define FMR_FINIT (1u << 0)
#define FILTER16_DATA_ONLY 0x18u /* RTR and IDE bits of a 16-bit filter: in the mask, with id 0 */
#define WAIT_LOOPS 200000u       /* about 10 ms at 168 MHz; INAK follows within 11 bit times */

const ks_bxcan_accept ks_bxcan_firmware_ids[] = {
    {KS_ID_EMCY, 0x780},       /* 0x080..0x0FF: EMCY of nodes 1..127 (and SYNC, which only the firmware sends) */
    {KS_ID_TPDO1, 0x780},      /* 0x180..0x1FF */
    {KS_ID_SDO_TX, 0x780},     /* 0x580..0x5FF */
    {KS_ID_HEARTBEAT, 0x780},  /* 0x700..0x77F */
    {KS_ID_LINK_COMMAND, 0x7E0}, /* 0x680..0x69F: command, task, poses */
};
const unsigned ks_bxcan_firmware_ids_n = sizeof ks_bxcan_firmware_ids / sizeof ks_bxcan_firmware_ids[0];

static int wait_inak(ks_bxcan *d, bool set)
{
    return ks_wait_bits(&d->r->MSR, MSR_INAK, set ? MSR_INAK : 0u, WAIT_LOOPS, d->settle, d->ctx);
}

static uint32_t filter16(const ks_bxcan_accept *a)
{
    uint32_t id = (uint32_t)(a->id & 0x7FFu) << 5, mask = ((uint32_t)(a->mask & 0x7FFu) << 5) | FILTER16_DATA_ONLY;
    return (mask << 16) | id;
}

static void set_filters(ks_bxcan_regs *r, const ks_bxcan_accept *acc, unsigned n)
{
    r->FMR |= FMR_FINIT;
    unsigned banks = (n + 1u) / 2u;
    uint32_t used = (1u << banks) - 1u;
    r->FA1R &= ~used;
    r->FM1R &= ~used;  /* mask mode */
    r->FS1R &= ~used;  /* two 16-bit rules per bank */
    r->FFA1R &= ~used; /* FIFO 0 */
    for (unsigned b = 0; b < banks; b++) {
        const ks_bxcan_accept *second = 2u * b + 1u < n ? &acc[2u * b + 1u] : &acc[2u * b]; /* odd n: repeat */
        r->filter[b].FR1 = filter16(&acc[2u * b]);
        r->filter[b].FR2 = filter16(second);
    }
    r->FA1R |= used;
    r->FMR &= ~FMR_FINIT;
}

int ks_bxcan_init(ks_bxcan *d, ks_bxcan_regs *r, const ks_bxcan_timing *t, const ks_bxcan_accept *acc, unsigned n)
{
    void (*pend_tx)(void *) = d->pend_tx, (*settle)(void *) = d->settle;
    void *ctx = d->ctx;
    memset(d, 0, sizeof *d);
    d->r = r;
    d->pend_tx = pend_tx;
    d->settle = settle;
    d->ctx = ctx;
    KS_RING_INIT(&d->tx, d->tx_slot, KS_BXCAN_RING);
    KS_RING_INIT(&d->rx, d->rx_slot, KS_BXCAN_RING);
    if (n == 0 || n > KS_BXCAN_MAX_ACCEPT) return -1;
    r->MCR = MCR_INRQ; /* leaves sleep, requests initialisation; debug freeze, ABOM, NART, TXFP cleared */
    if (wait_inak(d, true) != 0) return -1;
    r->MCR = MCR_INRQ | MCR_TXFP;
    r->BTR = ks_bxcan_btr(t);
    set_filters(r, acc, n);
    r->IER = IER_TMEIE | IER_FMPIE0 | IER_FOVIE0 | IER_BOFIE | IER_ERRIE;
    r->MCR = MCR_TXFP; /* to normal mode: the controller joins after 11 recessive bits */
    return wait_inak(d, false);
}

int ks_bxcan_send(ks_bxcan *d, const ks_can_frame *f)
{
    ks_bxcan_tx_item item = {*f, atomic_load_explicit(&d->epoch, memory_order_relaxed)};
    if (ks_ring_put(&d->tx, &item, 1u) != 0) {
        d->n.tx_refused++;
        return -1;
    }
    if (d->pend_tx) d->pend_tx(d->ctx);
    return 0;
}

/* release: the interrupt that sees the new epoch sees every frame queued before it */
static void end_epoch(ks_bxcan *d)
{
    uint32_t e = atomic_load_explicit(&d->epoch, memory_order_relaxed);
    atomic_store_explicit(&d->epoch, e + 1u, memory_order_release);
    if (d->pend_tx) d->pend_tx(d->ctx);
}

void ks_bxcan_new_period(ks_bxcan *d) { end_epoch(d); }

int ks_bxcan_recv(ks_bxcan *d, ks_can_frame *f) { return ks_ring_take(&d->rx, f); }

static uint32_t bytes_le(const uint8_t *b) { return b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24; }

/* Epochs count up and wrap: tag is 1 to 2^31 epochs before now. (A frame queued after the interrupt
 * read the epoch may carry a newer one: it stays.) */
static bool epoch_before(uint32_t tag, uint32_t now) { return now - tag - 1u < 0x80000000u; }

static bool stale_item(const void *item, void *epoch)
{
    const ks_bxcan_tx_item *it = item;
    return ks_can_period_bound(it->frame.id) && epoch_before(it->epoch, *(const uint32_t *)epoch);
}

/* Once per epoch: the period-bound frames of earlier epochs out of the ring (counted) and their
 * mailboxes still pending (tsr's TME clear) to abort; returns those mailboxes' ABRQ bits. */
static uint32_t drop_stale(ks_bxcan *d, uint32_t tsr)
{
    uint32_t epoch = atomic_load_explicit(&d->epoch, memory_order_acquire);
    if (epoch == d->isr.epoch) return 0;
    d->isr.epoch = epoch;
    ks_shared_count_add(&d->n.tx_stale, ks_ring_discard(&d->tx, stale_item, &epoch));
    uint32_t abort = 0;
    for (unsigned m = 0; m < 3u; m++) {
        uint8_t bit = (uint8_t)(1u << m);
        if ((tsr & TSR_TME(m)) || !(d->isr.bound & bit) || !epoch_before(d->isr.mailbox_epoch[m], epoch)) continue;
        abort |= TSR_ABRQ(m);
        d->isr.aborting |= bit;
    }
    return abort;
}

void ks_bxcan_tx_isr(ks_bxcan *d)
{
    ks_bxcan_regs *r = d->r;
    uint32_t tsr = r->TSR, write = 0;
    for (unsigned m = 0; m < 3u; m++) {
        if (!(tsr & TSR_RQCP(m))) continue;
        uint8_t bit = (uint8_t)(1u << m);
        if (tsr & TSR_TXOK(m)) ks_shared_count_add(&d->n.tx_ok, 1u); /* also when an abort came too late */
        else if (d->isr.aborting & bit) ks_shared_count_add(&d->n.tx_stale, 1u);
        else ks_shared_count_add(&d->n.tx_failed, 1u); /* error or lost arbitration, and retransmission off */
        d->isr.aborting &= (uint8_t)~bit;
        write |= TSR_RQCP(m);
    }
    write |= drop_stale(d, tsr);
    if (write) r->TSR = write; /* 1s clear RQCP (and with it TXOK, ALST, TERR) and request the aborts */
    if (atomic_load_explicit(&d->in_bus_off, memory_order_acquire)) return;
    for (unsigned m = 0; m < 3u; m++) {
        ks_bxcan_tx_item it;
        if (!(tsr & TSR_TME(m)) || ks_ring_take(&d->tx, &it) != 1) continue;
        const ks_can_frame *f = &it.frame;
        uint8_t dlc = f->dlc > 8 ? 8 : f->dlc;
        r->tx[m].TDTR = dlc;
        r->tx[m].TDLR = bytes_le(&f->data[0]);
        r->tx[m].TDHR = bytes_le(&f->data[4]);
        r->tx[m].TIR = (uint32_t)(f->id & 0x7FFu) << 21 | TIR_TXRQ; /* last: TXRQ starts it */
        d->isr.mailbox_epoch[m] = it.epoch;
        if (ks_can_period_bound(f->id)) d->isr.bound |= (uint8_t)(1u << m);
        else d->isr.bound &= (uint8_t)~(1u << m);
    }
}

static void le_bytes(uint32_t v, uint8_t *b)
{
    for (unsigned i = 0; i < 4u; i++) b[i] = (uint8_t)(v >> (8u * i));
}

void ks_bxcan_rx0_isr(ks_bxcan *d)
{
    ks_bxcan_regs *r = d->r;
    bool overrun = (r->RF0R & RF0R_FOVR0) != 0;
    while (r->RF0R & RF0R_FMP0) {
        uint32_t rir = r->rx[0].RIR;
        ks_can_frame f;
        memset(&f, 0, sizeof f);
        f.id = rir >> 21;
        f.dlc = (uint8_t)(r->rx[0].RDTR & 0xFu);
        if (f.dlc > 8) f.dlc = 8;
        le_bytes(r->rx[0].RDLR, &f.data[0]);
        le_bytes(r->rx[0].RDHR, &f.data[4]);
        r->RF0R = RF0R_RFOM0; /* release the FIFO slot */
        ks_shared_count_add(&d->n.rx, 1u);
        if (rir & (RIR_IDE | RIR_RTR)) ks_shared_count_add(&d->n.rx_ignored, 1u);
        else if (ks_ring_put(&d->rx, &f, 1u) != 0) ks_shared_count_add(&d->n.rx_dropped, 1u);
    }
    if (overrun) {
        ks_shared_count_add(&d->n.rx_overruns, 1u);
        r->RF0R = RF0R_FOVR0; /* write 1 to clear */
    }
}

/* A recovery step the controller has not answered in time: counted, and another hold-off. */
static void recovery_timeout(ks_bxcan *d, uint32_t now_us)
{
    if (!ks_age_reached(&d->since, now_us, KS_BXCAN_RECOVERY_TIMEOUT_US)) return;
    d->r->MCR &= ~MCR_INRQ;
    d->n.recovery_failed++;
    ks_age_restart(&d->since, now_us, 0);
    d->bus = KS_BXCAN_BUS_OFF;
}

void ks_bxcan_poll(ks_bxcan *d, uint32_t now_us)
{
    ks_bxcan_regs *r = d->r;
    uint32_t esr = r->ESR;
    d->n.tec = (uint8_t)(esr >> 16);
    d->n.rec = (uint8_t)(esr >> 24);
    d->n.lec = (uint8_t)((esr >> 4) & 7u);
    d->n.error_passive = (esr & ESR_EPVF) != 0;
    switch (d->bus) {
    case KS_BXCAN_ON_BUS:
        if (!(esr & ESR_BOFF)) return;
        atomic_store_explicit(&d->in_bus_off, true, memory_order_release);
        d->n.bus_off++;
        ks_age_restart(&d->since, now_us, 0);
        d->bus = KS_BXCAN_BUS_OFF;
        return;
    case KS_BXCAN_BUS_OFF:
        if (!ks_age_reached(&d->since, now_us, KS_BXCAN_BUS_OFF_HOLDOFF_US)) return;
        end_epoch(d); /* the cut period's frames are aborted while the controller cannot send them */
        r->MCR |= MCR_INRQ;
        ks_age_restart(&d->since, now_us, 0);
        d->bus = KS_BXCAN_INIT_ENTER;
        return;
    case KS_BXCAN_INIT_ENTER:
        if (!(r->MSR & MSR_INAK)) {
            recovery_timeout(d, now_us);
            return;
        }
        r->MCR &= ~MCR_INRQ; /* the controller rejoins after 128 x 11 recessive bits; BOFF stays set until then */
        d->bus = KS_BXCAN_INIT_LEAVE;
        return;
    case KS_BXCAN_INIT_LEAVE:
        if ((r->MSR & MSR_INAK) || (esr & ESR_BOFF)) {
            recovery_timeout(d, now_us);
            return;
        }
        d->bus = KS_BXCAN_ON_BUS;
        d->n.recoveries++;
        atomic_store_explicit(&d->in_bus_off, false, memory_order_release);
        if (d->pend_tx) d->pend_tx(d->ctx); /* mailboxes were idle: start on the queued frames */
        return;
    }
}
