/* Run-time actions and the status line: see control.h. */
#include "control.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ks_cia.h"

#define MAX_TOKENS 4
#define MAX_LINE 256

static void fail(char *err, size_t len, const char *fmt, ...)
{
    if (err == NULL || len == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
}

/* splits a copy of line (comment cut at '#') into at most MAX_TOKENS words; -1 when there are more */
static int tokenize(const char *line, char *copy, size_t copy_len, char **tok)
{
    size_t n = strlen(line);
    if (n >= copy_len) return -2;
    memcpy(copy, line, n + 1);
    char *hash = strchr(copy, '#');
    if (hash != NULL) *hash = '\0';
    int count = 0;
    char *p = copy;
    for (;;) {
        while (*p != '\0' && isspace((unsigned char)*p)) p++;
        if (*p == '\0') break;
        if (count == MAX_TOKENS) return -1;
        tok[count++] = p;
        while (*p != '\0' && !isspace((unsigned char)*p)) p++;
        if (*p != '\0') *p++ = '\0';
    }
    return count;
}

static int parse_node(const char *s, uint8_t *node, char *err, size_t len)
{
    if (strcmp(s, "all") == 0) {
        *node = 0;
        return 0;
    }
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < 1 || v > KS_BUS_MAX_NODE) { /* 0 is not "all" */
        fail(err, len, "node '%s' is not 1..%d or all", s, KS_BUS_MAX_NODE);
        return -1;
    }
    *node = (uint8_t)v;
    return 0;
}

static int parse_fraction(const char *s, double *f, char *err, size_t len)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= 0.0 && v <= 1.0)) {
        fail(err, len, "drop fraction '%s' is not a number in 0..1", s);
        return -1;
    }
    *f = v;
    return 0;
}

static int parse_code(const char *s, uint16_t *code, char *err, size_t len)
{
    char *end;
    errno = 0;
    unsigned long v = strtoul(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || s[0] == '-' || v > 0xFFFFul) {
        fail(err, len, "EMCY code '%s' is not 0..0xFFFF", s);
        return -1;
    }
    *code = (uint16_t)v;
    return 0;
}

int ks_action_parse(const char *line, ks_action *a, char *err, size_t err_len)
{
    char copy[MAX_LINE];
    char *tok[MAX_TOKENS];
    memset(a, 0, sizeof *a);
    int n = tokenize(line, copy, sizeof copy, tok);
    if (n == -2) {
        fail(err, err_len, "line longer than %d characters", MAX_LINE - 1);
        return -1;
    }
    if (n == -1) {
        fail(err, err_len, "too many words in '%s'", line);
        return -1;
    }
    if (n == 0) return 0;
    const char *cmd = tok[0];
    int nargs = n - 1;
    struct {
        const char *name;
        ks_action_kind kind;
    } const node_cmds[] = {
        {"silence", KS_ACT_SILENCE}, {"restore", KS_ACT_RESTORE}, {"noheartbeat", KS_ACT_NOHEARTBEAT},
        {"stick", KS_ACT_STICK},     {"fault", KS_ACT_FAULT}};
    for (size_t i = 0; i < sizeof node_cmds / sizeof node_cmds[0]; i++) {
        if (strcmp(cmd, node_cmds[i].name) != 0) continue;
        if (nargs != 1) {
            fail(err, err_len, "usage: %s NODE", cmd);
            return -1;
        }
        a->kind = node_cmds[i].kind;
        return parse_node(tok[1], &a->node, err, err_len) == 0 ? 1 : -1;
    }
    if (strcmp(cmd, "emcy") == 0) {
        if (nargs < 2 || nargs > 3 || (nargs == 3 && strcmp(tok[3], "fault") != 0)) {
            fail(err, err_len, "usage: emcy NODE CODE [fault]");
            return -1;
        }
        a->kind = KS_ACT_EMCY;
        a->fault = nargs == 3;
        if (parse_node(tok[1], &a->node, err, err_len) != 0) return -1;
        return parse_code(tok[2], &a->code, err, err_len) == 0 ? 1 : -1;
    }
    if (strcmp(cmd, "drop") == 0) {
        a->kind = KS_ACT_DROP;
        if (nargs == 1) return parse_fraction(tok[1], &a->fraction, err, err_len) == 0 ? 1 : -1;
        if (nargs == 2) {
            if (parse_node(tok[1], &a->node, err, err_len) != 0) return -1;
            return parse_fraction(tok[2], &a->fraction, err, err_len) == 0 ? 1 : -1;
        }
        fail(err, err_len, "usage: drop FRACTION | drop NODE FRACTION");
        return -1;
    }
    if (strcmp(cmd, "status") == 0 || strcmp(cmd, "quit") == 0) {
        if (nargs != 0) {
            fail(err, err_len, "usage: %s", cmd);
            return -1;
        }
        a->kind = strcmp(cmd, "status") == 0 ? KS_ACT_STATUS : KS_ACT_QUIT;
        return 1;
    }
    fail(err, err_len, "unknown command '%s' (silence, restore, noheartbeat, stick, emcy, fault, drop, status, quit)",
         cmd);
    return -1;
}

