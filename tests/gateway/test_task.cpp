/* Task setup and commands to the firmware: the setup frames decoded back by the firmware's own
 * accumulator (ks_link_setup) and command decoder against the grasps the test task was built from;
 * when the gateway uploads; the transmit queue; --autostart; COMMAND checks; the multicast route check. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "gw_fixture.hpp"
#include "mcast_route.hpp"

extern "C" {
#include <cmocka.h>
}

using ks::gw::Reject;

namespace {

const int64_t T0 = 10000000;

std::vector<ks_can_frame> with_id(const std::vector<ks_can_frame> &v, uint32_t id)
{
    std::vector<ks_can_frame> out;
    for (const auto &f : v)
        if (f.id == id) out.push_back(f);
    return out;
}

ks_link_command command_of(const ks_can_frame &f)
{
    ks_link_command c{};
    assert_int_equal(ks_link_dec_command(&f, &c), 0);
    return c;
}

void test_setup_frames_decode_to_the_task(void **)
{
    const auto frames = ks::gw::task_setup_frames(gwt::task());
    assert_int_equal(frames.size(), 5 + 6 * 2);
    // planner settings first: set_mode, then set_param mu, lambda, subbase_gain, network_eta
    const ks_link_command mode = command_of(frames[0]);
    assert_int_equal(mode.command, KS_LINK_CMD_SET_MODE);
    assert_int_equal(mode.method, KS_LINK_METHOD_TRADITIONAL);
    assert_int_equal(mode.network, 0);
    const float want[4] = {0.031f, 0.0125f, 0.25f, 0.045f};
    for (int p = 0; p < 4; p++) {
        const ks_link_command c = command_of(frames[1 + static_cast<size_t>(p)]);
        assert_int_equal(c.command, KS_LINK_CMD_SET_PARAM);
        assert_int_equal(c.param, KS_LINK_PARAM_MU + p);
        assert_true(c.value == want[p]);
        assert_int_equal(ks_link_command_check(&c), 0);
    }
    // the grasps, through the firmware's accumulator
    ks_link_setup s;
    ks_link_setup_init(&s);
    int last = -1;
    for (size_t i = 5; i < frames.size(); i++) last = ks_link_setup_frame(&s, &frames[i]);
    assert_int_equal(last, 1);
    assert_true(s.ready);
    assert_int_equal(s.n_ees, 2);
    assert_int_equal(ks_link_setup_refused(&s), 0);
    // truth: the translations and angle-axis pairs test_task() was built from
    const double g0[6] = {0.11, -0.02, 0.03, 0, 0, 0}, g1[6] = {-0.12, 0.01, 0.0, 0, 0, 0};
    const Eigen::Vector3d rv0 = 0.7 * Eigen::Vector3d(1, 2, -1).normalized();
    const Eigen::Vector3d rv1 = 2.9 * Eigen::Vector3d(-1, 0.5, 0.3).normalized();
    const double *g[2] = {g0, g1};
    const Eigen::Vector3d *rv[2] = {&rv0, &rv1};
    const uint8_t frame_of[2] = {1, 0};
    for (int e = 0; e < 2; e++) {
        assert_int_equal(s.ee[e].frame_id, frame_of[e]);
        for (int k = 0; k < 3; k++) {
            assert_true(std::fabs(s.ee[e].grasp[k] - g[e][k]) < 1e-7);
            assert_true(std::fabs(s.ee[e].grasp[3 + k] - (*rv[e])[k]) < 1e-6);
        }
    }
}

void test_unsendable_task(void **)
{
    auto t = gwt::task();
    t.task.grasps[0].frame = 9;
    bool threw = false;
    try {
        ks::gw::task_setup_frames(t);
    } catch (const ks::TaskFileError &e) {
        threw = strstr(e.what(), "test-task.json: ees[0].frame") != nullptr;
    }
    assert_true(threw);
    // a task whose EE count is not the robot's
    auto c = gwt::config();
    c.task.task.grasps.push_back(c.task.task.grasps[0]);
    gwt::Capture cap;
    threw = false;
    try {
        ks::gw::Gateway g(c, cap.io());
    } catch (const ks::TaskFileError &e) {
        threw = strstr(e.what(), "robot dual_arm_13 has 2 EEs, the task 3") != nullptr;
    }
    assert_true(threw);
}

void test_when_the_task_is_sent(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    const auto setup = ks::gw::task_setup_frames(gwt::task());
    auto uploads = [&] { return with_id(cap.sent, KS_ID_LINK_TASK).size() / 12; };
    g.on_can(gwt::status_frame(KS_LINK_STATE_CONFIGURE, false, 0), T0);
    g.on_can(gwt::status_frame(KS_LINK_STATE_ENABLE, false, 10000), T0 + 10000);
    assert_int_equal(cap.sent.size(), 0);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 20000), T0 + 20000);
    assert_int_equal(cap.sent.size(), setup.size());
    for (size_t i = 0; i < setup.size(); i++) assert_memory_equal(&cap.sent[i], &setup[i], sizeof(ks_can_frame));
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 30000), T0 + 30000);  // not ready yet: wait
    assert_int_equal(uploads(), 1);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 1030000), T0 + 1030000);  // still not: again
    assert_int_equal(uploads(), 2);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 1040000), T0 + 1040000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_RUN, true, 1050000), T0 + 1050000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_RUN, false, 3000000), T0 + 3000000);  // lost in RUN: never sent there
    g.on_can(gwt::status_frame(KS_LINK_STATE_HOLD, false, 3010000), T0 + 3010000);
    assert_int_equal(uploads(), 2);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 3020000), T0 + 3020000);  // READY again, task lost
    assert_int_equal(uploads(), 3);
    assert_int_equal(g.counters().task_uploads, 3);

    // a firmware that already holds a task (from an earlier gateway) gets this one at its first READY
    gwt::Capture cap2;
    ks::gw::Gateway g2(gwt::config(), cap2.io());
    g2.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 0), T0);
    g2.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 10000), T0 + 10000);
    assert_int_equal(with_id(cap2.sent, KS_ID_LINK_TASK).size(), 12);
}

void test_tx_queue_keeps_order(void **)
{
    gwt::Capture cap;
    cap.accept = 3;  // the interface takes 3 frames, then refuses
    ks::gw::Gateway g(gwt::config(), cap.io());
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 0), T0);
    assert_int_equal(cap.sent.size(), 3);
    assert_true(g.tx_pending());
    g.tick(T0 + 1000);
    assert_int_equal(cap.sent.size(), 3);
    cap.accept = -1;
    g.tick(T0 + 2000);
    assert_false(g.tx_pending());
    const auto setup = ks::gw::task_setup_frames(gwt::task());
    assert_int_equal(cap.sent.size(), setup.size());
    for (size_t i = 0; i < setup.size(); i++) assert_memory_equal(&cap.sent[i], &setup[i], sizeof(ks_can_frame));
    assert_int_equal(g.counters().can_tx, setup.size());
    // a bus that takes nothing: the queue fills, then frames are dropped, counted and reported
    cap.accept = 0;
    cap.clear();
    for (int i = 0; i < 200; i++) {
        auto f0 = gwt::object_frame(0, T0 + 3000 + i, {0, 0, 0}, Eigen::Quaterniond::Identity());
        gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(i, {f0}), T0 + 3000 + i);
    }
    assert_int_equal(g.counters().tx_dropped, 200 * 4 - 512);
    const auto faults = cap.take<kinsync::ks_fault_t>("FAULTS");
    assert_int_equal(faults.size(), 1);
    assert_string_equal(faults[0].reason_name.c_str(), "tx_queue_full");
}

// Poses of both task frames at host time t.
void both_frames(ks::gw::Gateway &g, int32_t seq, int64_t t)
{
    const auto q = Eigen::Quaterniond::Identity();
    gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(seq, {gwt::object_frame(0, t, {0, 0, 0}, q), gwt::object_frame(1, t, {1, 0, 0}, q)}), t);
}

size_t starts(const gwt::Capture &cap)
{
    size_t n = 0;
    for (const auto &f : with_id(cap.sent, KS_ID_LINK_COMMAND)) n += command_of(f).command == KS_LINK_CMD_START;
    return n;
}

void test_autostart(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(true), cap.io());
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 0), T0);
    both_frames(g, 1, T0 + 5000);
    g.tick(T0 + 6000);
    assert_int_equal(starts(cap), 0);  // the firmware has not confirmed the task
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 10000), T0 + 10000);
    // only frame 0 flows (EE 0 follows frame 1): no start
    gwt::feed(g, "OBJECT_POSES", gwt::poses_msg(2, {gwt::object_frame(0, T0 + 20000, {0, 0, 0}, Eigen::Quaterniond::Identity())}),
              T0 + 20000);
    g.tick(T0 + 300000);  // frame 1's pose is 295 ms old: not flowing
    assert_int_equal(starts(cap), 0);
    // both frames at 30 Hz from 310 ms, with a 250 ms gap at 600 ms: the stream counts from 850 ms
    int32_t seq = 3;
    int64_t t = T0 + 310000;
    for (; t < T0 + 600000; t += 33000) both_frames(g, seq++, t);
    for (t += 250000; t < T0 + 1849000; t += 33000) {
        both_frames(g, seq++, t);
        g.tick(t);
        assert_int_equal(starts(cap), 0);  // flowing, but not yet for 1 s since the gap
    }
    both_frames(g, seq++, t);  // 1.001 s after the gap
    g.tick(t);
    assert_int_equal(starts(cap), 1);
    const int64_t first = t;
    for (t += 33000; t < first + 1000000; t += 33000) {
        both_frames(g, seq++, t);
        g.tick(t);
        assert_int_equal(starts(cap), 1);
    }
    t = first + 1001000;  // still READY after 1 s (start refused): once more
    both_frames(g, seq++, t);
    g.tick(t);
    assert_int_equal(starts(cap), 2);
    g.on_can(gwt::status_frame(KS_LINK_STATE_RUN, true, static_cast<uint32_t>(t + 8000 - T0)), t + 8000);
    g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 5000000), T0 + 5000000);  // stopped by someone
    for (t = T0 + 5001000; t < T0 + 7000000; t += 33000) {
        both_frames(g, seq++, t);
        g.tick(t);
    }
    assert_int_equal(starts(cap), 2);  // disarmed once the firmware ran
    assert_int_equal(g.counters().autostarts, 2);

    // a COMMAND from LCM disarms it too
    gwt::Capture cap2;
    ks::gw::Gateway g2(gwt::config(true), cap2.io());
    g2.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 0), T0);
    g2.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 10000), T0 + 10000);
    gwt::feed(g2, "COMMAND", gwt::command_msg(KS_LINK_CMD_SET_MODE, 1, 1), T0 + 11000);
    for (int64_t t2 = T0 + 12000, i = 1; t2 < T0 + 1500000; t2 += 33000, i++) {  // flowing for 1.5 s
        both_frames(g2, static_cast<int32_t>(i), t2);
        g2.tick(t2);
    }
    assert_int_equal(starts(cap2), 0);
}

// Poses at 5 Hz: gaps of 200 ms and more never flow for the default 200 ms (the firmware's default
// pose timeout would hold on them too); with flow_us = 400 ms (--pose-timeout 400) they do.
void test_autostart_slow_camera(void **)
{
    for (const int64_t flow_us : {int64_t(200000), int64_t(400000)}) {
        gwt::Capture cap;
        ks::gw::GatewayConfig cfg = gwt::config(true);
        cfg.flow_us = flow_us;
        ks::gw::Gateway g(cfg, cap.io());
        g.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, 0), T0);
        g.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 10000), T0 + 10000);
        int32_t seq = 1;
        for (int64_t t = T0 + 11000; t < T0 + 2500000; t += 201000) {
            both_frames(g, seq++, t);
            g.tick(t);
        }
        if (flow_us == 400000)
            assert_true(starts(cap) >= 1);  // (and again each second: the test's firmware never runs)
        else
            assert_int_equal(starts(cap), 0);
    }
}

void test_commands(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    struct Case {
        int8_t command, method, network, param;
        float value;
        bool ok;
        ks_link_command want;
    } cases[] = {
        {1, 0, 0, 0, 0.0f, true, {1, 0, 0, 0, 0.0f}},
        {2, 1, 1, 3, nan, true, {2, 0, 0, 0, 0.0f}},  // fields a command does not use are not carried
        {3, 0, 0, 0, 0.0f, true, {3, 0, 0, 0, 0.0f}},
        {4, 0, 0, 0, 0.0f, true, {4, 0, 0, 0, 0.0f}},
        {5, 1, 1, 9, nan, true, {5, 1, 1, 0, 0.0f}},
        {5, 0, 0, 0, 0.0f, true, {5, 0, 0, 0, 0.0f}},
        {6, 7, 7, 2, 0.05f, true, {6, 0, 0, 2, 0.05f}},
        {6, 0, 0, 4, 0.5f, true, {6, 0, 0, 4, 0.5f}},
        {0, 0, 0, 0, 0.0f, false, {}},
        {8, 0, 0, 0, 0.0f, false, {}},
        {-1, 0, 0, 0, 0.0f, false, {}},
        {5, 2, 0, 0, 0.0f, false, {}},
        {5, -1, 0, 0, 0.0f, false, {}},
        {5, 0, 2, 0, 0.0f, false, {}},
        {6, 0, 0, 0, 1.0f, false, {}},
        {6, 0, 0, 5, 1.0f, false, {}},
        {6, 0, 0, -3, 1.0f, false, {}},
        {6, 0, 0, 1, nan, false, {}},
        {6, 0, 0, 1, inf, false, {}},
    };
    int64_t refused = 0, t = T0;
    for (const Case &c : cases) {
        cap.clear();
        gwt::feed(g, "COMMAND", gwt::command_msg(c.command, c.method, c.network, c.param, c.value), t += 2000000);
        const auto sent = with_id(cap.sent, KS_ID_LINK_COMMAND);
        assert_int_equal(sent.size(), c.ok ? 1 : 0);
        refused += !c.ok;
        assert_int_equal(g.counters()[Reject::LcmCommand], refused);
        if (!c.ok) continue;
        const ks_link_command got = command_of(sent[0]);
        assert_int_equal(got.command, c.want.command);
        assert_int_equal(got.method, c.want.method);
        assert_int_equal(got.network, c.want.network);
        assert_int_equal(got.param, c.want.param);
        assert_true(got.value == c.want.value);
    }
    assert_int_equal(g.counters().commands_sent, 8);
    auto m = gwt::command_msg(1);
    m.resize(m.size() - 2);
    gwt::feed(g, "COMMAND", m, t);
    assert_int_equal(g.counters()[Reject::LcmDecode], 1);
}

void test_multicast_route(void **)
{
    const std::string head = "Iface\tDestination\tGateway \tFlags\tRefCnt\tUse\tMetric\tMask\t\tMTU\tWindow\tIRTT\n";
    const std::string eth = "eth0\t00000000\t010200C0\t0003\t0\t0\t0\t00000000\t0\t0\t0\n";
    assert_true(ks::gw::lo_has_multicast_route(head + eth + "lo\t000000E0\t00000000\t0001\t0\t0\t0\t000000F0\t0\t0\t0\n"));
    assert_false(ks::gw::lo_has_multicast_route(head + eth));
    assert_false(ks::gw::lo_has_multicast_route(head + "eth0\t000000E0\t00000000\t0001\t0\t0\t0\t000000F0\t0\t0\t0\n"));
    assert_false(ks::gw::lo_has_multicast_route(head + "lo\t0000007F\t00000000\t0001\t0\t0\t0\t000000FF\t0\t0\t0\n"));
    assert_false(ks::gw::lo_has_multicast_route(head + "lo\t000000EF\t00000000\t0001\t0\t0\t0\t000000FF\t0\t0\t0\n"));
    assert_true(ks::gw::lo_has_multicast_route(head + "lo\t00000000\t00000000\t0001\t0\t0\t0\t00000000\t0\t0\t0\n"));
    assert_false(ks::gw::lo_has_multicast_route(head + "lo\tzz\tyy\n"));
    assert_false(ks::gw::lo_has_multicast_route(""));
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setup_frames_decode_to_the_task), cmocka_unit_test(test_unsendable_task),
        cmocka_unit_test(test_when_the_task_is_sent),           cmocka_unit_test(test_tx_queue_keeps_order),
        cmocka_unit_test(test_autostart),                       cmocka_unit_test(test_autostart_slow_camera),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_multicast_route),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
