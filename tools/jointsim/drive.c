/* One simulated CiA 402 drive: see drive.h and docs/jointsim.md. */
#include "drive.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "ks_cia.h"
#include "ks_counts.h"
#include "ks_time.h"

/* ---- helpers ------------------------------------------------------------------------------------ */

static int32_t round_i32(double x)
{
    if (!(x > -2147483648.0)) return INT32_MIN; /* also NaN */
    if (x >= 2147483647.0) return INT32_MAX;
    return (int32_t)lround(x);
}

static uint32_t mix(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7FEB352Du;
    x ^= x >> 15;
    x *= 0x846CA68Bu;
    x ^= x >> 16;
    return x;
}

/* uniform in [0, 1): xorshift32 */
static double next_random(ks_drive *d)
{
    uint32_t x = d->rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    d->rng = x;
    return (double)(x >> 8) / 16777216.0;
}

static void emit(ks_drive *d, const ks_can_frame *f)
{
    if (d->silenced) {
        d->stats.tx_silenced++;
        return;
    }
    if (d->drop > 0.0 && next_random(d) < d->drop) {
        d->stats.tx_dropped++;
        return;
    }
    if (d->tx.send != NULL && d->tx.send(d->tx.ctx, f) == 0)
        d->stats.tx++;
    else
        d->stats.tx_failed++;
}

/* EMCY is a pre-operational / operational service (CiA 301) */
static int emcy_allowed(const ks_drive *d)
{
    return d->nmt == KS_NMT_STATE_PREOP || d->nmt == KS_NMT_STATE_OPERATIONAL;
}

static void send_emcy(ks_drive *d, uint16_t code, uint8_t reg)
{
    ks_emcy e;
    memset(&e, 0, sizeof e);
    e.code = code;
    e.reg = reg;
    ks_can_frame f;
    ks_enc_emcy(&f, d->cfg.node, &e);
    emit(d, &f);
}

/* error register (0x1001) bits of an EMCY error code (CiA 301): generic + the code's class */
static uint8_t error_register_of(uint16_t code)
{
    if (code == 0) return 0;
    uint8_t reg = 0x01;
    switch (code >> 12) {
    case 0x2: reg |= 0x02; break; /* current */
    case 0x3: reg |= 0x04; break; /* voltage */
    case 0x4: reg |= 0x08; break; /* temperature */
    case 0x8:                     /* monitoring: only 81xx communication and 82xx protocol errors */
        if ((code >> 8) == 0x81 || (code >> 8) == 0x82) reg |= 0x10;
        break;
    case 0xF:                     /* FFxx device specific; F0xx (additional functions) is not */
        if ((code >> 8) == 0xFF) reg |= 0x80;
        break;
    default: break;
    }
    return reg;
}

static void clear_error(ks_drive *d)
{
    if (d->error_announced && emcy_allowed(d)) send_emcy(d, 0x0000, 0x00); /* error reset */
    d->error_register = 0;
    d->error_code = 0;
    d->error_announced = 0;
}

static int following(const ks_drive *d)
{
    return d->state == KS_DS_OPERATION_ENABLED && d->mode == KS_DRIVE_MODE_CSP;
}

/* stop where the joint is: the demand becomes the actual position */
static void hold(ks_drive *d)
{
    d->demand = ks_drive_position(d);
    d->limit_active = 0;
}

/* ---- dynamics ----------------------------------------------------------------------------------- */

/* Exact solution over dt of dx/dt = clamp((demand - x) / tau, -vmax, vmax): a ramp at vmax while the error
 * exceeds vmax * tau, then exponential decay. Never faster than vmax. */
static double follow(double x, double demand, double vmax, double tau, double dt)
{
    double e = demand - x;
    if (vmax > 0.0) {
        double band = vmax * tau, ae = fabs(e), s = e < 0.0 ? -1.0 : 1.0;
        if (ae > band) {
            double t_ramp = (ae - band) / vmax;
            if (dt <= t_ramp) return x + s * vmax * dt;
            dt -= t_ramp;
            e = s * band;
        }
    }
    if (tau <= 0.0) return demand;
    return demand - e * exp(-dt / tau);
}

static void send_heartbeat(ks_drive *d)
{
    ks_can_frame f;
    ks_enc_heartbeat(&f, d->cfg.node, d->nmt);
    emit(d, &f);
}

