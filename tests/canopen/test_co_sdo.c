/* SDO client: expedited download sizes, upload response forms, response matching, aborts, app access. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "co_fake.h"

static co_bus bus;
static ks_canopen co;
static ks_sdo_client c;

static ks_sdo resp(uint8_t cmd, uint16_t index, uint8_t sub, uint32_t data)
{
    ks_sdo s = {cmd, index, sub, data};
    return s;
}

static void expect_last(uint32_t id, const uint8_t d[8])
{
    const ks_can_frame *f = &bus.sent[bus.n_sent - 1];
    assert_int_equal(f->id, id);
    assert_int_equal(f->dlc, 8);
    assert_memory_equal(f->data, d, 8);
}

static void client(void)
{
    co_bus_init(&bus, 0); /* no fake drives: the test answers */
    ks_sdo_init(&c, &bus.tx, 1000, 1);
}

static void test_download_sizes(void **state)
{
    (void)state;
    client();
    static const uint8_t cmd[5] = {0, 0x2F, 0x2B, 0x27, 0x23};
    for (uint8_t size = 1; size <= 4; size++) {
        assert_int_equal(ks_sdo_download(&c, 5, 0x2345, 0x06, 0xA1B2C3D4u, size, 0), 0);
        uint8_t d[8] = {cmd[size], 0x45, 0x23, 0x06, 0, 0, 0, 0};
        const uint8_t v[4] = {0xD4, 0xC3, 0xB2, 0xA1};
        memcpy(d + 4, v, size);
        expect_last(0x605, d);
        assert_int_equal(c.status, KS_SDO_BUSY);
        ks_sdo r = resp(0x60, 0x2345, 0x06, 0);
        assert_int_equal(ks_sdo_on_response(&c, 5, &r), 1);
        assert_int_equal(c.status, KS_SDO_DONE);
    }
    assert_int_equal(ks_sdo_download(&c, 5, 0x2345, 0, 1, 0, 0), -1);
    assert_int_equal(ks_sdo_download(&c, 5, 0x2345, 0, 1, 5, 0), -1);
    assert_int_equal(ks_sdo_download(&c, 0, 0x2345, 0, 1, 1, 0), -1);
    assert_int_equal(ks_sdo_download(&c, 128, 0x2345, 0, 1, 1, 0), -1);
    assert_int_equal(ks_sdo_download(&c, 5, 0x2345, 0, 1, 1, 0), 0);
    assert_int_equal(ks_sdo_download(&c, 6, 0x2345, 0, 1, 1, 0), -1); /* one outstanding at a time */
    assert_int_equal(ks_sdo_upload(&c, 6, 0x2345, 0, 0), -1);
}

static void test_upload_forms(void **state)
{
    (void)state;
    static const struct {
        uint8_t cmd;
        uint8_t size;
        uint32_t value;
    } t[] = {{0x4F, 1, 0x000000D4u}, {0x4B, 2, 0x0000C3D4u}, {0x47, 3, 0x00B2C3D4u},
             {0x43, 4, 0xA1B2C3D4u}, {0x42, 4, 0xA1B2C3D4u}};
    client();
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        assert_int_equal(ks_sdo_upload(&c, 7, 0x6064, 0x00, 0), 0);
        const uint8_t d[8] = {0x40, 0x64, 0x60, 0x00, 0, 0, 0, 0};
        expect_last(0x607, d);
        ks_sdo r = resp(t[i].cmd, 0x6064, 0x00, 0xA1B2C3D4u);
        assert_int_equal(ks_sdo_on_response(&c, 7, &r), 1);
        assert_int_equal(c.status, KS_SDO_DONE);
        assert_int_equal(c.size, t[i].size);
        assert_int_equal(c.value, t[i].value);
    }
    /* a segmented upload (0x41) or a download answer to an upload: protocol error, aborted on the server */
    static const uint8_t bad[] = {0x41, 0x60};
    for (size_t i = 0; i < sizeof bad; i++) {
        assert_int_equal(ks_sdo_upload(&c, 7, 0x6064, 0x00, 0), 0);
        ks_sdo r = resp(bad[i], 0x6064, 0x00, 100);
        assert_int_equal(ks_sdo_on_response(&c, 7, &r), 1);
        assert_int_equal(c.status, KS_SDO_ABORTED);
        assert_int_equal(c.abort_code, 0x05040001u);
        const uint8_t d[8] = {0x80, 0x64, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05};
        expect_last(0x607, d);
    }
}

static void test_response_matching(void **state)
{
    (void)state;
    client();
    assert_int_equal(ks_sdo_download(&c, 3, 0x1017, 0x00, 50, 2, 0), 0);
    ks_sdo wrong_index = resp(0x60, 0x1016, 0x00, 0), wrong_sub = resp(0x60, 0x1017, 0x01, 0);
    ks_sdo ok = resp(0x60, 0x1017, 0x00, 0), abort = resp(0x80, 0x1017, 0x00, 0x06010002u);
    assert_int_equal(ks_sdo_on_response(&c, 4, &ok), 0);
    assert_int_equal(ks_sdo_on_response(&c, 3, &wrong_index), 0);
    assert_int_equal(ks_sdo_on_response(&c, 3, &wrong_sub), 0);
    assert_int_equal(c.status, KS_SDO_BUSY);
    assert_int_equal(ks_sdo_on_response(&c, 3, &abort), 1);
    assert_int_equal(c.status, KS_SDO_ABORTED);
    assert_int_equal(c.abort_code, 0x06010002u);
    assert_int_equal(c.aborts, 1);
    assert_int_equal(ks_sdo_on_response(&c, 3, &ok), 0); /* nothing outstanding any more */
    assert_int_equal(c.status, KS_SDO_ABORTED);
}

