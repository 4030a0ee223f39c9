/* libFuzzer harness: the input is the byte stream of a serial line into the SLCAN receiver
 * (firmware/port/slcan). Every line ending in '\r' gives exactly one event, or none for an empty line;
 * a frame re-encodes to its line (hex digits in upper case); a command is the line itself; the counters
 * add up to the lines. */
#include <ctype.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fz_check.h"
#include "ks_slcan.h"

#define MAX_MODEL_LINE 4096 /* the harness's own copy of the line (the input may hold longer ones) */

static void check_line(const char *line, size_t len, ks_slcan_event e, const ks_can_frame *f, const char *cmd)
{
    if (len == 0) {
        FZ_CHECK(e == KS_SLCAN_NONE);
        return;
    }
    FZ_CHECK(e != KS_SLCAN_NONE);
    if (e == KS_SLCAN_FRAME) {
        char buf[KS_SLCAN_MAX_LINE];
        int n = ks_slcan_encode(f, buf, sizeof buf);
        FZ_CHECK(n == (int)len + 1 && buf[len] == '\r');
        FZ_CHECK(buf[0] == 't' && line[0] == 't');
        for (size_t i = 1; i < len; i++) FZ_CHECK(buf[i] == (char)toupper((unsigned char)line[i]));
    } else if (e == KS_SLCAN_COMMAND) {
        FZ_CHECK(len < KS_SLCAN_MAX_LINE && strlen(cmd) == len && memcmp(cmd, line, len) == 0);
        FZ_CHECK(isalpha((unsigned char)line[0]) && strchr("tTrR", line[0]) == NULL);
    } else {
        FZ_CHECK(e == KS_SLCAN_MALFORMED);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ks_slcan_rx rx;
    static char line[MAX_MODEL_LINE];
    ks_slcan_rx_init(&rx);
    size_t len = 0, full = 0; /* the line so far: kept (up to MAX_MODEL_LINE) and whole length */
    uint32_t lines = 0;
    for (size_t i = 0; i < size; i++) {
        char c = (char)data[i];
        ks_can_frame f;
        char cmd[KS_SLCAN_MAX_LINE];
        ks_slcan_event e = ks_slcan_feed(&rx, c, &f, cmd);
        if (c == '\n') {
            FZ_CHECK(e == KS_SLCAN_NONE);
        } else if (c != '\r') {
            FZ_CHECK(e == KS_SLCAN_NONE);
            if (len < MAX_MODEL_LINE) line[len++] = c;
            full++;
        } else {
            if (full > len) FZ_CHECK(e == KS_SLCAN_MALFORMED); /* far too long: surely refused */
            else check_line(line, len, e, &f, cmd);
            lines += full > 0;
            len = full = 0;
        }
    }
    FZ_CHECK(rx.frames + rx.commands + rx.malformed == lines);
    return 0;
}
