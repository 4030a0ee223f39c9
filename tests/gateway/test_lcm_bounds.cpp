/* The bounds check before the generated LCM decoders (host/gateway/lcm_bounds.hpp, the layout generated
 * from the .lcm files by lcmtypes/lcm_schema.py): the layout's fingerprints against lcm-gen's; random
 * valid messages of every type pass and decode exactly; every prefix and extension of them is refused;
 * each kind of bad length or count is refused with the field and the byte named; and whatever passes
 * among 2 x 10^4 mutated messages per type decodes with the generated decoder to the same bytes again. */
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "gw_fixture.hpp"
#include "ks_test_util.h"
#include "lcm_msg.hpp"

extern "C" {
#include <cmocka.h>
}

namespace {

using ks::gw::lcm_decode;
using ks::gw::lcm_encode;

std::string text(ks_test_rng *g, size_t max)
{
    std::string s(ks_test_next(g) % (max + 1), 'x');
    for (char &c : s) c = static_cast<char>('a' + ks_test_next(g) % 26);
    return s;
}

double real(ks_test_rng *g) { return ks_test_range(g, -10.0, 10.0); }

kinsync::ks_object_poses_t poses(ks_test_rng *g)
{
    kinsync::ks_object_poses_t m{};
    m.seq = static_cast<int32_t>(ks_test_next(g));
    m.source = text(g, 12);
    m.n_frames = static_cast<int16_t>(ks_test_next(g) % 4);
    for (int i = 0; i < m.n_frames; i++) {
        kinsync::ks_object_frame_t f{};
        f.id = i;
        f.stamp_us = static_cast<int64_t>(ks_test_next(g));
        for (double &v : f.position) v = real(g);
        for (double &v : f.orientation) v = real(g);
        m.frames.push_back(f);
    }
    return m;
}

kinsync::ks_command_t command(ks_test_rng *g)
{
    kinsync::ks_command_t m{};
    m.command = static_cast<int8_t>(ks_test_next(g) % 8);
    m.param = static_cast<int8_t>(ks_test_next(g) % 5);
    m.value = static_cast<float>(real(g));
    return m;
}

kinsync::ks_joint_state_t joints(ks_test_rng *g)
{
    kinsync::ks_joint_state_t m{};
    m.n_joints = static_cast<int16_t>(ks_test_next(g) % 16);
    for (int j = 0; j < m.n_joints; j++) {
        m.position.push_back(real(g));
        m.velocity.push_back(real(g));
        m.command.push_back(real(g));
        m.statusword.push_back(static_cast<int32_t>(ks_test_next(g) % 0x10000));
        m.drive_state.push_back(text(g, 20));
    }
    return m;
}

kinsync::ks_ee_state_t ees(ks_test_rng *g)
{
    kinsync::ks_ee_state_t m{};
    m.n_ees = static_cast<int16_t>(ks_test_next(g) % 4);
    for (int e = 0; e < m.n_ees; e++) {
        for (auto *v : {&m.position, &m.rotvec, &m.target_position, &m.target_rotvec})
            v->push_back({real(g), real(g), real(g)});
        m.pos_error.push_back(real(g));
        m.rot_error.push_back(real(g));
        for (auto *v : {&m.velocity, &m.target_velocity}) v->push_back({real(g), real(g), real(g), real(g), real(g), real(g)});
    }
    return m;
}

kinsync::ks_planner_status_t status(ks_test_rng *g)
{
    kinsync::ks_planner_status_t m{};
    m.state_name = text(g, 10);
    m.reason_name = text(g, 10);
    m.n_ees = static_cast<int16_t>(ks_test_next(g) % 4);
    for (int e = 0; e < m.n_ees; e++) {
        m.err_norm.push_back(static_cast<float>(real(g)));
        m.gain.push_back(static_cast<float>(real(g)));
        m.winner.push_back(static_cast<int8_t>(ks_test_next(g) & 1));
    }
    return m;
}

kinsync::ks_fault_t fault(ks_test_rng *g)
{
    kinsync::ks_fault_t m{};
    m.source = text(g, 8);
    m.reason_name = text(g, 8);
    m.text = text(g, 60);
    return m;
}

// why of a refused message (the test fails if it passes).
template <class T>
std::string refused(const std::vector<uint8_t> &b)
{
    T m;
    std::string why;
    const bool ok = lcm_decode(b.empty() ? nullptr : b.data(), static_cast<int>(b.size()), m, &why);
    printf("  %-20s %4zu bytes: %s\n", T::getTypeName(), b.size(), ok ? "PASSED" : why.c_str());
    assert_false(ok);
    return why;
}

void put_be(std::vector<uint8_t> &b, size_t at, int64_t v, int bytes)
{
    for (int i = 0; i < bytes; i++) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * (bytes - 1 - i)));
}

