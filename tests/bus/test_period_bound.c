/* ks_can_period_bound (firmware/bus/ks_can.h), the frames a port drops once their period has ended:
 * SYNC and RPDO1 of nodes 1..24, by their kinsync.dbc names, and no other standard id. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "ks_can.h"

static void test_sync_and_rpdo1_only(void **state)
{
    (void)state;
    assert_true(ks_can_period_bound(KS_ID_SYNC));
    for (uint32_t node = 1; node <= KS_BUS_MAX_NODE; node++) {
        assert_true(ks_can_period_bound(KS_ID_RPDO1 + node));   /* RPDO1_n */
        assert_false(ks_can_period_bound(KS_ID_EMCY + node));   /* EMCY_n: the drives' */
        assert_false(ks_can_period_bound(KS_ID_TPDO1 + node));
        assert_false(ks_can_period_bound(KS_ID_SDO_RX + node)); /* SDO_RX_n: configuration */
        assert_false(ks_can_period_bound(KS_ID_SDO_TX + node));
        assert_false(ks_can_period_bound(KS_ID_HEARTBEAT + node));
    }
    const uint32_t not_bound[] = {KS_ID_NMT, KS_ID_LINK_COMMAND, KS_ID_LINK_TASK, KS_ID_LINK_POSE_X,
                                  KS_ID_LINK_POSE_Y, KS_ID_LINK_POSE_Z, KS_ID_LINK_POSE_STAMP,
                                  KS_ID_FW_STATUS, KS_ID_FW_EE, KS_ID_FW_LOOP, KS_ID_FW_FAULT};
    for (size_t i = 0; i < sizeof not_bound / sizeof not_bound[0]; i++) assert_false(ks_can_period_bound(not_bound[i]));
    unsigned bound = 0;
    for (uint32_t id = 0; id < 0x800u; id++) bound += ks_can_period_bound(id);
    assert_int_equal(bound, 1 + KS_BUS_MAX_NODE); /* RPDO1 of node 0 (0x200) and of node 25 are not frames */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sync_and_rpdo1_only),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
