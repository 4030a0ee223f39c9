// kinsync-taskgen: publishes a task file's object motion as LCM OBJECT_POSES at a camera-like rate,
// so that everything downstream is the same whether the poses come from a camera or from a script.
#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "lock_memory.h"
#include "mcast_route.hpp"
#include "mono_clock.hpp"
#include "poses.hpp"
#include "task_file.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int sig) { g_stop = sig; }

struct Options {
    std::string task, lcm_url;
    double rate = 0, duration = -1, hold = 0;  // rate 0 / duration < 0: the task file's
};

void usage(std::FILE *f)
{
    std::fprintf(f,
                 "usage: kinsync-taskgen --task FILE [--rate HZ] [--duration S] [--hold S] [--lcm URL]\n"
                 "Publishes the object frames of the task file FILE (host/tasks/*.json) on LCM channel\n"
                 "OBJECT_POSES (kinsync.ks_object_poses_t), stamped with CLOCK_MONOTONIC at generation:\n"
                 "first the poses at task time 0 for --hold S seconds (default 0: the reach phase), then the\n"
                 "motion for --duration S seconds (default: the task's duration), then it exits.\n"
                 "--rate HZ: messages per second (default: the task's pose_rate, 30 Hz). --lcm URL: the LCM\n"
                 "URL (default: $LCM_DEFAULT_URL, else LCM's loopback-only default). SIGINT/SIGTERM stop it.\n");
}

[[noreturn]] void bad(const std::string &why)
{
    std::fprintf(stderr, "kinsync-taskgen: %s\n", why.c_str());
    usage(stderr);
    std::exit(2);
}

// The value of a numeric option, which must lie in [lo, hi].
double number(const std::string &opt, const char *v, double lo, double hi, const char *expected)
{
    char *end = nullptr;
    double x = std::strtod(v, &end);
    if (*v == '\0' || *end != '\0' || !std::isfinite(x) || x < lo || x > hi)
        bad(opt + " takes " + expected + ", not '" + v + "'");
    return x;
}

Options parse(int argc, char **argv)
{
    Options o;
    for (int a = 1; a < argc; a++) {
        std::string opt = argv[a];
        if (opt == "--help" || opt == "-h") {
            usage(stdout);
            std::exit(0);
        }
        if (opt != "--task" && opt != "--rate" && opt != "--duration" && opt != "--hold" && opt != "--lcm")
            bad("unknown option '" + opt + "'");
        if (a + 1 >= argc) bad(opt + " needs a value");
        const char *v = argv[++a];
        if (opt == "--task") o.task = v;
        else if (opt == "--lcm") o.lcm_url = v;
        else if (opt == "--rate") o.rate = number(opt, v, ks::kPoseRateMinHz, ks::kPoseRateMaxHz, "a rate in [0.1, 1000] Hz");
        else if (opt == "--duration") o.duration = number(opt, v, 0, 1e7, "a number of seconds in [0, 1e7]");
        else o.hold = number(opt, v, 0, 1e7, "a number of seconds in [0, 1e7]");
    }
    if (o.task.empty()) bad("--task FILE is required");
    return o;
}

}  // namespace

int main(int argc, char **argv)
{
    Options o = parse(argc, argv);
    ks::TaskFile t;
    try {
        t = ks::load_task_for_robot(o.task);
    } catch (const ks::TaskFileError &e) {
        std::fprintf(stderr, "kinsync-taskgen: %s\n", e.what());
        return 2;
    }
    const double rate = o.rate > 0 ? o.rate : t.rate_hz;
    const double duration = o.duration >= 0 ? o.duration : t.task.duration;
    const char *env_url = std::getenv("LCM_DEFAULT_URL");
    const std::string url = !o.lcm_url.empty() ? o.lcm_url : env_url ? env_url : "";
    lcm::LCM lcm(url);
    if (!lcm.good()) {
        std::string why = ks::gw::multicast_diagnosis();
        std::fprintf(stderr, "kinsync-taskgen: LCM cannot start on '%s': %s\n", url.empty() ? "(LCM's default)" : url.c_str(),
                     why.empty() ? "lo has the multicast route LCM needs (224.0.0.0/4), so check the URL"
                                 : ("LCM needs a multicast route on lo, and " + why).c_str());
        return 1;
    }
    ks_lock_memory("kinsync-taskgen");  // its publishing is the poses' clock: no page fault in the loop
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::fprintf(stderr, "taskgen: task '%s', object frames: %zu, on OBJECT_POSES at %.4g Hz: hold %.4g s, motion %.4g s\n",
                 t.name.c_str(), t.task.frames.size(), rate, o.hold, duration);

    const int64_t t0 = ks::mono_us(), period_us = std::llround(1e6 / rate);
    int64_t next = t0, next_report = t0 + 1000000;
    long sent = 0, failed = 0;
    int32_t seq = 0;
    while (!g_stop) {
        ks::sleep_until_us(next);  // EINTR: the loop checks g_stop
        if (g_stop) break;
        const int64_t now = ks::mono_us();
        const double t_run = double(now - t0) * 1e-6;
        if (t_run > o.hold + duration) break;
        const double tau = ks::task_time(t_run, o.hold);
        kinsync::ks_object_poses_t m = ks::object_poses(t.task, tau, now, seq++);
        if (lcm.publish("OBJECT_POSES", &m) == 0) sent++;
        else failed++;
        if (now >= next_report) {
            std::fprintf(stderr, "taskgen: t=%.1f s %s tau=%.3f s, %ld sent, %ld failed, seq %d\n", t_run,
                         t_run < o.hold ? "hold" : "motion", tau, sent, failed, m.seq);
            next_report += 1000000;
        }
        next += period_us;
        if (next < now) next = now;  // fell behind (a stalled machine): resume the rate from now
    }
    std::fprintf(stderr, "taskgen: %s after %.1f s: %ld messages sent, %ld failed\n",
                 g_stop ? (g_stop == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM") : "done",
                 double(ks::mono_us() - t0) * 1e-6, sent, failed);
    return failed ? 1 : 0;
}