void ks_drive_advance(ks_drive *d, uint32_t now_us)
{
    int32_t delta = ks_time_offset(now_us, d->now_us);
    if (delta <= 0) return; /* no time, or a time before the last one */
    double dt = (double)delta * 1e-6;
    d->now_us = now_us;

    if (d->state == KS_DS_QUICK_STOP_ACTIVE) d->state = KS_DS_SWITCH_ON_DISABLED;   /* 12: stopped */
    if (d->state == KS_DS_FAULT_REACTION_ACTIVE) d->state = KS_DS_FAULT;           /* 14 */

    if (following(d) && !d->stuck) {
        double before = d->pos;
        d->pos = follow(d->pos, (double)d->demand, d->vmax, d->cfg.tau, dt);
        d->vel = (d->pos - before) / dt;
    } else {
        d->vel = 0.0;
    }

    uint32_t period = (uint32_t)d->heartbeat_ms * 1000u;
    if (period > 0 && ks_age_reached(&d->heartbeat_age, now_us, period)) {
        if (d->beat_muted)
            d->stats.beats_muted++;
        else
            send_heartbeat(d);
        ks_age_restart(&d->heartbeat_age, now_us, d->heartbeat_age.age_us % period); /* keep the phase, skip missed beats */
    }
}

/* ---- NMT ---------------------------------------------------------------------------------------- */

static void leave_operational(ks_drive *d)
{
    /* loss of the operational connection (CiA 402 abort connection, option "disable voltage") */
    if (d->state == KS_DS_OPERATION_ENABLED || d->state == KS_DS_QUICK_STOP_ACTIVE) {
        d->state = KS_DS_SWITCH_ON_DISABLED;
        hold(d);
    }
    d->rpdo_pending = 0;
}

static void set_nmt(ks_drive *d, uint8_t s)
{
    if (d->nmt == KS_NMT_STATE_OPERATIONAL && s != KS_NMT_STATE_OPERATIONAL) leave_operational(d);
    if (s == KS_NMT_STATE_OPERATIONAL && d->nmt != KS_NMT_STATE_OPERATIONAL) {
        d->sync_count = 0;
        d->tpdo_sent = 0;
    }
    d->nmt = s;
}

static void reset_communication(ks_drive *d)
{
    d->heartbeat_ms = d->cfg.heartbeat_ms;
    d->rpdo_cobid = KS_ID_RPDO1 + d->cfg.node;
    d->tpdo_cobid = KS_ID_TPDO1 + d->cfg.node;
    d->rpdo_type = 255; /* asynchronous: applied on receipt */
    d->tpdo_type = 1;   /* every SYNC */
    d->rpdo_map_n = 2;
    d->rpdo_map[0] = KS_MAP_CONTROLWORD;
    d->rpdo_map[1] = KS_MAP_TARGET;
    d->tpdo_map_n = 2;
    d->tpdo_map[0] = KS_MAP_STATUSWORD;
    d->tpdo_map[1] = KS_MAP_POSITION;
    d->sync_count = 0;
    d->tpdo_sent = 0;
    d->rpdo_pending = 0;
}

static void reset_application(ks_drive *d)
{
    d->state = KS_DS_SWITCH_ON_DISABLED; /* 0 and 1: not ready to switch on, then automatically SOD */
    d->controlword = 0;
    d->mode = 0;
    d->interp_value = 1;
    d->interp_index = -3;
    d->target_raw = ks_drive_position(d);
    hold(d);
    d->error_register = 0;
    d->error_code = 0;
    d->error_announced = 0;
}

static void boot(ks_drive *d)
{
    d->nmt = KS_NMT_STATE_BOOTUP;
    ks_can_frame f;
    ks_enc_heartbeat(&f, d->cfg.node, KS_NMT_STATE_BOOTUP);
    emit(d, &f);
    d->nmt = KS_NMT_STATE_PREOP;
    ks_age_restart(&d->heartbeat_age, d->now_us, 0);
}

