/* Malformed and random input: 10^5 random CAN frames, each classified here from the DBC's id ranges and
 * lengths (docs/bus.md) to predict the reject kind the gateway must count; 10^6 random LCM byte strings
 * and damaged valid messages (bytes changed, lengths and counts overwritten, cut, extended) on each of
 * OBJECT_POSES and COMMAND, each either decoded or counted as refused. Whatever the gateway publishes
 * meanwhile must decode, with seq +1 per message on each channel. ASan and UBSan watch for the rest.
 * KS_FUZZ_SEED changes the streams. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <functional>
#include <iterator>
#include <map>

#include "gw_fixture.hpp"
#include "ks_test_util.h"

extern "C" {
#include <cmocka.h>
}

using ks::gw::Reject;

namespace {

const int kFrames = 100000, kMessages = 1000000;

uint64_t seed() { return std::getenv("KS_FUZZ_SEED") ? std::strtoull(std::getenv("KS_FUZZ_SEED"), nullptr, 0) : 1; }

// Decodes everything the gateway publishes and checks seq per channel.
struct Checker {
    std::map<std::string, int32_t> next_seq;
    int64_t published = 0, bad = 0;
    template <class T>
    void check(const std::string &ch, const std::vector<uint8_t> &b)
    {
        T m;
        if (m.decode(b.data(), 0, static_cast<int>(b.size())) != static_cast<int>(b.size()) || m.seq != next_seq[ch]) bad++;
        next_seq[ch] = m.seq + 1;
    }
    ks::gw::GatewayIo io()
    {
        ks::gw::GatewayIo io;
        io.send_can = [](const ks_can_frame &) { return true; };
        io.log = [](const std::string &) {};
        io.publish = [this](const char *c, const std::vector<uint8_t> &b) {
            const std::string ch = c;
            published++;
            if (ch == "PLANNER_STATUS") check<kinsync::ks_planner_status_t>(ch, b);
            else if (ch == "JOINT_STATE") check<kinsync::ks_joint_state_t>(ch, b);
            else if (ch == "EE_STATE") check<kinsync::ks_ee_state_t>(ch, b);
            else if (ch == "FAULTS") check<kinsync::ks_fault_t>(ch, b);
            else bad++;
            return true;
        };
        return io;
    }
};

// The test's own reading of the DBC: the DLC of each id, or -1 for an id no node sends.
int dbc_dlc(uint32_t id)
{
    auto in = [id](uint32_t base) { return id > base && id <= base + 24; };
    if (id == 0x000) return 2;
    if (id == 0x080) return 0;
    if (in(0x080) || in(0x580) || in(0x600)) return 8;
    if (in(0x180) || in(0x200)) return 6;
    if (in(0x700)) return 1;
    if (id == 0x680 || id == 0x681 || (id >= 0x690 && id <= 0x693) || (id >= 0x6A0 && id <= 0x6A3)) return 8;
    return -1;
}

float f32(const uint8_t *p)
{
    uint32_t u = static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
                 static_cast<uint32_t>(p[3]) << 24;
    float x;
    std::memcpy(&x, &u, sizeof x);
    return x;
}

// The reject kind a frame must get (Reject::N: accepted).
Reject expected(const ks_can_frame &f, int n_joints, int n_ees)
{
    const int dlc = dbc_dlc(f.id);
    if (dlc < 0) return Reject::CanUnknownId;
    if (f.dlc != dlc) return Reject::CanDlc;
    const bool drive = (f.id > 0x080 && f.id <= 0x098) || (f.id > 0x180 && f.id <= 0x198) || (f.id > 0x200 && f.id <= 0x218);
    if (drive && static_cast<int>(f.id & 0x7F) > n_joints) return Reject::CanNode;
    const uint8_t *d = f.data;
    if (f.id == 0x6A0 && (d[0] > 6 || d[1] > 10 || d[3] > 24)) return Reject::CanValue;
    if (f.id == 0x6A1 && (d[0] >= n_ees || !std::isfinite(f32(d + 4)))) return Reject::CanValue;
    if (f.id == 0x6A3 && (d[0] > 10 || d[1] > 24)) return Reject::CanValue;
    return Reject::N;
}

void test_random_can_frames(void **)
{
    const ks_model *m = gwt::robot();
    ks_test_rng g{seed()};
    Checker chk;
    ks::gw::Gateway gw(gwt::config(true), chk.io());
    std::vector<uint32_t> known;
    for (uint32_t id = 0; id < 0x800; id++)
        if (dbc_dlc(id) >= 0) known.push_back(id);
    int64_t want[ks::gw::kRejectKinds] = {};
    int64_t now = 1000000;
    for (int i = 0; i < kFrames; i++) {
        ks_can_frame f{};
        const uint64_t r = ks_test_next(&g);
        f.id = (r & 1) ? known[(r >> 8) % known.size()] : static_cast<uint32_t>((r >> 8) & 0x7FF);
        const int dlc = dbc_dlc(f.id);
        f.dlc = static_cast<uint8_t>(((r >> 1) & 3) && dlc >= 0 ? dlc : static_cast<int>((r >> 40) % 16));
        const uint64_t bytes = ks_test_next(&g);
        std::memcpy(f.data, &bytes, 8);
        if (f.id == 0x6A0 && (r >> 3 & 1)) {  // keep many FW_STATUS valid so that the periods run
            f.data[0] %= 7;
            f.data[1] %= 11;
            f.data[3] %= 25;
        }
        const Reject e = expected(f, m->n_joints, m->n_ees);
        if (e != Reject::N) want[static_cast<int>(e)]++;
        gw.on_can(f, now);
        now += static_cast<int64_t>((r >> 50) % 3000);
        if (i % 64 == 0) gw.tick(now);
    }
    const auto &n = gw.counters();
    assert_int_equal(n.can_rx, kFrames);
    for (int k = 0; k < ks::gw::kRejectKinds; k++) {
        if (ks::gw::reject_is_can(static_cast<Reject>(k)))
            printf("%-16s %7lld (expected %lld)\n", ks::gw::reject_name(static_cast<Reject>(k)),
                   static_cast<long long>(n.rejects[static_cast<size_t>(k)]), static_cast<long long>(want[k]));
        assert_int_equal(n.rejects[static_cast<size_t>(k)], want[k]);
    }
    printf("published %lld messages, %lld bad\n", static_cast<long long>(chk.published), static_cast<long long>(chk.bad));
    assert_true(chk.published > 1000);
    assert_int_equal(chk.bad, 0);
    assert_int_equal(n.lcm_rejects(), 0);
}

// One damaged or random message into b, from the valid encodings of the channel's type (and one of
// another type): noise, noise after the right type hash, 1..4 bytes changed, cut or extended, a length
// or count value (INT32_MIN, -1, 0, ... as 2 or 4 big-endian bytes) written anywhere after the hash,
// another type's message, two messages back to back.
void damage(std::vector<uint8_t> &b, const std::vector<std::vector<uint8_t>> &valid, const std::vector<uint8_t> &other,
            ks_test_rng *g)
{
    static const int64_t values[] = {INT32_MIN, INT32_MIN + 1, -2, -1, 0, 1, 2, 3, 8, 0x7f, 0x80, 0xff, 0x7fff, 0x8000,
                                     0xffff, 0x10000, INT32_MAX};
    const uint64_t r = ks_test_next(g);
    const std::vector<uint8_t> &v = valid[(r >> 4) % valid.size()];
    auto noise = [&](size_t from, size_t to) {
        b.resize(to);
        for (size_t k = from; k < to; k += 8) {
            const uint64_t x = ks_test_next(g);
            std::memcpy(b.data() + k, &x, std::min<size_t>(8, to - k));
        }
    };
    switch (r % 7) {
    case 0: noise(0, (r >> 8) % 200); break;
    case 1:
        b.assign(v.begin(), v.begin() + 8);
        noise(8, 8 + (r >> 8) % 200);
        break;
    case 2:
        b = v;
        for (uint64_t k = 0; k <= ((r >> 8) & 3); k++) b[ks_test_next(g) % b.size()] ^= static_cast<uint8_t>(1 + ks_test_next(g) % 255);
        break;
    case 3:  // cut, or extended with zeros
        b = v;
        b.resize((r >> 8) % (2 * v.size()));
        break;
    case 4: {
        b = v;
        const int bytes = (r >> 8) & 1 ? 4 : 2;
        const size_t at = 8 + (r >> 9) % (b.size() - 8 - static_cast<size_t>(bytes) + 1);
        const uint64_t x = static_cast<uint64_t>(values[(r >> 32) % std::size(values)]);
        for (int i = 0; i < bytes; i++) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(x >> (8 * (bytes - 1 - i)));
        break;
    }
    case 5: b = other; break;
    default:
        b = v;
        b.insert(b.end(), v.begin(), v.end());
        break;
    }
}

// Feeds kMessages damaged or random messages on channel; valid() gives the channel's valid encodings for
// host time now (fresh stamps: the damaged poses reach every check).
void feed_random(ks::gw::Gateway &gw, const char *channel, const std::function<std::vector<std::vector<uint8_t>>(int64_t)> &valid,
                    const std::vector<uint8_t> &other, ks_test_rng *g, int64_t &now)
{
    std::vector<uint8_t> b;
    std::vector<std::vector<uint8_t>> v = valid(now);
    for (int i = 0; i < kMessages; i++, now += 1000) {
        if (i % 256 == 0) v = valid(now);
        damage(b, v, other, g);
        gw.on_lcm(channel, b.empty() ? nullptr : b.data(), static_cast<int>(b.size()), now);
        if (i % 64 == 0) gw.tick(now);
    }
}

std::vector<std::vector<uint8_t>> valid_poses(int64_t now)
{
    const auto q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
    static int32_t seq = 0;
    return {gwt::poses_msg(seq++, {}, "vision"),
            gwt::poses_msg(seq++, {gwt::object_frame(1, now - 100, {0, 0, 1}, q, 0.5f)}, "taskgen"),
            gwt::poses_msg(seq++, {gwt::object_frame(0, now - 200, {0.1, 0.2, 0.3}, q), gwt::object_frame(1, now - 200, {0, 0, 1}, q)})};
}

std::vector<std::vector<uint8_t>> valid_commands(int64_t)
{
    return {gwt::command_msg(KS_LINK_CMD_SET_PARAM, 0, 0, KS_LINK_PARAM_MU, 0.03f), gwt::command_msg(KS_LINK_CMD_STOP),
            gwt::command_msg(KS_LINK_CMD_SET_MODE, 1, 1)};
}

// 10^6 random and damaged messages on each channel the gateway subscribes to (main.cpp: OBJECT_POSES,
// COMMAND), through Gateway::on_lcm, the function its LCM callback calls. Every one is decoded or counted
// as refused; everything published meanwhile decodes, seq +1; a valid message afterwards still goes through.
void test_random_lcm(void **)
{
    ks_test_rng g{seed() + 100};
    int64_t now = 50000000;
    {
        Checker chk;
        ks::gw::Gateway gw(gwt::config(), chk.io());
        gw.on_can(gwt::status_frame(KS_LINK_STATE_READY, true, 0), now);
        feed_random(gw, "OBJECT_POSES", valid_poses, valid_commands(now)[0], &g, now);
        const int64_t fed = kMessages;
        const auto &n = gw.counters();
        printf("OBJECT_POSES: %lld fed, %lld decoded, %lld decode rejects, %lld other rejects, %lld poses sent\n",
               static_cast<long long>(fed), static_cast<long long>(n.pose_msgs), static_cast<long long>(n[Reject::LcmDecode]),
               static_cast<long long>(n.lcm_rejects() - n[Reject::LcmDecode]), static_cast<long long>(n.poses_sent));
        assert_int_equal(n.pose_msgs + n[Reject::LcmDecode], fed);
        assert_true(n[Reject::LcmDecode] > fed / 3);
        assert_true(n.pose_msgs > fed / 10);
        assert_true(n.poses_sent > fed / 100);
        const int64_t sent = n.poses_sent, can_tx = n.can_tx;
        gwt::feed(gw, "OBJECT_POSES", valid_poses(now)[2], now);  // still healthy: both frames forwarded
        assert_int_equal(n.poses_sent, sent + 2);
        assert_int_equal(n.can_tx, can_tx + 8);
        printf("published %lld messages, %lld bad\n", static_cast<long long>(chk.published), static_cast<long long>(chk.bad));
        assert_true(chk.published > 0);
        assert_int_equal(chk.bad, 0);
    }
    {
        Checker chk;
        ks::gw::Gateway gw(gwt::config(), chk.io());
        feed_random(gw, "COMMAND", valid_commands, valid_poses(now)[1], &g, now);
        const int64_t fed = kMessages;
        const auto &n = gw.counters();
        printf("COMMAND: %lld fed, %lld sent, %lld refused, %lld decode rejects\n", static_cast<long long>(fed),
               static_cast<long long>(n.commands_sent), static_cast<long long>(n[Reject::LcmCommand]),
               static_cast<long long>(n[Reject::LcmDecode]));
        assert_int_equal(n.commands_sent + n[Reject::LcmCommand] + n[Reject::LcmDecode], fed);
        assert_true(n.commands_sent > fed / 10);
        assert_true(n[Reject::LcmDecode] > fed / 3);
        const int64_t sent = n.commands_sent;
        gwt::feed(gw, "COMMAND", gwt::command_msg(KS_LINK_CMD_START), now);
        assert_int_equal(n.commands_sent, sent + 1);
        assert_int_equal(chk.bad, 0);
    }
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_can_frames),
        cmocka_unit_test(test_random_lcm),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
