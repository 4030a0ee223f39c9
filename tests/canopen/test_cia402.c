/* CiA 402: statusword decoding against the profile's state table, the controlword for every state,
 * the walk to Operation Enabled and back against a drive-side model, the fault reset edge, RPDO1 frames. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "co_fake.h"

static co_bus bus;
static ks_canopen co;

/* CiA 402 statusword table: state = (sw & mask) == value */
static const struct {
    uint16_t mask, value;
    ks_402_state state;
} sw_table[] = {
    {0x4F, 0x00, KS_402_NOT_READY},          {0x4F, 0x40, KS_402_SWITCH_ON_DISABLED},
    {0x6F, 0x21, KS_402_READY_TO_SWITCH_ON}, {0x6F, 0x23, KS_402_SWITCHED_ON},
    {0x6F, 0x27, KS_402_OPERATION_ENABLED},  {0x6F, 0x07, KS_402_QUICK_STOP_ACTIVE},
    {0x4F, 0x0F, KS_402_FAULT_REACTION_ACTIVE}, {0x4F, 0x08, KS_402_FAULT},
};
#define N_SW ((int)(sizeof sw_table / sizeof sw_table[0]))

/* A typical statusword of each state (voltage enabled, remote). */
static uint16_t sw_of(ks_402_state s)
{
    static const uint16_t sw[] = {0x0000, 0x0250, 0x0231, 0x0233, 0x0237, 0x0217, 0x021F, 0x0218};
    return sw[s];
}

static void test_decode_table(void **state)
{
    (void)state;
    for (uint32_t sw = 0; sw <= 0xFFFF; sw++) {
        int hits = 0;
        ks_402_state want = (sw & 0x08) ? KS_402_FAULT : KS_402_UNKNOWN; /* bit 3: a fault, whatever else */
        for (int i = 0; i < N_SW; i++)
            if ((sw & sw_table[i].mask) == sw_table[i].value) {
                hits++;
                want = sw_table[i].state;
            }
        assert_true(hits <= 1);
        assert_int_equal(ks_402_decode((uint16_t)sw), want);
    }
    for (int s = KS_402_NOT_READY; s <= KS_402_FAULT; s++)
        assert_int_equal(ks_402_decode(sw_of((ks_402_state)s)), s);
}

static void test_controlword_table(void **state)
{
    (void)state;
    static const struct {
        ks_402_state s;
        uint16_t enable, disable;
    } t[] = {
        {KS_402_NOT_READY, 0x00, 0x00},          /* automatic transition 1: command nothing */
        {KS_402_SWITCH_ON_DISABLED, 0x06, 0x00}, /* 2 shutdown */
        {KS_402_READY_TO_SWITCH_ON, 0x07, 0x00}, /* 3 switch on / 7 disable voltage */
        {KS_402_SWITCHED_ON, 0x0F, 0x06},        /* 4 enable operation / 6 shutdown */
        {KS_402_OPERATION_ENABLED, 0x0F, 0x07},  /* stay / 5 disable operation */
        {KS_402_QUICK_STOP_ACTIVE, 0x02, 0x02},  /* keep the quick stop until the drive leaves */
        {KS_402_FAULT_REACTION_ACTIVE, 0x00, 0x00},
        {KS_402_FAULT, 0x06, 0x00},              /* no reset asked */
        {KS_402_UNKNOWN, 0x00, 0x00},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        assert_int_equal(ks_402_controlword(t[i].s, true, false, 0), t[i].enable);
        assert_int_equal(ks_402_controlword(t[i].s, false, false, 0), t[i].disable);
        if (t[i].s != KS_402_FAULT) /* a reset request only matters in FAULT */
            assert_int_equal(ks_402_controlword(t[i].s, true, true, 0), t[i].enable);
        assert_non_null(ks_402_name(t[i].s));
    }
    assert_int_equal(ks_402_controlword(KS_402_FAULT, true, true, 0x06), 0x80);
    assert_int_equal(ks_402_controlword(KS_402_FAULT, false, true, 0x00), 0x80);
    assert_int_equal(ks_402_controlword(KS_402_FAULT, true, true, 0x80), 0x06);
    assert_int_equal(ks_402_controlword(KS_402_FAULT, false, true, 0x80), 0x00);
}

