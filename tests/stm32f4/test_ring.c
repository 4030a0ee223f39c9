/* The ring between an interrupt and the main loop (firmware/port/stm32f4/ks_ring.c), of CAN frames
 * and of bytes: order, full and empty, all-or-none puts of several items, drops counted, and
 * indices wrapping past 2^32, against a plain counter model; the consumer's discard. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "ks_can.h"
#include "ks_ring.h"

#define N 64u

static ks_can_frame frame(uint32_t k)
{
    ks_can_frame f = {k & 0x7FFu, (uint8_t)(k % 9u), {(uint8_t)k, (uint8_t)(k >> 8)}};
    return f;
}

static void test_fifo_full_empty(void **state)
{
    (void)state;
    static ks_ring r;
    static ks_can_frame slots[N];
    KS_RING_INIT(&r, slots, N);
    ks_can_frame f;
    assert_int_equal(ks_ring_take(&r, &f), 0);
    for (uint32_t k = 0; k < N; k++) {
        ks_can_frame g = frame(k);
        assert_int_equal(ks_ring_put(&r, &g, 1u), 0);
    }
    ks_can_frame extra = frame(999);
    assert_int_equal(ks_ring_put(&r, &extra, 1u), -1); /* full */
    assert_int_equal(r.dropped, 1);
    assert_int_equal(ks_ring_count(&r), N);
    for (uint32_t k = 0; k < N; k++) {
        assert_int_equal(ks_ring_take(&r, &f), 1);
        assert_int_equal(f.id, frame(k).id);
        assert_int_equal(f.data[0], frame(k).data[0]);
    }
    assert_int_equal(ks_ring_take(&r, &f), 0);
}

/* Random interleavings against a plain counter model, starting just below the 2^32 wrap. */
static void test_interleaved_across_wrap(void **state)
{
    (void)state;
    static ks_ring r;
    static ks_can_frame slots[N];
    KS_RING_INIT(&r, slots, N);
    r.head = r.tail = 0xFFFFFF00u;
    srand(5);
    uint32_t put = 0, taken = 0, refused = 0;
    for (int k = 0; k < 200000; k++) {
        if (rand() % 2) {
            ks_can_frame g = frame(put);
            int full = put - taken >= N;
            assert_int_equal(ks_ring_put(&r, &g, 1u), full ? -1 : 0);
            if (full) refused++;
            else put++;
        } else {
            ks_can_frame f;
            int have = put != taken;
            assert_int_equal(ks_ring_take(&r, &f), have);
            if (have) {
                assert_int_equal(f.id, frame(taken).id);
                assert_int_equal(f.dlc, frame(taken).dlc);
                assert_int_equal(f.data[1], frame(taken).data[1]);
                taken++;
            }
        }
        assert_int_equal(ks_ring_count(&r), put - taken);
    }
    assert_int_equal(r.dropped, refused);
    assert_true(r.head < 0xFFFFFF00u); /* the indices did wrap */
}

/* Bytes, put several at once: a put that does not fit entirely leaves nothing, and counts all. */
static void test_bytes_all_or_none(void **state)
{
    (void)state;
    static ks_ring r;
    static uint8_t buf[16];
    KS_RING_INIT(&r, buf, sizeof buf);
    r.head = r.tail = 0xFFFFFFF8u; /* the copy wraps the storage and the indices wrap too */
    assert_int_equal(ks_ring_put(&r, "abcdefghij", 10u), 0);
    assert_true(ks_ring_room(&r, 6u));
    assert_false(ks_ring_room(&r, 7u));
    assert_int_equal(ks_ring_put(&r, "0123456", 7u), -1);
    assert_int_equal(r.dropped, 7u);
    assert_int_equal(ks_ring_count(&r), 10u);
    assert_int_equal(ks_ring_put(&r, "klmnop", 6u), 0);
    char out[17] = {0};
    for (int i = 0; i < 16; i++) assert_int_equal(ks_ring_take(&r, &out[i]), 1);
    assert_string_equal(out, "abcdefghijklmnop");
    uint8_t c;
    assert_int_equal(ks_ring_take(&r, &c), 0);
}

static bool odd_id(const void *item, void *ctx)
{
    (void)ctx;
    return ((const ks_can_frame *)item)->id % 2u == 1u;
}

static bool every(const void *item, void *ctx)
{
    (void)item;
    ++*(int *)ctx;
    return true;
}

/* The consumer drops the items a predicate picks and keeps the rest in order, across the storage's
 * end and the indices' wrap; the slots it frees are the producer's again. */
static void test_discard_keeps_the_rest_in_order(void **state)
{
    (void)state;
    static ks_ring r;
    static ks_can_frame slots[8];
    KS_RING_INIT(&r, slots, 8u);
    r.head = r.tail = 0xFFFFFFFCu;
    for (uint32_t k = 0; k < 7; k++) {
        ks_can_frame g = frame(k);
        assert_int_equal(ks_ring_put(&r, &g, 1u), 0);
    }
    assert_int_equal(ks_ring_discard(&r, odd_id, NULL), 3);
    assert_int_equal(ks_ring_count(&r), 4);
    assert_true(ks_ring_room(&r, 4u));
    for (uint32_t k = 7; k < 11; k++) {
        ks_can_frame g = frame(k);
        assert_int_equal(ks_ring_put(&r, &g, 1u), 0);
    }
    const uint32_t want[] = {0, 2, 4, 6, 7, 8, 9, 10};
    for (unsigned i = 0; i < 8; i++) {
        ks_can_frame f;
        assert_int_equal(ks_ring_take(&r, &f), 1);
        assert_int_equal(f.id, frame(want[i]).id);
        assert_int_equal(f.data[0], frame(want[i]).data[0]);
    }
    assert_int_equal(ks_ring_discard(&r, odd_id, NULL), 0); /* empty */
    int asked = 0;
    ks_can_frame g = frame(3);
    assert_int_equal(ks_ring_put(&r, &g, 1u), 0);
    assert_int_equal(ks_ring_put(&r, &g, 1u), 0);
    assert_int_equal(ks_ring_discard(&r, every, &asked), 2);
    assert_int_equal(asked, 2);
    assert_int_equal(ks_ring_count(&r), 0);
    assert_true(r.head < 0xFFFFFFFCu); /* the indices did wrap */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fifo_full_empty),
        cmocka_unit_test(test_interleaved_across_wrap),
        cmocka_unit_test(test_bytes_all_or_none),
        cmocka_unit_test(test_discard_keeps_the_rest_in_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
