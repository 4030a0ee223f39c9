/* Host-link frame codecs (layouts: firmware/bus/kinsync.dbc). */
#include "ks_link.h"

#include <string.h>

static const char *const cmd_names[] = {NULL, "start", "stop", "hold", "fault_reset", "set_mode", "set_param",
                                             "watchdog_test"};
static const char *const param_names[] = {NULL, "mu", "lambda", "subbase_gain", "network_eta"};
static const char *const state_names[] = {"boot", "configure", "enable", "ready", "run", "hold", "fault"};
static const char *const reason_names[] = {"none",           "drive_silent",   "heartbeat_lost", "drive_fault",
                                           "emcy",           "target_stale",   "target_invalid", "planner_error",
                                           "config_failed",  "command",        "task_missing"};

static const char *name_of(const char *const *names, unsigned n, unsigned v)
{
    return (v < n && names[v] != NULL) ? names[v] : "unknown";
}

#define N_OF(a) ((unsigned)(sizeof(a) / sizeof((a)[0])))
const char *ks_link_cmd_name(unsigned v) { return name_of(cmd_names, N_OF(cmd_names), v); }
const char *ks_link_param_name(unsigned v) { return name_of(param_names, N_OF(param_names), v); }
const char *ks_link_state_name(unsigned v) { return name_of(state_names, N_OF(state_names), v); }
const char *ks_link_reason_name(unsigned v) { return name_of(reason_names, N_OF(reason_names), v); }

