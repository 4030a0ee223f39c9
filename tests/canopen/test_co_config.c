/* Start-up configuration: the exact SDO table and NMT sequence, boot-up wait, SDO timeouts and aborts. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "co_fake.h"

static co_bus bus;
static ks_canopen co;

/* The configuration as CiA 301/402 bytes, written out by hand: command, index, subindex, value. */
typedef struct {
    uint8_t cmd;
    uint16_t index;
    uint8_t sub;
    uint32_t value;
    int plus_node;
} want_sdo;

static const want_sdo want[] = {
    {0x2F, 0x6060, 0x00, 8, 0},           {0x2F, 0x60C2, 0x01, 10, 0},
    {0x2F, 0x60C2, 0x02, 0xFD, 0},        {0x23, 0x1400, 0x01, 0x80000200u, 1},
    {0x2F, 0x1600, 0x00, 0, 0},           {0x23, 0x1600, 0x01, 0x60400010u, 0},
    {0x23, 0x1600, 0x02, 0x607A0020u, 0}, {0x2F, 0x1600, 0x00, 2, 0},
    {0x2F, 0x1400, 0x02, 1, 0},           {0x23, 0x1400, 0x01, 0x00000200u, 1},
    {0x23, 0x1800, 0x01, 0xC0000180u, 1}, {0x2F, 0x1A00, 0x00, 0, 0},
    {0x23, 0x1A00, 0x01, 0x60410010u, 0}, {0x23, 0x1A00, 0x02, 0x60640020u, 0},
    {0x2F, 0x1A00, 0x00, 2, 0},           {0x2F, 0x1800, 0x02, 1, 0},
    {0x23, 0x1800, 0x01, 0x40000180u, 1}, {0x2B, 0x1017, 0x00, 50, 0},
};
#define N_WANT ((int)(sizeof want / sizeof want[0]))

static void expect_frame(const ks_can_frame *f, uint32_t id, uint8_t dlc, const uint8_t *data)
{
    assert_int_equal(f->id, id);
    assert_int_equal(f->dlc, dlc);
    assert_memory_equal(f->data, data, dlc);
}

static void expect_nmt(const ks_can_frame *f, uint8_t command)
{
    const uint8_t d[2] = {command, 0};
    expect_frame(f, 0x000, 2, d);
}

static void expect_sdo(const ks_can_frame *f, uint8_t node, const want_sdo *w)
{
    uint32_t v = w->value + (w->plus_node ? node : 0u);
    const uint8_t d[8] = {w->cmd, (uint8_t)w->index, (uint8_t)(w->index >> 8), w->sub,
                          (uint8_t)v, (uint8_t)(v >> 8), (uint8_t)(v >> 16), (uint8_t)(v >> 24)};
    expect_frame(f, 0x600u + node, 8, d);
}

static void init(int n, ks_co_config c)
{
    co_bus_init(&bus, n);
    assert_int_equal(ks_co_init(&co, &bus.tx, (uint8_t)n, &c), 0);
}

static void test_sequence_exact(void **state)
{
    (void)state;
    init(3, co_test_config());
    assert_int_equal(KS_CO_CFG_WRITES, N_WANT);
    ks_co_configure(&co, 5000);
    assert_int_equal(co.cfg, KS_CO_CFG_RUNNING);
    co_bus_pump(&bus, &co, 5000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);
    assert_int_equal(bus.n_sent, 2 + 3 * N_WANT + 1);
    expect_nmt(&bus.sent[0], 0x82); /* reset communication, all */
    expect_nmt(&bus.sent[1], 0x80); /* pre-operational, all (every boot-up arrived) */
    int k = 2;
    for (uint8_t node = 1; node <= 3; node++)
        for (int i = 0; i < N_WANT; i++) expect_sdo(&bus.sent[k++], node, &want[i]);
    expect_nmt(&bus.sent[k], 0x01); /* start, all */
    uint32_t v;
    assert_int_equal(co_fake_get(&bus, 2, 0x1800, 1, &v), 0);
    assert_int_equal(v, 0x40000182u);
    assert_true(co.supervising);
    assert_int_equal(co.sdo.retries_used, 0);
    for (int j = 0; j < 3; j++) assert_int_equal(bus.drive[j].nmt, 0x05);
}

static void test_boot_wait(void **state)
{
    (void)state;
    init(2, co_test_config());
    bus.drive[1].no_bootup = true;
    ks_co_configure(&co, 1000);
    co_bus_pump(&bus, &co, 1000);
    assert_int_equal(bus.n_sent, 1); /* reset communication only: waiting for drive 2 */
    ks_co_poll(&co, 1000 + 100000 - 1);
    assert_int_equal(bus.n_sent, 1);
    ks_co_poll(&co, 1000 + 100000);
    assert_int_equal(bus.n_sent, 3);
    expect_nmt(&bus.sent[1], 0x80);
    expect_sdo(&bus.sent[2], 1, &want[0]);
    co_bus_pump(&bus, &co, 1000 + 100000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);
}

