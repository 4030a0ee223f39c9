/* 10^5 random frames into a simulated drive in each NMT state (and silenced, and with fault injections among
 * them): random ids (half of them the ids the drive listens to or sends on), random dlc 0..8 (or the right
 * one), random data, random time steps. ASan + UBSan catch undefined behaviour; after every frame the test
 * checks that the state is valid and that the counters add up against its own tally of what each frame was. */
#include "fixture.h"

#include <stdio.h>

#define FRAMES 100000
#define NODE 5

typedef struct {
    uint32_t n;             /* frames sent */
    uint32_t sdo_responses;
} sink;

static uint64_t rng_state;

/* splitmix64 */
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint32_t below(uint32_t n) { return (uint32_t)(rnd() % n); }

/* a frame the drive sends: only on its own ids, with the right length */
static int sink_send(void *ctx, const ks_can_frame *f)
{
    sink *s = (sink *)ctx;
    switch (f->id) {
    case 0x080 + NODE: assert_int_equal(f->dlc, 8); break; /* EMCY */
    case 0x180 + NODE: assert_int_equal(f->dlc, 6); break; /* TPDO1 */
    case 0x580 + NODE: assert_int_equal(f->dlc, 8); s->sdo_responses++; break;
    case 0x700 + NODE: assert_int_equal(f->dlc, 1); break; /* heartbeat */
    default: fail_msg("frame sent on id 0x%03X", (unsigned)f->id);
    }
    s->n++;
    return 0;
}

typedef struct {
    ks_drive d;
    sink out;
    uint32_t t;
    uint32_t mine;     /* frames for this drive, by the test's own reading of CiA 301 */
    uint32_t syncs;    /* SYNCs it had to process */
    uint32_t in_state[8];
} rig;

static rig R;

/* the objects the drive serves, to aim some SDO requests at */
static const uint16_t od_index[] = {0x1000, 0x1001, 0x1017, 0x1018, 0x1400, 0x1600, 0x1800, 0x1A00,
                                    0x603F, 0x6040, 0x6041, 0x6060, 0x6061, 0x6064, 0x606C, 0x607A, 0x60C2, 0x6502};

static void random_frame(ks_can_frame *f)
{
    memset(f, 0, sizeof *f);
    const uint32_t other = NODE + 1 + below(KS_BUS_MAX_NODE - 1); /* 6..28: another node, or none */
    switch (below(16)) {
    case 0: case 1: case 2: case 3: f->id = below(0x800); break;
    case 4: f->id = KS_ID_NMT; break;
    case 5: f->id = KS_ID_SYNC; break;
    case 6: case 7: f->id = KS_ID_SDO_RX + NODE; break;
    case 8: case 9: f->id = KS_ID_RPDO1 + NODE; break;
    case 10: f->id = KS_ID_TPDO1 + NODE; break;
    case 11: f->id = KS_ID_SDO_TX + NODE; break;
    case 12: f->id = KS_ID_HEARTBEAT + NODE; break;
    case 13: f->id = KS_ID_EMCY + NODE; break;
    case 14: f->id = KS_ID_SDO_RX + other; break;
    default: f->id = KS_ID_RPDO1 + other; break;
    }
    for (int i = 0; i < 8; i++) f->data[i] = (uint8_t)below(256);
    if (below(2)) {
        f->dlc = (uint8_t)below(9);
        return;
    }
    /* the length (and some contents) the decoders accept, to get past them */
    switch (f->id) {
    case KS_ID_NMT: {
        f->dlc = 2;
        static const uint8_t cmds[] = {KS_NMT_START, KS_NMT_STOP, KS_NMT_PREOP, KS_NMT_RESET_NODE, KS_NMT_RESET_COMM};
        if (below(2)) f->data[0] = cmds[below(5)];
        uint32_t who = below(3);
        if (who < 2) f->data[1] = who == 0 ? 0 : NODE;
        break;
    }
    case KS_ID_SYNC: f->dlc = (uint8_t)below(2); break;
    case KS_ID_SDO_RX + NODE:
        f->dlc = 8;
        if (below(2)) {
            uint16_t index = od_index[below(sizeof od_index / sizeof od_index[0])];
            f->data[1] = (uint8_t)index;
            f->data[2] = (uint8_t)(index >> 8);
            f->data[3] = (uint8_t)below(5);
        }
        break;
    case KS_ID_RPDO1 + NODE: f->dlc = 6; break;
    default: f->dlc = (uint8_t)below(9); break;
    }
}

