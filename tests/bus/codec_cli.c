/* The C side of tests/bus/test_dbc_codecs.py: drives the firmware codecs (firmware/bus/ks_cia.c,
 * firmware/link) line by line, one answer line per request line, in the DBC's message and signal
 * names and physical values. It knows nothing of the DBC file itself.
 *
 *   enc NAME Sig=value ...     -> ok ID DLC HEX | err refused | err <usage problem>
 *   dec ID HEX                 -> ok NAME Sig=value ... | err rejected | err <usage problem>
 *   decas NAME ID HEX          -> the same with NAME's decoder, whatever the id (to test refusals)
 *   ids                        -> ok KS_BUS_MAX_NODE=24 KS_ID_NMT=0x0 ...  (the ks_can.h constants)
 *   names TABLE                -> ok 1=start 2=stop ...  (TABLE: LINK_COMMAND.Command, ...)
 *
 * Values: integers in decimal (or 0x hex), floats as strtof reads them (decimal, hex float, nan,
 * inf); answers print floats as C hex floats (%a). HEX is the payload, "-" when empty.
 * Node messages are NAME_<node> (EMCY_5). FW_EE's GainExcess is the struct's gain minus 1. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ks_cia.h"
#include "ks_link.h"

/* ---- request key=value pairs ---- */
#define MAX_KV 16
static struct {
    char key[48];
    const char *val;
    bool used;
} kv[MAX_KV];
static int n_kv;
static char problem[160]; /* first usage problem of this request */

static void fail(const char *what, const char *key)
{
    if (problem[0] == '\0') snprintf(problem, sizeof problem, "%s %s", what, key);
}

static const char *take(const char *key)
{
    for (int i = 0; i < n_kv; i++)
        if (strcmp(kv[i].key, key) == 0) {
            kv[i].used = true;
            return kv[i].val;
        }
    fail("missing", key);
    return NULL;
}

static uint64_t get_u(const char *key, uint64_t max)
{
    const char *v = take(key);
    if (v == NULL) return 0;
    char *end;
    unsigned long long x = strtoull(v, &end, 0);
    if (*v == '-' || *end != '\0' || end == v || x > max) fail("bad value", key);
    return x;
}

static int64_t get_i(const char *key, int64_t lo, int64_t hi)
{
    const char *v = take(key);
    if (v == NULL) return 0;
    char *end;
    long long x = strtoll(v, &end, 0);
    if (*end != '\0' || end == v || x < lo || x > hi) fail("bad value", key);
    return x;
}

static float get_f(const char *key)
{
    const char *v = take(key);
    if (v == NULL) return 0.0f;
    char *end;
    float x = strtof(v, &end);
    if (*end != '\0' || end == v) fail("bad value", key);
    return x;
}

#define U8(k) ((uint8_t)get_u(k, UINT8_MAX))
#define U16(k) ((uint16_t)get_u(k, UINT16_MAX))
#define U32(k) ((uint32_t)get_u(k, UINT32_MAX))
#define BOOL(k) (get_u(k, 1) != 0)

/* ---- answer ---- */
static char out[1024];
static size_t out_n;

static void put(const char *fmt_key, unsigned long long v) { out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, " %s=%llu", fmt_key, v); }
static void put_i(const char *key, long long v) { out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, " %s=%lld", key, v); }
static void put_f(const char *key, float v) { out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, " %s=%a", key, (double)v); }

/* ---- messages ---- */
typedef int (*enc_fn)(ks_can_frame *f, uint8_t node);
typedef int (*dec_fn)(const ks_can_frame *f); /* puts the signals, or returns -1 */

static int enc_nmt(ks_can_frame *f, uint8_t node)
{
    (void)node;
    uint8_t c = U8("NMT_Command"), n = U8("NMT_Node");
    ks_enc_nmt(f, c, n);
    return 0;
}
static int dec_nmt(const ks_can_frame *f)
{
    uint8_t c, n;
    if (ks_dec_nmt(f, &c, &n) != 0) return -1;
    put("NMT_Command", c);
    put("NMT_Node", n);
    return 0;
}

