/* Fault injection of the simulated drive: silence (nothing out, nothing processed, time goes on), a muted
 * heartbeat (no beat, its phase kept, every other frame as before), restore,
 * stick (position frozen while the drive reports following), EMCY (the CiA 301 frame: code, error register,
 * 0x1001 / 0x603F, warning bit; with fault: FAULT and statusword bit 3), fault without EMCY, and the drop
 * fraction measured over many frames against binomial bounds. */
#include "fixture.h"

static fixture X;

#define EMCY_ID (0x80u + FX_NODE)

/* every frame on the manager's side: NMT start, SYNC, an SDO read, an RPDO */
static void one_of_each(void)
{
    fx_nmt(&X, KS_NMT_START, FX_NODE);
    fx_sync(&X, NULL);
    fx_sdo(&X, 0x40, 0x1000, 0, 0, NULL);
    fx_rpdo(&X, 0x06, 0);
}

/* the last EMCY frame sent, checked against the CiA 301 layout: 8 bytes, code LE, register, 5 zero bytes */
static void last_emcy(uint16_t *code, uint8_t *reg)
{
    for (int i = X.cap.n - 1; i >= 0; i--) {
        const ks_can_frame *f = &X.cap.f[i];
        if (f->id != EMCY_ID) continue;
        assert_int_equal(f->dlc, 8);
        *code = (uint16_t)(f->data[0] | f->data[1] << 8);
        *reg = f->data[2];
        for (int b = 3; b < 8; b++) assert_int_equal(f->data[b], 0);
        return;
    }
    fail_msg("no EMCY frame");
}

static uint16_t tpdo_statusword(void)
{
    ks_pdo p;
    assert_int_equal(fx_sync(&X, &p), 1);
    return p.word;
}

static int32_t tpdo_position(void)
{
    ks_pdo p;
    assert_int_equal(fx_sync(&X, &p), 1);
    return p.position;
}

static void silence_sends_and_sees_nothing(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0);
    fx_clear(&X);
    ks_drive_set_silence(&X.d, 1);
    ks_drive_stats before = X.d.stats;
    one_of_each();
    fx_nmt(&X, KS_NMT_RESET_NODE, 0);
    assert_int_equal(X.cap.n, 0);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);               /* NMT start and reset not seen */
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    assert_int_equal(X.d.stats.rx, before.rx);
    assert_int_equal(X.d.stats.rx_ignored, before.rx_ignored);
    assert_int_equal(X.d.stats.rx_silenced, before.rx_silenced + 5);
    /* frames for other nodes are not this drive's to count */
    fx_nmt(&X, KS_NMT_START, FX_NODE + 1);
    ks_can_frame f;
    ks_pdo p = {.word = 0x06, .position = 0};
    ks_enc_pdo(&f, KS_ID_RPDO1, FX_NODE + 1, &p);
    fx_frame(&X, &f);
    assert_int_equal(X.d.stats.rx_silenced, before.rx_silenced + 5);
    /* heartbeats (10 ms) and an EMCY are not sent but counted */
    fx_run(&X, 100000, 1000);
    ks_drive_inject_emcy(&X.d, 0x2310, 0, X.t);
    assert_int_equal(X.cap.n, 0);
    assert_int_equal(X.d.stats.tx_silenced, 11);
    assert_int_equal(X.d.stats.tx, before.tx);
    /* the error it would have announced is there */
    assert_int_equal(X.d.error_register, 0x03);
}