bool contains(const std::string &s, const char *part)
{
    if (s.find(part) != std::string::npos) return true;
    printf("  '%s' does not hold '%s'\n", s.c_str(), part);
    return false;
}

template <class T>
void expect_layout()
{
    const ks::lcmb::Type *t = ks::gw::lcm_layout<T>();
    assert_non_null(t);
    assert_int_equal(t->fingerprint, static_cast<uint64_t>(T::getHash()));
}

void test_layout_matches_lcm_gen(void **)
{
    expect_layout<kinsync::ks_object_poses_t>();
    expect_layout<kinsync::ks_object_frame_t>();
    expect_layout<kinsync::ks_command_t>();
    expect_layout<kinsync::ks_planner_status_t>();
    expect_layout<kinsync::ks_ee_state_t>();
    expect_layout<kinsync::ks_joint_state_t>();
    expect_layout<kinsync::ks_fault_t>();
    assert_int_equal(std::size(ks::lcm_schema::kTypes), 7);
}

// Random valid messages of T pass and decode to the same bytes; every prefix and a longer buffer do not.
template <class T>
void valid_and_cut(T (*make)(ks_test_rng *), ks_test_rng *g)
{
    for (int i = 0; i < 200; i++) {
        const std::vector<uint8_t> b = lcm_encode(make(g));
        T m;
        std::string why;
        assert_true(lcm_decode(b.data(), static_cast<int>(b.size()), m, &why));
        assert_true(lcm_encode(m) == b);
        for (size_t n = 0; n < b.size(); n++) {
            assert_false(lcm_decode(b.data(), static_cast<int>(n), m, &why));
            assert_false(lcm_decode(b.data(), static_cast<int>(n), m, nullptr));  // the same without a reason
        }
        std::vector<uint8_t> longer = b;
        longer.push_back(0);
        assert_false(lcm_decode(longer.data(), static_cast<int>(longer.size()), m, &why));
        assert_true(contains(why, "1 byte after the end of the"));
    }
}

void test_valid_messages_pass_and_cuts_do_not(void **)
{
    ks_test_rng g{11};
    valid_and_cut(poses, &g);
    valid_and_cut(command, &g);
    valid_and_cut(joints, &g);
    valid_and_cut(ees, &g);
    valid_and_cut(status, &g);
    valid_and_cut(fault, &g);
}

void test_strings(void **)
{
    // OBJECT_POSES: hash 0..7, utime 8..15, seq 16..19, source length 20..23, "ab\0" 24..26, n_frames 27..28
    kinsync::ks_object_poses_t m{};
    m.source = "ab";
    const std::vector<uint8_t> good = lcm_encode(m);
    assert_int_equal(good.size(), 29);
    for (int64_t len : {INT32_MIN, -1, 0, 6, 7, INT32_MAX}) {
        auto b = good;
        put_be(b, 20, len, 4);
        const std::string why = refused<kinsync::ks_object_poses_t>(b);
        assert_true(contains(why, ("source (byte 20): string length " + std::to_string(len) + ", 5 bytes left (a length counts the NUL").c_str()));
    }
    auto b = good;
    b[26] = 'c';  // no NUL at the end
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "source (byte 20): the string of 3 bytes does not end in a NUL"));
    b = good;
    b[25] = 0;  // "a\0\0": C sees "a", C++ and Python "a\0"
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "source (byte 20): a NUL inside the string, at its byte 1"));
    // a string array: the third drive_state of a JOINT_STATE
    kinsync::ks_joint_state_t j{};
    j.n_joints = 3;
    j.position = j.velocity = j.command = {0, 0, 0};
    j.statusword = {0, 0, 0};
    j.drive_state = {"a", "b", "c"};
    b = lcm_encode(j);
    put_be(b, b.size() - 6, -7, 4);  // the last string: length (4) "c\0"
    assert_true(contains(refused<kinsync::ks_joint_state_t>(b), "drive_state[2] ("));
    assert_true(contains(refused<kinsync::ks_joint_state_t>(b), "string length -7, 2 bytes left"));
}