static int enc_sync(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_enc_sync(f);
    return 0;
}
/* SYNC has no payload and ks_cia has no decoder for it: only id and DLC are checked, here. */
static int dec_sync(const ks_can_frame *f) { return (f->id == KS_ID_SYNC && f->dlc == 0) ? 0 : -1; }

static int enc_emcy(ks_can_frame *f, uint8_t node)
{
    ks_emcy e = {.code = U16("EMCY_ErrorCode"), .reg = U8("EMCY_ErrorRegister")};
    uint64_t vendor = get_u("EMCY_Vendor", (1ull << 40) - 1);
    for (int i = 0; i < 5; i++) e.vendor[i] = (uint8_t)(vendor >> (8 * i));
    ks_enc_emcy(f, node, &e);
    return 0;
}
static int dec_emcy(const ks_can_frame *f)
{
    uint8_t node;
    ks_emcy e;
    if (ks_dec_emcy(f, &node, &e) != 0) return -1;
    uint64_t vendor = 0;
    for (int i = 0; i < 5; i++) vendor |= (uint64_t)e.vendor[i] << (8 * i);
    put("EMCY_ErrorCode", e.code);
    put("EMCY_ErrorRegister", e.reg);
    put("EMCY_Vendor", vendor);
    return 0;
}

static int enc_pdo(ks_can_frame *f, uint8_t node, uint32_t base, const char *word, const char *pos)
{
    ks_pdo p = {.word = U16(word), .position = (int32_t)get_i(pos, INT32_MIN, INT32_MAX)};
    ks_enc_pdo(f, base, node, &p);
    return 0;
}
static int dec_pdo(const ks_can_frame *f, uint32_t base, const char *word, const char *pos)
{
    uint8_t node;
    ks_pdo p;
    if (ks_dec_pdo(f, base, &node, &p) != 0) return -1;
    put(word, p.word);
    put_i(pos, p.position);
    return 0;
}
static int enc_tpdo(ks_can_frame *f, uint8_t node) { return enc_pdo(f, node, KS_ID_TPDO1, "Statusword", "PositionActual"); }
static int dec_tpdo(const ks_can_frame *f) { return dec_pdo(f, KS_ID_TPDO1, "Statusword", "PositionActual"); }
static int enc_rpdo(ks_can_frame *f, uint8_t node) { return enc_pdo(f, node, KS_ID_RPDO1, "Controlword", "TargetPosition"); }
static int dec_rpdo(const ks_can_frame *f) { return dec_pdo(f, KS_ID_RPDO1, "Controlword", "TargetPosition"); }

static int enc_sdo(ks_can_frame *f, uint8_t node, uint32_t base)
{
    ks_sdo s = {.command = U8("SDO_Command"), .index = U16("SDO_Index"), .subindex = U8("SDO_Subindex"), .data = U32("SDO_Data")};
    ks_enc_sdo(f, base, node, &s);
    return 0;
}
static int dec_sdo(const ks_can_frame *f, uint32_t base)
{
    uint8_t node;
    ks_sdo s;
    if (ks_dec_sdo(f, base, &node, &s) != 0) return -1;
    put("SDO_Command", s.command);
    put("SDO_Index", s.index);
    put("SDO_Subindex", s.subindex);
    put("SDO_Data", s.data);
    return 0;
}
static int enc_sdo_tx(ks_can_frame *f, uint8_t node) { return enc_sdo(f, node, KS_ID_SDO_TX); }
static int dec_sdo_tx(const ks_can_frame *f) { return dec_sdo(f, KS_ID_SDO_TX); }
static int enc_sdo_rx(ks_can_frame *f, uint8_t node) { return enc_sdo(f, node, KS_ID_SDO_RX); }
static int dec_sdo_rx(const ks_can_frame *f) { return dec_sdo(f, KS_ID_SDO_RX); }