static void silence_keeps_time_going(void **state)
{
    (void)state;
    fx_init_tau(&X, 0.0);
    fx_enable(&X);
    fx_rpdo(&X, 0x0F, 10000);
    ks_drive_set_silence(&X.d, 1);
    fx_run(&X, 100000, 1000);
    ks_drive_set_silence(&X.d, 0);
    assert_int_equal(tpdo_position(), 10000); /* it moved on while silent */
    /* heartbeat phase kept: 0x1017 = 10 ms set at t0, silent t0 .. t0 + 35 ms, beats at t0 + 40, 50 ms */
    fx_init(&X);
    uint32_t t0 = X.t;
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0);
    fx_clear(&X);
    ks_drive_set_silence(&X.d, 1);
    fx_run(&X, 35000, 1000);
    ks_drive_restore(&X.d, X.t);
    fx_run(&X, 20000, 1000);
    assert_int_equal(X.cap.n, 2);
    assert_int_equal(X.cap.t[0], t0 + 40000);
    assert_int_equal(X.cap.t[1], t0 + 50000);
    assert_int_equal(X.d.stats.tx_silenced, 3);
}

static void muted_heartbeat_sends_everything_else(void **state)
{
    (void)state;
    fx_init(&X);
    fx_enable(&X);
    uint32_t t0 = X.t;
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0); /* beats due at t0 + 10, 20, ... ms */
    fx_clear(&X);
    ks_drive_set_beat_muted(&X.d, 1);
    fx_run(&X, 35000, 1000);
    assert_int_equal(fx_count_id(&X, 0x700u + FX_NODE), 0);
    assert_int_equal(X.d.stats.beats_muted, 3);
    /* PDOs, SDO answers and EMCY still go out */
    assert_int_equal(fx_sync(&X, NULL), 1);
    ks_sdo r;
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, &r), 1);
    ks_drive_inject_emcy(&X.d, 0x2310, 0, X.t);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 1);
    assert_int_equal(X.d.stats.tx_silenced, 0);
    /* restore: the beats come back in their phase, at t0 + 40 and 50 ms */
    ks_drive_restore(&X.d, X.t);
    fx_clear(&X);
    fx_run(&X, 20000, 1000);
    assert_int_equal(X.cap.n, 2);
    assert_int_equal(X.cap.f[0].id, 0x700u + FX_NODE);
    assert_int_equal(X.cap.t[0], t0 + 40000);
    assert_int_equal(X.cap.t[1], t0 + 50000);
    assert_int_equal(X.d.beat_muted, 0);
    assert_int_equal(X.d.stats.beats_muted, 3);
}

static void restore_ends_every_injection(void **state)
{
    (void)state;
    fx_init_tau(&X, 0.0);
    fx_enable(&X);
    ks_drive_set_silence(&X.d, 1);
    ks_drive_set_beat_muted(&X.d, 1);
    ks_drive_set_stick(&X.d, 1);
    ks_drive_set_drop(&X.d, 1.0);
    ks_drive_restore(&X.d, X.t);
    assert_int_equal(X.d.silenced, 0);
    assert_int_equal(X.d.beat_muted, 0);
    assert_int_equal(X.d.stuck, 0);
    assert_true(X.d.drop == 0.0);
    /* answers again, moves again, loses nothing */
    fx_clear(&X);
    ks_sdo r;
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, &r), 1);
    fx_rpdo(&X, 0x0F, 3000);
    fx_run(&X, 10000, 1000);
    for (int i = 0; i < 100; i++) assert_int_equal(tpdo_position(), 3000);
    assert_int_equal(X.cap.n, 101);
    assert_int_equal(X.d.stats.tx_dropped, 0);
    /* restore of a healthy drive changes nothing and sends nothing */
    fx_clear(&X);
    ks_drive_state st = X.d.state;
    ks_drive_restore(&X.d, X.t);
    assert_int_equal(X.cap.n, 0);
    assert_int_equal(X.d.state, st);
}

