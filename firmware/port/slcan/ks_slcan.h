/* SLCAN (Lawicel ASCII) framing of CAN frames over a serial line, the device side: the QEMU build
 * of the firmware carries its CAN frames this way over USART1 (QEMU models no bxCAN), and Linux's
 * slcand turns the line into slcan0. Lines end in '\r': "tIIILDD..." is a standard data frame (3
 * hex id digits, 1 dlc digit, 2 hex digits per byte); other lines are commands ("O", "C", "S8",
 * "V", ...). Pure C, no OS, no allocation. */
#ifndef KS_SLCAN_H
#define KS_SLCAN_H

#include <stdint.h>

#include "ks_can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KS_SLCAN_MAX_LINE 32 /* "t" + 3 + 1 + 16 + '\r' = 22; longer lines are malformed */

/* Encodes f ("tIIILDD..\r") into buf; returns the length, or -1 for an id over 0x7FF, dlc over 8
 * or a buffer under KS_SLCAN_MAX_LINE bytes. */
int ks_slcan_encode(const ks_can_frame *f, char *buf, unsigned n);

typedef enum {
    KS_SLCAN_NONE = 0,    /* no complete line yet */
    KS_SLCAN_FRAME,       /* a standard data frame: *f */
    KS_SLCAN_COMMAND,     /* any other line that is well formed: cmd holds it, NUL-terminated */
    KS_SLCAN_MALFORMED,   /* a bad frame line, an unsupported frame (extended, remote) or too long */
} ks_slcan_event;

typedef struct {
    char line[KS_SLCAN_MAX_LINE];
    uint8_t len;
    uint8_t overflow;     /* the current line is too long: dropped at its '\r' */
    uint32_t frames, commands, malformed;
} ks_slcan_rx;

void ks_slcan_rx_init(ks_slcan_rx *rx);

/* Feeds one received byte; at a line's end returns what the line was ('\n' is ignored, so "\r\n"
 * works). cmd (KS_SLCAN_MAX_LINE bytes) receives a command line. */
ks_slcan_event ks_slcan_feed(ks_slcan_rx *rx, char c, ks_can_frame *f, char *cmd);

#ifdef __cplusplus
}
#endif

#endif
