#include "ks_slcan.h"

static const char HEX[] = "0123456789ABCDEF";

int ks_slcan_encode(const ks_can_frame *f, char *buf, unsigned n)
{
    if (f->id > 0x7FFu || f->dlc > 8u || n < KS_SLCAN_MAX_LINE) return -1;
    int k = 0;
    buf[k++] = 't';
    for (int shift = 8; shift >= 0; shift -= 4) buf[k++] = HEX[(f->id >> shift) & 0xFu];
    buf[k++] = HEX[f->dlc];
    for (unsigned i = 0; i < f->dlc; i++) {
        buf[k++] = HEX[f->data[i] >> 4];
        buf[k++] = HEX[f->data[i] & 0xFu];
    }
    buf[k++] = '\r';
    return k;
}

void ks_slcan_rx_init(ks_slcan_rx *rx)
{
    rx->len = 0;
    rx->overflow = 0;
    rx->frames = rx->commands = rx->malformed = 0;
}

/* 0..15 of a hex digit (either case), -1 otherwise */
static int hex(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

/* "tIIILDD..": 0 and *f when well formed */
static int parse_frame(const char *s, unsigned len, ks_can_frame *f)
{
    if (len < 5) return -1;
    uint32_t id = 0;
    for (unsigned i = 1; i <= 3; i++) {
        int d = hex(s[i]);
        if (d < 0) return -1;
        id = (id << 4) | (uint32_t)d;
    }
    int dlc = hex(s[4]);
    if (id > 0x7FFu || dlc < 0 || dlc > 8 || len != 5u + 2u * (unsigned)dlc) return -1;
    f->id = id;
    f->dlc = (uint8_t)dlc;
    for (int i = 0; i < 8; i++) f->data[i] = 0;
    for (int i = 0; i < dlc; i++) {
        int hi = hex(s[5 + 2 * i]), lo = hex(s[6 + 2 * i]);
        if (hi < 0 || lo < 0) return -1;
        f->data[i] = (uint8_t)(hi << 4 | lo);
    }
    return 0;
}

/* A command is printable ASCII starting with a letter that is not a frame type. */
static int is_command(const char *s, unsigned len)
{
    if (len == 0 || !((s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z'))) return 0;
    for (unsigned i = 0; i < len; i++)
        if (s[i] < 0x20 || s[i] > 0x7E) return 0;
    return 1;
}

ks_slcan_event ks_slcan_feed(ks_slcan_rx *rx, char c, ks_can_frame *f, char *cmd)
{
    if (c == '\n') return KS_SLCAN_NONE;
    if (c != '\r') {
        if (rx->len + 1u >= KS_SLCAN_MAX_LINE) rx->overflow = 1;
        else rx->line[rx->len++] = c;
        return KS_SLCAN_NONE;
    }
    unsigned len = rx->len;
    uint8_t overflow = rx->overflow;
    rx->len = 0;
    rx->overflow = 0;
    if (len == 0 && !overflow) return KS_SLCAN_NONE; /* an empty line: nothing */
    const char *s = rx->line;
    if (!overflow && s[0] == 't' && parse_frame(s, len, f) == 0) {
        rx->frames++;
        return KS_SLCAN_FRAME;
    }
    if (!overflow && s[0] != 't' && s[0] != 'T' && s[0] != 'r' && s[0] != 'R' && is_command(s, len)) {
        for (unsigned i = 0; i < len; i++) cmd[i] = s[i];
        cmd[len] = '\0';
        rx->commands++;
        return KS_SLCAN_COMMAND;
    }
    rx->malformed++;
    return KS_SLCAN_MALFORMED;
}