static void on_nmt(ks_drive *d, const ks_can_frame *f)
{
    uint8_t cmd, node;
    if (ks_dec_nmt(f, &cmd, &node) != 0) {
        d->stats.rx_ignored++;
        return;
    }
    if (node != 0 && node != d->cfg.node) return; /* for_this_drive already left those out */
    if (cmd != KS_NMT_START && cmd != KS_NMT_STOP && cmd != KS_NMT_PREOP && cmd != KS_NMT_RESET_NODE &&
        cmd != KS_NMT_RESET_COMM) {
        d->stats.rx_ignored++;
        return;
    }
    d->stats.rx++;
    switch (cmd) {
    case KS_NMT_START: set_nmt(d, KS_NMT_STATE_OPERATIONAL); break;
    case KS_NMT_STOP: set_nmt(d, KS_NMT_STATE_STOPPED); break;
    case KS_NMT_PREOP: set_nmt(d, KS_NMT_STATE_PREOP); break;
    case KS_NMT_RESET_NODE:
        set_nmt(d, KS_NMT_STATE_PREOP);
        reset_communication(d);
        reset_application(d);
        boot(d);
        break;
    case KS_NMT_RESET_COMM:
        set_nmt(d, KS_NMT_STATE_PREOP);
        reset_communication(d);
        boot(d);
        break;
    default:
        break;
    }
}

/* ---- CiA 402 state machine ---------------------------------------------------------------------- */

typedef enum { CMD_DISABLE_VOLTAGE, CMD_QUICK_STOP, CMD_SHUTDOWN, CMD_SWITCH_ON, CMD_ENABLE } cw_command;

/* the command of controlword bits 0..3 (bit 7 clear) */
static cw_command decode_command(uint16_t cw)
{
    if (!(cw & KS_CW_ENABLE_VOLTAGE)) return CMD_DISABLE_VOLTAGE;      /* xx0x */
    if (!(cw & KS_CW_QUICK_STOP)) return CMD_QUICK_STOP;               /* x01x */
    if (!(cw & KS_CW_SWITCH_ON)) return CMD_SHUTDOWN;                  /* x110 */
    if (!(cw & KS_CW_ENABLE_OPERATION)) return CMD_SWITCH_ON;          /* 0111 */
    return CMD_ENABLE;                                                 /* 1111 */
}

static void enter_operation_enabled(ks_drive *d)
{
    d->state = KS_DS_OPERATION_ENABLED;
    hold(d); /* no jump: follow from where the joint is until a new target arrives */
}

static void enter_fault(ks_drive *d)
{
    if (d->state == KS_DS_FAULT) return;
    d->state = KS_DS_FAULT_REACTION_ACTIVE; /* 13; 14 (-> FAULT) at the next advance */
    hold(d);
}

static void set_controlword(ks_drive *d, uint16_t cw)
{
    uint16_t prev = d->controlword;
    d->controlword = cw;
    if (d->state == KS_DS_FAULT) {
        if (!(prev & KS_CW_FAULT_RESET) && (cw & KS_CW_FAULT_RESET)) { /* 15 */
            d->state = KS_DS_SWITCH_ON_DISABLED;
            clear_error(d);
        }
        return;
    }
    if (cw & KS_CW_FAULT_RESET) return; /* every other command needs bit 7 clear */
    cw_command c = decode_command(cw);
    switch (d->state) {
    case KS_DS_SWITCH_ON_DISABLED:
        if (c == CMD_SHUTDOWN) d->state = KS_DS_READY_TO_SWITCH_ON; /* 2 */
        break;
    case KS_DS_READY_TO_SWITCH_ON:
        if (c == CMD_SWITCH_ON) d->state = KS_DS_SWITCHED_ON;                       /* 3 */
        else if (c == CMD_ENABLE) enter_operation_enabled(d);                       /* 3 + 4 */
        else if (c == CMD_DISABLE_VOLTAGE || c == CMD_QUICK_STOP) d->state = KS_DS_SWITCH_ON_DISABLED; /* 7 */
        break;
    case KS_DS_SWITCHED_ON:
        if (c == CMD_ENABLE) enter_operation_enabled(d);                            /* 4 */
        else if (c == CMD_SHUTDOWN) d->state = KS_DS_READY_TO_SWITCH_ON;           /* 6 */
        else if (c == CMD_DISABLE_VOLTAGE || c == CMD_QUICK_STOP) d->state = KS_DS_SWITCH_ON_DISABLED; /* 10 */
        break;
    case KS_DS_OPERATION_ENABLED:
        if (c == CMD_SWITCH_ON) d->state = KS_DS_SWITCHED_ON;                       /* 5 */
        else if (c == CMD_SHUTDOWN) d->state = KS_DS_READY_TO_SWITCH_ON;           /* 8 */
        else if (c == CMD_DISABLE_VOLTAGE) d->state = KS_DS_SWITCH_ON_DISABLED;    /* 9 */
        else if (c == CMD_QUICK_STOP) d->state = KS_DS_QUICK_STOP_ACTIVE;          /* 11 */
        if (d->state != KS_DS_OPERATION_ENABLED) hold(d);
        break;
    case KS_DS_QUICK_STOP_ACTIVE:
        /* quick stop option code 2: stop, then SOD automatically (12); no return to OE (16) */
        if (c == CMD_DISABLE_VOLTAGE) d->state = KS_DS_SWITCH_ON_DISABLED;         /* 12 */
        break;
    case KS_DS_NOT_READY:
    case KS_DS_FAULT_REACTION_ACTIVE:
    case KS_DS_FAULT:
        break;
    }
}

