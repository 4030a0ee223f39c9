/* The app loop end to end on an in-memory bus: configuration, enable, the reach to a grasp, and each
 * fault path of docs/firmware.md ("Hold and fault reasons") (silent drive, lost heartbeat, drive fault, EMCY, stale target,
 * malformed frames), with simulated CiA 402 drives. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ks_counts.h"
#include "ks_math.h"
#include "ks_robots.h"
#include "rig_carry.h"

static loop_rig rig;

static void start_rig(void)
{
    assert_true(rig_start_carry(&rig, NULL));
    assert_true(rig.app.task_ok);
}

static int teardown(void **state)
{
    (void)state;
    rig_free(&rig);
    return 0;
}

static void test_reach(void **state)
{
    (void)state;
    start_rig();
    rig_run(&rig, 8000000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
    print_message("after 8 s: EE errors %g %g, loop %u us, periods %u, late %u\n", (double)rig.ee[0].err_norm,
                  (double)rig.ee[1].err_norm, rig.app.n.loop_time_us, rig.app.n.periods, rig.app.n.late_plans);
    for (int i = 0; i < 2; i++) assert_true(rig.ee[i].err_norm < 1e-3f); /* < 1 mm and < 1 mrad at L = 1 m */
    /* independent of the app's telemetry: the drives' own positions put the EEs on the grasp poses */
    const ks_model *m = ks_robot_find("dual_arm_13");
    float q[13];
    for (int j = 0; j < 13; j++) q[j] = ks_from_counts(ks_drive_position(&rig.drive[j]), 0);
    ks_kin want, got;
    ks_fk(m, rig_carry_goal, &want);
    ks_fk(m, q, &got);
    for (int i = 0; i < 2; i++) {
        float dp[3], rel[9], rv[3];
        for (int k = 0; k < 3; k++) dp[k] = got.ee[i].p[k] - want.ee[i].p[k];
        ks_rot_mul_bt(got.ee[i].r, want.ee[i].r, rel);
        ks_rot_log(rel, rv);
        assert_true(ks_norm(dp, 3) < 1e-3f);
        assert_true(ks_norm(rv, 3) < 1e-3f);
    }
}

/* last RPDO target sent to node since log index from */
static int rpdo_targets_constant(unsigned from, uint8_t node)
{
    int32_t first = 0;
    int seen = 0;
    for (unsigned k = from; k < rig.n_log; k++) {
        ks_pdo p;
        uint8_t n;
        if (ks_dec_pdo(&rig.log[k].f, KS_ID_RPDO1, &n, &p) != 0 || n != node) continue;
        if (seen++ == 0) first = p.position;
        else if (p.position != first) return 0;
    }
    return seen > 0;
}