static void stick_freezes_the_position(void **state)
{
    (void)state;
    const double tau = FX_TAU;
    fx_init(&X);
    fx_enable(&X);
    fx_rpdo(&X, 0x0F, 5000); /* inside the band: pure lag */
    fx_run(&X, 10000, 1000);
    int32_t frozen = tpdo_position();
    double x1 = X.d.pos;
    ks_drive_set_stick(&X.d, 1);
    for (int ms = 0; ms < 200; ms++) {
        fx_run(&X, 1000, 1000);
        ks_pdo p;
        assert_int_equal(fx_sync(&X, &p), 1);
        assert_int_equal(p.position, frozen);
        assert_int_equal(p.word, 0x1237); /* still operation enabled, following */
    }
    assert_int_equal(fx_read_value(&X, 0x606C, 0), 0);
    /* new targets are taken, not followed */
    fx_rpdo(&X, 0x0F, -2000);
    fx_run(&X, 50000, 1000);
    assert_int_equal(tpdo_position(), frozen);
    assert_int_equal(fx_read_value(&X, 0x607A, 0), (uint32_t)-2000);
    /* restore: the lag goes on from where it stuck, towards the last target */
    ks_drive_restore(&X.d, X.t);
    fx_run(&X, 10000, 1000);
    double want = -2000.0 + (x1 + 2000.0) * exp(-0.01 / tau);
    assert_true(fabs(X.d.pos - want) < 1e-6);
    /* stick off by the function itself */
    ks_drive_set_stick(&X.d, 1);
    ks_drive_set_stick(&X.d, 0);
    fx_run(&X, 1000000, 1000);
    assert_int_equal(tpdo_position(), -2000);
}

/* error register (0x1001) of each EMCY class, from the CiA 301 tables: bit 0 generic with any error,
 * bit 1 current (2xxx), bit 2 voltage (3xxx), bit 3 temperature (4xxx), bit 4 communication (81xx, 82xx),
 * bit 7 manufacturer specific (FFxx device specific) */
static void emcy_frame_per_cia301(void **state)
{
    (void)state;
    const struct {
        uint16_t code;
        uint8_t reg;
    } cases[] = {
        {0x1000, 0x01}, {0x2310, 0x03}, {0x2214, 0x03}, {0x3210, 0x05}, {0x3120, 0x05}, {0x4210, 0x09},
        {0x5000, 0x01}, {0x6100, 0x01}, {0x7300, 0x01}, {0x8110, 0x11}, {0x8130, 0x11}, {0x8210, 0x11},
        {0x8611, 0x01}, {0x9000, 0x01}, {0xF000, 0x01}, {0xFF01, 0x81},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fx_init(&X);
        fx_enable(&X);
        fx_clear(&X);
        ks_drive_inject_emcy(&X.d, cases[i].code, 0, X.t);
        assert_int_equal(X.cap.n, 1);
        assert_int_equal(X.cap.f[0].id, EMCY_ID);
        uint16_t code;
        uint8_t reg;
        last_emcy(&code, &reg);
        assert_int_equal(code, cases[i].code);
        if (reg != cases[i].reg) fail_msg("EMCY 0x%04X: error register 0x%02X, want 0x%02X", code, reg, cases[i].reg);
        assert_int_equal(fx_read_value(&X, 0x1001, 0), cases[i].reg);
        assert_int_equal(fx_read_value(&X, 0x603F, 0), cases[i].code);
        /* without fault: a warning (bit 7), the state stays */
        assert_int_equal(X.d.state, KS_DS_OPERATION_ENABLED);
        assert_int_equal(tpdo_statusword(), 0x1237 | KS_SW_WARNING);
    }
    /* the exact bytes of one: 0x2310 over-current on node 3 */
    fx_init(&X);
    fx_clear(&X);
    ks_drive_inject_emcy(&X.d, 0x2310, 0, X.t);
    const uint8_t want[8] = {0x10, 0x23, 0x03, 0, 0, 0, 0, 0};
    assert_int_equal(X.cap.f[0].id, 0x083);
    assert_memory_equal(X.cap.f[0].data, want, 8);
}