static double interpolation_period(const ks_drive *d)
{
    return (double)d->interp_value * pow(10.0, (double)d->interp_index);
}

static void set_target(ks_drive *d, int32_t t)
{
    d->target_raw = t;
    if (!following(d)) return; /* "target position ignored" outside CSP operation enabled */
    int32_t c = t;
    d->limit_active = 0;
    if (d->limited && c < d->lo) {
        c = d->lo;
        d->limit_active = 1;
    }
    if (d->limited && c > d->hi) {
        c = d->hi;
        d->limit_active = 1;
    }
    double period = interpolation_period(d);
    if (d->vmax > 0.0 && period > 0.0 && fabs((double)c - (double)d->demand) > 1.1 * d->vmax * period + 2.0)
        d->stats.target_jumps++;
    d->demand = c;
}

static void apply_rpdo(ks_drive *d, uint16_t word, int32_t position)
{
    set_controlword(d, word);
    set_target(d, position);
}

/* ---- PDO ---------------------------------------------------------------------------------------- */

static void on_sync(ks_drive *d, const ks_can_frame *f)
{
    if (f->dlc > 1 || d->nmt != KS_NMT_STATE_OPERATIONAL) { /* SYNC: no data, or a 1-byte counter */
        d->stats.rx_ignored++;
        return;
    }
    d->stats.rx++;
    d->stats.syncs++;
    if (d->rpdo_pending) {
        d->rpdo_pending = 0;
        apply_rpdo(d, d->pending_word, d->pending_pos);
    }
    if ((d->tpdo_cobid & KS_PDO_INVALID) || d->tpdo_map_n != 2) return;
    uint16_t sw = ks_drive_statusword(d);
    int32_t pos = ks_drive_position(d); /* sampled at SYNC */
    if (d->tpdo_type == 0) {            /* acyclic synchronous: at SYNC, when something changed */
        if (d->tpdo_sent && sw == d->last_sw && pos == d->last_pos) return;
    } else if (++d->sync_count < d->tpdo_type) {
        return;
    }
    d->sync_count = 0;
    ks_pdo p = {.word = sw, .position = pos};
    ks_can_frame out;
    ks_enc_pdo(&out, KS_ID_TPDO1, d->cfg.node, &p);
    emit(d, &out);
    d->tpdo_sent = 1;
    d->last_sw = sw;
    d->last_pos = pos;
}

static void on_rpdo(ks_drive *d, const ks_can_frame *f)
{
    uint8_t node;
    ks_pdo p;
    if (ks_dec_pdo(f, KS_ID_RPDO1, &node, &p) != 0 || d->nmt != KS_NMT_STATE_OPERATIONAL ||
        (d->rpdo_cobid & KS_PDO_INVALID) || d->rpdo_map_n != 2) {
        d->stats.rx_ignored++;
        return;
    }
    d->stats.rx++;
    if (d->rpdo_type <= 240) { /* synchronous: actuated at the next SYNC */
        d->rpdo_pending = 1;
        d->pending_word = p.word;
        d->pending_pos = p.position;
    } else {
        apply_rpdo(d, p.word, p.position);
    }
}

/* ---- SDO server --------------------------------------------------------------------------------- */

typedef struct {
    uint16_t index;
    uint8_t sub;
    uint8_t size;     /* bytes */
    uint8_t writable;
} od_entry;