/* The boot-up wait across the 2^32 us wrap, polled every ms: over at exactly boot_wait_us. */
static void test_boot_wait_across_wrap(void **state)
{
    (void)state;
    const uint32_t t0 = 0xFFFFFFFFu - 40000u;
    init(2, co_test_config());
    bus.drive[1].no_bootup = true;
    ks_co_configure(&co, t0);
    co_bus_pump(&bus, &co, t0);
    for (uint32_t e = 1000; e < 100000; e += 1000) {
        ks_co_poll(&co, t0 + e);
        assert_int_equal(bus.n_sent, 1);
    }
    ks_co_poll(&co, t0 + 100000);
    assert_int_equal(bus.n_sent, 3);
    co_bus_pump(&bus, &co, t0 + 100000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);
}

static void test_period_codes(void **state)
{
    (void)state;
    static const struct {
        uint32_t us;
        int ok;
        uint8_t v;
        int8_t e;
    } t[] = {{10000, 0, 10, -3}, {1000, 0, 1, -3},   {255000, 0, 255, -3}, {2500, 0, 25, -4},
             {250, 0, 25, -5},   {251, 0, 251, -6}, {2550, 0, 255, -5}, {3330, -1, 0, 0}, {3333, -1, 0, 0},     {256000, -1, 0, 0},
             {500000, 0, 50, -2}, {1000000, 0, 100, -2}, {3000000, 0, 30, -1}, {0, -1, 0, 0}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        uint8_t v = 0;
        int8_t e = 0;
        assert_int_equal(ks_co_period_code(t[i].us, &v, &e), t[i].ok);
        if (t[i].ok == 0) {
            assert_int_equal(v, t[i].v);
            assert_int_equal(e, t[i].e);
        }
    }
    ks_co_config c = co_test_config();
    co_bus_init(&bus, 1);
    assert_int_equal(ks_co_init(&co, &bus.tx, 0, &c), -1);
    assert_int_equal(ks_co_init(&co, &bus.tx, KS_BUS_MAX_NODE + 1, &c), -1);
    assert_int_equal(ks_co_init(&co, &bus.tx, KS_BUS_MAX_NODE, &c), 0);
    c.period_us = 3333;
    assert_int_equal(ks_co_init(&co, &bus.tx, 1, &c), -1);
    c = co_test_config();
    c.heartbeat_timeout_ms = c.heartbeat_ms;
    assert_int_equal(ks_co_init(&co, &bus.tx, 1, &c), -1);
    c = co_test_config();
    c.sdo_timeout_us = 0;
    assert_int_equal(ks_co_init(&co, &bus.tx, 1, &c), -1);
}

/* Drive 2 never answers 0x1600:01: 1 + 2 retries, one SDO timeout apart, then failure (near the wrap). */
static void test_timeout_retries_then_fail(void **state)
{
    (void)state;
    const uint32_t t0 = 0xFFFFF000u, T = 20000;
    init(3, co_test_config());
    bus.drive[1].drop_index = 0x1600;
    bus.drive[1].drop_sub = 0x01;
    bus.drive[1].drop_count = -1;
    ks_co_configure(&co, t0);
    co_bus_pump(&bus, &co, t0);
    int stuck = bus.n_sent;
    assert_int_equal(bus.drive[1].requests, 6); /* up to 0x1600:01 */
    for (int attempt = 1; attempt <= 2; attempt++) {
        ks_co_poll(&co, t0 + (uint32_t)attempt * T - 1);
        assert_int_equal(bus.n_sent, stuck);
        ks_co_poll(&co, t0 + (uint32_t)attempt * T);
        assert_int_equal(bus.n_sent, ++stuck);
        expect_sdo(&bus.sent[stuck - 1], 2, &want[5]);
        assert_int_equal(co.cfg, KS_CO_CFG_RUNNING);
    }
    ks_co_poll(&co, t0 + 3 * T - 1);
    assert_int_equal(co.cfg, KS_CO_CFG_RUNNING);
    ks_co_poll(&co, t0 + 3 * T);
    assert_int_equal(co.cfg, KS_CO_CFG_FAILED);
    assert_int_equal(co.cfg_fail_node, 2);
    assert_int_equal(co.cfg_fail_index, 0x1600);
    assert_int_equal(co.cfg_fail_subindex, 0x01);
    assert_int_equal(co.cfg_fail_abort, 0);
    assert_int_equal(co.sdo.timeouts, 1);
    assert_int_equal(co.sdo.retries_used, 2);
    const uint8_t abort[8] = {0x80, 0x00, 0x16, 0x01, 0x00, 0x00, 0x04, 0x05};
    expect_frame(&bus.sent[bus.n_sent - 1], 0x602, 8, abort);
    int n = bus.n_sent;
    for (uint32_t t = 0; t < 10; t++) ks_co_poll(&co, t0 + 4 * T + t * T);
    assert_int_equal(bus.n_sent, n);              /* nothing more: no drive 3, no NMT start */
    assert_int_equal(bus.drive[2].requests, 0);
    assert_int_equal(co_bus_count(&bus, 0x000), 2); /* reset communication and pre-operational only */
    assert_false(co.supervising);
}