void test_counts(void **)
{
    ks_test_rng g{5};
    kinsync::ks_object_poses_t m = poses(&g);
    m.source = "ab";
    while (m.frames.size() < 2) m.frames.push_back(m.frames.empty() ? kinsync::ks_object_frame_t{} : m.frames[0]);
    m.n_frames = 2;
    const std::vector<uint8_t> good = lcm_encode(m);  // n_frames at 27..28, frames from 29, 72 bytes each
    auto b = good;
    put_be(b, 27, -1, 2);
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "frames (byte 29): count n_frames = -1 is negative"));
    put_be(b, 27, 32767, 2);
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b),
                         "frames (byte 29): n_frames = 32767: 32767 values need at least 72 bytes each, 144 left"));
    put_be(b, 27, 3, 2);
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "need at least 72 bytes each, 144 left"));
    put_be(b, 27, 1, 2);
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "72 bytes after the end of the ks_object_poses_t (byte 101)"));
    b = good;
    b.resize(good.size() - 3);  // the second frame's quality cut: the frames do not fit
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "frames (byte 29): n_frames = 2: 2 values need at least 72 bytes each, 141 left"));
    // two dimensions: EE_STATE position[n_ees][3]
    kinsync::ks_ee_state_t e = ees(&g);
    while (e.n_ees < 1) e = ees(&g);
    b = lcm_encode(e);  // n_ees at 20..21
    put_be(b, 20, -2, 2);
    assert_true(contains(refused<kinsync::ks_ee_state_t>(b), "position (byte 22): count n_ees = -2 is negative"));
    put_be(b, 20, 1000, 2);
    assert_true(contains(refused<kinsync::ks_ee_state_t>(b), "position (byte 22): n_ees = 1000: 3000 values need at least 8 bytes"));
}

void test_other_types_and_sizes(void **)
{
    ks_test_rng g{9};
    auto b = lcm_encode(command(&g));
    assert_true(contains(refused<kinsync::ks_object_poses_t>(b), "(the bytes are a ks_command_t)"));
    b[0] ^= 1;
    const std::string why = refused<kinsync::ks_command_t>(b);
    assert_true(contains(why, "type hash 0x63b1370c03a5f9ce, not ks_command_t's 0x62b1370c03a5f9ce"));
    assert_true(why.find("the bytes are a") == std::string::npos);
    assert_true(contains(refused<kinsync::ks_command_t>({1, 2, 3}), "3 bytes, fewer than a type hash (8)"));
    assert_true(contains(refused<kinsync::ks_command_t>({}), "0 bytes, fewer than a type hash (8)"));
    kinsync::ks_fault_t f = fault(&g);
    f.text.assign(ks::gw::kMaxLcmBytes, 'x');
    assert_true(contains(refused<kinsync::ks_fault_t>(lcm_encode(f)), "more than 65536 bytes"));
}

// 2 x 10^4 mutations per type that has lengths or counts: whatever passes the check decodes, exactly, and encodes to the same bytes.
template <class T>
void mutations(T (*make)(ks_test_rng *), ks_test_rng *g)
{
    int64_t passed = 0, refused_n = 0;
    static const int64_t interesting[] = {INT32_MIN, -1, 0, 1, 2, 0x7fff, 0x8000, 0xffff, INT32_MAX};
    for (int i = 0; i < 20000; i++) {
        std::vector<uint8_t> b = lcm_encode(make(g));
        const uint64_t r = ks_test_next(g);
        const size_t at = 8 + (r >> 8) % (b.size() - 8);  // keep the type hash
        if (r & 1) put_be(b, at < b.size() - 4 ? at : b.size() - 4, interesting[(r >> 40) % 9], (r & 2) ? 4 : 2);
        else b[at] ^= static_cast<uint8_t>(1 + (r >> 40) % 255);
        T m;
        std::string why;
        const bool quiet = lcm_decode(b.data(), static_cast<int>(b.size()), m, nullptr);
        assert_int_equal(quiet, lcm_decode(b.data(), static_cast<int>(b.size()), m, &why));
        if (quiet) {
            passed++;
            assert_true(lcm_encode(m) == b);
        } else {
            refused_n++;
        }
    }
    printf("%-20s 20000 mutations: %lld passed (and decode to the same bytes), %lld refused\n", T::getTypeName(),
           static_cast<long long>(passed), static_cast<long long>(refused_n));
    assert_true(passed > 500);
    assert_true(refused_n > 500);
}

void test_mutations(void **)
{
    ks_test_rng g{21};
    mutations(poses, &g);  // (a COMMAND has no length or count to damage)
    mutations(joints, &g);
    mutations(ees, &g);
    mutations(status, &g);
    mutations(fault, &g);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout_matches_lcm_gen), cmocka_unit_test(test_valid_messages_pass_and_cuts_do_not),
        cmocka_unit_test(test_strings),                cmocka_unit_test(test_counts),
        cmocka_unit_test(test_other_types_and_sizes),  cmocka_unit_test(test_mutations),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
