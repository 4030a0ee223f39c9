#include "ks_slcan_serial.h"

void ks_slcan_serial_init(ks_slcan_serial *s, ks_serial *line)
{
    *s = (ks_slcan_serial){.line = line, .open = false};
    ks_slcan_rx_init(&s->parse);
}

int ks_slcan_serial_send(ks_slcan_serial *s, const ks_can_frame *f)
{
    char line[KS_SLCAN_MAX_LINE];
    int n = ks_slcan_encode(f, line, sizeof line);
    if (!s->open || n < 0 || ks_serial_write(s->line, line, (unsigned)n) != 0) {
        s->tx_refused++;
        return -1;
    }
    s->tx_frames++;
    return 0;
}

int ks_slcan_serial_text(ks_slcan_serial *s, const char *text, unsigned n)
{
    if (s->silent || !ks_serial_room(s->line, n + 1u)) return -1;
    ks_serial_write(s->line, text, n);
    return ks_serial_write(s->line, "\r", 1u); /* not "\r\n": slcan would take "\nt..." for a bad frame */
}

static void answer(ks_slcan_serial *s, const char *text, unsigned n) { ks_serial_write(s->line, text, n); }

/* Lawicel commands slcand sends: O open, C close, S0..S8 bit rate (the emulated line has none),
 * V/v versions, F status flags. */
static void command(ks_slcan_serial *s, const char *cmd)
{
    switch (cmd[0]) {
    case 'O':
        s->open = true;
        s->silent = false;
        break;
    case 'C':
        s->silent = s->open;
        s->open = false;
        break;
    case 'S': break;
    case 'V': answer(s, "V0101", 5u); break;
    case 'v': answer(s, "v0101", 5u); break;
    case 'F': answer(s, "F00", 3u); break;
    default:
        s->unknown_commands++;
        answer(s, "\a", 1u);
        return;
    }
    answer(s, "\r", 1u);
}

int ks_slcan_serial_recv(ks_slcan_serial *s, ks_can_frame *f)
{
    uint8_t c;
    char cmd[KS_SLCAN_MAX_LINE];
    while (ks_serial_getc(s->line, &c)) {
        ks_slcan_event e = ks_slcan_feed(&s->parse, (char)c, f, cmd);
        if (e == KS_SLCAN_COMMAND) command(s, cmd);
        if (e == KS_SLCAN_FRAME) {
            s->open = true; /* the host sends frames: its side is up */
            s->silent = false;
            return 1;
        }
    }
    return 0;
}
