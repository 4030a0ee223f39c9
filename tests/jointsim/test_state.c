/* CiA 402 drive state machine of the simulated drive: every state x every controlword command, the state
 * and statusword each yields (seen in TPDO1 at SYNC), fault reset on the 0 -> 1 edge of bit 7, the
 * automatic transitions, faults from every state. Expectations are written from the CiA 402 tables. */
#include "fixture.h"

static fixture X;

enum { DV, QS, SD, SO, EN }; /* disable voltage, quick stop, shutdown, switch on, enable operation */

/* the command of each controlword low nibble (bit 7 clear), from the CiA 402 command coding */
static const int command_of[16] = {
    /* 0000 */ DV, /* 0001 */ DV, /* 0010 */ QS, /* 0011 */ QS,
    /* 0100 */ DV, /* 0101 */ DV, /* 0110 */ SD, /* 0111 */ SO,
    /* 1000 */ DV, /* 1001 */ DV, /* 1010 */ QS, /* 1011 */ QS,
    /* 1100 */ DV, /* 1101 */ DV, /* 1110 */ SD, /* 1111 */ EN,
};

/* statusword of each state in CSP with voltage applied and remote on (CiA 402 state coding + bits 4, 9, 12) */
static uint16_t statusword_of(ks_drive_state s)
{
    switch (s) {
    case KS_DS_SWITCH_ON_DISABLED: return 0x0250;
    case KS_DS_READY_TO_SWITCH_ON: return 0x0231;
    case KS_DS_SWITCHED_ON: return 0x0233;
    case KS_DS_OPERATION_ENABLED: return 0x1237;
    case KS_DS_QUICK_STOP_ACTIVE: return 0x0217;
    case KS_DS_FAULT_REACTION_ACTIVE: return 0x021F;
    case KS_DS_FAULT: return 0x0218;
    default: return 0xFFFF;
    }
}

/* the CiA 402 masks: x0xx 0000 / x1xx 0000 / x01x 0001 / x01x 0011 / x01x 0111 / x00x 0111 / x0xx 1111 / x0xx 1000 */
static int coding_matches(ks_drive_state s, uint16_t sw)
{
    switch (s) {
    case KS_DS_NOT_READY: return (sw & 0x4F) == 0x00;
    case KS_DS_SWITCH_ON_DISABLED: return (sw & 0x4F) == 0x40;
    case KS_DS_READY_TO_SWITCH_ON: return (sw & 0x6F) == 0x21;
    case KS_DS_SWITCHED_ON: return (sw & 0x6F) == 0x23;
    case KS_DS_OPERATION_ENABLED: return (sw & 0x6F) == 0x27;
    case KS_DS_QUICK_STOP_ACTIVE: return (sw & 0x6F) == 0x07;
    case KS_DS_FAULT_REACTION_ACTIVE: return (sw & 0x4F) == 0x0F;
    case KS_DS_FAULT: return (sw & 0x4F) == 0x08;
    }
    return 0;
}

#define NSTATES 7
static const ks_drive_state states[NSTATES] = {
    KS_DS_SWITCH_ON_DISABLED, KS_DS_READY_TO_SWITCH_ON, KS_DS_SWITCHED_ON, KS_DS_OPERATION_ENABLED,
    KS_DS_QUICK_STOP_ACTIVE, KS_DS_FAULT_REACTION_ACTIVE, KS_DS_FAULT};

/* next state of each state under each command (transition numbers of CiA 402 in the comments) */
static const ks_drive_state next_state[NSTATES][5] = {
    /* SOD:  DV, QS stay; SD 2 */
    {KS_DS_SWITCH_ON_DISABLED, KS_DS_SWITCH_ON_DISABLED, KS_DS_READY_TO_SWITCH_ON, KS_DS_SWITCH_ON_DISABLED,
     KS_DS_SWITCH_ON_DISABLED},
    /* RTSO: DV 7, QS 7, SD stays, SO 3, EN 3+4 */
    {KS_DS_SWITCH_ON_DISABLED, KS_DS_SWITCH_ON_DISABLED, KS_DS_READY_TO_SWITCH_ON, KS_DS_SWITCHED_ON,
     KS_DS_OPERATION_ENABLED},
    /* SO:   DV 10, QS 10, SD 6, SO stays, EN 4 */
    {KS_DS_SWITCH_ON_DISABLED, KS_DS_SWITCH_ON_DISABLED, KS_DS_READY_TO_SWITCH_ON, KS_DS_SWITCHED_ON,
     KS_DS_OPERATION_ENABLED},
    /* OE:   DV 9, QS 11, SD 8, SO (disable operation) 5, EN stays */
    {KS_DS_SWITCH_ON_DISABLED, KS_DS_QUICK_STOP_ACTIVE, KS_DS_READY_TO_SWITCH_ON, KS_DS_SWITCHED_ON,
     KS_DS_OPERATION_ENABLED},
    /* QSA:  DV 12; no 16 with quick stop option code 2 */
    {KS_DS_SWITCH_ON_DISABLED, KS_DS_QUICK_STOP_ACTIVE, KS_DS_QUICK_STOP_ACTIVE, KS_DS_QUICK_STOP_ACTIVE,
     KS_DS_QUICK_STOP_ACTIVE},
    /* FRA:  no command acts */
    {KS_DS_FAULT_REACTION_ACTIVE, KS_DS_FAULT_REACTION_ACTIVE, KS_DS_FAULT_REACTION_ACTIVE,
     KS_DS_FAULT_REACTION_ACTIVE, KS_DS_FAULT_REACTION_ACTIVE},
    /* FAULT: only fault reset acts */
    {KS_DS_FAULT, KS_DS_FAULT, KS_DS_FAULT, KS_DS_FAULT, KS_DS_FAULT},
};