static void emcy_errors_add_up_and_reset(void **state)
{
    (void)state;
    fx_init(&X);
    fx_enable(&X);
    fx_clear(&X);
    ks_drive_inject_emcy(&X.d, 0x2310, 0, X.t);
    ks_drive_inject_emcy(&X.d, 0x4210, 0, X.t);
    uint16_t code;
    uint8_t reg;
    last_emcy(&code, &reg);
    assert_int_equal(code, 0x4210);
    assert_int_equal(reg, 0x0B); /* generic + current + temperature */
    assert_int_equal(fx_read_value(&X, 0x603F, 0), 0x4210);
    /* restore: error reset EMCY 0x0000 with register 0, warning gone */
    ks_drive_restore(&X.d, X.t);
    last_emcy(&code, &reg);
    assert_int_equal(code, 0x0000);
    assert_int_equal(reg, 0x00);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 3);
    assert_int_equal(fx_read_value(&X, 0x1001, 0), 0);
    assert_int_equal(fx_read_value(&X, 0x603F, 0), 0);
    assert_int_equal(tpdo_statusword(), 0x1237);
    /* EMCY code 0 is an error reset of its own */
    ks_drive_inject_emcy(&X.d, 0x3210, 0, X.t);
    ks_drive_inject_emcy(&X.d, 0x0000, 0, X.t);
    last_emcy(&code, &reg);
    assert_int_equal(code, 0x0000);
    assert_int_equal(reg, 0x00);
    assert_int_equal(tpdo_statusword(), 0x1237);
    /* stopped: no EMCY (CiA 301), the error is kept; never announced, so no reset EMCY later either */
    fx_nmt(&X, KS_NMT_STOP, 0);
    fx_clear(&X);
    ks_drive_inject_emcy(&X.d, 0x2310, 0, X.t);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 0);
    fx_nmt(&X, KS_NMT_PREOP, 0);
    assert_int_equal(fx_read_value(&X, 0x1001, 0), 0x03);
    ks_drive_restore(&X.d, X.t);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 0);
    assert_int_equal(fx_read_value(&X, 0x1001, 0), 0);
}

static void emcy_with_fault_enters_fault(void **state)
{
    (void)state;
    fx_init_tau(&X, 0.0);
    fx_enable(&X);
    fx_rpdo(&X, 0x0F, 100000);
    fx_run(&X, 100000, 1000);
    int32_t at_fault = tpdo_position();
    assert_true(at_fault > 0 && at_fault < 100000);
    fx_clear(&X);
    ks_drive_inject_emcy(&X.d, 0x2310, 1, X.t);
    uint16_t code;
    uint8_t reg;
    last_emcy(&code, &reg);
    assert_int_equal(code, 0x2310);
    assert_int_equal(reg, 0x03);
    assert_int_equal(X.d.state, KS_DS_FAULT_REACTION_ACTIVE);
    uint16_t sw = tpdo_statusword();
    assert_int_equal(sw, 0x021F); /* fault reaction active: bit 3 set */
    fx_run(&X, 1000, 1000);
    sw = tpdo_statusword();
    assert_int_equal(sw, 0x0218); /* FAULT: bit 3, no warning bit */
    assert_true(sw & KS_SW_FAULT);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    /* stopped where the fault came; restore leaves the latched FAULT alone */
    fx_run(&X, 100000, 1000);
    assert_int_equal(tpdo_position(), at_fault);
    fx_clear(&X);
    ks_drive_restore(&X.d, X.t);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 0);
    assert_int_equal(fx_read_value(&X, 0x603F, 0), 0x2310);
    /* the manager's fault reset: SOD, EMCY 0x0000 */
    fx_rpdo(&X, 0x80, at_fault);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    last_emcy(&code, &reg);
    assert_int_equal(code, 0x0000);
    assert_int_equal(reg, 0x00);
    assert_int_equal(tpdo_statusword(), 0x0250);
    assert_int_equal(fx_read_value(&X, 0x1001, 0), 0);
}