/* Drive side of CiA 402: the state after controlword cw (previous prev) in state s. */
static ks_402_state drive_next(ks_402_state s, uint16_t cw, uint16_t prev)
{
    int shutdown = (cw & 0x87) == 0x06, switch_on = (cw & 0x8F) == 0x07, enable_op = (cw & 0x8F) == 0x0F;
    int disable_voltage = (cw & 0x82) == 0x00, quick_stop = (cw & 0x86) == 0x02;
    switch (s) {
    case KS_402_NOT_READY: return KS_402_SWITCH_ON_DISABLED;                          /* 1 */
    case KS_402_SWITCH_ON_DISABLED: return shutdown ? KS_402_READY_TO_SWITCH_ON : s;  /* 2 */
    case KS_402_READY_TO_SWITCH_ON:
        if (switch_on) return KS_402_SWITCHED_ON;                                     /* 3 */
        if (enable_op) return KS_402_OPERATION_ENABLED;                               /* 3 + 4 */
        return (disable_voltage || quick_stop) ? KS_402_SWITCH_ON_DISABLED : s;       /* 7 */
    case KS_402_SWITCHED_ON:
        if (enable_op) return KS_402_OPERATION_ENABLED;                               /* 4 */
        if (shutdown) return KS_402_READY_TO_SWITCH_ON;                               /* 6 */
        return (disable_voltage || quick_stop) ? KS_402_SWITCH_ON_DISABLED : s;       /* 10 */
    case KS_402_OPERATION_ENABLED:
        if (switch_on) return KS_402_SWITCHED_ON;                                     /* 5 */
        if (shutdown) return KS_402_READY_TO_SWITCH_ON;                               /* 8 */
        if (disable_voltage) return KS_402_SWITCH_ON_DISABLED;                        /* 9 */
        return quick_stop ? KS_402_QUICK_STOP_ACTIVE : s;                             /* 11 */
    case KS_402_QUICK_STOP_ACTIVE: /* option code 2: the ramp ends, then switch on disabled */
        return quick_stop ? KS_402_SWITCH_ON_DISABLED : s;                            /* 12 */
    case KS_402_FAULT_REACTION_ACTIVE: return KS_402_FAULT;                           /* 14 */
    case KS_402_FAULT: return ((cw & 0x80) && !(prev & 0x80)) ? KS_402_SWITCH_ON_DISABLED : s; /* 15 */
    default: return s;
    }
}

/* Runs periods of RPDO -> drive model -> TPDO on drive 1; returns the controlwords sent. */
static int walk(ks_402_state from, bool enable, bool fault_reset, int periods, uint16_t *cws, ks_402_state *end)
{
    co_configured(&co, &bus, 1, 0);
    ks_402_state s = from;
    uint16_t prev = 0;
    int32_t target = 123;
    ks_can_frame f = co_tpdo(1, sw_of(s), 123);
    ks_co_on_frame(&co, &f, 0);
    for (int p = 0; p < periods; p++) {
        assert_int_equal(ks_co_send_rpdo(&co, &target, enable, fault_reset), 0);
        const ks_can_frame *r = &bus.sent[bus.n_sent - 1];
        cws[p] = (uint16_t)(r->data[0] | (r->data[1] << 8));
        s = drive_next(s, cws[p], prev);
        prev = cws[p];
        f = co_tpdo(1, sw_of(s), 123);
        ks_co_on_frame(&co, &f, 0);
    }
    *end = s;
    return periods;
}

static void test_walk_to_enabled(void **state)
{
    (void)state;
    uint16_t cw[8];
    ks_402_state end;
    walk(KS_402_SWITCH_ON_DISABLED, true, false, 5, cw, &end);
    const uint16_t up[5] = {0x06, 0x07, 0x0F, 0x0F, 0x0F};
    assert_memory_equal(cw, up, sizeof up);
    assert_int_equal(end, KS_402_OPERATION_ENABLED);
    for (int s = KS_402_NOT_READY; s <= KS_402_OPERATION_ENABLED; s++) { /* every state on the way up */
        walk((ks_402_state)s, true, false, 5, cw, &end);
        assert_int_equal(end, KS_402_OPERATION_ENABLED);
    }
    walk(KS_402_QUICK_STOP_ACTIVE, true, false, 5, cw, &end); /* stop completes, then up again */
    assert_int_equal(cw[0], 0x02);
    assert_int_equal(end, KS_402_OPERATION_ENABLED);
    walk(KS_402_FAULT, true, false, 6, cw, &end); /* no reset asked: stays in fault */
    assert_int_equal(end, KS_402_FAULT);
    walk(KS_402_FAULT_REACTION_ACTIVE, true, true, 6, cw, &end); /* reaction ends, reset, then up */
    const uint16_t fra[6] = {0x00, 0x80, 0x06, 0x07, 0x0F, 0x0F};
    assert_memory_equal(cw, fra, sizeof fra);
    assert_int_equal(end, KS_402_OPERATION_ENABLED);
}

