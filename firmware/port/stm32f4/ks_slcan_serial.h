/* The CAN bus of the QEMU build: SLCAN lines (firmware/port/slcan) over a serial line, the device
 * side of Linux's slcand. The main loop parses received lines, answers commands and queues whole
 * lines. The channel opens with "O" (slcand -o) or with the first frame the host sends (after a
 * reset of the image slcand does not open it again), and closes with "C": while closed, frames are
 * refused, as a closed adapter's would be, and once the host has closed it, text lines too: nothing
 * may pile up in a line nobody reads (QEMU would stop the CPU on it). */
#ifndef KS_SLCAN_SERIAL_H
#define KS_SLCAN_SERIAL_H

#include <stdbool.h>
#include <stdint.h>

#include "ks_can.h"
#include "ks_serial.h"
#include "ks_slcan.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    ks_serial *line;
    ks_slcan_rx parse;
    bool open;
    bool silent;                     /* closed by the host after being open: not even text */
    uint32_t tx_frames, tx_refused;  /* frames queued; frames refused (channel closed, TX ring full) */
    uint32_t unknown_commands;       /* answered with BEL */
} ks_slcan_serial;

void ks_slcan_serial_init(ks_slcan_serial *s, ks_serial *line);

/* Queues f as one SLCAN line; 0, or -1 (counted) when closed or the TX ring is full. */
int ks_slcan_serial_send(ks_slcan_serial *s, const ks_can_frame *f);

/* Queues a text line and its '\r' (slcan ignores lines that are not frames) whole or not at all, and
 * not after the host closed the channel: 0 or -1. */
int ks_slcan_serial_text(ks_slcan_serial *s, const char *text, unsigned n);

/* Parses received bytes until a frame (1 and *f) or none are left (0); commands are answered on
 * the way ("\r" done, BEL unknown). */
int ks_slcan_serial_recv(ks_slcan_serial *s, ks_can_frame *f);

#ifdef __cplusplus
}
#endif

#endif
