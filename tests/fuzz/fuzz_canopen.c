/* libFuzzer harness: frames from the drives into the CANopen manager (firmware/canopen): SDO answers,
 * EMCY, heartbeats, TPDOs, and anything else on the joint bus, between polls, SYNCs, RPDOs,
 * reconfigurations and SDO requests of the app. The input: n_drives, a refusal mask for the bus (bit i:
 * the bus refuses frame i mod 8), the start time, then operations (one byte each, with their fields).
 * Besides no crash: return values agree with the id ranges of ks_canopen.h, the counters add up
 * (malformed, TPDO, EMCY, heartbeat losses, frames the bus refused), the manager sends only well-formed
 * frames to its own drives, and it is supervising exactly when its configuration is done. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_input.h"
#include "fz_check.h"
#include "ks_canopen.h"

static struct {
    ks_canopen co;
    uint8_t refuse_mask;
    uint32_t sent, refused;           /* frames offered to the bus; refused by it */
    uint32_t tpdos, emcys;            /* frames the manager took as TPDO1 and EMCY */
} h;

static int bus_send(void *ctx, const ks_can_frame *f)
{
    (void)ctx;
    FZ_CHECK(f->id <= 0x7FFu && f->dlc <= 8);
    uint8_t node = f->data[1];
    if (f->id == KS_ID_NMT) FZ_CHECK(f->dlc == 2 && node == 0); /* the manager addresses all nodes */
    else if (f->id == KS_ID_SYNC) FZ_CHECK(f->dlc == 0);
    else if ((node = ks_node_of(f->id, KS_ID_SDO_RX)) != 0) FZ_CHECK(f->dlc == 8 && node <= 127);
    else if ((node = ks_node_of(f->id, KS_ID_RPDO1)) != 0)
        FZ_CHECK(f->dlc == 6 && node <= h.co.n_drives && h.co.cfg == KS_CO_CFG_DONE);
    else FZ_CHECK(0 && "a frame the manager never sends");
    int refuse = (h.refuse_mask >> (h.sent++ % 8)) & 1;
    h.refused += (uint32_t)refuse;
    return refuse ? -1 : 0;
}

/* Ids the manager consumes (ks_canopen.h): NMT, SYNC/EMCY, PDOs, SDO, heartbeat ranges. */
static int joint_bus_id(uint32_t id)
{
    return id == 0x000 || (id >= 0x080 && id <= 0x0FF) || (id >= 0x180 && id <= 0x67F) || (id >= 0x700 && id <= 0x77F);
}

static void frame(const ks_can_frame *f, uint32_t now)
{
    uint32_t malformed = h.co.malformed, unexpected = h.co.unexpected;
    int rc = ks_co_on_frame(&h.co, f, now);
    FZ_CHECK(rc >= -1 && rc <= 1 && (rc == 0) == !joint_bus_id(f->id));
    FZ_CHECK(h.co.malformed - malformed == (rc == -1) && h.co.unexpected - unexpected <= (uint32_t)(rc == 1));
    if (rc == 1 && h.co.unexpected == unexpected) {
        h.tpdos += ks_node_of(f->id, KS_ID_TPDO1) != 0;
        h.emcys += ks_node_of(f->id, KS_ID_EMCY) != 0;
    }
}

/* The answer a drive would give the outstanding SDO request: its node and object, a fuzzed specifier and data. */
static ks_can_frame sdo_answer(fz_input *in)
{
    ks_sdo s = {fz_u8(in), h.co.sdo.index, h.co.sdo.subindex, fz_u32(in)};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_TX, h.co.sdo.node, &s);
    return f;
}

static uint8_t some_node(fz_input *in) { return (uint8_t)(1 + fz_u8(in) % h.co.n_drives); }

static void app_call(fz_input *in, uint32_t now)
{
    int32_t target[KS_BUS_MAX_NODE];
    uint8_t op = fz_u8(in);
    switch (op % 5) {
    case 0:
        (void)ks_co_sync(&h.co, now);
        for (int j = 0; j < h.co.n_drives; j++) target[j] = (int32_t)fz_u32(in);
        FZ_CHECK((ks_co_send_rpdo(&h.co, target, op & 8, op & 16) == -1) >= (h.co.cfg != KS_CO_CFG_DONE));
        break;
    case 1: ks_co_configure(&h.co, now); break;
    case 2: (void)ks_co_sdo_read(&h.co, some_node(in), fz_u16(in), fz_u8(in), now); break;
    case 3: (void)ks_co_sdo_write(&h.co, some_node(in), fz_u16(in), fz_u8(in), fz_u32(in), fz_u8(in), now); break;
    default: ks_co_clear_emcy(&h.co); break;
    }
}

static void check_state(void)
{
    FZ_CHECK(h.co.cfg >= KS_CO_CFG_IDLE && h.co.cfg <= KS_CO_CFG_FAILED);
    FZ_CHECK(h.co.supervising == (h.co.cfg == KS_CO_CFG_DONE));
    FZ_CHECK(h.refused == h.co.tx_errors + h.co.sdo.tx_errors);
    uint32_t tpdos = 0, emcys = 0, losses = 0;
    for (int j = 0; j < h.co.n_drives; j++) {
        tpdos += h.co.drive[j].tpdo_count;
        emcys += h.co.drive[j].emcy_count;
        losses += h.co.drive[j].heartbeat_losses;
        FZ_CHECK(!h.co.drive[j].heartbeat_lost || h.co.drive[j].watched);
    }
    FZ_CHECK(tpdos == h.tpdos && emcys == h.emcys && losses == h.co.heartbeat_losses);
    int j;
    ks_co_fault f = ks_co_first_fault(&h.co, &j);
    FZ_CHECK((f == KS_CO_FAULT_NONE) == (j == -1) && j < h.co.n_drives && ks_co_fault_of(&h.co, j) == f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_input in = {data, size};
    h.tpdos = h.emcys = h.sent = h.refused = 0;
    uint8_t n_drives = (uint8_t)(1 + fz_u8(&in) % KS_BUS_MAX_NODE);
    h.refuse_mask = fz_u8(&in);
    uint32_t now = fz_u32(&in);
    ks_co_config cfg = {.period_us = 10000, .heartbeat_ms = 100, .heartbeat_timeout_ms = 350,
                        .sdo_timeout_us = 50000, .sdo_retries = 2, .boot_wait_us = 500000};
    ks_can_tx tx = {bus_send, NULL};
    FZ_CHECK(ks_co_init(&h.co, &tx, n_drives, &cfg) == 0);
    ks_co_configure(&h.co, now);
    while (fz_more(&in)) {
        uint8_t op = fz_u8(&in);
        ks_can_frame f;
        switch (op % 8) {
        case 3: /* an answer to the outstanding SDO request (while one is), else any frame */
            f = h.co.sdo.status == KS_SDO_BUSY ? sdo_answer(&in) : fz_frame(&in);
            frame(&f, now);
            break;
        case 4: ks_enc_heartbeat(&f, some_node(&in), fz_u8(&in)); frame(&f, now); break;
        case 5: {
            ks_pdo p = {fz_u16(&in), (int32_t)fz_u32(&in)};
            ks_enc_pdo(&f, KS_ID_TPDO1, some_node(&in), &p);
            frame(&f, now);
            break;
        }
        case 6:
            now += (uint32_t)fz_u16(&in) * 16u; /* up to a second */
            ks_co_poll(&h.co, now);
            break;
        case 7: app_call(&in, now); break;
        default: f = fz_frame(&in); frame(&f, now); break;
        }
        check_state();
    }
    return 0;
}