/* the drive's state is one it can be in, and its outputs agree with it */
static void check_valid(void)
{
    const ks_drive *d = &R.d;
    assert_true(d->nmt == KS_NMT_STATE_PREOP || d->nmt == KS_NMT_STATE_OPERATIONAL || d->nmt == KS_NMT_STATE_STOPPED);
    assert_true(d->state >= KS_DS_SWITCH_ON_DISABLED && d->state <= KS_DS_FAULT);
    uint16_t sw = ks_drive_statusword(d);
    switch (d->state) {
    case KS_DS_SWITCH_ON_DISABLED: assert_int_equal(sw & 0x4F, 0x40); break;
    case KS_DS_READY_TO_SWITCH_ON: assert_int_equal(sw & 0x6F, 0x21); break;
    case KS_DS_SWITCHED_ON: assert_int_equal(sw & 0x6F, 0x23); break;
    case KS_DS_OPERATION_ENABLED: assert_int_equal(sw & 0x6F, 0x27); break;
    case KS_DS_QUICK_STOP_ACTIVE: assert_int_equal(sw & 0x6F, 0x07); break;
    case KS_DS_FAULT_REACTION_ACTIVE: assert_int_equal(sw & 0x4F, 0x0F); break;
    case KS_DS_FAULT: assert_int_equal(sw & 0x4F, 0x08); break;
    default: fail();
    }
    assert_true(isfinite(d->pos) && isfinite(d->vel));
    assert_true(d->pos >= d->lo && d->pos <= d->hi); /* starts inside, never leaves */
    assert_true(fabs(d->vel) <= d->vmax * (1.0 + 1e-9) + 1e-6);
    assert_true(d->drop >= 0.0 && d->drop <= 1.0);
    if (d->rpdo_pending) assert_int_equal(d->nmt, KS_NMT_STATE_OPERATIONAL);
    assert_int_equal(R.out.n, d->stats.tx);
    assert_int_equal(d->stats.rx + d->stats.rx_ignored + d->stats.rx_silenced, R.mine);
    assert_int_equal(d->stats.syncs, R.syncs);
}

/* one frame in, with what it must do by the test's own reading; random: one of the fuzz frames */
static void feed_frame(const ks_can_frame *f, int random)
{
    ks_drive *d = &R.d;
    const ks_drive_stats before = d->stats;
    const uint32_t responses = R.out.sdo_responses, sent = R.out.n;
    const uint8_t nmt = d->nmt, silenced = d->silenced;
    const int mine = (f->id == KS_ID_NMT && (f->dlc != 2 || f->data[1] == 0 || f->data[1] == NODE)) ||
                     f->id == KS_ID_SYNC || f->id == KS_ID_SDO_RX + NODE || f->id == KS_ID_RPDO1 + NODE;
    R.t += below(3000);
    if (random) {
        R.in_state[nmt == KS_NMT_STATE_OPERATIONAL ? 0 : nmt == KS_NMT_STATE_PREOP ? 1 : 2]++;
        R.in_state[3 + (d->state == KS_DS_OPERATION_ENABLED)]++;
    }
    ks_drive_on_frame(d, f, R.t);

    R.mine += (uint32_t)mine;
    if (!mine) {
        assert_int_equal(d->stats.rx, before.rx);
        assert_int_equal(d->stats.rx_ignored, before.rx_ignored);
        assert_int_equal(d->stats.rx_silenced, before.rx_silenced);
    } else if (silenced) {
        assert_int_equal(d->stats.rx_silenced, before.rx_silenced + 1);
    }
    if (silenced) assert_int_equal(R.out.n, sent); /* heartbeats due meanwhile are not sent either */
    if (f->id == KS_ID_SYNC && f->dlc <= 1 && nmt == KS_NMT_STATE_OPERATIONAL && !silenced) R.syncs++;
    /* every expedited SDO request in pre-operational / operational gets one answer, but a client's abort */
    int answer = f->id == KS_ID_SDO_RX + NODE && f->dlc == 8 && !silenced && d->drop == 0.0 &&
                 (nmt == KS_NMT_STATE_PREOP || nmt == KS_NMT_STATE_OPERATIONAL) && (f->data[0] >> 5) != 4;
    if (d->drop == 0.0) assert_int_equal(R.out.sdo_responses - responses, (uint32_t)answer);
    check_valid();
}

static void feed(const ks_can_frame *f) { feed_frame(f, 0); }

static void nmt_to(uint8_t want)
{
    static const uint8_t cmd_of[3] = {KS_NMT_START, KS_NMT_PREOP, KS_NMT_STOP};
    uint8_t cmd = cmd_of[want == KS_NMT_STATE_OPERATIONAL ? 0 : want == KS_NMT_STATE_PREOP ? 1 : 2];
    ks_can_frame f;
    ks_enc_nmt(&f, cmd, NODE);
    feed(&f);
    assert_int_equal(R.d.nmt, want);
}

static void start(uint32_t seed)
{
    memset(&R, 0, sizeof R);
    rng_state = seed;
    ks_drive_config c;
    fx_config(&c, NODE, FX_TAU);
    c.heartbeat_ms = 10;
    R.t = 1000;
    ks_can_tx tx = {.send = sink_send, .ctx = &R.out};
    ks_drive_init(&R.d, &c, tx, R.t);
    check_valid();
}