static int enc_heartbeat(ks_can_frame *f, uint8_t node)
{
    ks_enc_heartbeat(f, node, U8("NMT_State"));
    return 0;
}
static int dec_heartbeat(const ks_can_frame *f)
{
    uint8_t node, state;
    if (ks_dec_heartbeat(f, &node, &state) != 0) return -1;
    put("NMT_State", state);
    return 0;
}

static int enc_command(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_link_command c = {.command = U8("Command"), .method = U8("Method"), .network = U8("Network"),
                         .param = U8("Param"), .value = get_f("Value")};
    return problem[0] ? 0 : ks_link_enc_command(f, &c);
}
static int dec_command(const ks_can_frame *f)
{
    ks_link_command c;
    if (ks_link_dec_command(f, &c) != 0) return -1;
    put("Command", c.command);
    put("Method", c.method);
    put("Network", c.network);
    put("Param", c.param);
    put_f("Value", c.value);
    return 0;
}

static int enc_task(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_link_task t = {.ee = U8("Ee"), .frame_id = U8("FrameId"), .field = U8("Field"), .n_ees = U8("NumEes"),
                      .value = get_f("Value")};
    return problem[0] ? 0 : ks_link_enc_task(f, &t);
}
static int dec_task(const ks_can_frame *f)
{
    ks_link_task t;
    if (ks_link_dec_task(f, &t) != 0) return -1;
    put("Ee", t.ee);
    put("FrameId", t.frame_id);
    put("Field", t.field);
    put("NumEes", t.n_ees);
    put_f("Value", t.value);
    return 0;
}

static const char *const pos_key[3] = {"PosX", "PosY", "PosZ"};
static const char *const rot_key[3] = {"RotX", "RotY", "RotZ"};

static int enc_pose(ks_can_frame *f, uint8_t part)
{
    ks_link_pose_part p = {.part = part, .seq = U8("Seq"), .frame_id = U8("FrameId")};
    if (part == KS_LINK_PART_STAMP) {
        p.stamp_us = U32("StampUs");
        p.quality = U8("Quality");
        p.flags = U8("Flags");
    } else {
        p.pos = get_f(pos_key[part]);
        p.rot = get_f(rot_key[part]);
    }
    return problem[0] ? 0 : ks_link_enc_pose_part(f, &p);
}
static int enc_pose_x(ks_can_frame *f, uint8_t node) { (void)node; return enc_pose(f, KS_LINK_PART_X); }
static int enc_pose_y(ks_can_frame *f, uint8_t node) { (void)node; return enc_pose(f, KS_LINK_PART_Y); }
static int enc_pose_z(ks_can_frame *f, uint8_t node) { (void)node; return enc_pose(f, KS_LINK_PART_Z); }
static int enc_pose_stamp(ks_can_frame *f, uint8_t node) { (void)node; return enc_pose(f, KS_LINK_PART_STAMP); }
static int dec_pose(const ks_can_frame *f)
{
    ks_link_pose_part p;
    if (ks_link_dec_pose_part(f, &p) != 0) return -1;
    put("Seq", p.seq);
    put("FrameId", p.frame_id);
    if (p.part == KS_LINK_PART_STAMP) {
        put("StampUs", p.stamp_us);
        put("Quality", p.quality);
        put("Flags", p.flags);
    } else {
        put_f(pos_key[p.part], p.pos);
        put_f(rot_key[p.part], p.rot);
    }
    return 0;
}

static int enc_status(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_link_status s = {.state = U8("State"), .reason = U8("Reason"), .fault_node = U8("FaultNode"),
                        .method_subbase = BOOL("Method"), .network = BOOL("Network"),
                        .task_ready = BOOL("TaskReady"), .time_us = U32("TimeUs")};
    return problem[0] ? 0 : ks_link_enc_status(f, &s);
}
static int dec_status(const ks_can_frame *f)
{
    ks_link_status s;
    if (ks_link_dec_status(f, &s) != 0) return -1;
    put("State", s.state);
    put("Reason", s.reason);
    put("Method", s.method_subbase);
    put("Network", s.network);
    put("TaskReady", s.task_ready);
    put("FaultNode", s.fault_node);
    put("TimeUs", s.time_us);
    return 0;
}