static const od_entry od[] = {
    {0x1000, 0, 4, 0}, {0x1001, 0, 1, 0}, {0x1017, 0, 2, 1},
    {0x1018, 0, 1, 0}, {0x1018, 1, 4, 0}, {0x1018, 2, 4, 0}, {0x1018, 3, 4, 0}, {0x1018, 4, 4, 0},
    {0x1400, 0, 1, 0}, {0x1400, 1, 4, 1}, {0x1400, 2, 1, 1},
    {0x1600, 0, 1, 1}, {0x1600, 1, 4, 1}, {0x1600, 2, 4, 1},
    {0x1800, 0, 1, 0}, {0x1800, 1, 4, 1}, {0x1800, 2, 1, 1},
    {0x1A00, 0, 1, 1}, {0x1A00, 1, 4, 1}, {0x1A00, 2, 4, 1},
    {0x603F, 0, 2, 0}, {0x6040, 0, 2, 1}, {0x6041, 0, 2, 0},
    {0x6060, 0, 1, 1}, {0x6061, 0, 1, 0}, {0x6064, 0, 4, 0}, {0x606C, 0, 4, 0}, {0x607A, 0, 4, 1},
    {0x60C2, 0, 1, 0}, {0x60C2, 1, 1, 1}, {0x60C2, 2, 1, 1}, {0x6502, 0, 4, 0},
};

/* the entry of index:sub, or NULL with the abort code in *abort */
static const od_entry *od_find(uint16_t index, uint8_t sub, uint32_t *abort)
{
    int index_found = 0;
    for (size_t i = 0; i < sizeof od / sizeof od[0]; i++) {
        if (od[i].index != index) continue;
        index_found = 1;
        if (od[i].sub == sub) return &od[i];
    }
    *abort = index_found ? KS_SDO_ABORT_NO_SUBINDEX : KS_SDO_ABORT_NO_OBJECT;
    return NULL;
}

#define KEY(index, sub) (((uint32_t)(index) << 8) | (uint32_t)(sub))

static uint32_t od_value(const ks_drive *d, uint16_t index, uint8_t sub)
{
    switch (KEY(index, sub)) {
    case KEY(0x1000, 0): return KS_DRIVE_DEVICE_TYPE;
    case KEY(0x1001, 0): return d->error_register;
    case KEY(0x1017, 0): return d->heartbeat_ms;
    case KEY(0x1018, 0): return 4;
    case KEY(0x1018, 1): return 0;          /* vendor id: none */
    case KEY(0x1018, 2): return 0x4B534A53; /* product code "KSJS" (kinsync jointsim) */
    case KEY(0x1018, 3): return 1;          /* revision */
    case KEY(0x1018, 4): return d->cfg.node; /* serial number */
    case KEY(0x1400, 0): return 2;
    case KEY(0x1400, 1): return d->rpdo_cobid;
    case KEY(0x1400, 2): return d->rpdo_type;
    case KEY(0x1600, 0): return d->rpdo_map_n;
    case KEY(0x1600, 1): return d->rpdo_map[0];
    case KEY(0x1600, 2): return d->rpdo_map[1];
    case KEY(0x1800, 0): return 2;
    case KEY(0x1800, 1): return d->tpdo_cobid;
    case KEY(0x1800, 2): return d->tpdo_type;
    case KEY(0x1A00, 0): return d->tpdo_map_n;
    case KEY(0x1A00, 1): return d->tpdo_map[0];
    case KEY(0x1A00, 2): return d->tpdo_map[1];
    case KEY(0x603F, 0): return d->error_code;
    case KEY(0x6040, 0): return d->controlword;
    case KEY(0x6041, 0): return ks_drive_statusword(d);
    case KEY(0x6060, 0):
    case KEY(0x6061, 0): return (uint8_t)d->mode;
    case KEY(0x6064, 0): return (uint32_t)ks_drive_position(d);
    case KEY(0x606C, 0): return (uint32_t)round_i32(d->vel);
    case KEY(0x607A, 0): return (uint32_t)d->target_raw;
    case KEY(0x60C2, 0): return 2;
    case KEY(0x60C2, 1): return d->interp_value;
    case KEY(0x60C2, 2): return (uint8_t)d->interp_index;
    case KEY(0x6502, 0): return 1u << 7; /* supported drive modes: CSP only */
    default: return 0;
    }
}