static void test_walk_down(void **state)
{
    (void)state;
    uint16_t cw[6];
    ks_402_state end;
    walk(KS_402_OPERATION_ENABLED, false, false, 5, cw, &end);
    const uint16_t down[5] = {0x07, 0x06, 0x00, 0x00, 0x00};
    assert_memory_equal(cw, down, sizeof down);
    assert_int_equal(end, KS_402_SWITCH_ON_DISABLED);
    for (int s = KS_402_NOT_READY; s <= KS_402_FAULT; s++) {
        walk((ks_402_state)s, false, false, 5, cw, &end);
        assert_int_equal(end, s >= KS_402_FAULT_REACTION_ACTIVE ? KS_402_FAULT : KS_402_SWITCH_ON_DISABLED);
    }
}

/* A fault reset is one 0 -> 1 edge of bit 7: 0x80 once, then bit 7 clear (0x06), then a new edge. */
static void test_fault_reset_edge(void **state)
{
    (void)state;
    co_configured(&co, &bus, 2, 0);
    int32_t target[2] = {0, 0};
    ks_can_frame f = co_tpdo(1, 0x0218, 0);
    ks_co_on_frame(&co, &f, 0);
    f = co_tpdo(2, 0x0237, 0);
    ks_co_on_frame(&co, &f, 0);
    const uint16_t want1[] = {0x80, 0x06, 0x80, 0x06};
    for (int p = 0; p < 4; p++) {
        ks_co_send_rpdo(&co, target, true, true);
        const ks_can_frame *r1 = &bus.sent[bus.n_sent - 2], *r2 = &bus.sent[bus.n_sent - 1];
        assert_int_equal(r1->data[0] | (r1->data[1] << 8), want1[p]); /* drive 1 still in FAULT */
        assert_int_equal(r2->data[0] | (r2->data[1] << 8), 0x0F);     /* drive 2 untouched by the reset */
    }
    ks_co_send_rpdo(&co, target, true, false);
    assert_int_equal(bus.sent[bus.n_sent - 2].data[0], 0x06);
    ks_co_send_rpdo(&co, target, false, true);
    assert_int_equal(bus.sent[bus.n_sent - 2].data[0], 0x80);
    ks_co_send_rpdo(&co, target, false, false);
    assert_int_equal(bus.sent[bus.n_sent - 2].data[0], 0x00);
}

static void test_rpdo_frames(void **state)
{
    (void)state;
    ks_co_config c = co_test_config();
    co_bus_init(&bus, 3);
    assert_int_equal(ks_co_init(&co, &bus.tx, 3, &c), 0);
    int32_t target[3] = {0x12345678, -2, 0};
    assert_int_equal(ks_co_send_rpdo(&co, target, true, false), -1); /* not configured: nothing */
    assert_int_equal(bus.n_sent, 0);
    ks_co_configure(&co, 0);
    co_bus_pump(&bus, &co, 0);
    ks_can_frame f = co_tpdo(2, 0x0233, 0);
    ks_co_on_frame(&co, &f, 0);
    int n = bus.n_sent;
    assert_int_equal(ks_co_send_rpdo(&co, target, true, false), 0);
    assert_int_equal(bus.n_sent, n + 3);
    const uint8_t d1[6] = {0x00, 0x00, 0x78, 0x56, 0x34, 0x12}; /* not ready (no TPDO yet): 0x0000 */
    const uint8_t d2[6] = {0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF}; /* switched on -> enable operation */
    for (int j = 0; j < 3; j++) {
        assert_int_equal(bus.sent[n + j].id, 0x201u + (uint32_t)j);
        assert_int_equal(bus.sent[n + j].dlc, 6);
    }
    assert_memory_equal(bus.sent[n].data, d1, 6);
    assert_memory_equal(bus.sent[n + 1].data, d2, 6);
    assert_int_equal(co.drive[1].controlword, 0x0F);
    bus.refuse = true;
    assert_int_equal(ks_co_send_rpdo(&co, target, true, false), -1);
    assert_int_equal(co.tx_errors, 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decode_table),     cmocka_unit_test(test_controlword_table),
        cmocka_unit_test(test_walk_to_enabled),  cmocka_unit_test(test_walk_down),
        cmocka_unit_test(test_fault_reset_edge), cmocka_unit_test(test_rpdo_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
