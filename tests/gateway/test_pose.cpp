/* OBJECT_POSES -> host link: the quaternion -> rotation-vector conversion against Eigen's AngleAxis,
 * the whole path (LCM bytes in, LINK_POSE frames out, reassembled by the firmware's ks_link_rx) with
 * the firmware-time stamp computed here from the scripted FW_STATUS, and every validation rule. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "gw_fixture.hpp"
#include "ks_test_util.h"

extern "C" {
#include <cmocka.h>
}

using ks::gw::Reject;

namespace {

Eigen::Quaterniond random_quat(ks_test_rng *g)
{
    double n[3];
    ks_test_unit3(g, n);
    const double angle = ks_test_range(g, -2.0 * M_PI, 2.0 * M_PI);
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d(n[0], n[1], n[2])));
}

Eigen::Vector3d truth_rotvec(const Eigen::Quaterniond &q)
{
    Eigen::AngleAxisd aa(q);  // angle in [0, pi]: Eigen takes |w|
    return aa.angle() * aa.axis();
}

void test_rotvec_against_angleaxis(void **)
{
    ks_test_rng g{42};
    double worst = 0.0;
    for (int i = 0; i < 20000; i++) {
        Eigen::Quaterniond q = random_quat(&g);
        if (i % 4 == 1) q.coeffs() = -q.coeffs();  // the same rotation with w of the other sign
        const Eigen::Vector3d rv = ks::gw::quat_to_rotvec(q);
        worst = std::fmax(worst, (rv - truth_rotvec(q)).norm());
        assert_true(rv.norm() <= M_PI + 1e-12);
    }
    printf("worst |rv - AngleAxis| over 20000 random quaternions: %.3g rad\n", worst);
    assert_true(worst < 1e-12);
    // small angles (Eigen gives exactly 0 below its epsilon; the gateway keeps the tiny rotation)
    for (double a : {1e-3, 1e-7, 1e-10, 1e-13}) {
        const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
        const Eigen::Quaterniond q(Eigen::AngleAxisd(a, axis));
        assert_true((ks::gw::quat_to_rotvec(q) - a * axis).norm() < 1e-15 + 1e-9 * a);
        assert_true((ks::gw::quat_to_rotvec(Eigen::Quaterniond(-q.coeffs())) - a * axis).norm() < 1e-15 + 1e-9 * a);
    }
    // half turn: w = 0, angle pi
    const Eigen::Quaterniond half(0.0, 0.0, 1.0, 0.0);
    assert_true((ks::gw::quat_to_rotvec(half) - Eigen::Vector3d(0, M_PI, 0)).norm() < 1e-15);
    // identity
    assert_true(ks::gw::quat_to_rotvec(Eigen::Quaterniond::Identity()).norm() == 0.0);
}

// A gateway that has seen FW_STATUS (READY, task ready) with firmware time t_fw at host time t_host.
struct Rig {
    gwt::Capture cap;
    ks::gw::Gateway gw;
    explicit Rig(int64_t t_host = 5000000, uint32_t t_fw = 123456, bool with_status = true) : gw(gwt::config(), cap.io())
    {
        if (with_status) gw.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, t_fw), t_host);
        cap.clear();
    }
    std::vector<ks_can_frame> pose_frames() const
    {
        std::vector<ks_can_frame> out;
        for (const auto &f : cap.sent)
            if (f.id >= KS_ID_LINK_POSE_X && f.id <= KS_ID_LINK_POSE_STAMP) out.push_back(f);
        return out;
    }
    size_t faults() const { return cap.take<kinsync::ks_fault_t>("FAULTS").size(); }
};

void check_path(uint32_t t_fw)
{
    const int64_t t_host = 7000000;
    Rig r(t_host, t_fw);
    ks_test_rng g{7 + t_fw};
    const int64_t now = t_host + 10000;
    std::vector<kinsync::ks_object_frame_t> frames;
    for (int id = 0; id < 2; id++) {
        const Eigen::Vector3d p(ks_test_range(&g, -1, 1), ks_test_range(&g, -1, 1), ks_test_range(&g, -1, 1));
        frames.push_back(gwt::object_frame(id, now - 4000 - 1000 * id, p, random_quat(&g), id ? 0.5f : 0.9f));
    }
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, frames), now);
    const auto sent = r.pose_frames();
    assert_int_equal(sent.size(), 8);
    ks_link_rx rx;
    ks_link_rx_init(&rx);
    int complete = 0;
    for (const auto &f : sent) complete += ks_link_rx_frame(&rx, &f) == 1;
    assert_int_equal(complete, 2);
    assert_int_equal(ks_link_rx_dropped(&rx), 0);
    for (const auto &in : frames) {
        const ks_link_pose *p = ks_link_rx_pose(&rx, static_cast<uint8_t>(in.id), 0);
        assert_non_null(p);
        for (int c = 0; c < 3; c++) assert_true(std::fabs(p->p[c] - in.position[c]) <= 0.5e-6 + 1e-7);
        const Eigen::Quaterniond q(in.orientation[0], in.orientation[1], in.orientation[2], in.orientation[3]);
        const Eigen::Vector3d rv = truth_rotvec(q);
        for (int c = 0; c < 3; c++) assert_true(std::fabs(p->rv[c] - rv[c]) <= 0.5e-4 + 1e-6);
        // firmware clock = host clock - (t_host - t_fw), modulo 2^32
        const uint32_t want = static_cast<uint32_t>(static_cast<uint64_t>(in.stamp_us - t_host) + t_fw);
        assert_int_equal(p->stamp_us, want);
        assert_int_equal(p->quality, std::lround(in.quality * 255.0));
    }
    assert_int_equal(r.gw.counters().poses_sent, 2);
    assert_int_equal(r.gw.counters().lcm_rejects(), 0);
}

void test_path_to_firmware(void **)
{
    check_path(123456);
    check_path(0xFFFFFFF0u);  // the stamps wrap past 2^32
}

// One message: frame 0 valid, frame 1 as `bad` makes it. Expects exactly one reject of kind k, frame 0 sent.
void expect_frame_reject(const char *what, Reject k, kinsync::ks_object_frame_t bad)
{
    Rig r;
    const int64_t now = 5010000;
    auto good = gwt::object_frame(0, now - 1000, {0.1, 0.2, 0.3}, Eigen::Quaterniond::Identity());
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {good, bad}), now);
    const auto &n = r.gw.counters();
    printf("%-28s -> %s %lld\n", what, ks::gw::reject_name(k), static_cast<long long>(n[k]));
    assert_int_equal(n[k], 1);
    assert_int_equal(n.lcm_rejects(), 1);
    assert_int_equal(r.pose_frames().size(), 4);
    assert_int_equal(r.pose_frames()[0].data[1], 0);  // frame id 0
    const auto faults = r.cap.take<kinsync::ks_fault_t>("FAULTS");
    assert_int_equal(faults.size(), 1);
    assert_string_equal(faults[0].source.c_str(), "gateway");
    assert_string_equal(faults[0].reason_name.c_str(), ks::gw::reject_name(k));
    assert_int_equal(faults[0].detail, 1);
}

void test_frame_rules(void **)
{
    const int64_t now = 5010000;
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    using Frame = kinsync::ks_object_frame_t;
    const struct {
        const char *what;
        Reject kind;
        void (*spoil)(Frame &, int64_t now, double nan, double inf);
    } cases[] = {
        {"frame id 2 (task has 0..1)", Reject::LcmFrameId, [](Frame &x, int64_t, double, double) { x.id = 2; }},
        {"frame id -1", Reject::LcmFrameId, [](Frame &x, int64_t, double, double) { x.id = -1; }},
        {"NaN position", Reject::LcmNotFinite, [](Frame &x, int64_t, double n, double) { x.position[1] = n; }},
        {"infinite orientation", Reject::LcmNotFinite, [](Frame &x, int64_t, double, double i) { x.orientation[3] = i; }},
        {"NaN quality", Reject::LcmNotFinite, [](Frame &x, int64_t, double n, double) { x.quality = static_cast<float>(n); }},
        {"|q| = 1.0011", Reject::LcmQuaternion, [](Frame &x, int64_t, double, double) { x.orientation[0] = 1.0011; }},
        {"zero quaternion", Reject::LcmQuaternion, [](Frame &x, int64_t, double, double) { x.orientation[0] = 0.0; }},
        {"quality 1.01", Reject::LcmQuality, [](Frame &x, int64_t, double, double) { x.quality = 1.01f; }},
        {"quality -0.01", Reject::LcmQuality, [](Frame &x, int64_t, double, double) { x.quality = -0.01f; }},
        {"stamp 25 ms ahead", Reject::LcmStamp, [](Frame &x, int64_t t, double, double) { x.stamp_us = t + 25000; }},
        {"stamp 1 s old", Reject::LcmStamp, [](Frame &x, int64_t t, double, double) { x.stamp_us = t - 1000001; }},
        {"stamp INT64_MIN", Reject::LcmStamp,
         [](Frame &x, int64_t, double, double) { x.stamp_us = std::numeric_limits<int64_t>::min(); }},
        {"position 2200 m", Reject::LcmRange, [](Frame &x, int64_t, double, double) { x.position[0] = 2200.0; }},
    };
    const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
    for (const auto &c : cases) {
        Frame x = gwt::object_frame(1, now - 2000, {0.1, 0.2, 0.3}, id);
        c.spoil(x, now, nan, inf);
        expect_frame_reject(c.what, c.kind, x);
    }

    // within the tolerances: accepted
    Rig r;
    auto f = [&](int fid) { return gwt::object_frame(fid, now - 2000, {0.1, 0.2, 0.3}, id); };
    Frame x = f(1);
    x.orientation[0] = 1.0009;   // |q| - 1 < 1e-3
    x.stamp_us = now + 19000;    // < 20 ms ahead
    x.quality = 1.0f;
    auto y = f(0);
    y.stamp_us = now - 999000;   // < 1 s old
    y.quality = 0.0f + 1e-6f;
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {x, y}), now);
    assert_int_equal(r.gw.counters().lcm_rejects(), 0);
    assert_int_equal(r.pose_frames().size(), 8);
}

void test_message_rules(void **)
{
    const int64_t now = 5010000;
    const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
    auto f = [&](int fid, int64_t age = 2000) { return gwt::object_frame(fid, now - age, {0.1, 0.2, 0.3}, id); };
    {   // more frames than the link carries: the whole message
        Rig r;
        std::vector<kinsync::ks_object_frame_t> many;
        for (int i = 0; i < 9; i++) many.push_back(f(i % 2, 2000 + i));
        gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, many), now);
        assert_int_equal(r.gw.counters()[Reject::LcmFrames], 1);
        assert_int_equal(r.pose_frames().size(), 0);
    }
    {   // one id twice
        Rig r;
        gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {f(1), f(0), f(1, 3000)}), now);
        assert_int_equal(r.gw.counters()[Reject::LcmFrames], 1);
        assert_int_equal(r.pose_frames().size(), 0);
    }
    {   // empty message: fine, nothing sent; the same poses again: not newer
        Rig r;
        gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {}), now);
        assert_int_equal(r.gw.counters().pose_msgs, 1);
        assert_int_equal(r.gw.counters().lcm_rejects(), 0);
        const auto m = gwt::poses_msg(2, {f(0), f(1)});
        gwt::feed(r.gw, "OBJECT_POSES", m, now);
        gwt::feed(r.gw, "OBJECT_POSES", m, now + 1000);
        assert_int_equal(r.gw.counters()[Reject::LcmStamp], 2);
        assert_int_equal(r.gw.counters().poses_sent, 2);
    }
    {   // quality 0: valid but unusable, not sent, not a reject
        Rig r;
        auto z = f(0);
        z.quality = 0.0f;
        gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {z}), now);
        assert_int_equal(r.gw.counters().poses_unusable, 1);
        assert_int_equal(r.gw.counters().lcm_rejects(), 0);
        assert_int_equal(r.pose_frames().size(), 0);
    }
    {   // before any FW_STATUS the firmware clock is unknown: held back
        Rig r(0, 0, false);
        gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {f(0), f(1)}), now);
        assert_int_equal(r.gw.counters().poses_no_clock, 2);
        assert_int_equal(r.pose_frames().size(), 0);
    }
    {   // truncated, one byte too many, another type, garbage: decode failures
        Rig r;
        auto m = gwt::poses_msg(1, {f(0)});
        auto shorter = m;
        shorter.pop_back();
        auto longer = m;
        longer.push_back(0);
        auto other = m;
        other[3] ^= 0x10;  // type hash
        auto cmd = gwt::command_msg(KS_LINK_CMD_START);
        for (const auto *b : {&shorter, &longer, &other, &cmd}) gwt::feed(r.gw, "OBJECT_POSES", *b, now);
        r.gw.on_lcm("OBJECT_POSES", nullptr, 0, now);
        assert_int_equal(r.gw.counters()[Reject::LcmDecode], 5);
        assert_int_equal(r.gw.counters().pose_msgs, 0);
        assert_int_equal(r.pose_frames().size(), 0);
    }
}

// Issue 11: 24 bytes on OBJECT_POSES, the right type hash, utime and seq 0, and the string length of
// `source` INT32_MIN. The generated decoder computed length - 1 (INT32_MAX) and copied 2 GiB: SIGSEGV
// (under UBSan: the signed overflow). Now refused before it decodes, counted, reported; the gateway goes on.
void test_string_length_int32_min(void **)
{
    Rig r;
    const int64_t now = 5010000;
    const std::vector<uint8_t> hostile = {0x5b, 0xc2, 0xbe, 0x39, 0xfb, 0x6c, 0x50, 0xb3, 0, 0, 0, 0, 0, 0, 0, 0,
                                          0,    0,    0,    0,    0x80, 0,    0,    0};
    gwt::feed(r.gw, "OBJECT_POSES", hostile, now);
    assert_int_equal(r.gw.counters()[Reject::LcmDecode], 1);
    assert_int_equal(r.gw.counters().lcm_rejects(), 1);
    const auto faults = r.cap.take<kinsync::ks_fault_t>("FAULTS");
    assert_int_equal(faults.size(), 1);
    printf("FAULTS text: %s\n", faults[0].text.c_str());
    assert_string_equal(faults[0].reason_name.c_str(), "lcm_decode");
    assert_non_null(strstr(faults[0].text.c_str(), "OBJECT_POSES: 24 bytes do not decode as ks_object_poses_t: source "
                                                   "(byte 20): string length -2147483648, 0 bytes left"));
    // the same hash with a COMMAND's layout is named; a valid message still goes through
    gwt::feed(r.gw, "COMMAND", hostile, now);
    assert_int_equal(r.gw.counters()[Reject::LcmDecode], 2);
    const auto f = gwt::object_frame(0, now - 1000, {0.1, 0.2, 0.3}, Eigen::Quaterniond::Identity());
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {f}), now);
    assert_int_equal(r.gw.counters().poses_sent, 1);
    assert_int_equal(r.pose_frames().size(), 4);
}

void test_seq_gaps(void **)
{
    Rig r;
    const int64_t now = 5010000;
    for (int32_t s : {1, 2, 5, 6}) gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(s, {}, "vision"), now);
    for (int32_t s : {100, 101}) gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(s, {}, "taskgen"), now);
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(9, {}, "vision"), now);  // 7, 8 lost
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(0, {}, "vision"), now);  // restarted: no gap
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(1, {}, "vision"), now);
    assert_int_equal(r.gw.counters().pose_seq_gaps, 4);
    assert_int_equal(r.gw.counters().pose_msgs, 9);
}

void test_fault_events_rate_limited(void **)
{
    Rig r;
    int64_t now = 5010000;
    auto bad = gwt::object_frame(0, now, {0, 0, 0}, Eigen::Quaterniond::Identity(), 2.0f);
    for (int i = 0; i < 10; i++) gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(i, {bad}), now + i * 50000);
    assert_int_equal(r.gw.counters()[Reject::LcmQuality], 10);
    assert_int_equal(r.faults(), 1);  // 10 rejects within 0.5 s: one event
    now += 1100000;
    bad.stamp_us = now;
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(11, {bad}), now);
    const auto faults = r.cap.take<kinsync::ks_fault_t>("FAULTS");
    assert_int_equal(faults.size(), 2);
    assert_int_equal(faults[1].detail, 11);
    assert_int_equal(faults[1].seq, faults[0].seq + 1);
    assert_non_null(strstr(faults[1].text.c_str(), "quality 2 outside 0..1"));
    // another kind is not held back by this one
    auto nan = bad;
    nan.position[0] = NAN;
    gwt::feed(r.gw, "OBJECT_POSES", gwt::poses_msg(12, {nan}), now + 1);
    assert_int_equal(r.faults(), 3);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotvec_against_angleaxis), cmocka_unit_test(test_path_to_firmware),
        cmocka_unit_test(test_frame_rules),              cmocka_unit_test(test_message_rules),
        cmocka_unit_test(test_string_length_int32_min),  cmocka_unit_test(test_seq_gaps),
        cmocka_unit_test(test_fault_events_rate_limited),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
