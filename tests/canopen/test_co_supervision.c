/* Supervision: heartbeat loss timing, NMT state, EMCY, statusword fault, TPDO freshness across SYNC,
 * malformed joint-bus frames, host-link and foreign ids. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "co_fake.h"

static co_bus bus;
static ks_canopen co;

static int feed(ks_can_frame f, uint32_t now_us) { return ks_co_on_frame(&co, &f, now_us); }

/* Timeout 150 ms: lost at the first poll more than 150 ms after the last heartbeat, not at 150 ms. */
static void test_heartbeat_loss_timing(void **state)
{
    (void)state;
    const uint32_t t0 = 0xFFFF0000u; /* the timing crosses the 32-bit wrap */
    co_configured(&co, &bus, 3, t0);
    for (uint32_t t = t0; t != t0 + 160000; t += 10000) { /* drives 2, 3 beat every 10 ms; drive 1 once */
        if (t == t0 + 10000) feed(co_heartbeat(1, 0x05), t);
        feed(co_heartbeat(2, 0x05), t);
        feed(co_heartbeat(3, 0x05), t);
        ks_co_poll(&co, t);
    }
    ks_co_poll(&co, t0 + 10000 + 150000);
    assert_false(co.drive[0].heartbeat_lost);
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_NONE);
    ks_co_poll(&co, t0 + 10000 + 150001);
    assert_true(co.drive[0].heartbeat_lost);
    assert_false(co.drive[1].heartbeat_lost);
    assert_false(co.drive[2].heartbeat_lost);
    assert_int_equal(co.heartbeat_losses, 1);
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_HEARTBEAT_LOST);
    int j;
    assert_int_equal(ks_co_first_fault(&co, &j), KS_CO_FAULT_HEARTBEAT_LOST);
    assert_int_equal(j, 0);
    ks_co_poll(&co, t0 + 10000 + 150001 + 5000000); /* stays lost, counted once */
    assert_true(co.drive[0].heartbeat_lost);
    assert_int_equal(co.drive[0].heartbeat_losses, 1);
    feed(co_heartbeat(1, 0x05), t0 + 6000000); /* back: the cause is gone */
    ks_co_poll(&co, t0 + 6000000);
    assert_false(co.drive[0].heartbeat_lost);
    assert_int_equal(co.drive[0].heartbeat_losses, 1);
    assert_int_equal(co.heartbeat_losses, 3); /* drives 2, 3 fell silent in the 5 s gap too */
}

/* A silent drive polled every 10 ms from just before the 2^32 us wrap: lost at the first poll past
 * the timeout, and still lost (counted once) after 2^31 - 1, 2^31 and 2^32 + 5 us of silence; a
 * heartbeat then clears it and the timeout counts from that heartbeat again. */
static void test_heartbeat_silence_across_wrap(void **state)
{
    (void)state;
    const uint32_t t0 = 0xFFFFFFFFu - 75000u;
    co_configured(&co, &bus, 2, t0);
    const uint64_t end = 0x100000005ull;
    for (uint64_t e = 10000; e <= end + 10000; e += 10000) {
        uint32_t t = (uint32_t)(t0 + e);
        feed(co_heartbeat(2, 0x05), t);
        ks_co_poll(&co, t);
        assert_int_equal(co.drive[0].heartbeat_lost, e > 150000);
        if (e == 0x7FFFFFFFull / 10000 * 10000 || e == 0x80000000ull / 10000 * 10000 + 10000 || e > end)
            assert_int_equal(co.drive[0].heartbeat_losses, 1);
    }
    assert_false(co.drive[1].heartbeat_lost);
    uint32_t back = (uint32_t)(t0 + end + 20000);
    feed(co_heartbeat(1, 0x05), back);
    ks_co_poll(&co, back + 150000);
    assert_false(co.drive[0].heartbeat_lost);
    ks_co_poll(&co, back + 150001);
    assert_true(co.drive[0].heartbeat_lost);
    assert_int_equal(co.drive[0].heartbeat_losses, 2);
}

/* No heartbeat at all: lost timeout after NMT start, not during configuration. */
static void test_heartbeat_never_seen(void **state)
{
    (void)state;
    ks_co_config c = co_test_config();
    co_bus_init(&bus, 2);
    bus.drive[1].drop_index = 0x1017;
    bus.drive[1].drop_count = 1;
    assert_int_equal(ks_co_init(&co, &bus.tx, 2, &c), 0);
    ks_co_configure(&co, 1000);
    co_bus_pump(&bus, &co, 1000);
    ks_co_poll(&co, 1000 + 19999); /* configuration stalls a long time: no supervision yet */
    assert_false(co.drive[0].heartbeat_lost);
    ks_co_poll(&co, 1000 + 20000); /* retry of drive 2's 0x1017 */
    co_bus_pump(&bus, &co, 1000 + 20000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);
    const uint32_t start = 21000;
    assert_int_equal(co.start_us, start);
    ks_co_poll(&co, start + 150000);
    assert_false(co.drive[0].heartbeat_lost);
    assert_false(co.drive[1].heartbeat_lost);
    ks_co_poll(&co, start + 150001);
    assert_true(co.drive[0].heartbeat_lost);
    assert_true(co.drive[1].heartbeat_lost);
    assert_int_equal(co.heartbeat_losses, 2);
}

