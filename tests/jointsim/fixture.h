/* Test fixture for tools/jointsim/drive.c: one drive whose frames are captured in memory, a clock, and the
 * manager's side of NMT, SYNC, SDO (expedited) and RPDO1, decoded with the bus codecs. */
#ifndef KS_TEST_JOINTSIM_FIXTURE_H
#define KS_TEST_JOINTSIM_FIXTURE_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "drive.h"
#include "ks_cia.h"
#include "ks_counts.h"

#define CAP_MAX 16384
#define FX_NODE 3
#define FX_VMAX 2.0   /* rad/s */
#define FX_TAU 0.02   /* s */

typedef struct {
    ks_can_frame f[CAP_MAX];
    uint32_t t[CAP_MAX]; /* time each frame was sent */
    int n;
    int refuse;          /* the bus refuses frames (send returns -1) */
} capture;

typedef struct {
    ks_drive d;
    capture cap;
    uint32_t t; /* us */
} fixture;

static inline int cap_send(void *ctx, const ks_can_frame *f)
{
    fixture *x = (fixture *)ctx;
    if (x->cap.refuse) return -1;
    assert_true(x->cap.n < CAP_MAX);
    x->cap.f[x->cap.n] = *f;
    x->cap.t[x->cap.n] = x->t;
    x->cap.n++;
    return 0;
}

static inline double fx_counts_per_rad(void) { return (double)KS_COUNTS_PER_RAD; }

/* vmax of the fixture drive in counts/s */
static inline double fx_vmax_counts(void) { return FX_VMAX * fx_counts_per_rad(); }

static inline void fx_config(ks_drive_config *c, uint8_t node, double tau)
{
    memset(c, 0, sizeof *c);
    c->node = node;
    c->max_velocity = FX_VMAX;
    c->lower = -6.283185307179586;
    c->upper = 6.283185307179586;
    c->tau = tau;
    c->seed = 7;
}

static inline void fx_init_at(fixture *x, const ks_drive_config *c, uint32_t t)
{
    memset(&x->cap, 0, sizeof x->cap);
    x->t = t;
    ks_can_tx tx = {.send = cap_send, .ctx = x};
    ks_drive_init(&x->d, c, tx, x->t);
}

static inline void fx_init_cfg(fixture *x, const ks_drive_config *c) { fx_init_at(x, c, 1000); }

static inline void fx_init_tau(fixture *x, double tau)
{
    ks_drive_config c;
    fx_config(&c, FX_NODE, tau);
    fx_init_cfg(x, &c);
}

static inline void fx_init(fixture *x) { fx_init_tau(x, FX_TAU); }

static inline void fx_clear(fixture *x) { x->cap.n = 0; }

static inline void fx_frame(fixture *x, const ks_can_frame *f) { ks_drive_on_frame(&x->d, f, x->t); }

/* advances the clock by dt_us in steps of at most step_us, calling ks_drive_advance at each */
static inline void fx_run(fixture *x, uint32_t dt_us, uint32_t step_us)
{
    uint32_t end = x->t + dt_us;
    while (x->t != end) {
        uint32_t s = end - x->t < step_us ? end - x->t : step_us;
        x->t += s;
        ks_drive_advance(&x->d, x->t);
    }
}

static inline int fx_count_id(const fixture *x, uint32_t id)
{
    int n = 0;
    for (int i = 0; i < x->cap.n; i++) n += x->cap.f[i].id == id;
    return n;
}

static inline void fx_nmt(fixture *x, uint8_t cmd, uint8_t node)
{
    ks_can_frame f;
    ks_enc_nmt(&f, cmd, node);
    fx_frame(x, &f);
}