static void test_timeout_and_refused_send(void **state)
{
    (void)state;
    client(); /* 1000 us, 1 retry */
    bus.refuse = true;
    assert_int_equal(ks_sdo_download(&c, 2, 0x6060, 0, 8, 1, 100), 0);
    assert_int_equal(c.tx_errors, 1);
    bus.refuse = false;
    ks_sdo_poll(&c, 1099);
    assert_int_equal(bus.n_sent, 0);
    ks_sdo_poll(&c, 1100); /* the retry puts the refused request on the bus */
    assert_int_equal(bus.n_sent, 1);
    ks_sdo_poll(&c, 2099);
    assert_int_equal(c.status, KS_SDO_BUSY);
    ks_sdo_poll(&c, 2100);
    assert_int_equal(c.status, KS_SDO_TIMEOUT);
    assert_int_equal(c.timeouts, 1);
    assert_int_equal(c.retries_used, 1);
    const uint8_t d[8] = {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05};
    expect_last(0x602, d);
}

/* Timeouts across the 2^32 us wrap, polled every 100 us: each attempt times out exactly timeout_us
 * after it was sent, whichever side of the wrap the stamps fall; after the last attempt the client
 * stays timed out through waits of 2^31 - 1, 2^31 and 2^32 + 5 us (no poll then looks "early"). */
static void test_timeout_across_wrap(void **state)
{
    (void)state;
    const uint32_t starts[] = {0xFFFFFFFFu - 1500u, 0xFFFFFFFFu, 0x7FFFFF00u};
    for (unsigned k = 0; k < sizeof starts / sizeof starts[0]; k++) {
        client(); /* 1000 us, 1 retry */
        uint32_t t0 = starts[k];
        assert_int_equal(ks_sdo_upload(&c, 3, 0x6064, 0, t0), 0);
        for (uint32_t e = 100; e <= 3000; e += 100) {
            ks_sdo_poll(&c, t0 + e);
            assert_int_equal(bus.n_sent, e < 1000 ? 1 : e < 2000 ? 2 : 3); /* request, retry, abort */
            assert_int_equal(c.status, e < 2000 ? KS_SDO_BUSY : KS_SDO_TIMEOUT);
        }
        const uint64_t waits[] = {0x7FFFFFFFull, 0x80000000ull, 0x100000005ull};
        for (unsigned w = 0; w < 3; w++) {
            ks_sdo_poll(&c, (uint32_t)(t0 + waits[w]));
            assert_int_equal(c.status, KS_SDO_TIMEOUT);
            assert_int_equal(c.timeouts, 1);
            assert_int_equal(bus.n_sent, 3);
        }
    }
}

static void test_manager_access(void **state)
{
    (void)state;
    ks_co_config cfg = co_test_config();
    co_bus_init(&bus, 2);
    bus.drive[1].no_bootup = true;
    assert_int_equal(ks_co_init(&co, &bus.tx, 2, &cfg), 0);
    ks_co_configure(&co, 0);
    assert_int_equal(ks_co_sdo_read(&co, 1, 0x1017, 0, 0), -1); /* configuring: the channel is taken */
    assert_int_equal(ks_co_sdo_write(&co, 1, 0x1017, 0, 1, 2, 0), -1);
    co_bus_pump(&bus, &co, 0);
    ks_co_poll(&co, 100000);
    co_bus_pump(&bus, &co, 100000);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);

    assert_int_equal(ks_co_sdo_read(&co, 2, 0x1017, 0, 200000), 0);
    co_bus_pump(&bus, &co, 200000);
    assert_int_equal(co.sdo.status, KS_SDO_DONE);
    assert_int_equal(co.sdo.value, 50);
    assert_int_equal(co.sdo.size, 2);
    assert_int_equal(ks_co_sdo_read(&co, 2, 0x6064, 0, 200000), 0); /* never written: fake aborts */
    co_bus_pump(&bus, &co, 200000);
    assert_int_equal(co.sdo.status, KS_SDO_ABORTED);
    assert_int_equal(co.sdo.abort_code, 0x06020000u);
    assert_int_equal(ks_co_sdo_write(&co, 1, 0x2000, 3, 0x1234, 2, 200000), 0);
    co_bus_pump(&bus, &co, 200000);
    assert_int_equal(co.sdo.status, KS_SDO_DONE);
    uint32_t v;
    assert_int_equal(co_fake_get(&bus, 1, 0x2000, 3, &v), 0);
    assert_int_equal(v, 0x1234);
    assert_int_equal(co.cfg, KS_CO_CFG_DONE);

    /* a stray response (nothing outstanding) is counted, not taken */
    uint32_t before = co.unexpected;
    const uint8_t d[8] = {0x60, 0x17, 0x10, 0x00};
    ks_can_frame f = co_frame(0x581, 8, d);
    assert_int_equal(ks_co_on_frame(&co, &f, 300000), 1);
    assert_int_equal(co.unexpected, before + 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_download_sizes),    cmocka_unit_test(test_upload_forms),
        cmocka_unit_test(test_response_matching), cmocka_unit_test(test_timeout_and_refused_send),
        cmocka_unit_test(test_manager_access),    cmocka_unit_test(test_timeout_across_wrap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