static void test_nmt_state_after_start(void **state)
{
    (void)state;
    co_configured(&co, &bus, 2, 0);
    feed(co_heartbeat(1, 0x7F), 100); /* still pre-operational right after start: not yet a fault */
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_NONE);
    feed(co_heartbeat(1, 0x05), 200);
    feed(co_heartbeat(2, 0x05), 200);
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_NONE);
    feed(co_heartbeat(1, 0x7F), 300); /* left operational */
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_NOT_OPERATIONAL);
    feed(co_heartbeat(2, 0x00), 300); /* rebooted */
    feed(co_heartbeat(2, 0x05), 400); /* its configuration is gone: stays a fault until reconfigured */
    assert_int_equal(ks_co_fault_of(&co, 1), KS_CO_FAULT_NOT_OPERATIONAL);
    assert_int_equal(co.drive[1].bootups, 2);
}

static void test_emcy_pending(void **state)
{
    (void)state;
    co_configured(&co, &bus, 3, 0);
    const uint8_t d[8] = {0x10, 0x23, 0x03, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE}; /* 0x2310 over-current */
    assert_int_equal(feed(co_frame(0x082, 8, d), 10), 1);
    assert_true(co.drive[1].emcy_pending);
    assert_int_equal(co.drive[1].last_emcy.code, 0x2310);
    assert_int_equal(co.drive[1].last_emcy.reg, 0x03);
    const uint8_t vendor[5] = {0xAA, 0xBB, 0xCC, 0xDD, 0xEE};
    assert_memory_equal(co.drive[1].last_emcy.vendor, vendor, 5);
    assert_int_equal(co.drive[1].emcy_count, 1);
    assert_false(co.drive[0].emcy_pending);
    assert_int_equal(ks_co_fault_of(&co, 1), KS_CO_FAULT_EMCY);
    const uint8_t reset[8] = {0};
    assert_int_equal(feed(co_frame(0x081, 8, reset), 20), 1); /* error reset: recorded, not pending */
    assert_false(co.drive[0].emcy_pending);
    assert_int_equal(co.drive[0].emcy_count, 1);
    assert_true(co.drive[1].emcy_pending); /* pending until the app clears it */
    ks_co_clear_emcy(&co);
    assert_false(co.drive[1].emcy_pending);
    assert_int_equal(co.drive[1].last_emcy.code, 0x2310);
}

static void test_statusword_fault(void **state)
{
    (void)state;
    co_configured(&co, &bus, 2, 0);
    assert_int_equal(feed(co_tpdo(1, 0x0237, -5), 10), 1);
    assert_int_equal(ks_co_drive_state(&co, 0), KS_402_OPERATION_ENABLED);
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_NONE);
    feed(co_tpdo(1, 0x0218, -5), 20);
    assert_int_equal(ks_co_drive_state(&co, 0), KS_402_FAULT);
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_DRIVE_FAULT);
    feed(co_tpdo(2, 0x021F, 0), 20);
    assert_int_equal(ks_co_drive_state(&co, 1), KS_402_FAULT_REACTION_ACTIVE);
    assert_int_equal(ks_co_fault_of(&co, 1), KS_CO_FAULT_DRIVE_FAULT);
    feed(co_tpdo(1, 0x0250, -5), 30); /* reset: switch on disabled */
    assert_int_equal(ks_co_fault_of(&co, 0), KS_CO_FAULT_NONE);
}

