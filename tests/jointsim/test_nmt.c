/* NMT slave and heartbeat producer of the simulated drive: boot-up, every NMT command, the services of each
 * NMT state, resets, and heartbeat timing from 0x1017. */
#include "fixture.h"

static fixture X;

/* the state byte of the last heartbeat sent, or -1 */
static int last_heartbeat(const fixture *x)
{
    for (int i = x->cap.n - 1; i >= 0; i--) {
        uint8_t node, st;
        if (ks_dec_heartbeat(&x->cap.f[i], &node, &st) == 0) {
            assert_int_equal(node, x->d.cfg.node);
            return st;
        }
    }
    return -1;
}

static void boot_up_at_power_on(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(X.cap.n, 1);
    assert_int_equal(X.cap.f[0].id, 0x700 + FX_NODE);
    assert_int_equal(X.cap.f[0].dlc, 1);
    assert_int_equal(X.cap.f[0].data[0], 0x00);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    /* heartbeat off by default (0x1017 = 0): nothing more, ever */
    fx_run(&X, 5000000, 10000);
    assert_int_equal(X.cap.n, 1);
}

static void commands_and_heartbeat_states(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0);
    fx_run(&X, 10000, 1000);
    assert_int_equal(last_heartbeat(&X), 0x7F);
    fx_nmt(&X, KS_NMT_START, FX_NODE);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_OPERATIONAL);
    fx_run(&X, 10000, 1000);
    assert_int_equal(last_heartbeat(&X), 0x05);
    fx_nmt(&X, KS_NMT_STOP, FX_NODE);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_STOPPED);
    fx_run(&X, 10000, 1000);
    assert_int_equal(last_heartbeat(&X), 0x04);
    fx_nmt(&X, KS_NMT_START, FX_NODE); /* stopped -> operational */
    assert_int_equal(X.d.nmt, KS_NMT_STATE_OPERATIONAL);
    fx_nmt(&X, KS_NMT_PREOP, FX_NODE);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
    fx_run(&X, 10000, 1000);
    assert_int_equal(last_heartbeat(&X), 0x7F);
    fx_nmt(&X, KS_NMT_STOP, 0); /* broadcast */
    assert_int_equal(X.d.nmt, KS_NMT_STATE_STOPPED);
    fx_nmt(&X, KS_NMT_PREOP, 0);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
}

static void ignores_other_nodes_and_bad_frames(void **state)
{
    (void)state;
    fx_init(&X);
    fx_clear(&X);
    fx_nmt(&X, KS_NMT_START, FX_NODE + 1);
    fx_nmt(&X, KS_NMT_RESET_NODE, FX_NODE - 1);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
    ks_can_frame f;
    ks_enc_nmt(&f, KS_NMT_START, FX_NODE);
    f.dlc = 1;
    fx_frame(&X, &f);
    f.dlc = 3;
    fx_frame(&X, &f);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
    fx_nmt(&X, 0x03, FX_NODE); /* not a command */
    fx_nmt(&X, 0x83, 0);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
    assert_int_equal(X.d.stats.rx_ignored, 4);
    assert_int_equal(X.cap.n, 0);
}

static void reset_node_restores_every_default(void **state)
{
    (void)state;
    fx_init_tau(&X, 0.0);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 50), 0);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 5), 0);
    fx_enable(&X);
    fx_rpdo(&X, 0x0F, 5000);
    fx_run(&X, 100000, 1000);
    assert_int_equal(ks_drive_position(&X.d), 5000);
    fx_clear(&X);
    fx_nmt(&X, KS_NMT_RESET_NODE, FX_NODE);
    assert_int_equal(X.cap.n, 1);
    assert_int_equal(X.cap.f[0].id, 0x700 + FX_NODE);
    assert_int_equal(X.cap.f[0].data[0], 0);
    assert_int_equal(X.d.nmt, KS_NMT_STATE_PREOP);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 0);
    assert_int_equal(fx_read_value(&X, 0x1800, 2), 1);
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 0);
    assert_int_equal(fx_read_value(&X, 0x6040, 0), 0);
    assert_int_equal(fx_read_value(&X, 0x6064, 0), 5000); /* the joint did not move */
    fx_clear(&X);
    fx_run(&X, 1000000, 1000);
    assert_int_equal(X.cap.n, 0); /* heartbeat off again */
}

static void reset_communication_keeps_the_application(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 20), 0);
    assert_int_equal(fx_write(&X, 0x1A00, 0, 1, 0), 0);
    assert_int_equal(fx_write(&X, 0x6060, 0, 1, 8), 0);
    assert_int_equal(fx_write(&X, 0x6040, 0, 2, 0x06), 0);
    assert_int_equal(fx_write(&X, 0x6040, 0, 2, 0x07), 0);
    assert_int_equal(X.d.state, KS_DS_SWITCHED_ON);
    fx_clear(&X);
    fx_nmt(&X, KS_NMT_RESET_COMM, 0);
    assert_int_equal(X.cap.n, 1);
    assert_int_equal(X.cap.f[0].id, 0x700 + FX_NODE);
    assert_int_equal(X.cap.f[0].data[0], 0);
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 0);
    assert_int_equal(fx_read_value(&X, 0x1A00, 0), 2);
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 8);
    assert_int_equal(X.d.state, KS_DS_SWITCHED_ON);
}

