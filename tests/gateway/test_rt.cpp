/* lcm_receiver_first (host/common): under SCHED_FIFO the caller steps one priority below LCM's
 * receive thread, which a real LCM instance creates at subscribe with the caller's priority (read
 * back from the kernel per thread); not real-time: nothing changes; at the lowest priority: said.
 * Needs permission for SCHED_FIFO (root); without it the real-time cases are skipped, saying so. */
#include <dirent.h>
#include <lcm/lcm.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "lcm_receiver_first.hpp"

extern "C" {
#include <cmocka.h>
}

namespace {

bool set_self(int policy, int prio)
{
    sched_param sp{};
    sp.sched_priority = prio;
    return pthread_setschedparam(pthread_self(), policy, &sp) == 0;
}

int self_priority()
{
    int policy = 0;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    return sp.sched_priority;
}

// real-time priority of every thread of this process, from the kernel
std::vector<std::pair<pid_t, int>> thread_priorities()
{
    std::vector<std::pair<pid_t, int>> out;
    DIR *d = opendir("/proc/self/task");
    while (dirent *e = d ? readdir(d) : nullptr) {
        if (e->d_name[0] == '.') continue;
        const pid_t tid = static_cast<pid_t>(std::atoi(e->d_name));
        sched_param sp{};
        sched_getparam(tid, &sp);
        out.emplace_back(tid, sp.sched_priority);
    }
    if (d) closedir(d);
    return out;
}

void on_msg(const lcm_recv_buf_t *, const char *, void *) {}

void test_not_realtime_unchanged(void **)
{
    assert_true(set_self(SCHED_OTHER, 0));
    assert_string_equal(ks::lcm_receiver_first().c_str(), "");
    int policy = -1;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    assert_int_equal(policy, SCHED_OTHER);
}

void test_lcm_receiver_above_loop(void **)
{
    if (!set_self(SCHED_FIFO, 20)) skip();
    lcm_t *lcm = lcm_create("udpm://239.255.76.67:7693?ttl=0");
    assert_non_null(lcm);
    lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", on_msg, nullptr);
    const std::string said = ks::lcm_receiver_first();
    assert_string_equal(said.c_str(), "loop at real-time priority 19, LCM's receive thread at 20");
    assert_int_equal(self_priority(), 19);
    const pid_t me = static_cast<pid_t>(gettid());
    int receivers = 0;
    for (const auto &[tid, prio] : thread_priorities()) {
        if (tid == me) {
            assert_int_equal(prio, 19);
        } else {
            assert_int_equal(prio, 20);  // LCM's receive thread kept the caller's old priority
            receivers++;
        }
    }
    assert_int_equal(receivers, 1);
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    set_self(SCHED_OTHER, 0);
}

void test_lowest_priority_said(void **)
{
    if (!set_self(SCHED_FIFO, sched_get_priority_min(SCHED_FIFO))) skip();
    const std::string said = ks::lcm_receiver_first();
    assert_true(said.find("lowest real-time priority") != std::string::npos);
    assert_int_equal(self_priority(), sched_get_priority_min(SCHED_FIFO));
    set_self(SCHED_OTHER, 0);
}

}  // namespace

int main()
{
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_not_realtime_unchanged),
        cmocka_unit_test(test_lcm_receiver_above_loop),
        cmocka_unit_test(test_lowest_priority_said),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