static void test_tpdo_freshness(void **state)
{
    (void)state;
    co_configured(&co, &bus, 3, 0);
    int n = bus.n_sent;
    assert_int_equal(ks_co_sync(&co, 10000), 0);
    assert_int_equal(bus.n_sent, n + 1);
    assert_int_equal(bus.sent[n].id, 0x080);
    assert_int_equal(bus.sent[n].dlc, 0);
    assert_int_equal(ks_co_all_fresh(&co), 0);
    feed(co_tpdo(1, 0x0237, 1000), 10100);
    feed(co_tpdo(3, 0x0237, -2000000000), 10200);
    assert_int_equal(ks_co_fresh_mask(&co), 0x5u);
    assert_int_equal(ks_co_all_fresh(&co), 0);
    feed(co_tpdo(2, 0x0237, 7), 10300);
    assert_int_equal(ks_co_all_fresh(&co), 1);
    assert_int_equal(co.drive[2].position, -2000000000);
    assert_int_equal(co.drive[1].last_tpdo_us, 10300);
    ks_co_sync(&co, 20000); /* new period: nothing fresh */
    assert_int_equal(ks_co_fresh_mask(&co), 0);
    assert_int_equal(ks_co_all_fresh(&co), 0);
    feed(co_tpdo(1, 0x0237, 1001), 20100);
    feed(co_tpdo(2, 0x0237, 8), 20100);
    assert_int_equal(ks_co_fresh_mask(&co), 0x3u); /* drive 3 missing this period */
    assert_int_equal(co.drive[0].tpdo_count, 2);
    assert_int_equal(co.drive[2].tpdo_count, 1);
    assert_int_equal(co.sync_count, 2);
}

static void test_malformed(void **state)
{
    (void)state;
    co_configured(&co, &bus, 3, 0);
    feed(co_tpdo(1, 0x0237, 42), 1);
    feed(co_heartbeat(1, 0x05), 1);
    const uint8_t z[8] = {0x37, 0x02, 9, 9, 9, 9, 9, 9};
    ks_can_frame bad[] = {
        co_frame(0x181, 5, z),  co_frame(0x181, 8, z),  co_frame(0x181, 0, z),   /* TPDO1 length */
        co_frame(0x180, 6, z),  co_frame(0x184, 6, z),  co_frame(0x1FF, 6, z),   /* TPDO1 node 0, > n */
        co_frame(0x081, 7, z),  co_frame(0x084, 8, z),  co_frame(0x0FF, 8, z),   /* EMCY */
        co_frame(0x581, 7, z),  co_frame(0x580, 8, z),  co_frame(0x599, 8, z),   /* SDO response */
        co_frame(0x701, 2, z),  co_frame(0x701, 0, z),  co_frame(0x700, 1, z),   /* heartbeat */
        co_frame(0x704, 1, z),  co_frame(0x77F, 1, z),  co_frame(0x701, 1, z),   /* ... state 0x37 */
        co_frame(0x181, 12, z),                                                   /* dlc > 8 */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) assert_int_equal(feed(bad[i], 2), -1);
    assert_int_equal(co.malformed, sizeof bad / sizeof bad[0]);
    assert_int_equal(co.drive[0].statusword, 0x0237); /* nothing taken from them */
    assert_int_equal(co.drive[0].position, 42);
    assert_int_equal(co.drive[0].tpdo_count, 1);
    assert_int_equal(co.drive[0].nmt_state, 0x05);
    assert_int_equal(co.drive[0].emcy_count, 0);
    assert_int_equal(co.unexpected, 0);
}

static void test_foreign_ids(void **state)
{
    (void)state;
    co_configured(&co, &bus, 3, 0);
    const uint8_t z[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    static const uint32_t host[] = {0x680, 0x681, 0x690, 0x691, 0x692, 0x693, 0x6A0, 0x6A1,
                                    0x6A2, 0x6A3, 0x6FF, 0x100, 0x001, 0x07F, 0x7E5, 0x7FF, 0x800};
    for (size_t i = 0; i < sizeof host / sizeof host[0]; i++)
        for (uint8_t dlc = 0; dlc <= 8; dlc++) assert_int_equal(feed(co_frame(host[i], dlc, z), 1), 0);
    assert_int_equal(co.malformed, 0);
    assert_int_equal(co.unexpected, 0);
    /* joint-bus frames that are nobody's business here: another master, PDOs we did not map */
    static const uint32_t other[] = {0x000, 0x080, 0x201, 0x281, 0x301, 0x481, 0x57F, 0x601, 0x67F};
    for (size_t i = 0; i < sizeof other / sizeof other[0]; i++)
        assert_int_equal(feed(co_frame(other[i], 2, z), 1), 1);
    assert_int_equal(co.unexpected, sizeof other / sizeof other[0]);
    assert_int_equal(co.malformed, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heartbeat_loss_timing),
        cmocka_unit_test(test_heartbeat_silence_across_wrap), cmocka_unit_test(test_heartbeat_never_seen),
        cmocka_unit_test(test_nmt_state_after_start), cmocka_unit_test(test_emcy_pending),
        cmocka_unit_test(test_statusword_fault),      cmocka_unit_test(test_tpdo_freshness),
        cmocka_unit_test(test_malformed),             cmocka_unit_test(test_foreign_ids),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