static void fault_without_emcy(void **state)
{
    (void)state;
    fx_init(&X);
    fx_enable(&X);
    fx_clear(&X);
    ks_drive_inject_fault(&X.d, X.t);
    assert_int_equal(X.cap.n, 0);
    assert_int_equal(X.d.state, KS_DS_FAULT_REACTION_ACTIVE);
    fx_run(&X, 1000, 1000);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    assert_int_equal(tpdo_statusword(), 0x0218);
    assert_int_equal(fx_read_value(&X, 0x603F, 0), KS_EMCY_FAULT_GENERIC);
    assert_int_equal(fx_read_value(&X, 0x1001, 0), 0x01);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 0);
    /* a second fault changes nothing */
    ks_drive_inject_fault(&X.d, X.t);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    /* fault reset: SOD; the error was never announced, so no EMCY 0x0000 either */
    fx_rpdo(&X, 0x80, 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    assert_int_equal(fx_count_id(&X, EMCY_ID), 0);
    assert_int_equal(fx_read_value(&X, 0x603F, 0), 0);
    /* after a warning EMCY, the fault keeps that code */
    fx_init(&X);
    ks_drive_inject_emcy(&X.d, 0x4210, 0, X.t);
    ks_drive_inject_fault(&X.d, X.t);
    assert_int_equal(fx_read_value(&X, 0x603F, 0), 0x4210);
}

/* count within 5 standard deviations of its mean */
static void within(uint32_t count, double mean, double sd, const char *what)
{
    if (!(fabs(count - mean) <= 5.0 * sd + 1e-9))
        fail_msg("%s: %u, expected %.1f +- %.1f (5 sd)", what, count, mean, 5.0 * sd);
}

/* frames lost at fraction p over n independent sends: binomial, mean n p, variance n p (1 - p) */
static void within_binomial(uint32_t lost, uint32_t n, double p)
{
    within(lost, n * p, sqrt(n * p * (1.0 - p)), "frames lost");
}

static void drop_fraction_is_binomial(void **state)
{
    (void)state;
    const double fractions[] = {0.01, 0.1, 0.3, 0.5, 0.9};
    const uint32_t n = 12000;
    for (size_t k = 0; k < sizeof fractions / sizeof fractions[0]; k++) {
        for (uint32_t seed = 1; seed <= 4; seed++) {
            ks_drive_config c;
            fx_config(&c, FX_NODE, FX_TAU);
            c.seed = seed;
            fx_init_cfg(&X, &c);
            fx_nmt(&X, KS_NMT_START, 0);
            fx_clear(&X);
            const uint32_t tx0 = X.d.stats.tx; /* the boot-up */
            ks_drive_set_drop(&X.d, fractions[k]);
            uint32_t pairs = 0, prev_lost = 0;
            for (uint32_t i = 0; i < n; i++) {
                uint32_t lost = X.d.stats.tx_dropped;
                fx_sync(&X, NULL);
                uint32_t now_lost = X.d.stats.tx_dropped - lost;
                assert_true(now_lost <= 1);
                pairs += prev_lost && now_lost;
                prev_lost = now_lost;
            }
            /* counters add up: every TPDO went out or was dropped */
            assert_int_equal(X.d.stats.tx_dropped + (uint32_t)X.cap.n, n);
            assert_int_equal(X.d.stats.tx - tx0, (uint32_t)X.cap.n);
            within_binomial(X.d.stats.tx_dropped, n, fractions[k]);
            /* and independent from one frame to the next: two in a row at q = p^2; overlapping pairs
             * (i, i+1) and (i+1, i+2) share a frame: variance (n-1) q (1-q) + 2 (n-2) (p^3 - q^2) */
            double p = fractions[k], q = p * p;
            within(pairs, (n - 1) * q, sqrt((n - 1) * q * (1.0 - q) + 2.0 * (n - 2) * (p * q - q * q)),
                   "two lost in a row");
        }
    }
}