/* a fresh operational drive in CSP, brought to state s by the controlword path (no time passes) */
static void reach(ks_drive_state s, int by_sdo)
{
    fx_init(&X);
    fx_nmt(&X, KS_NMT_START, 0);
    assert_int_equal(fx_write(&X, 0x6060, 0, 1, 8), 0);
    uint16_t path[3];
    int n = 0;
    switch (s) {
    case KS_DS_READY_TO_SWITCH_ON: path[n++] = 0x06; break;
    case KS_DS_SWITCHED_ON: path[n++] = 0x06, path[n++] = 0x07; break;
    case KS_DS_OPERATION_ENABLED:
    case KS_DS_QUICK_STOP_ACTIVE: path[n++] = 0x06, path[n++] = 0x07, path[n++] = 0x0F; break;
    default: break;
    }
    for (int i = 0; i < n; i++) {
        if (by_sdo)
            assert_int_equal(fx_write(&X, 0x6040, 0, 2, path[i]), 0);
        else
            fx_rpdo(&X, path[i], 0);
    }
    if (s == KS_DS_QUICK_STOP_ACTIVE) fx_rpdo(&X, 0x02, 0);
    if (s == KS_DS_FAULT_REACTION_ACTIVE || s == KS_DS_FAULT) ks_drive_inject_fault(&X.d, X.t);
    if (s == KS_DS_FAULT) {
        X.t += 1000;
        ks_drive_advance(&X.d, X.t);
    }
    assert_int_equal(X.d.state, s);
}

static uint16_t tpdo_statusword(void)
{
    ks_pdo p;
    assert_int_equal(fx_sync(&X, &p), 1);
    return p.word;
}

static void every_state_every_controlword(void **state)
{
    (void)state;
    for (int si = 0; si < NSTATES; si++) {
        for (int by_sdo = 0; by_sdo < 2; by_sdo++) {
            for (uint16_t nib = 0; nib < 16; nib++) {
                /* bits 4..6 and 8..15 (operation mode specific, halt, manufacturer) do not select a command */
                const uint16_t extra[] = {0x0000, 0x0070, 0xFF00};
                for (size_t e = 0; e < sizeof extra / sizeof extra[0]; e++) {
                    reach(states[si], by_sdo);
                    uint16_t before = tpdo_statusword();
                    assert_int_equal(before, statusword_of(states[si]));
                    assert_true(coding_matches(states[si], before));
                    uint16_t cw = (uint16_t)(nib | extra[e]);
                    if (by_sdo)
                        assert_int_equal(fx_write(&X, 0x6040, 0, 2, cw), 0);
                    else
                        fx_rpdo(&X, cw, 0);
                    ks_drive_state want = next_state[si][command_of[nib]];
                    assert_int_equal(X.d.state, want);
                    uint16_t sw = tpdo_statusword();
                    assert_int_equal(sw, statusword_of(want));
                    assert_true(coding_matches(want, sw));
                    assert_int_equal(ks_drive_statusword(&X.d), sw);
                    assert_int_equal(fx_read_value(&X, 0x6041, 0), sw);
                }
            }
        }
    }
}

/* a controlword with bit 7 set is a fault reset: no other command acts, in any state */
static void bit7_blocks_other_commands(void **state)
{
    (void)state;
    for (int si = 0; si < 5; si++) {
        for (uint16_t nib = 0; nib < 16; nib++) {
            reach(states[si], 0);
            fx_rpdo(&X, (uint16_t)(0x80 | nib), 0);
            assert_int_equal(X.d.state, states[si]);
        }
    }
}

