/* Firmware telemetry -> PLANNER_STATUS and FAULTS, from scripted frames made with the firmware's encoders:
 * one message per period with the period's FW_STATUS, FW_EE and FW_LOOP values, NaN for EEs not
 * reported, a lost FW_LOOP, the unwrapped firmware clock, seq; FW_FAULT, EMCY and entry into FAULT. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "faults.hpp"
#include "gw_fixture.hpp"

extern "C" {
#include <cmocka.h>
}

namespace {

const int64_t H = 20000000;  // host time of the first frame

void test_planner_status_per_period(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    // READY: no FW_EE
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 0xFFFFF000u), H);
    g.on_can(gwt::loop_frame(800, 1, 2, 3), H + 100);
    // RUN, two EEs
    g.on_can(gwt::status_frame(KS_LINK_STATE_RUN, true, 0x00000F00u), H + 10000);
    g.on_can(gwt::ee_frame(1, false, 1.0f, 0.25f), H + 10100);
    g.on_can(gwt::ee_frame(0, true, 1.02f, 0.5f), H + 10200);
    g.on_can(gwt::loop_frame(1234, 5, 6, 7), H + 10300);
    // HOLD, EE 1 only, FW_LOOP lost: closed by the next FW_STATUS
    g.on_can(gwt::status_frame(KS_LINK_STATE_HOLD, true, 0x00003610u, KS_LINK_REASON_HEARTBEAT_LOST, 7), H + 20000);
    g.on_can(gwt::ee_frame(1, true, 1.65535f, 3.5f), H + 20100);
    g.on_can(gwt::status_frame(KS_LINK_STATE_HOLD, true, 0x00005D20u, KS_LINK_REASON_HEARTBEAT_LOST, 7), H + 30000);

    bool decoded;
    const auto m = cap.take<kinsync::ks_planner_status_t>("PLANNER_STATUS", &decoded);
    assert_true(decoded);
    assert_int_equal(m.size(), 3);
    for (size_t i = 0; i < m.size(); i++) {
        assert_int_equal(m[i].seq, static_cast<int32_t>(i));
        assert_int_equal(m[i].n_ees, 2);
        assert_true(m[i].task_ready && m[i].method_subbase && m[i].network);
    }
    assert_int_equal(m[0].state, KS_LINK_STATE_READY);
    assert_string_equal(m[0].state_name.c_str(), "ready");
    assert_int_equal(m[0].utime, H);
    assert_int_equal(m[0].fw_time_us, 0xFFFFF000ll);
    assert_true(std::isnan(m[0].err_norm[0]) && std::isnan(m[0].gain[1]) && !m[0].winner[0]);
    assert_int_equal(m[0].loop_time_us, 800);
    assert_int_equal(m[0].overruns, 1);
    assert_int_equal(m[0].fw_rx_dropped, 2);
    assert_int_equal(m[0].fw_poses_dropped, 3);

    assert_string_equal(m[1].state_name.c_str(), "run");
    assert_int_equal(m[1].fw_time_us, (1ll << 32) + 0xF00);  // past the wrap
    assert_true(m[1].err_norm[0] == 0.5f && m[1].err_norm[1] == 0.25f);
    assert_true(std::fabs(m[1].gain[0] - 1.02f) < 1e-5f && m[1].gain[1] == 1.0f);
    assert_true(m[1].winner[0] && !m[1].winner[1]);
    assert_int_equal(m[1].loop_time_us, 1234);
    assert_int_equal(m[1].fw_poses_dropped, 7);

    assert_string_equal(m[2].state_name.c_str(), "hold");
    assert_string_equal(m[2].reason_name.c_str(), "heartbeat_lost");
    assert_int_equal(m[2].fault_node, 7);
    assert_true(std::isnan(m[2].err_norm[0]) && m[2].err_norm[1] == 3.5f && m[2].winner[1]);
    assert_int_equal(m[2].loop_time_us, 1234);  // its FW_LOOP never came: the last one's values
    assert_int_equal(m[2].gw_can_rx, 9);  // published on the 9th frame
    assert_int_equal(m[2].gw_can_rejects, 0);
}

void test_gateway_counters_in_status(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    ks_can_frame bad{};
    bad.id = 0x7FF;
    bad.dlc = 2;
    g.on_can(bad, H);
    const std::vector<uint8_t> junk = {1, 2, 3};
    gwt::feed(g, "OBJECT_POSES", junk, H);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 0), H + 1000);
    auto q = Eigen::Quaterniond::Identity();
    gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(1, {gwt::object_frame(0, H + 1500, {0, 0, 0}, q)}), H + 2000);
    g.on_can(gwt::loop_frame(0, 0, 0, 0), H + 3000);
    const auto m = cap.take<kinsync::ks_planner_status_t>("PLANNER_STATUS");
    assert_int_equal(m.size(), 1);
    assert_int_equal(m[0].gw_can_rx, 3);
    assert_int_equal(m[0].gw_can_rejects, 1);
    assert_int_equal(m[0].gw_lcm_rejects, 1);
    assert_int_equal(m[0].gw_poses_sent, 1);
    // the status line says the same
    const std::string line = g.status_line();
    assert_non_null(strstr(line.c_str(), "fw ready reason none task ready"));
    assert_non_null(strstr(line.c_str(), "rejects: can_unknown_id 1, lcm_decode 1"));
    assert_non_null(strstr(line.c_str(), "publish failed 0 |"));
}

// A message LCM refuses is counted, and the next one still takes the next seq number (the gap tells
// the subscribers a message is missing).
void test_publish_failure_counted(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 0), H);
    cap.publish_ok = false;
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 10000), H + 10000);
    cap.publish_ok = true;
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 20000), H + 20000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 30000), H + 30000);
    const auto m = cap.take<kinsync::ks_planner_status_t>("PLANNER_STATUS");
    assert_int_equal(m.size(), 3);  // the capture keeps what was offered, refused or not
    assert_int_equal(m[1].seq, 1);
    assert_int_equal(m[2].seq, 2);
    assert_non_null(strstr(g.status_line().c_str(), "publish failed 1 |"));
}

void test_faults(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    ks_link_fault x{KS_LINK_REASON_DRIVE_SILENT, 3, 0x8611, 777};
    ks_can_frame f{};
    ks_link_enc_fault(&f, &x);
    g.on_can(f, H);
    ks_emcy e{0x2310, 0x03, {1, 2, 3, 4, 5}};
    ks_enc_emcy(&f, 5, &e);
    g.on_can(f, H + 1000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_CONFIGURE, false, 0), H + 2000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_FAULT, false, 10000, KS_LINK_REASON_CONFIG_FAILED, 4), H + 12000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_FAULT, false, 20000, KS_LINK_REASON_CONFIG_FAILED, 4), H + 22000);
    bool decoded;
    const auto m = cap.take<kinsync::ks_fault_t>("FAULTS", &decoded);
    assert_true(decoded);
    assert_int_equal(m.size(), 3);  // the second FAULT status is no new event
    assert_string_equal(m[0].source.c_str(), "firmware");
    assert_int_equal(m[0].reason, KS_LINK_REASON_DRIVE_SILENT);
    assert_string_equal(m[0].reason_name.c_str(), "drive_silent");
    assert_int_equal(m[0].node, 3);
    assert_int_equal(m[0].emcy_code, 0x8611);
    assert_int_equal(m[0].detail, 777);
    assert_int_equal(m[0].utime, H);
    assert_non_null(strstr(m[0].text.c_str(), "drive_silent, drive node 3, EMCY 0x8611"));
    assert_string_equal(m[1].source.c_str(), "drive");
    assert_int_equal(m[1].node, 5);
    assert_int_equal(m[1].emcy_code, 0x2310);
    assert_int_equal(m[1].detail, 3);
    assert_non_null(strstr(m[1].text.c_str(), "EMCY 0x2310 (current)"));
    assert_string_equal(m[2].source.c_str(), "firmware");
    assert_string_equal(m[2].reason_name.c_str(), "config_failed");
    assert_int_equal(m[2].node, 4);
    for (size_t i = 0; i < m.size(); i++) assert_int_equal(m[i].seq, static_cast<int32_t>(i));
    assert_string_equal(ks::gw::emcy_class(0x0000), "error reset or no error");
    assert_string_equal(ks::gw::emcy_class(0x4210), "temperature");
    assert_string_equal(ks::gw::emcy_class(0x8130), "monitoring");
    assert_string_equal(ks::gw::emcy_class(0xFF01), "device specific");
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planner_status_per_period),
        cmocka_unit_test(test_gateway_counters_in_status),
        cmocka_unit_test(test_publish_failure_counted),
        cmocka_unit_test(test_faults),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