/* writes v to a writable entry; 0 or the abort code */
static uint32_t od_store(ks_drive *d, uint16_t index, uint8_t sub, uint32_t v)
{
    switch (KEY(index, sub)) {
    case KEY(0x1017, 0):
        d->heartbeat_ms = (uint16_t)v;
        ks_age_restart(&d->heartbeat_age, d->now_us, 0);
        return 0;
    case KEY(0x1400, 1):
        if ((v & ~KS_PDO_INVALID) != KS_ID_RPDO1 + d->cfg.node) return KS_SDO_ABORT_VALUE;
        d->rpdo_cobid = v;
        return 0;
    case KEY(0x1400, 2):
        if (v > 240 && v < 254) return KS_SDO_ABORT_VALUE;
        d->rpdo_type = (uint8_t)v;
        d->rpdo_pending = 0;
        return 0;
    case KEY(0x1800, 1):
        if ((v & ~(KS_PDO_INVALID | 0x40000000u)) != KS_ID_TPDO1 + d->cfg.node) return KS_SDO_ABORT_VALUE;
        d->tpdo_cobid = v;
        return 0;
    case KEY(0x1800, 2):
        if (v > 240) return KS_SDO_ABORT_VALUE; /* event-driven types 254/255 are not simulated */
        d->tpdo_type = (uint8_t)v;
        d->sync_count = 0;
        return 0;
    case KEY(0x1600, 0):
        if (v != 0 && v != 2) return KS_SDO_ABORT_VALUE;
        d->rpdo_map_n = (uint8_t)v;
        return 0;
    case KEY(0x1600, 1):
    case KEY(0x1600, 2):
        if (v != (sub == 1 ? KS_MAP_CONTROLWORD : KS_MAP_TARGET)) return KS_SDO_ABORT_NOT_MAPPABLE;
        d->rpdo_map[sub - 1] = v;
        return 0;
    case KEY(0x1A00, 0):
        if (v != 0 && v != 2) return KS_SDO_ABORT_VALUE;
        d->tpdo_map_n = (uint8_t)v;
        return 0;
    case KEY(0x1A00, 1):
    case KEY(0x1A00, 2):
        if (v != (sub == 1 ? KS_MAP_STATUSWORD : KS_MAP_POSITION)) return KS_SDO_ABORT_NOT_MAPPABLE;
        d->tpdo_map[sub - 1] = v;
        return 0;
    case KEY(0x6040, 0):
        set_controlword(d, (uint16_t)v);
        return 0;
    case KEY(0x6060, 0):
        if ((int8_t)(uint8_t)v != KS_DRIVE_MODE_CSP) return KS_SDO_ABORT_VALUE;
        if (d->mode != KS_DRIVE_MODE_CSP) {
            d->mode = KS_DRIVE_MODE_CSP;
            hold(d);
        }
        return 0;
    case KEY(0x607A, 0):
        set_target(d, (int32_t)v);
        return 0;
    case KEY(0x60C2, 1):
        d->interp_value = (uint8_t)v;
        return 0;
    case KEY(0x60C2, 2):
        if ((int8_t)(uint8_t)v > 63) return KS_SDO_ABORT_VALUE; /* CiA 402 range -128..63 */
        d->interp_index = (int8_t)(uint8_t)v;
        return 0;
    default:
        return KS_SDO_ABORT_READ_ONLY;
    }
}

static void sdo_send(ks_drive *d, uint8_t command, uint16_t index, uint8_t sub, uint32_t data)
{
    ks_sdo s = {.command = command, .index = index, .subindex = sub, .data = data};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_TX, d->cfg.node, &s);
    emit(d, &f);
}

static void sdo_abort(ks_drive *d, uint16_t index, uint8_t sub, uint32_t code)
{
    d->stats.sdo_aborts++;
    d->last_abort_index = index;
    d->last_abort_sub = sub;
    d->last_abort_code = code;
    sdo_send(d, 0x80, index, sub, code);
}

static uint32_t size_mask(uint8_t size) { return size >= 4 ? 0xFFFFFFFFu : (1u << (8u * size)) - 1u; }