static void test_timeout_retry_succeeds(void **state)
{
    (void)state;
    init(2, co_test_config());
    bus.drive[0].drop_index = 0x6060;
    bus.drive[0].drop_count = 1;
    ks_co_configure(&co, 0);
    co_bus_pump(&bus, &co, 0);
    assert_int_equal(co.cfg, KS_CO_CFG_RUNNING);
    ks_co_poll(&co, 20000);
    co_bus_pump(&bus, &co, 20000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);
    assert_int_equal(co.sdo.retries_used, 1);
    assert_int_equal(co.sdo.timeouts, 0);
    assert_int_equal(bus.drive[0].requests, N_WANT + 1);
    assert_int_equal(bus.drive[1].requests, N_WANT);
}

static void test_abort_reported(void **state)
{
    (void)state;
    init(3, co_test_config());
    bus.drive[2].abort_index = 0x60C2;
    bus.drive[2].abort_sub = 0x02;
    bus.drive[2].abort_code = 0x06090030u; /* value range exceeded */
    ks_co_configure(&co, 0);
    co_bus_pump(&bus, &co, 0);
    assert_int_equal(co.cfg, KS_CO_CFG_FAILED);
    assert_int_equal(co.cfg_fail_node, 3);
    assert_int_equal(co.cfg_fail_index, 0x60C2);
    assert_int_equal(co.cfg_fail_subindex, 0x02);
    assert_int_equal(co.cfg_fail_abort, 0x06090030u);
    assert_int_equal(co.sdo.aborts, 1);
    int n = bus.n_sent;
    ks_co_poll(&co, 1000000);
    assert_int_equal(bus.n_sent, n);
    assert_int_equal(bus.drive[2].requests, 3); /* nothing after the aborted write */
    assert_int_equal(co_bus_count(&bus, 0x000), 2);
    /* a new configuration starts over */
    bus.drive[2].abort_code = 0;
    ks_co_configure(&co, 2000000);
    co_bus_pump(&bus, &co, 2000000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);
    assert_int_equal(co.cfg_fail_node, 0);
}

/* 0x60C2:02 is read-only on some drives: fine when it already says -3, a failure when it does not. */
static void test_read_only_verified(void **state)
{
    (void)state;
    for (int holds = 1; holds >= 0; holds--) {
        init(2, co_test_config());
        bus.drive[1].abort_index = 0x60C2;
        bus.drive[1].abort_sub = 0x02;
        bus.drive[1].abort_code = 0x06010002u;
        co_fake_set(&bus, 2, 0x60C2, 0x02, 1, holds ? 0xFDu : 0xFCu);
        ks_co_configure(&co, 0);
        co_bus_pump(&bus, &co, 0);
        int k = 2 + N_WANT + 2; /* drive 2's 0x60C2:02 write, then the read back */
        expect_sdo(&bus.sent[k], 2, &want[2]);
        const uint8_t read[8] = {0x40, 0xC2, 0x60, 0x02, 0, 0, 0, 0};
        expect_frame(&bus.sent[k + 1], 0x602, 8, read);
        if (holds) {
            assert_int_equal(co.cfg, KS_CO_CFG_DONE);
            expect_sdo(&bus.sent[k + 2], 2, &want[3]);
        } else {
            assert_int_equal(co.cfg, KS_CO_CFG_FAILED);
            assert_int_equal(co.cfg_fail_node, 2);
            assert_int_equal(co.cfg_fail_index, 0x60C2);
            assert_int_equal(co.cfg_fail_subindex, 0x02);
            assert_int_equal(co.cfg_fail_abort, 0x06010002u);
            assert_int_equal(bus.n_sent, k + 2);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sequence_exact),          cmocka_unit_test(test_boot_wait),
        cmocka_unit_test(test_boot_wait_across_wrap),
        cmocka_unit_test(test_period_codes),            cmocka_unit_test(test_timeout_retries_then_fail),
        cmocka_unit_test(test_timeout_retry_succeeds),  cmocka_unit_test(test_abort_reported),
        cmocka_unit_test(test_read_only_verified),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