/* one SYNC; returns the number of TPDO1 frames it produced (0 or 1), the last one decoded into *p */
static inline int fx_sync(fixture *x, ks_pdo *p)
{
    ks_can_frame f;
    ks_enc_sync(&f);
    int before = x->cap.n;
    fx_frame(x, &f);
    int got = 0;
    for (int i = before; i < x->cap.n; i++) {
        uint8_t node;
        ks_pdo q;
        if (ks_dec_pdo(&x->cap.f[i], KS_ID_TPDO1, &node, &q) == 0) {
            assert_int_equal(node, x->d.cfg.node);
            if (p != NULL) *p = q;
            got++;
        }
    }
    return got;
}

static inline void fx_rpdo(fixture *x, uint16_t cw, int32_t target)
{
    ks_pdo p = {.word = cw, .position = target};
    ks_can_frame f;
    ks_enc_pdo(&f, KS_ID_RPDO1, x->d.cfg.node, &p);
    fx_frame(x, &f);
}

/* sends an SDO request; returns the number of SDO responses (0 or 1), the response decoded into *r */
static inline int fx_sdo(fixture *x, uint8_t cmd, uint16_t index, uint8_t sub, uint32_t data, ks_sdo *r)
{
    ks_sdo s = {.command = cmd, .index = index, .subindex = sub, .data = data};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_RX, x->d.cfg.node, &s);
    int before = x->cap.n;
    fx_frame(x, &f);
    int got = 0;
    for (int i = before; i < x->cap.n; i++) {
        uint8_t node;
        ks_sdo q;
        if (ks_dec_sdo(&x->cap.f[i], KS_ID_SDO_TX, &node, &q) == 0) {
            assert_int_equal(node, x->d.cfg.node);
            if (r != NULL) *r = q;
            got++;
        }
    }
    return got;
}

/* expedited download of size bytes (1, 2, 4; 0: size not indicated): 0 when confirmed, else the abort code */
static inline uint32_t fx_write(fixture *x, uint16_t index, uint8_t sub, int size, uint32_t value)
{
    uint8_t cmd = (uint8_t)(size == 0 ? 0x22 : 0x23 | ((4 - size) << 2));
    ks_sdo r;
    assert_int_equal(fx_sdo(x, cmd, index, sub, value, &r), 1);
    assert_int_equal(r.index, index);
    assert_int_equal(r.subindex, sub);
    if (r.command == 0x80) return r.data;
    assert_int_equal(r.command, 0x60);
    assert_int_equal(r.data, 0);
    return 0;
}

/* expedited upload: 0 and *value, *size, or the abort code */
static inline uint32_t fx_read(fixture *x, uint16_t index, uint8_t sub, uint32_t *value, int *size)
{
    ks_sdo r;
    assert_int_equal(fx_sdo(x, 0x40, index, sub, 0, &r), 1);
    assert_int_equal(r.index, index);
    assert_int_equal(r.subindex, sub);
    if (r.command == 0x80) return r.data;
    assert_int_equal(r.command & 0xF3, 0x43); /* upload response, expedited, size indicated */
    int n = 4 - ((r.command >> 2) & 3);
    if (size != NULL) *size = n;
    if (value != NULL) *value = r.data;
    if (n < 4) assert_int_equal(r.data >> (8 * n), 0); /* unused bytes are zero */
    return 0;
}

static inline uint32_t fx_read_value(fixture *x, uint16_t index, uint8_t sub)
{
    uint32_t v = 0;
    assert_int_equal(fx_read(x, index, sub, &v, NULL), 0);
    return v;
}

/* operational, CSP, Operation enabled, holding the current position */
static inline void fx_enable(fixture *x)
{
    fx_nmt(x, KS_NMT_START, 0);
    assert_int_equal(fx_write(x, 0x6060, 0, 1, KS_DRIVE_MODE_CSP), 0);
    int32_t here = ks_drive_position(&x->d);
    fx_rpdo(x, 0x06, here);
    fx_rpdo(x, 0x07, here);
    fx_rpdo(x, 0x0F, here);
    assert_int_equal(x->d.state, KS_DS_OPERATION_ENABLED);
}

#endif