static void fault_reset_on_rising_edge(void **state)
{
    (void)state;
    /* 0 -> 1 edge: FAULT -> SOD (15) */
    reach(KS_DS_FAULT, 0);
    fx_rpdo(&X, 0x00, 0);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    fx_rpdo(&X, 0x80, 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    assert_int_equal(tpdo_statusword(), 0x0250);
    /* then the ordinary path to operation enabled again */
    fx_rpdo(&X, 0x06, 0);
    fx_rpdo(&X, 0x0F, 0);
    assert_int_equal(X.d.state, KS_DS_OPERATION_ENABLED);

    /* bit 7 already set when the fault came: no edge, no reset, until it goes 0 and back to 1 */
    reach(KS_DS_OPERATION_ENABLED, 0);
    fx_rpdo(&X, 0x8F, 0);
    assert_int_equal(X.d.state, KS_DS_OPERATION_ENABLED);
    ks_drive_inject_fault(&X.d, X.t);
    X.t += 1000;
    ks_drive_advance(&X.d, X.t);
    fx_rpdo(&X, 0x80, 0);
    fx_rpdo(&X, 0x8F, 0);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    fx_rpdo(&X, 0x0F, 0);
    assert_int_equal(X.d.state, KS_DS_FAULT);
    fx_rpdo(&X, 0x8F, 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    /* holding bit 7 does nothing more; the next command needs bit 7 clear */
    fx_rpdo(&X, 0x86, 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    fx_rpdo(&X, 0x06, 0);
    assert_int_equal(X.d.state, KS_DS_READY_TO_SWITCH_ON);

    /* by SDO too, and the edge is shared between SDO and RPDO writes */
    reach(KS_DS_FAULT, 1);
    assert_int_equal(fx_write(&X, 0x6040, 0, 2, 0x80), 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    reach(KS_DS_FAULT, 0);
    assert_int_equal(fx_write(&X, 0x6040, 0, 2, 0x80), 0);
    fx_rpdo(&X, 0x80, 0);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    assert_int_equal(X.d.error_register, 0);
    assert_int_equal(fx_read_value(&X, 0x603F, 0), 0);

    /* fault reaction active ignores the fault reset; FAULT follows at the next time step */
    reach(KS_DS_FAULT_REACTION_ACTIVE, 0);
    fx_rpdo(&X, 0x80, 0);
    assert_int_equal(X.d.state, KS_DS_FAULT_REACTION_ACTIVE);
    X.t += 1;
    ks_drive_advance(&X.d, X.t);
    assert_int_equal(X.d.state, KS_DS_FAULT);
}

static void automatic_transitions(void **state)
{
    (void)state;
    /* quick stop active -> SOD once the drive has stopped (12) */
    reach(KS_DS_QUICK_STOP_ACTIVE, 0);
    assert_int_equal(tpdo_statusword(), 0x0217);
    X.t += 1000;
    assert_int_equal(tpdo_statusword(), 0x0250);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    /* fault reaction active -> FAULT (14) */
    reach(KS_DS_FAULT_REACTION_ACTIVE, 0);
    assert_int_equal(tpdo_statusword(), 0x021F);
    X.t += 1000;
    assert_int_equal(tpdo_statusword(), 0x0218);
    /* no time, no transition */
    reach(KS_DS_QUICK_STOP_ACTIVE, 0);
    ks_drive_advance(&X.d, X.t);
    assert_int_equal(X.d.state, KS_DS_QUICK_STOP_ACTIVE);
}

static void fault_from_every_state(void **state)
{
    (void)state;
    for (int si = 0; si < 5; si++) {
        reach(states[si], 0);
        ks_drive_inject_fault(&X.d, X.t);
        assert_int_equal(X.d.state, KS_DS_FAULT_REACTION_ACTIVE);
        X.t += 1000;
        ks_drive_advance(&X.d, X.t);
        assert_int_equal(X.d.state, KS_DS_FAULT);
        assert_int_equal(tpdo_statusword(), 0x0218);
    }
}

static void mode_display_and_statusword_bits(void **state)
{
    (void)state;
    /* operation enabled without CSP: statusword bit 12 clear ("target position ignored") */
    fx_init(&X);
    fx_nmt(&X, KS_NMT_START, 0);
    fx_rpdo(&X, 0x06, 0);
    fx_rpdo(&X, 0x0F, 0);
    assert_int_equal(X.d.state, KS_DS_OPERATION_ENABLED);
    assert_int_equal(tpdo_statusword(), 0x0237);
    assert_int_equal(fx_write(&X, 0x6060, 0, 1, 8), 0);
    assert_int_equal(tpdo_statusword(), 0x1237);
    /* a warning (EMCY without fault) sets bit 7 in a non-fault state */
    ks_drive_inject_emcy(&X.d, 0x4210, 0, X.t);
    assert_int_equal(tpdo_statusword(), 0x12B7);
    ks_drive_restore(&X.d, X.t);
    assert_int_equal(tpdo_statusword(), 0x1237);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_state_every_controlword), cmocka_unit_test(bit7_blocks_other_commands),
        cmocka_unit_test(fault_reset_on_rising_edge),    cmocka_unit_test(automatic_transitions),
        cmocka_unit_test(fault_from_every_state),        cmocka_unit_test(mode_display_and_statusword_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