static void test_silent_drive(void **state)
{
    (void)state;
    start_rig();
    rig_run(&rig, 1000000u);
    uint32_t p0 = rig.app.n.periods;
    ks_drive_set_silence(&rig.drive[4], 1);
    while (rig.app.state == KS_LINK_STATE_RUN && rig.app.n.periods < p0 + 10) rig_run(&rig, 1000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    assert_true(rig.app.n.periods - p0 <= 3);
    assert_int_equal(rig.app.reason, KS_LINK_REASON_DRIVE_SILENT);
    assert_int_equal(rig.app.fault_node, 5);
    assert_int_equal(rig.last_fault.reason, KS_LINK_REASON_DRIVE_SILENT);
    unsigned from = rig.n_log;
    rig_run(&rig, 500000u);
    assert_true(rpdo_targets_constant(from, 5)); /* no command moves it afterwards */
    rig_send_command(&rig, KS_LINK_CMD_START);   /* refused while the drive is silent */
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    ks_drive_restore(&rig.drive[4], rig.now_us);
    rig_run(&rig, 100000u);
    rig_send_command(&rig, KS_LINK_CMD_START);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
}

/* The last line of defence: the planner's state corrupted (its previous command NaN, then far
 * outside a joint's limits) makes it output what it promises never to. No such command reaches the
 * bus: HOLD planner_error, counted, and every drive keeps its last command. */
static void test_broken_planner_command(void **state)
{
    (void)state;
    const ks_model *m = ks_robot_find("dual_arm_13");
    const float corrupt[2] = {NAN, m->joints[5].upper + 0.5f};
    start_rig();
    for (int k = 0; k < 2; k++) {
        rig_run(&rig, 300000u);
        assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
        int32_t before[13];
        memcpy(before, rig.app.hold, sizeof before);
        uint32_t blocked = rig.app.n.commands_blocked;
        rig.app.pl.theta_cmd[5] = corrupt[k];
        unsigned from = rig.n_log;
        rig_run(&rig, 200000u);
        assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
        assert_int_equal(rig.app.reason, KS_LINK_REASON_PLANNER_ERROR);
        assert_int_equal(rig.app.n.commands_blocked, blocked + 1);
        for (uint8_t node = 1; node <= 13; node++) assert_true(rpdo_targets_constant(from, node));
        assert_memory_equal(rig.app.hold, before, sizeof before);
        rig_send_command(&rig, KS_LINK_CMD_START); /* the planner restarts from the measured positions */
        rig_run(&rig, 20000u);
    }
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
}

/* A foreign NMT stop: the drive stops its PDOs and reports "stopped" in its heartbeat. */
static void test_nmt_stopped(void **state)
{
    (void)state;
    start_rig();
    ks_can_frame f;
    ks_enc_nmt(&f, KS_NMT_STOP, 7);
    rig_send_raw(&rig, &f);
    rig_run(&rig, 100000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    assert_int_equal(rig.app.fault_node, 7);
    assert_true(rig.app.reason == KS_LINK_REASON_DRIVE_FAULT || rig.app.reason == KS_LINK_REASON_DRIVE_SILENT);
}

/* Heartbeats stop while the PDOs go on (a foreign SDO sets the drive's 0x1017 to 0). */
static void test_heartbeat_lost(void **state)
{
    (void)state;
    start_rig();
    ks_sdo s = {0x2B, 0x1017, 0, 0};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_RX, 9, &s);
    rig_send_raw(&rig, &f);
    rig_run(&rig, 240000u); /* the last heartbeat came at most 100 ms before: 350 ms timeout not yet passed */
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
    rig_run(&rig, 130000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    assert_int_equal(rig.app.reason, KS_LINK_REASON_HEARTBEAT_LOST);
    assert_int_equal(rig.app.fault_node, 9);
}

static void test_emcy_and_fault_reset(void **state)
{
    (void)state;
    start_rig();
    ks_drive_inject_emcy(&rig.drive[2], 0x2310, 1, rig.now_us);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    assert_int_equal(rig.app.fault_node, 3);
    assert_int_equal(rig.app.emcy_code, 0x2310);
    assert_int_equal(rig.last_fault.emcy_code, 0x2310);
    rig_send_command(&rig, KS_LINK_CMD_FAULT_RESET);
    rig_run(&rig, 200000u);
    assert_int_equal(ks_co_drive_state(&rig.app.co, 2), KS_402_OPERATION_ENABLED);
    rig_send_command(&rig, KS_LINK_CMD_START);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
}

/* A drive that reboots (NMT reset node from elsewhere): HOLD; a fault reset configures the drives
 * again, and start runs once more. */
static void test_drive_reboot(void **state)
{
    (void)state;
    start_rig();
    ks_can_frame f;
    ks_enc_nmt(&f, KS_NMT_RESET_NODE, 4);
    rig_send_raw(&rig, &f);
    rig_run(&rig, 100000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    assert_int_equal(rig.app.fault_node, 4);
    rig_send_command(&rig, KS_LINK_CMD_START);
    rig_run(&rig, 1000000u); /* its heartbeat is off again (0x1017 = 0 after a reboot): lost, too */
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD); /* refused: the drive is not configured */
    rig_send_command(&rig, KS_LINK_CMD_FAULT_RESET);
    assert_true(rig_run_until_state(&rig, KS_LINK_STATE_READY, 3000000u));
    rig_send_command(&rig, KS_LINK_CMD_START);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
}

/* After a drive fault the drive is re-enabled where it is, not at an older target. */
static void test_fault_reset_holds_measured(void **state)
{
    (void)state;
    start_rig();
    rig_run(&rig, 300000u); /* moving: the drive lags its command */
    ks_drive_inject_fault(&rig.drive[6], rig.now_us);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    int32_t at = ks_drive_position(&rig.drive[6]); /* stopped there by its fault reaction */
    unsigned from = rig.n_log;
    rig_send_command(&rig, KS_LINK_CMD_FAULT_RESET);
    rig_run(&rig, 200000u);
    assert_int_equal(ks_co_drive_state(&rig.app.co, 6), KS_402_OPERATION_ENABLED);
    assert_int_equal(ks_drive_position(&rig.drive[6]), at);
    for (unsigned k = from; k < rig.n_log; k++) {
        ks_pdo p;
        uint8_t n;
        if (ks_dec_pdo(&rig.log[k].f, KS_ID_RPDO1, &n, &p) == 0 && n == 7) {
            if (abs(p.position - at) > 0) print_message("RPDO to node 7: %d counts from where it is\n", p.position - at);
            assert_int_equal(p.position, at);
        }
    }
}

/* Shutdown leaves every drive out of Operation Enabled and out of NMT Operational. */
static void test_shutdown_safe(void **state)
{
    (void)state;
    start_rig();
    rig_run(&rig, 200000u);
    ks_app_shutdown(&rig.app, rig.now_us);
    rig_run(&rig, 1000u);
    for (int j = 0; j < 13; j++) {
        assert_true(rig.drive[j].state != KS_DS_OPERATION_ENABLED);
        assert_int_equal(rig.drive[j].nmt, KS_NMT_STATE_PREOP);
    }
}

/* Poses stop (a camera drop-out): HOLD on stale targets; they come back: RUN again by itself after
 * stale_resume_periods periods with usable poses. Without the resume, only start ends it; a hold for
 * another reason (the hold command) never ends by itself. */
static void test_stale_target(void **state)
{
    (void)state;
    start_rig();
    rig.host_sends_poses = false;
    rig_run(&rig, 300000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    assert_int_equal(rig.app.reason, KS_LINK_REASON_TARGET_STALE);
    rig.host_sends_poses = true;
    rig_run(&rig, 20000u); /* fresh for 2 periods or less: still held */
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
    assert_int_equal(rig.app.reason, KS_LINK_REASON_NONE);

    rig_send_command(&rig, KS_LINK_CMD_HOLD);
    rig_run(&rig, 100000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD); /* poses flow, but someone held it */

    rig.app.cfg.stale_resume_periods = 0;
    rig_send_command(&rig, KS_LINK_CMD_START);
    rig_run(&rig, 20000u);
    rig.host_sends_poses = false;
    rig_run(&rig, 300000u);
    assert_int_equal(rig.app.reason, KS_LINK_REASON_TARGET_STALE);
    rig.host_sends_poses = true;
    rig_run(&rig, 100000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_HOLD);
    rig_send_command(&rig, KS_LINK_CMD_START);
    rig_run(&rig, 50000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
}

static int watchdog_tests;
static void count_watchdog_test(void) { watchdog_tests++; }

/* KS_LINK_CMD_WATCHDOG_TEST: refused by a port without a watchdog, and while the robot runs under
 * control; outside RUN and HOLD the port's hook is called once. */
static void test_watchdog_test_command(void **state)
{
    (void)state;
    start_rig();
    uint32_t refused = rig.app.n.commands_refused;
    watchdog_tests = 0;
    rig_send_command(&rig, KS_LINK_CMD_WATCHDOG_TEST);
    rig_run(&rig, 20000u);
    assert_int_equal(rig.app.n.commands_refused, refused + 1); /* no hook */
    rig.app.cfg.watchdog_test = count_watchdog_test;
    rig_send_command(&rig, KS_LINK_CMD_WATCHDOG_TEST);
    rig_run(&rig, 20000u);
    assert_int_equal(rig.app.n.commands_refused, refused + 2); /* in RUN */
    assert_int_equal(watchdog_tests, 0);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
    rig_send_command(&rig, KS_LINK_CMD_STOP);
    rig_run(&rig, 20000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_READY);
    rig_send_command(&rig, KS_LINK_CMD_WATCHDOG_TEST);
    rig_run(&rig, 20000u);
    assert_int_equal(watchdog_tests, 1);
    assert_int_equal(rig.app.n.commands_refused, refused + 2);
}

static void test_malformed_burst(void **state)
{
    (void)state;
    start_rig();
    srand(5);
    uint32_t malformed0 = rig.app.n.rx_malformed, unknown0 = rig.app.n.rx_unknown;
    uint32_t dropped0 = ks_link_rx_dropped(&rig.app.rx);
    for (int k = 0; k < 300; k++) {
        ks_can_frame f;
        memset(&f, 0, sizeof f);
        switch (k % 3) {
        case 0: f.id = KS_ID_TPDO1 + 1u + (uint32_t)(k % 13); f.dlc = 3; break;  /* wrong length */
        case 1: f.id = 0x6F0u + (uint32_t)(k % 15); f.dlc = 8; break;             /* unknown id */
        default: f.id = KS_ID_LINK_POSE_Z; f.dlc = 8; f.data[0] = (uint8_t)k; break; /* a pose part out of order */
        }
        rig_send_raw(&rig, &f);
        if (k % 30 == 0) rig_run(&rig, 2000u);
    }
    rig_run(&rig, 200000u);
    assert_int_equal(rig.app.state, KS_LINK_STATE_RUN);
    assert_true(rig.app.n.rx_malformed - malformed0 >= 100);
    assert_true(rig.app.n.rx_unknown - unknown0 >= 100);
    assert_true(ks_link_rx_dropped(&rig.app.rx) - dropped0 >= 100);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_reach, teardown),
        cmocka_unit_test_teardown(test_watchdog_test_command, teardown),
        cmocka_unit_test_teardown(test_silent_drive, teardown),
        cmocka_unit_test_teardown(test_broken_planner_command, teardown),
        cmocka_unit_test_teardown(test_nmt_stopped, teardown),
        cmocka_unit_test_teardown(test_heartbeat_lost, teardown),
        cmocka_unit_test_teardown(test_emcy_and_fault_reset, teardown),
        cmocka_unit_test_teardown(test_drive_reboot, teardown),
        cmocka_unit_test_teardown(test_fault_reset_holds_measured, teardown),
        cmocka_unit_test_teardown(test_shutdown_safe, teardown),
        cmocka_unit_test_teardown(test_stale_target, teardown),
        cmocka_unit_test_teardown(test_malformed_burst, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
