/* Host <-> firmware clock mapping: ClockMap against a brute-force window minimum of simulated arrivals
 * (true offset + random delays), across the 2^32 us wrap, through a scheduling stall, a gateway that
 * stays seconds behind, firmware reboots (after a short and a long uptime, and one that leaves the clock
 * near the old one) and clock drift;
 * and the gateway's choice of the SYNC arrival as the host time of FW_STATUS.TimeUs. */
#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>

#include "gw_fixture.hpp"
#include "ks_test_util.h"

extern "C" {
#include <cmocka.h>
}

using ks::gw::ClockMap;

namespace {

const int64_t kPeriod = 10000;    // 100 Hz
const int64_t kWindow = 20000000;  // ClockMap's default window

// delay >= 50 us, exponential tail with mean 2 ms
int64_t delay(ks_test_rng *g) { return 50 + static_cast<int64_t>(-2000.0 * std::log(1.0 - ks_test_uniform(g))); }

void test_min_over_window(void **)
{
    ks_test_rng g{1};
    ClockMap c;
    assert_false(c.valid());
    const int64_t offset = 123456789;  // host - fw
    std::vector<std::pair<int64_t, int64_t>> arrivals;  // (host arrival, delay)
    for (int k = 0; k < 500; k++) {
        const int64_t fw = 1000000 + k * kPeriod, d = delay(&g), host = fw + offset + d;
        c.sample(static_cast<uint32_t>(fw), host);
        arrivals.emplace_back(host, d);
        int64_t best = INT64_MAX;
        for (const auto &a : arrivals)
            if (a.first >= host - kWindow) best = std::min(best, a.second);
        assert_true(c.valid());
        assert_int_equal(c.offset_us(), offset + best);
        assert_int_equal(c.to_fw(host), static_cast<uint32_t>(host - offset - best));
        assert_int_equal(c.to_host(fw), fw + offset + best);
    }
    assert_int_equal(c.resets(), 0);
}

void test_wrap(void **)
{
    ClockMap c;
    const uint64_t start = (1ull << 32) - 500000;  // 0.5 s before the firmware clock wraps
    const int64_t offset = -7000000;                // the firmware clock may be ahead of the host's
    for (int k = 0; k < 200; k++) {
        const uint64_t fw = start + static_cast<uint64_t>(k) * kPeriod;
        const int64_t host = static_cast<int64_t>(fw) + offset + 100;
        const int64_t unwrapped = c.sample(static_cast<uint32_t>(fw), host);
        assert_int_equal(unwrapped, static_cast<int64_t>(fw));  // continuous past 2^32
        assert_int_equal(c.to_fw(host + 5000), static_cast<uint32_t>(fw + 5000));
    }
    assert_int_equal(c.offset_us(), offset + 100);
}

void test_stall_is_not_a_jump(void **)
{
    ClockMap c;
    const int64_t offset = 1000;
    int64_t fw = 0;
    for (int k = 0; k < 100; k++, fw += kPeriod) c.sample(static_cast<uint32_t>(fw), fw + offset + 100);
    // the gateway sleeps 300 ms: 30 periods arrive at once, then steady again
    const int64_t wake = fw + offset + 300000;
    for (int k = 0; k < 30; k++, fw += kPeriod) c.sample(static_cast<uint32_t>(fw), wake);
    for (int k = 0; k < 100; k++, fw += kPeriod) c.sample(static_cast<uint32_t>(fw), fw + offset + 150);
    assert_int_equal(c.offset_us(), offset + 100);
    assert_int_equal(c.resets(), 0);
}

// A slow, congested link (the image's SLCAN line): every status late by 29 ms for 3 s, then by
// 94 ms for 1.5 s, then on time again. Neither is a new offset nor a reboot.
void test_congestion_is_not_a_jump(void **)
{
    ClockMap c;
    const int64_t offset = 5000;
    int64_t fw = 0;
    for (int k = 0; k < 100; k++, fw += 100000) c.sample(static_cast<uint32_t>(fw), fw + offset + 18000);  // 10 Hz, 18 ms
    for (int k = 0; k < 30; k++, fw += 100000) {
        c.sample(static_cast<uint32_t>(fw), fw + offset + 18000 + 29000);
        assert_int_equal(c.offset_us(), offset + 18000);
    }
    for (int k = 0; k < 15; k++, fw += 100000) {
        c.sample(static_cast<uint32_t>(fw), fw + offset + 18000 + 94000);
        assert_int_equal(c.offset_us(), offset + 18000);
    }
    for (int k = 0; k < 250; k++, fw += 100000) c.sample(static_cast<uint32_t>(fw), fw + offset + 20000);
    assert_int_equal(c.offset_us(), offset + 20000);  // the 18 ms samples left the window
    assert_int_equal(c.resets(), 0);
}

// The fault sweep on a slow guest: the gateway read its CAN socket 0.6 s, then 1.8 s behind, for 7 s
// each. Every sample is late; none is a new clock (a lag longer than the window would be followed).
void test_gateway_behind_is_not_a_jump(void **)
{
    ClockMap c;
    const int64_t offset = 150;
    int64_t fw = 0;
    for (int k = 0; k < 500; k++, fw += kPeriod) c.sample(static_cast<uint32_t>(fw), fw + offset);
    for (int64_t behind : {600000, 1800000})
        for (int k = 0; k < 700; k++, fw += kPeriod) {
            c.sample(static_cast<uint32_t>(fw), fw + offset + behind);
            assert_int_equal(c.offset_us(), offset);
        }
    assert_int_equal(c.resets(), 0);
}

// A reboot restarts the firmware clock from 0: followed at the first sample, after an uptime of 40 s
// and of 50 min (past 2^31 us, where a step back looks like one ahead modulo 2^32)
void test_reboot(void **)
{
    for (int64_t uptime : {40000000ll, 3000000000ll}) {
        ClockMap c;
        const int64_t host0 = 50000000, offset = host0 - uptime;
        int64_t host = host0;
        for (int k = 0; k < 100; k++, host += kPeriod) c.sample(static_cast<uint32_t>(host - offset), host + 200);
        const int64_t reboot = host + 1200000, offset2 = reboot; /* 1.2 s of boot without FW_STATUS */
        host = reboot;
        c.sample(0, host + 300);
        assert_int_equal(c.resets(), 1);
        assert_int_equal(c.offset_us(), offset2 + 300);
        for (int k = 1; k < 100; k++) c.sample(static_cast<uint32_t>(k * kPeriod), host + k * kPeriod + 250);
        assert_int_equal(c.offset_us(), offset2 + 250);
        assert_int_equal(c.resets(), 1);
    }
    // a clock that jumps ahead (offset shrinks) is followed at once: a lower sample is always better
    ClockMap c;
    for (int k = 0; k < 100; k++) c.sample(static_cast<uint32_t>(k * kPeriod), k * kPeriod + 1000);
    c.sample(static_cast<uint32_t>(100 * kPeriod + 3000000), 100 * kPeriod + 1000);
    assert_int_equal(c.offset_us(), 1000 - 3000000);
}

// A reboot that left the clock near where the old one would be (0.4 s behind it): not a jump, followed
// as the old samples leave the window
void test_small_reboot_followed_by_the_window(void **)
{
    ClockMap c;
    for (int k = 0; k < 100; k++) c.sample(static_cast<uint32_t>(k * kPeriod), k * kPeriod + 100);
    int64_t host = 100 * kPeriod + 700000;
    for (; host < 100 * kPeriod + 700000 + kWindow + kPeriod; host += kPeriod) c.sample(static_cast<uint32_t>(host - 400000 - 100), host);
    assert_int_equal(c.resets(), 0);
    assert_int_equal(c.offset_us(), 400000 + 100);
}

void test_drift(void **)
{
    ks_test_rng g{5};
    ClockMap c;
    const double ppm = 100e-6;  // the firmware's crystal is 100 ppm fast
    double worst = 0.0;
    for (int k = 0; k < 1000; k++) {
        const int64_t host = 1000000 + k * kPeriod;
        const int64_t fw = static_cast<int64_t>(std::llround(static_cast<double>(host) * (1.0 + ppm)));
        c.sample(static_cast<uint32_t>(fw), host + delay(&g));
        if (k > 300) worst = std::fmax(worst, std::fabs(static_cast<double>(static_cast<int64_t>(c.to_fw(host)) - fw)));
    }
    printf("worst firmware-time error with 100 ppm drift: %.0f us (drift over the window: %.0f us)\n", worst,
           ppm * static_cast<double>(kWindow));
    assert_true(worst <= ppm * static_cast<double>(kWindow) + 200.0);
    assert_int_equal(c.resets(), 0);
}

// The gateway pairs FW_STATUS.TimeUs with the arrival of its period's SYNC, not with its own arrival.
void test_gateway_uses_sync_arrival(void **)
{
    gwt::Capture cap;
    ks::gw::Gateway g(gwt::config(), cap.io());
    const int64_t h = 9000000;
    const uint32_t t = 4000000;
    g.on_can(gwt::sync_frame(), h);
    g.on_can(gwt::status_frame(KS_LINK_STATE_ENABLE, false, t), h + 4000);  // sent after the plan
    assert_true(g.clock().valid());
    assert_int_equal(g.clock().offset_us(), h - t);
    // CONFIGURE: no SYNC, the status goes out at the period start: its own arrival (higher: not the min)
    g.on_can(gwt::status_frame(KS_LINK_STATE_CONFIGURE, false, t + 10000), h + 10000 + 700);
    assert_int_equal(g.clock().offset_us(), h - t);
    // a SYNC long before the status (lost statuses) is not paired with it
    gwt::Capture cap2;
    ks::gw::Gateway g2(gwt::config(), cap2.io());
    g2.on_can(gwt::sync_frame(), h);
    g2.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, t + 80000), h + 80000 + 900);
    assert_int_equal(g2.clock().offset_us(), h - t + 900);
    // a SYNC that came before the previous status is not paired again
    g2.on_can(gwt::status_frame(KS_LINK_STATE_READY, false, t + 90000), h + 90000 + 300);
    assert_int_equal(g2.clock().offset_us(), h - t + 300);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_min_over_window),    cmocka_unit_test(test_wrap),  cmocka_unit_test(test_stall_is_not_a_jump),
        cmocka_unit_test(test_congestion_is_not_a_jump), cmocka_unit_test(test_gateway_behind_is_not_a_jump),
        cmocka_unit_test(test_small_reboot_followed_by_the_window),
        cmocka_unit_test(test_reboot),             cmocka_unit_test(test_drift), cmocka_unit_test(test_gateway_uses_sync_arrival),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
