/* The ring (firmware/port/stm32f4/ks_ring.c) with its producer and its consumer on two threads, built
 * with ThreadSanitizer: each item is put (one to three at a time) and either taken once, in order and
 * whole, or dropped by the consumer's discard (only those it picks), while the other side runs; TSan
 * fails the run on any access the ring's acquire/release pairs do not order (an item copy against its
 * index, or an index itself). */
#include <pthread.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_ring.h"

#define SLOTS 16u
#define ITEMS 100000u

typedef struct {
    uint32_t seq;
    uint32_t check[3]; /* from seq: a torn or stale copy shows */
} item;

static item make(uint32_t seq) { return (item){seq, {seq * 2654435761u, ~seq, seq ^ 0x5A5A5A5Au}}; }

static bool fifth(const void *it, void *ctx)
{
    (void)ctx;
    return ((const item *)it)->seq % 5u == 0;
}

static ks_ring ring;
static item slots[SLOTS];
static atomic_bool produced;

static void *producer(void *arg)
{
    (void)arg;
    for (uint32_t seq = 0; seq < ITEMS;) {
        item batch[3];
        uint32_t n = 1u + seq % 3u;
        if (n > ITEMS - seq) n = ITEMS - seq;
        for (uint32_t k = 0; k < n; k++) batch[k] = make(seq + k);
        if (ks_ring_put(&ring, batch, n) == 0) seq += n;
        else sched_yield(); /* full: let the consumer run */
    }
    atomic_store(&produced, true);
    return NULL;
}

static void test_two_threads(void **state)
{
    (void)state;
    KS_RING_INIT(&ring, slots, SLOTS);
    ring.head = ring.tail = 0xFFFFF000u; /* the indices wrap during the run */
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, producer, NULL), 0);
    uint32_t next = 0, taken = 0, discarded = 0, skipped = 0, bad = 0;
    for (uint32_t round = 0;; round++) {
        bool last = atomic_load(&produced); /* read before the ring: all was put if it is now empty */
        if (round % 7u == 0) discarded += ks_ring_discard(&ring, fifth, NULL);
        item it;
        if (!ks_ring_take(&ring, &it)) {
            if (last) break;
            sched_yield();
            continue;
        }
        for (; next < it.seq && next < ITEMS; next++, skipped++) bad += next % 5u != 0; /* only discarded ones */
        item want = make(next);
        if (it.seq != want.seq || it.check[0] != want.check[0] || it.check[1] != want.check[1] ||
            it.check[2] != want.check[2])
            bad++;
        next = it.seq + 1u;
        taken++;
    }
    for (; next < ITEMS; next++, skipped++) bad += next % 5u != 0;
    assert_int_equal(pthread_join(t, NULL), 0);
    assert_int_equal(bad, 0);
    assert_int_equal(skipped, discarded);
    assert_int_equal(taken + discarded, ITEMS);
    assert_true(discarded > 0);
    assert_int_equal(ks_ring_count(&ring), 0);
    assert_true(ring.head < 0xFFFFF000u); /* wrapped */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
