/* 10^5 random frames into ks_co_on_frame (plus polls, SYNCs, RPDOs, SDO transfers in between):
 * no crash, no sanitizer finding, return values that agree with an independent id classification. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "co_fake.h"

static co_bus bus;
static ks_canopen co;
static uint32_t sent;

static uint32_t rng = 0x9E3779B9u;
static uint32_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}

static int sink(void *ctx, const ks_can_frame *f)
{
    (void)ctx;
    assert_true(f->dlc <= 8 && f->id <= 0x7FF);
    sent++;
    return (next() & 15) ? 0 : -1; /* the bus refuses one frame in 16 */
}

/* 0 for ids outside the CiA 301 ranges the manager watches, as the header documents them */
static int joint_bus_id(uint32_t id)
{
    return id == 0x000 || (id >= 0x080 && id <= 0x0FF) || (id >= 0x180 && id <= 0x67F) ||
           (id >= 0x700 && id <= 0x77F);
}

static void random_frame(ks_can_frame *f, int biased)
{
    static const uint32_t base[] = {0x080, 0x180, 0x580, 0x700};
    memset(f, 0, sizeof *f);
    if (biased) { /* the consumed ranges, nodes 0..31, often the right length and the outstanding SDO */
        uint32_t b = base[next() & 3];
        f->id = b + (next() & 31);
        static const uint8_t len[] = {8, 6, 8, 1};
        f->dlc = (next() & 1) ? len[(b >> 7) == 1 ? 0 : (b >> 7) == 3 ? 1 : (b >> 7) == 11 ? 2 : 3]
                              : (uint8_t)(next() % 9);
    } else {
        f->id = next() & 0x7FF;
        f->dlc = (uint8_t)(next() % 9);
    }
    for (int i = 0; i < 8; i++) f->data[i] = (uint8_t)next(); /* bytes past dlc too: must not be read */
    if (biased && f->id >= 0x580 && f->id < 0x600 && co.sdo.status == KS_SDO_BUSY && (next() & 1)) {
        f->id = 0x580u + co.sdo.node;
        f->dlc = 8;
        f->data[1] = (uint8_t)co.sdo.index;
        f->data[2] = (uint8_t)(co.sdo.index >> 8);
        f->data[3] = co.sdo.subindex;
        static const uint8_t cmd[] = {0x60, 0x80, 0x4F, 0x4B, 0x47, 0x43, 0x42, 0x41, 0x00};
        if (next() & 1) f->data[0] = cmd[next() % sizeof cmd];
    }
}

static void run(int frames, int biased, uint32_t *now)
{
    int32_t target[KS_BUS_MAX_NODE] = {0};
    for (int i = 0; i < frames; i++) {
        ks_can_frame f;
        random_frame(&f, biased);
        uint32_t malformed = co.malformed;
        int rc = ks_co_on_frame(&co, &f, *now);
        assert_true(rc >= -1 && rc <= 1);
        assert_int_equal(rc == 0, !joint_bus_id(f.id));
        assert_int_equal(co.malformed - malformed, rc == -1 ? 1u : 0u);
        *now += next() % 2000;
        if (i % 50 == 0) ks_co_poll(&co, *now);
        if (i % 200 == 0) {
            ks_co_sync(&co, *now);
            for (int j = 0; j < co.n_drives; j++) target[j] = (int32_t)next();
            ks_co_send_rpdo(&co, target, next() & 1, next() & 1);
            (void)ks_co_all_fresh(&co);
            int k;
            (void)ks_co_first_fault(&co, &k);
            assert_true(k >= -1 && k < co.n_drives);
        }
        if (co.sdo.status != KS_SDO_BUSY && (next() & 7) == 0) {
            uint8_t node = (uint8_t)(1 + next() % co.n_drives);
            if (next() & 1)
                (void)ks_co_sdo_read(&co, node, (uint16_t)next(), (uint8_t)next(), *now);
            else
                (void)ks_co_sdo_write(&co, node, (uint16_t)next(), (uint8_t)next(), next(),
                                      (uint8_t)(1 + next() % 4), *now);
        }
        assert_true(co.cfg >= KS_CO_CFG_IDLE && co.cfg <= KS_CO_CFG_FAILED);
    }
}

static void test_fuzz_configured(void **state)
{
    (void)state;
    co_configured(&co, &bus, 13, 0);
    ks_can_tx tx = {sink, NULL};
    co.tx = tx;
    co.sdo.tx = tx;
    uint32_t now = 0xFFF00000u; /* wraps on the way */
    run(50000, 0, &now);
    run(50000, 1, &now);
    assert_int_equal(co.n_drives, 13);
    assert_true(co.malformed > 1000 && co.unexpected > 1000);
    assert_true(sent > 0);
}

static void test_fuzz_configuring(void **state)
{
    (void)state;
    ks_co_config c = co_test_config();
    ks_can_tx tx = {sink, NULL};
    assert_int_equal(ks_co_init(&co, &tx, KS_BUS_MAX_NODE, &c), 0);
    uint32_t now = 12345;
    ks_co_configure(&co, now); /* nobody answers but the fuzz */
    run(20000, 1, &now);
    assert_int_equal(co.n_drives, KS_BUS_MAX_NODE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fuzz_configured),
        cmocka_unit_test(test_fuzz_configuring),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
