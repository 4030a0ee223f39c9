/* The frame ring between an interrupt and the main loop (firmware/port/stm32f4/ks_can_ring.c):
 * order, full and empty, drops counted, and indices wrapping past 2^32. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_can_ring.h"

static ks_can_frame frame(uint32_t k)
{
    ks_can_frame f = {k & 0x7FFu, (uint8_t)(k % 9u), {(uint8_t)k, (uint8_t)(k >> 8)}};
    return f;
}

static void test_fifo_full_empty(void **state)
{
    (void)state;
    static ks_can_ring r;
    ks_can_ring_init(&r);
    ks_can_frame f;
    assert_int_equal(ks_can_ring_take(&r, &f), 0);
    for (uint32_t k = 0; k < KS_CAN_RING_SIZE; k++) {
        ks_can_frame g = frame(k);
        assert_int_equal(ks_can_ring_put(&r, &g), 0);
    }
    ks_can_frame extra = frame(999);
    assert_int_equal(ks_can_ring_put(&r, &extra), -1); /* full */
    assert_int_equal(r.dropped, 1);
    assert_int_equal(ks_can_ring_count(&r), KS_CAN_RING_SIZE);
    for (uint32_t k = 0; k < KS_CAN_RING_SIZE; k++) {
        assert_int_equal(ks_can_ring_take(&r, &f), 1);
        assert_int_equal(f.id, frame(k).id);
        assert_int_equal(f.data[0], frame(k).data[0]);
    }
    assert_int_equal(ks_can_ring_take(&r, &f), 0);
}

/* Random interleavings against a plain counter model, starting just below the 2^32 wrap. */
static void test_interleaved_across_wrap(void **state)
{
    (void)state;
    static ks_can_ring r;
    ks_can_ring_init(&r);
    r.head = r.tail = 0xFFFFFF00u;
    srand(5);
    uint32_t put = 0, taken = 0, refused = 0;
    for (int k = 0; k < 200000; k++) {
        if (rand() % 2) {
            ks_can_frame g = frame(put);
            int full = put - taken >= KS_CAN_RING_SIZE;
            assert_int_equal(ks_can_ring_put(&r, &g), full ? -1 : 0);
            if (full) refused++;
            else put++;
        } else {
            ks_can_frame f;
            int have = put != taken;
            assert_int_equal(ks_can_ring_take(&r, &f), have);
            if (have) {
                assert_int_equal(f.id, frame(taken).id);
                assert_int_equal(f.dlc, frame(taken).dlc);
                assert_int_equal(f.data[1], frame(taken).data[1]);
                taken++;
            }
        }
        assert_int_equal(ks_can_ring_count(&r), put - taken);
    }
    assert_int_equal(r.dropped, refused);
    assert_true(r.head < 0xFFFFFF00u); /* the indices did wrap */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fifo_full_empty),
        cmocka_unit_test(test_interleaved_across_wrap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