static int enc_ee(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_link_ee e = {.ee = U8("Ee"), .winner = BOOL("Winner"), .gain = 1.0f + get_f("GainExcess"),
                    .err_norm = get_f("ErrNorm")};
    return problem[0] ? 0 : ks_link_enc_ee(f, &e);
}
static int dec_ee(const ks_can_frame *f)
{
    ks_link_ee e;
    if (ks_link_dec_ee(f, &e) != 0) return -1;
    put("Ee", e.ee);
    put("Winner", e.winner);
    put_f("GainExcess", e.gain - 1.0f);
    put_f("ErrNorm", e.err_norm);
    return 0;
}

static int enc_loop(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_link_loop l = {.loop_time_us = U16("LoopTimeUs"), .overruns = U16("Overruns"),
                      .rx_dropped = U16("RxDropped"), .poses_dropped = U16("PosesDropped")};
    return problem[0] ? 0 : ks_link_enc_loop(f, &l);
}
static int dec_loop(const ks_can_frame *f)
{
    ks_link_loop l;
    if (ks_link_dec_loop(f, &l) != 0) return -1;
    put("LoopTimeUs", l.loop_time_us);
    put("Overruns", l.overruns);
    put("RxDropped", l.rx_dropped);
    put("PosesDropped", l.poses_dropped);
    return 0;
}

static int enc_fault(ks_can_frame *f, uint8_t node)
{
    (void)node;
    ks_link_fault x = {.reason = U8("Reason"), .node = U8("Node"), .emcy_code = U16("EmcyCode"), .detail = U32("Detail")};
    return problem[0] ? 0 : ks_link_enc_fault(f, &x);
}
static int dec_fault(const ks_can_frame *f)
{
    ks_link_fault x;
    if (ks_link_dec_fault(f, &x) != 0) return -1;
    put("Reason", x.reason);
    put("Node", x.node);
    put("EmcyCode", x.emcy_code);
    put("Detail", x.detail);
    return 0;
}

static const struct msg {
    const char *name; /* message name, or the prefix of NAME_<node> when per_node */
    bool per_node;
    uint32_t id;      /* the id, or the function-code base */
    enc_fn enc;
    dec_fn dec;
} msgs[] = {
    {"NMT", false, KS_ID_NMT, enc_nmt, dec_nmt},
    {"SYNC", false, KS_ID_SYNC, enc_sync, dec_sync},
    {"EMCY_", true, KS_ID_EMCY, enc_emcy, dec_emcy},
    {"TPDO1_", true, KS_ID_TPDO1, enc_tpdo, dec_tpdo},
    {"RPDO1_", true, KS_ID_RPDO1, enc_rpdo, dec_rpdo},
    {"SDO_TX_", true, KS_ID_SDO_TX, enc_sdo_tx, dec_sdo_tx},
    {"SDO_RX_", true, KS_ID_SDO_RX, enc_sdo_rx, dec_sdo_rx},
    {"HEARTBEAT_", true, KS_ID_HEARTBEAT, enc_heartbeat, dec_heartbeat},
    {"LINK_COMMAND", false, KS_ID_LINK_COMMAND, enc_command, dec_command},
    {"LINK_TASK", false, KS_ID_LINK_TASK, enc_task, dec_task},
    {"LINK_POSE_X", false, KS_ID_LINK_POSE_X, enc_pose_x, dec_pose},
    {"LINK_POSE_Y", false, KS_ID_LINK_POSE_Y, enc_pose_y, dec_pose},
    {"LINK_POSE_Z", false, KS_ID_LINK_POSE_Z, enc_pose_z, dec_pose},
    {"LINK_POSE_STAMP", false, KS_ID_LINK_POSE_STAMP, enc_pose_stamp, dec_pose},
    {"FW_STATUS", false, KS_ID_FW_STATUS, enc_status, dec_status},
    {"FW_EE", false, KS_ID_FW_EE, enc_ee, dec_ee},
    {"FW_LOOP", false, KS_ID_FW_LOOP, enc_loop, dec_loop},
    {"FW_FAULT", false, KS_ID_FW_FAULT, enc_fault, dec_fault},
};
#define N_MSGS (sizeof msgs / sizeof msgs[0])