int ks_inject_parse(const char *spec, double *t, ks_action *a, char *err, size_t err_len)
{
    const char *colon = strchr(spec, ':');
    if (colon == NULL) {
        fail(err, err_len, "inject '%s' is not T:ACTION (e.g. '2.5:silence 3')", spec);
        return -1;
    }
    char num[64];
    size_t n = (size_t)(colon - spec);
    if (n == 0 || n >= sizeof num) {
        fail(err, err_len, "inject '%s': no time before ':'", spec);
        return -1;
    }
    memcpy(num, spec, n);
    num[n] = '\0';
    char *end;
    errno = 0;
    double v = strtod(num, &end);
    while (*end != '\0' && isspace((unsigned char)*end)) end++;
    if (errno != 0 || end == num || *end != '\0' || !(v >= 0.0) || !isfinite(v) || v > 4000.0) {
        fail(err, err_len, "inject '%s': time '%s' is not 0..4000 s", spec, num);
        return -1;
    }
    char why[160];
    int r = ks_action_parse(colon + 1, a, why, sizeof why);
    if (r == 0) {
        fail(err, err_len, "inject '%s': no action after ':'", spec);
        return -1;
    }
    if (r < 0) {
        fail(err, err_len, "inject '%s': %s", spec, why);
        return -1;
    }
    *t = v;
    return 0;
}

static void apply_one(const ks_action *a, ks_drive *d, uint32_t now_us)
{
    switch (a->kind) {
    case KS_ACT_SILENCE: ks_drive_set_silence(d, 1); break;
    case KS_ACT_RESTORE: ks_drive_restore(d, now_us); break;
    case KS_ACT_NOHEARTBEAT: ks_drive_set_beat_muted(d, 1); break;
    case KS_ACT_STICK: ks_drive_set_stick(d, 1); break;
    case KS_ACT_EMCY: ks_drive_inject_emcy(d, a->code, a->fault, now_us); break;
    case KS_ACT_FAULT: ks_drive_inject_fault(d, now_us); break;
    case KS_ACT_DROP: ks_drive_set_drop(d, a->fraction); break;
    case KS_ACT_STATUS:
    case KS_ACT_QUIT: break;
    }
}

int ks_action_apply(const ks_action *a, ks_drive *drives, int n, uint32_t now_us)
{
    if (a->node > n) return -1;
    if (a->node != 0) {
        apply_one(a, &drives[a->node - 1], now_us);
        return 0;
    }
    for (int i = 0; i < n; i++) apply_one(a, &drives[i], now_us);
    return 0;
}

void ks_action_format(const ks_action *a, char *buf, size_t len)
{
    char node[8];
    if (a->node == 0)
        snprintf(node, sizeof node, "all");
    else
        snprintf(node, sizeof node, "%u", (unsigned)a->node);
    switch (a->kind) {
    case KS_ACT_SILENCE: snprintf(buf, len, "silence %s", node); break;
    case KS_ACT_RESTORE: snprintf(buf, len, "restore %s", node); break;
    case KS_ACT_NOHEARTBEAT: snprintf(buf, len, "noheartbeat %s", node); break;
    case KS_ACT_STICK: snprintf(buf, len, "stick %s", node); break;
    case KS_ACT_EMCY: snprintf(buf, len, "emcy %s 0x%04X%s", node, (unsigned)a->code, a->fault ? " fault" : ""); break;
    case KS_ACT_FAULT: snprintf(buf, len, "fault %s", node); break;
    case KS_ACT_DROP: snprintf(buf, len, "drop %s %.3f", node, a->fraction); break;
    case KS_ACT_STATUS: snprintf(buf, len, "status"); break;
    case KS_ACT_QUIT: snprintf(buf, len, "quit"); break;
    }
}

static char nmt_letter(uint8_t nmt)
{
    switch (nmt) {
    case KS_NMT_STATE_BOOTUP: return 'B';
    case KS_NMT_STATE_PREOP: return 'P';
    case KS_NMT_STATE_OPERATIONAL: return 'O';
    case KS_NMT_STATE_STOPPED: return 'S';
    default: return '?';
    }
}

/* appends to buf at *used, never past len */
static void append(char *buf, size_t len, size_t *used, const char *fmt, ...)
{
    if (*used >= len) return;
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(buf + *used, len - *used, fmt, ap);
    va_end(ap);
    if (w < 0) return;
    *used += (size_t)w;
    if (*used >= len) *used = len - 1;
}

void ks_status_format(char *buf, size_t len, uint32_t frames_in, const ks_drive *drives, int n)
{
    if (buf == NULL || len == 0) return;
    buf[0] = '\0';
    unsigned long tx = 0, dropped = 0, silenced = 0, failed = 0, aborts = 0, jumps = 0;
    for (int i = 0; i < n; i++) {
        tx += drives[i].stats.tx;
        dropped += drives[i].stats.tx_dropped;
        silenced += drives[i].stats.tx_silenced;
        failed += drives[i].stats.tx_failed;
        aborts += drives[i].stats.sdo_aborts;
        jumps += drives[i].stats.target_jumps;
    }
    size_t used = 0;
    append(buf, len, &used, "frames in %lu out %lu (dropped %lu, silenced %lu, refused %lu) sdo aborts %lu jumps %lu |",
           (unsigned long)frames_in, tx, dropped, silenced, failed, aborts, jumps);
    for (int i = 0; i < n; i++) {
        const ks_drive *d = &drives[i];
        append(buf, len, &used, " %u:%c/%s", (unsigned)d->cfg.node, nmt_letter(d->nmt), ks_drive_state_name(d->state));
        if (d->silenced) append(buf, len, &used, "+silent");
        if (d->beat_muted) append(buf, len, &used, "+noheartbeat");
        if (d->stuck) append(buf, len, &used, "+stuck");
        if (d->drop > 0.0) append(buf, len, &used, "+drop%.2f", d->drop);
        if (d->error_register) append(buf, len, &used, "+err%04X", (unsigned)d->error_code);
    }
}
