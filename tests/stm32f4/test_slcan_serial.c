/* The interrupt-driven serial line (firmware/port/stm32f4/ks_serial.c) and the QEMU build's SLCAN
 * channel on it (ks_slcan_serial.c), on a USART model in RAM: the host's bytes enter through the
 * interrupt, the interrupt sends what the main loop queued while TXEIE is on. Lines are compared
 * with hand-written SLCAN; the channel's open/close, command answers, malformed lines, overruns and
 * full rings are counted. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_slcan_serial.h"

#define SR_ORE (1u << 3)
#define SR_RXNE (1u << 5)
#define SR_TXE (1u << 7)
#define CR1_RXNEIE (1u << 5)
#define CR1_TXEIE (1u << 7)
#define NOTHING 0xFFFFu /* DR before an interrupt: still there afterwards = nothing written */

static ks_usart_regs u;
static ks_serial line;
static ks_slcan_serial s;
static char out[8192]; /* what the USART sent */
static unsigned out_n;
static unsigned pends; /* the interrupt pended by a write */

static void count_pend(void *ctx)
{
    (void)ctx;
    pends++;
}

static int setup(void **state)
{
    (void)state;
    memset(&u, 0, sizeof u);
    out_n = 0;
    pends = 0;
    ks_serial_init(&line, &u, 84000000u, 3000000u, count_pend, 0);
    ks_slcan_serial_init(&s, &line);
    return 0;
}

static void host_sends(const char *text)
{
    for (const char *p = text; *p; p++) {
        u.DR = (uint8_t)*p;
        u.SR = SR_RXNE | SR_TXE;
        assert_int_equal(ks_serial_isr(&line), 1);
        u.SR = SR_TXE;
    }
}

/* runs the interrupt while it wants to send (at most max bytes); returns the bytes sent */
static unsigned drain(unsigned max)
{
    unsigned n = 0;
    while ((u.CR1 & CR1_TXEIE) && n < max) {
        u.SR = SR_TXE;
        u.DR = NOTHING;
        int moved = ks_serial_isr(&line);
        assert_int_equal(moved, u.DR != NOTHING); /* 1 exactly when it wrote a byte */
        if (u.DR != NOTHING) {
            assert_true(out_n < sizeof out);
            out[out_n++] = (char)u.DR;
            n++;
        }
    }
    out[out_n] = '\0';
    return n;
}

static const ks_can_frame rpdo = {.id = 0x201, .dlc = 6, .data = {0x01, 0x02, 0x03, 0x04, 0x05, 0xA6}};

static void test_init(void **state)
{
    (void)state;
    assert_int_equal(u.CR1, (1u << 13) | (1u << 3) | (1u << 2) | CR1_RXNEIE); /* UE TE RE RXNEIE */
    assert_int_equal(u.BRR, 28u); /* 84 MHz / 3 Mbaud = 28.0 */
    assert_false(s.open);
}

static void test_closed_refuses_frames(void **state)
{
    (void)state;
    assert_int_equal(ks_slcan_serial_send(&s, &rpdo), -1);
    assert_int_equal(s.tx_refused, 1u);
    assert_int_equal(drain(100), 0u);
}

static void test_slcand_opens_then_frames_go_out(void **state)
{
    (void)state;
    ks_can_frame f;
    host_sends("C\rS8\rO\r");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 0);
    assert_true(s.open);
    assert_int_equal(ks_slcan_serial_send(&s, &rpdo), 0);
    const ks_can_frame sync = {.id = 0x080, .dlc = 0, .data = {0}};
    assert_int_equal(ks_slcan_serial_send(&s, &sync), 0);
    drain(1000);
    assert_string_equal(out, "\r\r\rt20160102030405A6\rt0800\r");
    assert_int_equal(pends, 5u); /* each answer and each frame */
    u.SR = SR_TXE;
    assert_int_equal(ks_serial_isr(&line), 0); /* nothing left to move */
    assert_false(u.CR1 & CR1_TXEIE); /* the ring ran empty: no more TXE interrupts */
    assert_int_equal(s.tx_frames, 2u);
    assert_int_equal(ks_slcan_serial_text(&s, "open", 4), 0);
    host_sends("C\r");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 0);
    assert_false(s.open);
    assert_int_equal(ks_slcan_serial_send(&s, &rpdo), -1);
    assert_int_equal(ks_slcan_serial_text(&s, "closed", 6), -1); /* closed by the host: silent */
    host_sends("O\r");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 0);
    assert_int_equal(ks_slcan_serial_text(&s, "again", 5), 0);
}