static uint32_t f32_bits(float x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static float f32_of_bits(uint32_t b)
{
    float x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static bool finite(float x) { return ((f32_bits(x) >> 23) & 0xFFu) != 0xFFu; }

/* raw = round(x * scale), ties away from zero, computed exactly from the float's bits (x * scale
 * in float would lose up to 64 LSB of a 2 km position); 0 and *raw set when finite and within
 * [lo, hi], else -1. */
static int scale_round(float x, uint32_t scale, int32_t lo, int32_t hi, int32_t *raw)
{
    uint32_t b = f32_bits(x);
    uint32_t e = (b >> 23) & 0xFFu;
    uint64_t m = b & 0x7FFFFFu;
    if (e == 0xFFu) return -1; /* inf, NaN */
    if (e != 0) m |= 0x800000u; else e = 1;
    /* |x| = m * 2^(e - 150), m < 2^24, so m * scale < 2^44 for scale < 2^20 */
    int sh = (int)e - 150;
    uint64_t p = m * scale, mag;
    if (sh >= 0) {
        if (sh > 19) return -1; /* >= 2^42: outside any int32 */
        mag = p << sh;
    } else if (sh < -62) {
        mag = 0;
    } else {
        int n = -sh;
        mag = (p + ((uint64_t)1 << (n - 1))) >> n;
    }
    int64_t v = (b >> 31) ? -(int64_t)mag : (int64_t)mag;
    if (v < lo || v > hi) return -1;
    *raw = (int32_t)v;
    return 0;
}

static void start(ks_can_frame *f, uint32_t id)
{
    memset(f, 0, sizeof *f);
    f->id = id;
    f->dlc = KS_LINK_DLC;
}

static bool is(const ks_can_frame *f, uint32_t id) { return f->id == id && f->dlc == KS_LINK_DLC; }

int ks_link_enc_command(ks_can_frame *f, const ks_link_command *c)
{
    if (c->method > 1 || c->network > 1 || !finite(c->value)) return -1;
    start(f, KS_ID_LINK_COMMAND);
    f->data[0] = c->command;
    f->data[1] = c->method;
    f->data[2] = c->network;
    f->data[3] = c->param;
    ks_put_u32(f->data + 4, f32_bits(c->value));
    return 0;
}

int ks_link_dec_command(const ks_can_frame *f, ks_link_command *c)
{
    if (!is(f, KS_ID_LINK_COMMAND)) return -1;
    c->command = f->data[0];
    c->method = f->data[1];
    c->network = f->data[2];
    c->param = f->data[3];
    c->value = f32_of_bits(ks_get_u32(f->data + 4));
    return 0;
}

int ks_link_command_check(const ks_link_command *c)
{
    switch (c->command) {
    case KS_LINK_CMD_START:
    case KS_LINK_CMD_STOP:
    case KS_LINK_CMD_HOLD:
    case KS_LINK_CMD_FAULT_RESET:
    case KS_LINK_CMD_WATCHDOG_TEST: return 0;
    case KS_LINK_CMD_SET_MODE: return (c->method <= 1 && c->network <= 1) ? 0 : -1;
    case KS_LINK_CMD_SET_PARAM:
        return (c->param >= KS_LINK_PARAM_MU && c->param <= KS_LINK_PARAM_NETWORK_ETA && finite(c->value)) ? 0 : -1;
    default: return -1;
    }
}

int ks_link_enc_task(ks_can_frame *f, const ks_link_task *t)
{
    if (t->field >= KS_LINK_N_FIELDS || !finite(t->value)) return -1;
    start(f, KS_ID_LINK_TASK);
    f->data[0] = t->ee;
    f->data[1] = t->frame_id;
    f->data[2] = t->field;
    f->data[3] = t->n_ees;
    ks_put_u32(f->data + 4, f32_bits(t->value));
    return 0;
}

int ks_link_dec_task(const ks_can_frame *f, ks_link_task *t)
{
    if (!is(f, KS_ID_LINK_TASK)) return -1;
    t->ee = f->data[0];
    t->frame_id = f->data[1];
    t->field = f->data[2];
    t->n_ees = f->data[3];
    t->value = f32_of_bits(ks_get_u32(f->data + 4));
    return 0;
}

int ks_link_enc_pose_part(ks_can_frame *f, const ks_link_pose_part *p)
{
    if (p->part >= KS_LINK_N_PARTS) return -1;
    ks_can_frame out;
    start(&out, KS_ID_LINK_POSE_X + p->part);
    out.data[0] = p->seq;
    out.data[1] = p->frame_id;
    if (p->part == KS_LINK_PART_STAMP) {
        ks_put_u32(out.data + 2, p->stamp_us);
        out.data[6] = p->quality;
        out.data[7] = p->flags;
    } else {
        int32_t pos, rot;
        if (scale_round(p->pos, KS_LINK_POS_SCALE, INT32_MIN, INT32_MAX, &pos) != 0 ||
            scale_round(p->rot, KS_LINK_ROT_SCALE, INT16_MIN, INT16_MAX, &rot) != 0)
            return -1;
        ks_put_u32(out.data + 2, (uint32_t)pos);
        ks_put_u16(out.data + 6, (uint16_t)rot);
    }
    *f = out;
    return 0;
}

/* Position (m) of a raw value: the nearest float for |raw| <= 2^24 (raw and 1e6 exact in float,
 * one rounding); beyond, whole metres (exact) plus the exact fraction: within 1 ulp, not the
 * 2 ulp of (float)raw / 1e6f. */
static float pos_of_raw(int32_t raw)
{
    if (raw <= (1 << 24) && raw >= -(1 << 24)) return (float)raw / (float)KS_LINK_POS_SCALE;
    return (float)(raw / KS_LINK_POS_SCALE) + (float)(raw % KS_LINK_POS_SCALE) / (float)KS_LINK_POS_SCALE;
}

int ks_link_dec_pose_part(const ks_can_frame *f, ks_link_pose_part *p)
{
    if (f->id < KS_ID_LINK_POSE_X || f->id > KS_ID_LINK_POSE_STAMP || f->dlc != KS_LINK_DLC) return -1;
    memset(p, 0, sizeof *p);
    p->part = (uint8_t)(f->id - KS_ID_LINK_POSE_X);
    p->seq = f->data[0];
    p->frame_id = f->data[1];
    if (p->part == KS_LINK_PART_STAMP) {
        p->stamp_us = ks_get_u32(f->data + 2);
        p->quality = f->data[6];
        p->flags = f->data[7];
    } else {
        p->pos = pos_of_raw((int32_t)ks_get_u32(f->data + 2));
        /* int16 and the divisor are exact in float: one rounding, the nearest float */
        p->rot = (float)(int16_t)ks_get_u16(f->data + 6) / (float)KS_LINK_ROT_SCALE;
    }
    return 0;
}

int ks_link_enc_pose(ks_can_frame out[4], const ks_link_pose *p)
{
    ks_can_frame tmp[KS_LINK_N_PARTS];
    for (uint8_t k = 0; k < KS_LINK_N_PARTS; k++) {
        ks_link_pose_part part = {.part = k, .seq = p->seq, .frame_id = p->frame_id};
        if (k == KS_LINK_PART_STAMP) {
            part.stamp_us = p->stamp_us;
            part.quality = p->quality;
            part.flags = p->flags;
        } else {
            part.pos = p->p[k];
            part.rot = p->rv[k];
        }
        if (ks_link_enc_pose_part(&tmp[k], &part) != 0) return -1;
    }
    memcpy(out, tmp, sizeof tmp);
    return 0;
}

int ks_link_enc_status(ks_can_frame *f, const ks_link_status *s)
{
    if (s->state > KS_LINK_STATE_FAULT) return -1;
    start(f, KS_ID_FW_STATUS);
    f->data[0] = s->state;
    f->data[1] = s->reason;
    f->data[2] = (uint8_t)((s->method_subbase ? 1u : 0u) | (s->network ? 2u : 0u) | (s->task_ready ? 4u : 0u));
    f->data[3] = s->fault_node;
    ks_put_u32(f->data + 4, s->time_us);
    return 0;
}

int ks_link_dec_status(const ks_can_frame *f, ks_link_status *s)
{
    if (!is(f, KS_ID_FW_STATUS)) return -1;
    s->state = f->data[0];
    s->reason = f->data[1];
    s->method_subbase = (f->data[2] & 1u) != 0;
    s->network = (f->data[2] & 2u) != 0;
    s->task_ready = (f->data[2] & 4u) != 0;
    s->fault_node = f->data[3];
    s->time_us = ks_get_u32(f->data + 4);
    return 0;
}

int ks_link_enc_ee(ks_can_frame *f, const ks_link_ee *e)
{
    int32_t excess;
    /* gain - 1 is exact for gain in [0.5, 2] (Sterbenz); outside, it is out of range anyway */
    if (!finite(e->gain) || !finite(e->err_norm) ||
        scale_round(e->gain - 1.0f, KS_LINK_GAIN_SCALE, 0, UINT16_MAX, &excess) != 0)
        return -1;
    start(f, KS_ID_FW_EE);
    f->data[0] = e->ee;
    f->data[1] = e->winner ? 1u : 0u;
    ks_put_u16(f->data + 2, (uint16_t)excess);
    ks_put_u32(f->data + 4, f32_bits(e->err_norm));
    return 0;
}

int ks_link_dec_ee(const ks_can_frame *f, ks_link_ee *e)
{
    if (!is(f, KS_ID_FW_EE)) return -1;
    e->ee = f->data[0];
    e->winner = (f->data[1] & 1u) != 0;
    e->gain = 1.0f + (float)ks_get_u16(f->data + 2) / (float)KS_LINK_GAIN_SCALE;
    e->err_norm = f32_of_bits(ks_get_u32(f->data + 4));
    return 0;
}

int ks_link_enc_loop(ks_can_frame *f, const ks_link_loop *l)
{
    start(f, KS_ID_FW_LOOP);
    ks_put_u16(f->data + 0, l->loop_time_us);
    ks_put_u16(f->data + 2, l->overruns);
    ks_put_u16(f->data + 4, l->rx_dropped);
    ks_put_u16(f->data + 6, l->poses_dropped);
    return 0;
}

int ks_link_dec_loop(const ks_can_frame *f, ks_link_loop *l)
{
    if (!is(f, KS_ID_FW_LOOP)) return -1;
    l->loop_time_us = ks_get_u16(f->data + 0);
    l->overruns = ks_get_u16(f->data + 2);
    l->rx_dropped = ks_get_u16(f->data + 4);
    l->poses_dropped = ks_get_u16(f->data + 6);
    return 0;
}

int ks_link_enc_fault(ks_can_frame *f, const ks_link_fault *x)
{
    start(f, KS_ID_FW_FAULT);
    f->data[0] = x->reason;
    f->data[1] = x->node;
    ks_put_u16(f->data + 2, x->emcy_code);
    ks_put_u32(f->data + 4, x->detail);
    return 0;
}

int ks_link_dec_fault(const ks_can_frame *f, ks_link_fault *x)
{
    if (!is(f, KS_ID_FW_FAULT)) return -1;
    x->reason = f->data[0];
    x->node = f->data[1];
    x->emcy_code = ks_get_u16(f->data + 2);
    x->detail = ks_get_u32(f->data + 4);
    return 0;
}
