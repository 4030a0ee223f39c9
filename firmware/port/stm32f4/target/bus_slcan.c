/* The QEMU build's bus (QEMU models no bxCAN): CAN frames as SLCAN lines on USART1, which QEMU
 * connects to a socket and the rig's guest turns into slcan0 with slcand. Console lines share it. */
#include <stdio.h>

#include "board.h"
#include "ks_serial.h"
#include "ks_slcan_serial.h"

#define LINE_BAUD 3000000u /* QEMU does not pace the line; on a board this would carry the traffic */

static ks_serial *line;
static ks_slcan_serial slcan;

const char ks_board_bus_name[] = "SLCAN on USART1";

void ks_board_console_start(const ks_clocks *clk)
{
    line = ks_board_usart1_start(clk, LINE_BAUD);
    ks_slcan_serial_init(&slcan, line);
}

void ks_board_console(const char *text, unsigned n) { ks_slcan_serial_text(&slcan, text, n); }

int ks_board_bus_start(const ks_clocks *clk, const char **why)
{
    (void)clk;
    (void)why;
    return 0;
}

int ks_board_bus_open(void)
{
    ks_can_frame f;
    while (!slcan.open && ks_slcan_serial_recv(&slcan, &f)) {
    }
    return slcan.open;
}

int ks_board_bus_send(void *ctx, const ks_can_frame *f)
{
    (void)ctx;
    return ks_slcan_serial_send(&slcan, f);
}

/* Nothing to drop: a serial line has no bus-off, and a frame it cannot take now is refused, never
 * sent later. */
void ks_board_bus_new_period(void) {}

int ks_board_bus_recv(ks_can_frame *f) { return ks_slcan_serial_recv(&slcan, f); }

int ks_board_bus_idle(void) { return ks_ring_count(&line->rx) == 0; }

void ks_board_bus_poll(uint32_t now_us) { (void)now_us; }

void ks_board_bus_status(char *buf, unsigned n)
{
    snprintf(buf, n, "slcan tx %lu refused %lu rx %lu malformed %lu | line overruns %lu dropped %lu",
             (unsigned long)slcan.tx_frames, (unsigned long)slcan.tx_refused, (unsigned long)slcan.parse.frames,
             (unsigned long)slcan.parse.malformed, (unsigned long)ks_shared_count_get(&line->rx_overruns),
             (unsigned long)ks_shared_count_get(&line->rx_dropped));
}