/* The message called name (node set for NAME_<node>), or NULL. */
static const struct msg *by_name(const char *name, uint8_t *node)
{
    for (size_t i = 0; i < N_MSGS; i++) {
        const struct msg *m = &msgs[i];
        size_t n = strlen(m->name);
        if (!m->per_node) {
            if (strcmp(name, m->name) == 0) { *node = 0; return m; }
        } else if (strncmp(name, m->name, n) == 0 && name[n] != '\0') {
            char *end;
            long v = strtol(name + n, &end, 10);
            if (*end == '\0' && v >= 1 && v <= KS_BUS_MAX_NODE) { *node = (uint8_t)v; return m; }
        }
    }
    return NULL;
}

static const struct msg *by_id(uint32_t id, uint8_t *node)
{
    for (size_t i = 0; i < N_MSGS; i++) {
        const struct msg *m = &msgs[i];
        *node = m->per_node ? ks_node_of(id, m->id) : 0;
        if (m->per_node ? *node != 0 : id == m->id) return m;
    }
    return NULL;
}

static int parse_frame(ks_can_frame *f, const char *id, const char *hex)
{
    char *end;
    memset(f, 0, sizeof *f);
    unsigned long v = strtoul(id, &end, 0);
    if (*end != '\0' || v > 0x7FF) return -1;
    f->id = (uint32_t)v;
    if (strcmp(hex, "-") == 0) return 0;
    size_t n = strlen(hex);
    if (n % 2 != 0 || n > 16) return -1;
    for (size_t i = 0; i < n / 2; i++) {
        char b[3] = {hex[2 * i], hex[2 * i + 1], '\0'};
        unsigned long x = strtoul(b, &end, 16);
        if (*end != '\0') return -1;
        f->data[i] = (uint8_t)x;
    }
    f->dlc = (uint8_t)(n / 2);
    return 0;
}

static void answer_dec(const struct msg *m, uint8_t node, const ks_can_frame *f)
{
    if (m->per_node)
        out_n = (size_t)snprintf(out, sizeof out, "ok %s%u", m->name, node);
    else
        out_n = (size_t)snprintf(out, sizeof out, "ok %s", m->name);
    if (m->dec(f) != 0) snprintf(out, sizeof out, "err rejected");
}

static void names(const char *table)
{
    static const struct { const char *table; const char *(*fn)(unsigned); } t[] = {
        {"LINK_COMMAND.Command", ks_link_cmd_name}, {"LINK_COMMAND.Param", ks_link_param_name},
        {"FW_STATUS.State", ks_link_state_name},   {"FW_STATUS.Reason", ks_link_reason_name},
        {"FW_FAULT.Reason", ks_link_reason_name},
    };
    if (strcmp(table, "NMT.NMT_Command") == 0) { /* ks_cia's enum has values, not names */
        snprintf(out, sizeof out, "ok %d=start %d=stop %d=pre_operational %d=reset_node %d=reset_communication",
                 KS_NMT_START, KS_NMT_STOP, KS_NMT_PREOP, KS_NMT_RESET_NODE, KS_NMT_RESET_COMM);
        return;
    }
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strcmp(table, t[i].table) == 0) {
            out_n = (size_t)snprintf(out, sizeof out, "ok");
            for (unsigned v = 0; v < 256; v++) {
                const char *n = t[i].fn(v);
                if (strcmp(n, "unknown") != 0) out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, " %u=%s", v, n);
            }
            return;
        }
    snprintf(out, sizeof out, "err unknown table %s", table);
}

