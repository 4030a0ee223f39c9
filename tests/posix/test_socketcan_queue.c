/* kinsync-fw's transmit queue (firmware/port/posix/socketcan.c) on a socket pair in place of a CAN
 * socket: what the interface refuses stays queued, in order, for the next flush, but at a period
 * start the period-bound frames (SYNC, RPDO1) of the period that ended are dropped and counted, and
 * the rest goes out in order once the interface takes frames again. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmocka.h>

#include "socketcan.h"

#define SYNC 0x080u
#define RPDO(node) (0x200u + (node))
#define SDO_REQUEST 0x601u
#define FW_STATUS 0x6A0u

typedef struct {
    ks_socketcan s;
    int peer;    /* reads what the "interface" took */
    int refuser; /* a socket whose peer is gone: every send is refused */
    int taker;   /* the live end */
} rig;

static void rig_open(rig *r)
{
    int live[2], dead[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0, live), 0);
    assert_int_equal(socketpair(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0, dead), 0);
    close(dead[1]);
    memset(&r->s, 0, sizeof r->s);
    r->taker = live[0];
    r->peer = live[1];
    r->refuser = dead[0];
    r->s.fd = r->refuser;
}

static void rig_close(rig *r)
{
    close(r->taker);
    close(r->peer);
    close(r->refuser);
}

static void queue(rig *r, uint32_t id, uint8_t tag)
{
    ks_can_frame f = {id, 1, {tag}};
    assert_int_equal(ks_socketcan_queue(&r->s, &f), 0);
}

/* A period's frames as the app sends them: SYNC, the RPDO1s, its status. */
static void queue_period(rig *r, uint8_t period)
{
    queue(r, SYNC, period);
    for (uint32_t node = 1; node <= 3; node++) queue(r, RPDO(node), period);
    queue(r, FW_STATUS, period);
}

/* the next frame the interface took: id and first data byte */
static void assert_sent(rig *r, uint32_t id, uint8_t tag)
{
    struct can_frame cf;
    assert_int_equal(recv(r->peer, &cf, sizeof cf, MSG_DONTWAIT), (ssize_t)sizeof cf);
    assert_int_equal(cf.can_id, id);
    assert_int_equal(cf.data[0], tag);
}

/* Issue 11: the port re-queued what the interface refused, and after a bus-off (or a full interface
 * queue) the old SYNCs and RPDOs went out in a burst. */
static void test_refused_period_frames_do_not_outlive_their_period(void **state)
{
    (void)state;
    static rig r;
    rig_open(&r);
    queue_period(&r, 1);
    assert_int_equal(ks_socketcan_flush(&r.s), 5); /* refused: all stay queued */
    ks_socketcan_new_period(&r.s);
    assert_int_equal(r.s.tx_stale, 4);
    assert_int_equal(r.s.tx_n, 1);
    queue_period(&r, 2);
    queue(&r, SDO_REQUEST, 2);
    assert_int_equal(ks_socketcan_flush(&r.s), 7);
    ks_socketcan_new_period(&r.s);
    assert_int_equal(r.s.tx_stale, 8);
    /* the interface takes frames again: the statuses and the SDO request, then period 3 */
    r.s.fd = r.taker;
    queue_period(&r, 3);
    assert_int_equal(ks_socketcan_flush(&r.s), 0);
    assert_sent(&r, FW_STATUS, 1);
    assert_sent(&r, FW_STATUS, 2);
    assert_sent(&r, SDO_REQUEST, 2);
    assert_sent(&r, SYNC, 3);
    for (uint32_t node = 1; node <= 3; node++) assert_sent(&r, RPDO(node), 3);
    assert_sent(&r, FW_STATUS, 3);
    struct can_frame cf;
    assert_int_equal(recv(r.peer, &cf, sizeof cf, MSG_DONTWAIT), -1); /* nothing more */
    assert_int_equal(r.s.tx_stale, 8);
    assert_int_equal(r.s.tx_refused, 0);
    rig_close(&r);
}

/* Within a period a refused frame is only late: it stays queued and leaves at the next flush. */
static void test_refused_frames_wait_within_the_period(void **state)
{
    (void)state;
    static rig r;
    rig_open(&r);
    queue_period(&r, 1);
    assert_int_equal(ks_socketcan_flush(&r.s), 5);
    r.s.fd = r.taker;
    assert_int_equal(ks_socketcan_flush(&r.s), 0);
    assert_sent(&r, SYNC, 1);
    for (uint32_t node = 1; node <= 3; node++) assert_sent(&r, RPDO(node), 1);
    assert_sent(&r, FW_STATUS, 1);
    ks_socketcan_new_period(&r.s);
    assert_int_equal(r.s.tx_stale, 0);
    rig_close(&r);
}

/* A plan made in the loop pass that also starts the next period (a late pass under load) queued its
 * RPDOs after the last flush: the new period must give them their try before dropping anything.
 * The rig dropped ~13 RPDOs per late plan when it did not (lcm_carry: 1326 stale frames). */
static void test_last_plan_of_a_period_is_sent(void **state)
{
    (void)state;
    static rig r;
    rig_open(&r);
    r.s.fd = r.taker;
    queue_period(&r, 1);
    ks_socketcan_new_period(&r.s);
    assert_int_equal(r.s.tx_stale, 0);
    assert_int_equal(r.s.tx_n, 0);
    assert_sent(&r, SYNC, 1);
    for (uint32_t node = 1; node <= 3; node++) assert_sent(&r, RPDO(node), 1);
    assert_sent(&r, FW_STATUS, 1);
    rig_close(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refused_period_frames_do_not_outlive_their_period),
        cmocka_unit_test(test_refused_frames_wait_within_the_period),
        cmocka_unit_test(test_last_plan_of_a_period_is_sent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