static void on_sdo(ks_drive *d, const ks_can_frame *f)
{
    uint8_t node;
    ks_sdo s;
    if (ks_dec_sdo(f, KS_ID_SDO_RX, &node, &s) != 0 ||
        (d->nmt != KS_NMT_STATE_PREOP && d->nmt != KS_NMT_STATE_OPERATIONAL)) {
        d->stats.rx_ignored++;
        return;
    }
    d->stats.rx++;
    uint32_t abort = 0;
    const od_entry *e;
    switch (s.command >> 5) {
    case 1: { /* initiate download */
        if (!(s.command & 0x02)) { /* segmented transfer: not supported */
            sdo_abort(d, s.index, s.subindex, KS_SDO_ABORT_COMMAND);
            return;
        }
        uint8_t size = (s.command & 0x01) ? (uint8_t)(4u - ((s.command >> 2) & 3u)) : 0; /* 0: not given */
        e = od_find(s.index, s.subindex, &abort);
        if (e != NULL && !e->writable)
            abort = KS_SDO_ABORT_READ_ONLY;
        else if (e != NULL && size != 0 && size != e->size)
            abort = KS_SDO_ABORT_LENGTH;
        else if (e != NULL)
            abort = od_store(d, s.index, s.subindex, s.data & size_mask(e->size));
        if (abort)
            sdo_abort(d, s.index, s.subindex, abort);
        else
            sdo_send(d, 0x60, s.index, s.subindex, 0);
        return;
    }
    case 2: /* initiate upload */
        if ((e = od_find(s.index, s.subindex, &abort)) == NULL) {
            sdo_abort(d, s.index, s.subindex, abort);
            return;
        }
        sdo_send(d, (uint8_t)(0x43u | ((4u - e->size) << 2)), s.index, s.subindex,
                 od_value(d, s.index, s.subindex) & size_mask(e->size));
        return;
    case 4: /* abort from the client: nothing to answer */
        return;
    default: /* segments, block transfers, reserved */
        sdo_abort(d, s.index, s.subindex, KS_SDO_ABORT_COMMAND);
        return;
    }
}

/* ---- public ------------------------------------------------------------------------------------- */

void ks_drive_config_joint(ks_drive_config *c, const ks_model *m, int joint, double tau, uint32_t seed)
{
    const ks_joint *jt = &m->joints[joint];
    memset(c, 0, sizeof *c);
    c->node = (uint8_t)(joint + 1);
    c->prismatic = jt->type == KS_JOINT_PRISMATIC;
    c->max_velocity = (double)jt->max_velocity;
    c->lower = (double)jt->lower;
    c->upper = (double)jt->upper;
    c->tau = tau;
    float start = 0.0f; /* zero, or the nearest limit when zero is outside */
    if (jt->lower < jt->upper && jt->lower > 0.0f) start = jt->lower;
    if (jt->lower < jt->upper && jt->upper < 0.0f) start = jt->upper;
    c->start_counts = 0;
    (void)ks_to_counts(start, c->prismatic, &c->start_counts); /* a limit of the model: always fits */
    c->seed = seed;
}

void ks_drive_init(ks_drive *d, const ks_drive_config *c, ks_can_tx tx, uint32_t now_us)
{
    memset(d, 0, sizeof *d);
    d->cfg = *c;
    if (!(d->cfg.tau >= 0.0) || isinf(d->cfg.tau)) d->cfg.tau = 0.0;
    d->tx = tx;
    d->now_us = now_us;
    d->counts_per_unit = c->prismatic ? (double)KS_COUNTS_PER_M : (double)KS_COUNTS_PER_RAD;
    d->vmax = (c->max_velocity > 0.0 && !isinf(c->max_velocity)) ? c->max_velocity * d->counts_per_unit : 0.0;
    if (c->lower < c->upper) {
        d->limited = 1;
        d->lo = round_i32(ceil(c->lower * d->counts_per_unit));
        d->hi = round_i32(floor(c->upper * d->counts_per_unit));
    }
    d->pos = (double)c->start_counts;
    d->rng = mix(c->seed ^ mix((uint32_t)c->node * 0x9E3779B9u)) | 1u;
    d->nmt = KS_NMT_STATE_BOOTUP;
    reset_communication(d);
    reset_application(d);
    boot(d);
}

/* NMT (unless a well-formed command for another node), SYNC, its SDO request and RPDO1 */
static int for_this_drive(const ks_drive *d, const ks_can_frame *f)
{
    if (f->id == KS_ID_NMT) return f->dlc != 2 || f->data[1] == 0 || f->data[1] == d->cfg.node;
    return f->id == KS_ID_SYNC || f->id == KS_ID_SDO_RX + d->cfg.node || f->id == KS_ID_RPDO1 + d->cfg.node;
}