static void services_of_each_state(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0);
    /* pre-operational: SDO yes, PDO no */
    assert_int_equal(fx_sync(&X, NULL), 0);
    fx_rpdo(&X, 0x06, 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    /* operational: PDO */
    fx_nmt(&X, KS_NMT_START, 0);
    ks_pdo p;
    assert_int_equal(fx_sync(&X, &p), 1);
    assert_int_equal(p.word, 0x0250);
    fx_rpdo(&X, 0x06, 0);
    assert_int_equal(X.d.state, KS_DS_READY_TO_SWITCH_ON);
    /* stopped: no SDO, no PDO, no EMCY; heartbeat goes on */
    fx_nmt(&X, KS_NMT_STOP, 0);
    fx_clear(&X);
    assert_int_equal(fx_sync(&X, NULL), 0);
    fx_rpdo(&X, 0x07, 0);
    assert_int_equal(X.d.state, KS_DS_READY_TO_SWITCH_ON);
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, NULL), 0);
    ks_drive_inject_emcy(&X.d, 0x2310, 0, X.t);
    assert_int_equal(fx_count_id(&X, 0x80 + FX_NODE), 0);
    fx_run(&X, 100000, 1000);
    assert_int_equal(fx_count_id(&X, 0x700 + FX_NODE), 10);
    assert_int_equal(X.cap.n, 10);
}

static void leaving_operational_disables_the_drive(void **state)
{
    (void)state;
    const uint8_t leave[] = {KS_NMT_PREOP, KS_NMT_STOP, KS_NMT_RESET_COMM};
    for (size_t i = 0; i < sizeof leave / sizeof leave[0]; i++) {
        fx_init_tau(&X, 0.0);
        fx_enable(&X);
        fx_rpdo(&X, 0x0F, 100000);
        fx_run(&X, 10000, 1000);
        int32_t moving = ks_drive_position(&X.d);
        assert_true(moving > 0 && moving < 100000);
        fx_nmt(&X, leave[i], 0);
        assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
        fx_run(&X, 100000, 1000);
        assert_int_equal(ks_drive_position(&X.d), moving);
    }
}

/* heartbeats at exactly the 0x1017 period, measured with a 1 ms tick */
static void heartbeat_period(void **state)
{
    (void)state;
    fx_init(&X);
    uint32_t t_set = X.t;
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 100), 0);
    fx_clear(&X);
    fx_run(&X, 1050000, 1000);
    assert_int_equal(X.cap.n, 10);
    for (int i = 0; i < 10; i++) {
        assert_int_equal(X.cap.f[i].id, 0x700 + FX_NODE);
        assert_int_equal(X.cap.f[i].dlc, 1);
        assert_int_equal(X.cap.t[i] - t_set, 100000u * (uint32_t)(i + 1));
    }
    /* a new period starts counting when written */
    uint32_t t_new = X.t;
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 20), 0);
    fx_clear(&X);
    fx_run(&X, 100000, 1000);
    assert_int_equal(X.cap.n, 5);
    assert_int_equal(X.cap.t[0] - t_new, 20000);
    assert_int_equal(X.cap.t[4] - t_new, 100000);
    /* 0 stops it */
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 0), 0);
    fx_clear(&X);
    fx_run(&X, 1000000, 1000);
    assert_int_equal(X.cap.n, 0);
}

/* coarse or late ticks: one heartbeat per tick at most, the phase is kept, missed beats are skipped */
/* 100 ms heartbeats, ticks every 10 ms for 2^32 + 5 us from just before the wrap: one beat every
 * 100 ms exactly, none lost or doubled at 2^31 or at the wraps. */
static void heartbeat_for_hours(void **state)
{
    (void)state;
    ks_drive_config c;
    fx_config(&c, FX_NODE, FX_TAU);
    fx_init_at(&X, &c, 0xFFFFFFFFu - 55000u);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 100), 0);
    uint32_t t_set = X.t, beats = 0;
    for (uint64_t e = 10000; e <= 0x100000005ull; e += 10000) {
        fx_clear(&X);
        fx_run(&X, 10000, 10000);
        assert_int_equal(X.cap.n, e % 100000 == 0);
        beats += (uint32_t)X.cap.n;
    }
    assert_int_equal(beats, 0x100000005ull / 100000);
    assert_int_equal(X.t - t_set, 0x100000005ull / 10000 * 10000 % 0x100000000ull);
}

static void heartbeat_with_coarse_ticks(void **state)
{
    (void)state;
    fx_init(&X);
    uint32_t t_set = X.t;
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0);
    fx_clear(&X);
    fx_run(&X, 35000, 35000); /* one tick 35 ms later: 3 beats were due */
    assert_int_equal(X.cap.n, 1);
    fx_run(&X, 5000, 1000);   /* next due at 40 ms */
    assert_int_equal(X.cap.n, 2);
    assert_int_equal(X.cap.t[1] - t_set, 40000);
    /* the clock wraps around 2^32 us: beats go on */
    ks_drive_config c;
    fx_config(&c, FX_NODE, FX_TAU);
    fx_init_at(&X, &c, 0xFFFFFFFFu - 25000u);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 10), 0);
    fx_clear(&X);
    fx_run(&X, 100000, 1000);
    assert_int_equal(X.cap.n, 10);
    /* a time before the last one is no time */
    fx_clear(&X);
    ks_drive_advance(&X.d, X.t - 50000);
    assert_int_equal(X.cap.n, 0);
    fx_run(&X, 10000, 1000);
    assert_int_equal(X.cap.n, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(boot_up_at_power_on),
        cmocka_unit_test(commands_and_heartbeat_states),
        cmocka_unit_test(ignores_other_nodes_and_bad_frames),
        cmocka_unit_test(reset_node_restores_every_default),
        cmocka_unit_test(reset_communication_keeps_the_application),
        cmocka_unit_test(services_of_each_state),
        cmocka_unit_test(leaving_operational_disables_the_drive),
        cmocka_unit_test(heartbeat_period),
        cmocka_unit_test(heartbeat_with_coarse_ticks),
        cmocka_unit_test(heartbeat_for_hours),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
