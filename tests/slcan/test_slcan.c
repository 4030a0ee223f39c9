/* The SLCAN codec (firmware/port/slcan) against lines written by hand from the Lawicel format,
 * round trips of random frames, malformed lines, and 10^5 random bytes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_slcan.h"

/* Feeds a whole string; returns the last event and how many of each came. */
static ks_slcan_event feed_all(ks_slcan_rx *rx, const char *s, ks_can_frame *f, char *cmd)
{
    ks_slcan_event last = KS_SLCAN_NONE;
    for (; *s; s++) {
        ks_slcan_event e = ks_slcan_feed(rx, *s, f, cmd);
        if (e != KS_SLCAN_NONE) last = e;
    }
    return last;
}

static void test_known_lines(void **state)
{
    (void)state;
    char buf[KS_SLCAN_MAX_LINE];
    ks_can_frame f = {0x123, 8, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77}};
    assert_int_equal(ks_slcan_encode(&f, buf, sizeof buf), 22);
    assert_memory_equal(buf, "t12380011223344556677\r", 22);
    ks_can_frame sync = {0x080, 0, {0}};
    assert_int_equal(ks_slcan_encode(&sync, buf, sizeof buf), 6);
    assert_memory_equal(buf, "t0800\r", 6);
    ks_can_frame hb = {0x7FF, 1, {0xAB}};
    assert_int_equal(ks_slcan_encode(&hb, buf, sizeof buf), 8);
    assert_memory_equal(buf, "t7FF1AB\r", 8);

    ks_slcan_rx rx;
    ks_slcan_rx_init(&rx);
    ks_can_frame g;
    char cmd[KS_SLCAN_MAX_LINE];
    assert_int_equal(feed_all(&rx, "t6A28deadBEEF01020304\r", &g, cmd), KS_SLCAN_FRAME); /* either case */
    assert_int_equal(g.id, 0x6A2);
    assert_int_equal(g.dlc, 8);
    const uint8_t want[8] = {0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x02, 0x03, 0x04};
    assert_memory_equal(g.data, want, 8);
    assert_int_equal(feed_all(&rx, "t0800\r\n", &g, cmd), KS_SLCAN_FRAME);
    assert_int_equal(g.id, 0x080);
    assert_int_equal(g.dlc, 0);
}

static void test_round_trip(void **state)
{
    (void)state;
    srand(3);
    ks_slcan_rx rx;
    ks_slcan_rx_init(&rx);
    for (int k = 0; k < 10000; k++) {
        ks_can_frame f = {(uint32_t)(rand() & 0x7FF), (uint8_t)(rand() % 9), {0}};
        for (int i = 0; i < f.dlc; i++) f.data[i] = (uint8_t)rand();
        char buf[KS_SLCAN_MAX_LINE + 1];
        int n = ks_slcan_encode(&f, buf, KS_SLCAN_MAX_LINE);
        assert_int_equal(n, 6 + 2 * f.dlc);
        buf[n] = '\0';
        ks_can_frame g;
        char cmd[KS_SLCAN_MAX_LINE];
        assert_int_equal(feed_all(&rx, buf, &g, cmd), KS_SLCAN_FRAME);
        assert_int_equal(g.id, f.id);
        assert_int_equal(g.dlc, f.dlc);
        assert_memory_equal(g.data, f.data, f.dlc);
    }
    assert_int_equal(rx.frames, 10000);
    assert_int_equal(rx.malformed, 0);
}

static void test_encode_refuses(void **state)
{
    (void)state;
    char buf[KS_SLCAN_MAX_LINE];
    ks_can_frame big_id = {0x800, 0, {0}}, big_dlc = {0x100, 9, {0}};
    assert_int_equal(ks_slcan_encode(&big_id, buf, sizeof buf), -1);
    assert_int_equal(ks_slcan_encode(&big_dlc, buf, sizeof buf), -1);
    ks_can_frame ok = {0x100, 8, {0}};
    assert_int_equal(ks_slcan_encode(&ok, buf, KS_SLCAN_MAX_LINE - 1), -1);
}

static void test_malformed_and_commands(void **state)
{
    (void)state;
    static const char *bad[] = {
        "t12\r",                       /* too short */
        "t1238001122334455667\r",      /* one data digit missing */
        "t123800112233445566778\r",    /* one too many */
        "t12390011223344556677\r",     /* dlc 9 */
        "t12G0\r",                     /* not hex */
        "t8000\r",                     /* id over 0x7FF */
        "T123456780\r",                /* extended: not on this bus */
        "r1230\r",                     /* remote */
        "t1231zz\r",                   /* data not hex */
        "1234\r",                      /* no letter */
        "t1238001122334455667788990011\r", /* too long for a line */
    };
    ks_slcan_rx rx;
    ks_slcan_rx_init(&rx);
    ks_can_frame g;
    char cmd[KS_SLCAN_MAX_LINE];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        print_message("%s\n", bad[i]);
        assert_int_equal(feed_all(&rx, bad[i], &g, cmd), KS_SLCAN_MALFORMED);
    }
    assert_int_equal(rx.malformed, sizeof bad / sizeof bad[0]);
    /* what slcand -o -c -s8 sends, then a frame still decodes: nothing lost after the bad lines */
    assert_int_equal(feed_all(&rx, "C\r", &g, cmd), KS_SLCAN_COMMAND);
    assert_string_equal(cmd, "C");
    assert_int_equal(feed_all(&rx, "S8\r", &g, cmd), KS_SLCAN_COMMAND);
    assert_string_equal(cmd, "S8");
    assert_int_equal(feed_all(&rx, "O\r", &g, cmd), KS_SLCAN_COMMAND);
    assert_int_equal(feed_all(&rx, "\r", &g, cmd), KS_SLCAN_NONE); /* empty line */
    assert_int_equal(feed_all(&rx, "t1001AA\r", &g, cmd), KS_SLCAN_FRAME);
    assert_int_equal(g.data[0], 0xAA);
    assert_int_equal(rx.commands, 3);
    assert_int_equal(rx.frames, 1);
}

static void test_random_bytes(void **state)
{
    (void)state;
    srand(11);
    ks_slcan_rx rx;
    ks_slcan_rx_init(&rx);
    unsigned lines = 0, len = 0, events = 0;
    for (int k = 0; k < 100000; k++) {
        /* mostly frame-like characters, some line ends */
        static const char pool[] = "t0123456789ABCDEFabcdefTrRSOC \x01\xff\r\r\n";
        char c = pool[rand() % (int)(sizeof pool - 1)];
        ks_can_frame g;
        char cmd[KS_SLCAN_MAX_LINE];
        ks_slcan_event e = ks_slcan_feed(&rx, c, &g, cmd);
        if (c == '\r') {
            if (len > 0) lines++;
            len = 0;
        } else if (c != '\n') {
            len++;
        }
        if (e != KS_SLCAN_NONE) events++;
        if (e == KS_SLCAN_FRAME) assert_true(g.id <= 0x7FF && g.dlc <= 8);
    }
    assert_int_equal(events, lines);
    assert_int_equal(rx.frames + rx.commands + rx.malformed, lines);
    print_message("%u lines: %u frames, %u commands, %u malformed\n", lines, rx.frames, rx.commands, rx.malformed);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_lines), cmocka_unit_test(test_round_trip), cmocka_unit_test(test_encode_refuses),
        cmocka_unit_test(test_malformed_and_commands), cmocka_unit_test(test_random_bytes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