static void test_host_frame_opens_and_arrives(void **state)
{
    (void)state;
    ks_can_frame f;
    host_sends("t18160102030405F6\rt7011");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 1);
    assert_true(s.open);
    assert_int_equal(f.id, 0x181u);
    assert_int_equal(f.dlc, 6);
    const uint8_t want[6] = {0x01, 0x02, 0x03, 0x04, 0x05, 0xF6};
    assert_memory_equal(f.data, want, 6);
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 0); /* "t7011" is not complete yet */
    host_sends("05\r");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 1);
    assert_int_equal(f.id, 0x701u);
    assert_int_equal(f.dlc, 1);
    assert_int_equal(f.data[0], 0x05);
}

static void test_commands_answered(void **state)
{
    (void)state;
    ks_can_frame f;
    host_sends("V\rZ\rF\r");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 0);
    drain(100);
    assert_string_equal(out, "V0101\r\aF00\r");
    assert_int_equal(s.unknown_commands, 1u);
    assert_false(s.open);
}

static void test_malformed_lines_dropped(void **state)
{
    (void)state;
    ks_can_frame f;
    host_sends("t18G6010203040506\rt1816\rT0000018110\rt181601020304050607080910111213\rt0801AB\r");
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 1); /* only the last */
    assert_int_equal(f.id, 0x080u);
    assert_int_equal(f.data[0], 0xAB);
    assert_int_equal(s.parse.malformed, 4u);
    assert_int_equal(ks_slcan_serial_recv(&s, &f), 0);
}

static void test_overrun_and_full_rx_ring_counted(void **state)
{
    (void)state;
    u.DR = 'x';
    u.SR = SR_ORE | SR_RXNE | SR_TXE;
    ks_serial_isr(&line);
    assert_int_equal(line.rx_overruns, 1u);
    for (unsigned i = 0; i < KS_SERIAL_RING + 9u; i++) host_sends("y");
    assert_int_equal(line.rx_dropped, 10u); /* the ring holds KS_SERIAL_RING: 'x' and the first y's */
}

static void test_full_tx_ring_keeps_whole_lines(void **state)
{
    (void)state;
    host_sends("O\r");
    ks_can_frame f;
    ks_slcan_serial_recv(&s, &f);
    drain(10);
    out_n = 0;
    unsigned sent = 0;
    while (ks_slcan_serial_send(&s, &rpdo) == 0) sent++;
    assert_int_equal(sent, KS_SERIAL_RING / 18u); /* 18 bytes a line */
    assert_int_equal(s.tx_refused, 1u);
    assert_int_equal(ks_slcan_serial_text(&s, "kinsync-stm32f405: status", 25), -1); /* 14 bytes left: not a part of it */
    drain(100000);
    assert_int_equal(out_n, sent * 18u);
    for (unsigned i = 0; i < sent; i++) assert_memory_equal(out + 18u * i, "t20160102030405A6\r", 18);
    assert_int_equal(ks_slcan_serial_text(&s, "kinsync-stm32f405: status", 25), 0);
    out_n = 0;
    drain(100);
    assert_string_equal(out, "kinsync-stm32f405: status\r");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_init, setup),
        cmocka_unit_test_setup(test_closed_refuses_frames, setup),
        cmocka_unit_test_setup(test_slcand_opens_then_frames_go_out, setup),
        cmocka_unit_test_setup(test_host_frame_opens_and_arrives, setup),
        cmocka_unit_test_setup(test_commands_answered, setup),
        cmocka_unit_test_setup(test_malformed_lines_dropped, setup),
        cmocka_unit_test_setup(test_overrun_and_full_rx_ring_counted, setup),
        cmocka_unit_test_setup(test_full_tx_ring_keeps_whole_lines, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
