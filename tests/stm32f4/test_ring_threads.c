/* The ring (firmware/port/stm32f4/ks_ring.c) with its producer and its consumer on two threads, built
 * with ThreadSanitizer: each item is put (one to three at a time) and taken exactly once, in order
 * and whole, while the other side runs; TSan fails the run on any access the ring's acquire/release
 * pairs do not order (an item copy against its index, or an index itself). */
#include <pthread.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_ring.h"

#define SLOTS 16u
#define ITEMS 300000u

typedef struct {
    uint32_t seq;
    uint32_t check[3]; /* from seq: a torn or stale copy shows */
} item;

static item make(uint32_t seq) { return (item){seq, {seq * 2654435761u, ~seq, seq ^ 0x5A5A5A5Au}}; }

static ks_ring ring;
static item slots[SLOTS];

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
    return NULL;
}

static void test_two_threads(void **state)
{
    (void)state;
    KS_RING_INIT(&ring, slots, SLOTS);
    ring.head = ring.tail = 0xFFFFF000u; /* the indices wrap during the run */
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, producer, NULL), 0);
    uint32_t next = 0, bad = 0;
    while (next < ITEMS) {
        item it;
        if (!ks_ring_take(&ring, &it)) {
            sched_yield();
            continue;
        }
        item want = make(next);
        if (it.seq != want.seq || it.check[0] != want.check[0] || it.check[1] != want.check[1] ||
            it.check[2] != want.check[2])
            bad++;
        next = it.seq + 1u;
    }
    assert_int_equal(pthread_join(t, NULL), 0);
    assert_int_equal(bad, 0);
    assert_int_equal(ks_ring_count(&ring), 0);
    assert_int_equal(next, ITEMS);
    assert_true(ring.head < 0xFFFFF000u); /* wrapped */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