static void drop_applies_to_every_frame_and_stream(void **state)
{
    (void)state;
    /* 0 and 1 are exact */
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 1), 0);
    fx_clear(&X);
    ks_drive_set_drop(&X.d, 1.0);
    fx_run(&X, 1000000, 1000);
    assert_int_equal(X.cap.n, 0);
    assert_int_equal(X.d.stats.tx_dropped, 1000);
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, NULL), 0);
    ks_drive_set_drop(&X.d, 0.0);
    fx_run(&X, 1000000, 1000);
    assert_int_equal(X.cap.n, 1000);
    /* heartbeats lose their share too */
    ks_drive_set_drop(&X.d, 0.25);
    fx_clear(&X);
    uint32_t lost0 = X.d.stats.tx_dropped;
    fx_run(&X, 10000000, 1000);
    assert_int_equal((uint32_t)X.cap.n + X.d.stats.tx_dropped - lost0, 10000);
    within_binomial(X.d.stats.tx_dropped - lost0, 10000, 0.25);
    /* out-of-range fractions: clamped; NaN is 0 */
    ks_drive_set_drop(&X.d, 2.0);
    assert_true(X.d.drop == 1.0);
    ks_drive_set_drop(&X.d, -0.5);
    assert_true(X.d.drop == 0.0);
    ks_drive_set_drop(&X.d, NAN);
    assert_true(X.d.drop == 0.0);

    /* the seed and the node choose the stream: same seed and node, same losses; else others */
    uint32_t pattern[3][4];
    const struct {
        uint8_t node;
        uint32_t seed;
    } who[3] = {{FX_NODE, 7}, {FX_NODE, 8}, {FX_NODE + 1, 7}};
    for (int run = 0; run < 2; run++) {
        for (int w = 0; w < 3; w++) {
            ks_drive_config c;
            fx_config(&c, who[w].node, 0.0);
            c.seed = who[w].seed;
            fx_init_cfg(&X, &c);
            fx_nmt(&X, KS_NMT_START, 0);
            ks_drive_set_drop(&X.d, 0.5);
            uint32_t bits[4] = {0, 0, 0, 0};
            for (int i = 0; i < 128; i++) {
                uint32_t lost = X.d.stats.tx_dropped;
                fx_sync(&X, NULL);
                if (X.d.stats.tx_dropped != lost) bits[i / 32] |= 1u << (i % 32);
            }
            if (run == 0)
                memcpy(pattern[w], bits, sizeof bits);
            else
                assert_memory_equal(pattern[w], bits, sizeof bits);
        }
    }
    assert_memory_not_equal(pattern[0], pattern[1], sizeof pattern[0]);
    assert_memory_not_equal(pattern[0], pattern[2], sizeof pattern[0]);
}

static void refused_frames_counted(void **state)
{
    (void)state;
    fx_init(&X);
    fx_nmt(&X, KS_NMT_START, 0);
    X.cap.refuse = 1;
    for (int i = 0; i < 10; i++) fx_sync(&X, NULL);
    X.cap.refuse = 0;
    assert_int_equal(X.d.stats.tx_failed, 10);
    assert_int_equal(X.d.stats.tx, 1); /* the boot-up only */
    /* no sink at all: every frame is refused */
    ks_drive_config c;
    fx_config(&c, FX_NODE, FX_TAU);
    ks_drive d;
    ks_can_tx none = {.send = NULL, .ctx = NULL};
    ks_drive_init(&d, &c, none, 0);
    assert_int_equal(d.stats.tx_failed, 1);
    assert_int_equal(d.stats.tx, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(silence_sends_and_sees_nothing),
        cmocka_unit_test(silence_keeps_time_going),
        cmocka_unit_test(muted_heartbeat_sends_everything_else),
        cmocka_unit_test(restore_ends_every_injection),
        cmocka_unit_test(stick_freezes_the_position),
        cmocka_unit_test(emcy_frame_per_cia301),
        cmocka_unit_test(emcy_errors_add_up_and_reset),
        cmocka_unit_test(emcy_with_fault_enters_fault),
        cmocka_unit_test(fault_without_emcy),
        cmocka_unit_test(drop_fraction_is_binomial),
        cmocka_unit_test(drop_applies_to_every_frame_and_stream),
        cmocka_unit_test(refused_frames_counted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