static void ids(void)
{
#define ID(c) out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, " " #c "=0x%X", (unsigned)(c))
    out_n = (size_t)snprintf(out, sizeof out, "ok KS_BUS_MAX_NODE=%d", KS_BUS_MAX_NODE);
    ID(KS_ID_NMT); ID(KS_ID_SYNC); ID(KS_ID_EMCY); ID(KS_ID_TPDO1); ID(KS_ID_RPDO1);
    ID(KS_ID_SDO_TX); ID(KS_ID_SDO_RX); ID(KS_ID_HEARTBEAT);
    ID(KS_ID_LINK_COMMAND); ID(KS_ID_LINK_TASK); ID(KS_ID_LINK_POSE_X); ID(KS_ID_LINK_POSE_Y);
    ID(KS_ID_LINK_POSE_Z); ID(KS_ID_LINK_POSE_STAMP); ID(KS_ID_FW_STATUS); ID(KS_ID_FW_EE);
    ID(KS_ID_FW_LOOP); ID(KS_ID_FW_FAULT);
#undef ID
}

static void request(char *line)
{
    char *w[MAX_KV + 4];
    int n = 0;
    for (char *t = strtok(line, " \t\r\n"); t != NULL && n < MAX_KV + 4; t = strtok(NULL, " \t\r\n")) w[n++] = t;
    problem[0] = '\0';
    out_n = 0;
    out[0] = '\0';
    uint8_t node;
    const struct msg *m;
    ks_can_frame f;
    if (n == 0) {
        snprintf(out, sizeof out, "err empty request");
    } else if (strcmp(w[0], "ids") == 0 && n == 1) {
        ids();
    } else if (strcmp(w[0], "names") == 0 && n == 2) {
        names(w[1]);
    } else if (strcmp(w[0], "enc") == 0 && n >= 2) {
        if ((m = by_name(w[1], &node)) == NULL) { snprintf(out, sizeof out, "err unknown message %s", w[1]); return; }
        n_kv = 0;
        for (int i = 2; i < n; i++) {
            char *eq = strchr(w[i], '=');
            if (eq == NULL || n_kv == MAX_KV || (size_t)(eq - w[i]) >= sizeof kv[0].key) { fail("bad pair", w[i]); break; }
            memcpy(kv[n_kv].key, w[i], (size_t)(eq - w[i]));
            kv[n_kv].key[eq - w[i]] = '\0';
            kv[n_kv].val = eq + 1;
            kv[n_kv].used = false;
            n_kv++;
        }
        memset(&f, 0, sizeof f);
        int rc = problem[0] ? 0 : m->enc(&f, node);
        for (int i = 0; i < n_kv; i++)
            if (!kv[i].used) fail("unknown signal", kv[i].key);
        if (problem[0]) { snprintf(out, sizeof out, "err %s", problem); return; }
        if (rc != 0) { snprintf(out, sizeof out, "err refused"); return; }
        out_n = (size_t)snprintf(out, sizeof out, "ok 0x%03X %u ", (unsigned)f.id, f.dlc);
        for (unsigned i = 0; i < f.dlc; i++) out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, "%02X", f.data[i]);
        if (f.dlc == 0) out_n += (size_t)snprintf(out + out_n, sizeof out - out_n, "-");
    } else if (strcmp(w[0], "dec") == 0 && n == 3) {
        if (parse_frame(&f, w[1], w[2]) != 0) { snprintf(out, sizeof out, "err bad frame"); return; }
        if ((m = by_id(f.id, &node)) == NULL) { snprintf(out, sizeof out, "err unknown id 0x%X", (unsigned)f.id); return; }
        answer_dec(m, node, &f);
    } else if (strcmp(w[0], "decas") == 0 && n == 4) {
        if ((m = by_name(w[1], &node)) == NULL) { snprintf(out, sizeof out, "err unknown message %s", w[1]); return; }
        if (parse_frame(&f, w[2], w[3]) != 0) { snprintf(out, sizeof out, "err bad frame"); return; }
        answer_dec(m, node, &f);
    } else {
        snprintf(out, sizeof out, "err bad request %s", w[0]);
    }
}

int main(void)
{
    static char line[4096];
    while (fgets(line, sizeof line, stdin) != NULL) {
        request(line);
        puts(out);
    }
    return 0;
}