/* bring the drive to operation enabled in CSP (by frames, counted like the others) */
static void enable(void)
{
    nmt_to(KS_NMT_STATE_OPERATIONAL);
    ks_sdo s = {.command = 0x2F, .index = 0x6060, .subindex = 0, .data = KS_DRIVE_MODE_CSP};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_RX, NODE, &s);
    feed(&f);
    const uint16_t path[] = {0x80, 0x06, 0x07, 0x0F};
    for (int i = 0; i < 4; i++) {
        ks_pdo p = {.word = path[i], .position = ks_drive_position(&R.d)};
        ks_enc_pdo(&f, KS_ID_RPDO1, NODE, &p);
        feed(&f);
    }
}

static void random_injection(void)
{
    switch (below(7)) {
    case 0: ks_drive_set_stick(&R.d, (int)below(2)); break;
    case 1: ks_drive_inject_emcy(&R.d, (uint16_t)below(0x10000), (int)below(2), R.t); break;
    case 2: ks_drive_inject_fault(&R.d, R.t); break;
    case 3: ks_drive_set_drop(&R.d, (double)below(5) / 4.0); break;
    case 4: ks_drive_set_silence(&R.d, (int)below(2)); break;
    default: ks_drive_restore(&R.d, R.t); break;
    }
    check_valid();
}

/* FRAMES random frames with the drive kept in NMT state want (put back after a frame moved it) */
static void fuzz(uint8_t want, int silenced, int injections, uint32_t seed)
{
    start(seed);
    enable();
    if (want != KS_NMT_STATE_OPERATIONAL) nmt_to(want);
    ks_drive_set_silence(&R.d, silenced);
    uint32_t moved = 0;
    for (uint32_t i = 0; i < FRAMES; i++) {
        ks_can_frame f;
        random_frame(&f);
        feed_frame(&f, 1);
        if (injections && below(100) == 0) random_injection();
        if (R.d.silenced) continue;
        if (R.d.nmt != want) moved++;
        if (want == KS_NMT_STATE_OPERATIONAL && (R.d.nmt != want || i % 5000 == 4999))
            enable(); /* back, or a fresh start: random writes can switch the PDOs off */
        else if (R.d.nmt != want)
            nmt_to(want);
    }
    uint32_t total = R.in_state[0] + R.in_state[1] + R.in_state[2];
    uint32_t at = R.in_state[want == KS_NMT_STATE_OPERATIONAL ? 0 : want == KS_NMT_STATE_PREOP ? 1 : 2];
    printf("nmt %s%s%s: %u frames, %u in that state, %u in operation enabled, moved away %u times, "
           "rx %u ignored %u silenced %u, tx %u (dropped %u silenced %u), syncs %u, sdo aborts %u, jumps %u\n",
           ks_drive_nmt_name(want), silenced ? " silenced" : "", injections ? " with injections" : "", total, at,
           R.in_state[4], moved, R.d.stats.rx, R.d.stats.rx_ignored, R.d.stats.rx_silenced, R.d.stats.tx,
           R.d.stats.tx_dropped, R.d.stats.tx_silenced, R.d.stats.syncs, R.d.stats.sdo_aborts,
           R.d.stats.target_jumps);
    assert_int_equal(total, FRAMES);
    if (!injections) assert_int_equal(at, total); /* every random frame met the drive in that state */
    else assert_true(at >= total - total / 10);
    /* the paths were taken: processed and ignored frames; SDO aborts; in operational, SYNCs and motion */
    if (silenced) {
        assert_true(R.d.stats.rx_silenced > FRAMES / 4);
    } else {
        assert_true(R.d.stats.rx > 100 && R.d.stats.rx_ignored > 1000);
        if (want != KS_NMT_STATE_STOPPED) assert_true(R.d.stats.rx > 1000 && R.d.stats.sdo_aborts > 100);
        if (want == KS_NMT_STATE_OPERATIONAL) assert_true(R.syncs > 1000 && R.in_state[4] > 1000);
    }
}

static void fuzz_preoperational(void **state)
{
    (void)state;
    fuzz(KS_NMT_STATE_PREOP, 0, 0, 1);
}

static void fuzz_operational(void **state)
{
    (void)state;
    fuzz(KS_NMT_STATE_OPERATIONAL, 0, 0, 2);
}

static void fuzz_stopped(void **state)
{
    (void)state;
    fuzz(KS_NMT_STATE_STOPPED, 0, 0, 3);
}

static void fuzz_silenced(void **state)
{
    (void)state;
    fuzz(KS_NMT_STATE_OPERATIONAL, 1, 0, 4);
}

static void fuzz_with_injections(void **state)
{
    (void)state;
    fuzz(KS_NMT_STATE_OPERATIONAL, 0, 1, 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fuzz_preoperational), cmocka_unit_test(fuzz_operational), cmocka_unit_test(fuzz_stopped),
        cmocka_unit_test(fuzz_silenced),       cmocka_unit_test(fuzz_with_injections),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