void ks_drive_on_frame(ks_drive *d, const ks_can_frame *f, uint32_t now_us)
{
    ks_drive_advance(d, now_us);
    if (!for_this_drive(d, f)) return;
    if (d->silenced) {
        d->stats.rx_silenced++;
        return;
    }
    if (f->id == KS_ID_NMT)
        on_nmt(d, f);
    else if (f->id == KS_ID_SYNC)
        on_sync(d, f);
    else if (f->id == KS_ID_SDO_RX + d->cfg.node)
        on_sdo(d, f);
    else
        on_rpdo(d, f);
}

uint16_t ks_drive_statusword(const ks_drive *d)
{
    uint16_t sw;
    switch (d->state) {
    case KS_DS_SWITCH_ON_DISABLED: sw = 0x0040; break;
    case KS_DS_READY_TO_SWITCH_ON: sw = 0x0021; break;
    case KS_DS_SWITCHED_ON: sw = 0x0023; break;
    case KS_DS_OPERATION_ENABLED: sw = 0x0027; break;
    case KS_DS_QUICK_STOP_ACTIVE: sw = 0x0007; break;
    case KS_DS_FAULT_REACTION_ACTIVE: sw = 0x000F; break;
    case KS_DS_FAULT: sw = 0x0008; break;
    case KS_DS_NOT_READY:
    default: return 0x0000;
    }
    sw |= KS_SW_VOLTAGE_ENABLED | KS_SW_REMOTE;
    if (d->error_register && d->state != KS_DS_FAULT && d->state != KS_DS_FAULT_REACTION_ACTIVE) sw |= KS_SW_WARNING;
    if (following(d)) {
        sw |= KS_SW_CSP_FOLLOWING;
        if (d->limit_active) sw |= KS_SW_INTERNAL_LIMIT;
    }
    return sw;
}

int32_t ks_drive_position(const ks_drive *d) { return round_i32(d->pos); }

void ks_drive_set_silence(ks_drive *d, int on) { d->silenced = on != 0; }

void ks_drive_set_beat_muted(ks_drive *d, int on) { d->beat_muted = on != 0; }

void ks_drive_set_stick(ks_drive *d, int on) { d->stuck = on != 0; }

void ks_drive_set_drop(ks_drive *d, double fraction)
{
    if (!(fraction > 0.0)) fraction = 0.0;
    if (fraction > 1.0) fraction = 1.0;
    d->drop = fraction;
}

void ks_drive_inject_emcy(ks_drive *d, uint16_t code, int enter, uint32_t now_us)
{
    ks_drive_advance(d, now_us);
    uint8_t reg = error_register_of(code);
    if (code == 0) {
        clear_error(d);
        return;
    }
    d->error_code = code;
    d->error_register |= reg;
    if (emcy_allowed(d)) {
        send_emcy(d, code, d->error_register);
        d->error_announced = 1;
    }
    if (enter) enter_fault(d);
}

void ks_drive_inject_fault(ks_drive *d, uint32_t now_us)
{
    ks_drive_advance(d, now_us);
    if (d->error_code == 0) d->error_code = KS_EMCY_FAULT_GENERIC;
    d->error_register |= 0x01;
    enter_fault(d);
}

void ks_drive_restore(ks_drive *d, uint32_t now_us)
{
    ks_drive_advance(d, now_us);
    d->silenced = 0;
    d->beat_muted = 0;
    d->stuck = 0;
    d->drop = 0.0;
    if (d->error_register && d->state != KS_DS_FAULT && d->state != KS_DS_FAULT_REACTION_ACTIVE) clear_error(d);
}

const char *ks_drive_state_name(ks_drive_state s)
{
    switch (s) {
    case KS_DS_NOT_READY: return "NRTSO";
    case KS_DS_SWITCH_ON_DISABLED: return "SOD";
    case KS_DS_READY_TO_SWITCH_ON: return "RTSO";
    case KS_DS_SWITCHED_ON: return "SO";
    case KS_DS_OPERATION_ENABLED: return "OE";
    case KS_DS_QUICK_STOP_ACTIVE: return "QSA";
    case KS_DS_FAULT_REACTION_ACTIVE: return "FRA";
    case KS_DS_FAULT: return "FAULT";
    }
    return "?";
}

const char *ks_drive_nmt_name(uint8_t nmt)
{
    switch (nmt) {
    case KS_NMT_STATE_BOOTUP: return "boot-up";
    case KS_NMT_STATE_PREOP: return "pre-operational";
    case KS_NMT_STATE_OPERATIONAL: return "operational";
    case KS_NMT_STATE_STOPPED: return "stopped";
    default: return "?";
    }
}
