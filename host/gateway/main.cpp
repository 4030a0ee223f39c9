// kinsync-gateway: the Gateway core (gateway.hpp) on SocketCAN and LCM. One thread: poll on the CAN
// socket and the LCM socket, a tick at least every 50 ms (1 ms while frames wait for the bus).
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "gateway.hpp"
#include "lcm_msg.hpp"
#include "lcm_receiver_first.hpp"
#include "mcast_route.hpp"
#include "mono_clock.hpp"
#include "options.hpp"
#include "task_file.hpp"

extern "C" {
#include "lock_memory.h"
#include "socketcan.h"
}

namespace {

constexpr const char *kProg = "kinsync-gateway";
// Per loop pass at most so many CAN frames, then so many LCM messages: neither input waits for the
// other to run dry. An unbounded CAN drain never ended while the frames came as fast as a starved
// gateway took them in, and poses waited 640 ms in the rig (docs/rig.md).
constexpr int kCanPerPass = 64;
constexpr int kLcmPerPass = 64;
constexpr const char *kLcmDefault = "udpm://239.255.76.67:7667?ttl=0";

volatile sig_atomic_t stop_requested = 0;
void on_signal(int) { stop_requested = 1; }

// Exit statuses: 2 for what the command line asks for (options, the task file it names), 1 for what the
// machine refuses (CAN, LCM, the bus failing later).
int fail(int status, const std::string &msg, bool options = false)
{
    std::fprintf(stderr, "%s: error: %s%s\n", kProg, msg.c_str(), options ? " (kinsync-gateway --help lists the options)" : "");
    return status;
}

struct LcmInput {
    ks::gw::Gateway *gw;
};

void on_lcm(const lcm::ReceiveBuffer *rb, const std::string &channel, LcmInput *in)
{
    try {
        in->gw->on_lcm(channel, rb->data, static_cast<int>(rb->data_size), ks::mono_us());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s: %s message dropped: %s\n", kProg, channel.c_str(), e.what());
    }
}

}  // namespace

int main(int argc, char **argv)
{
    ks::gw::Options o;
    std::string err;
    if (!ks::gw::parse_options(argc, argv, o, err)) return fail(2, err, true);
    if (o.help) {
        std::fputs(ks::gw::usage_text().c_str(), stdout);
        return 0;
    }
    ks::gw::GatewayConfig cfg;
    cfg.robot = o.robot;
    cfg.autostart = o.autostart;
    cfg.flow_us = int64_t(o.pose_timeout_ms) * 1000;
    try {
        // a bare name (carry) is a shipped task: host/tasks/carry.json
        const bool name = o.task.find('/') == std::string::npos && o.task.size() > 0 &&
                          (o.task.size() < 5 || o.task.compare(o.task.size() - 5, 5, ".json") != 0);
        cfg.task = ks::load_task_for_robot(name ? ks::task_path(o.task) : o.task);
    } catch (const std::exception &e) {
        return fail(2, e.what());
    }
    if (!cfg.task.robot.empty() && cfg.task.robot != o.robot->name)
        return fail(2, cfg.task.path + ": robot: the task is for robot '" + cfg.task.robot + "', not --robot " + o.robot->name);

    char why[256];
    ks_lock_memory(kProg);
    static ks_socketcan bus;
    if (ks_socketcan_open(&bus, o.can.c_str(), why, sizeof why) != 0) return fail(1, why);

    const char *env_url = std::getenv("LCM_DEFAULT_URL");
    const std::string url = !o.lcm_url.empty() ? o.lcm_url : (env_url && *env_url) ? env_url : kLcmDefault;
    lcm::LCM lcm(url);
    if (!lcm.good()) {
        std::string msg = "LCM cannot start on " + url;
        if (url.rfind("udpm://", 0) == 0) {
            const std::string d = ks::gw::multicast_diagnosis();
            msg += d.empty() ? " (lo has a multicast route: check the URL and that UDP sockets are allowed)" : ": " + d;
        }
        return fail(1, msg);
    }
    if (url.rfind("udpm://", 0) == 0) {
        const std::string d = ks::gw::multicast_diagnosis();
        if (!d.empty()) std::fprintf(stderr, "%s: warning: LCM started, but %s (if no messages arrive, this is why)\n", kProg, d.c_str());
    }

    ks::gw::GatewayIo io;
    io.send_can = [](const ks_can_frame &f) { return ks_socketcan_send(&bus, &f) == 0; };
    io.publish = [&lcm](const char *channel, const std::vector<uint8_t> &b) {
        return lcm.publish(channel, b.data(), static_cast<unsigned>(b.size())) == 0;
    };
    io.log = [](const std::string &line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    std::unique_ptr<ks::gw::Gateway> gw;
    try {
        gw = std::make_unique<ks::gw::Gateway>(cfg, io);
    } catch (const std::exception &e) {
        return fail(2, e.what());
    }
    LcmInput in{gw.get()};
    lcm.subscribeFunction(ks::gw::kChanObjectPoses, &on_lcm, &in);
    lcm.subscribeFunction(ks::gw::kChanCommand, &on_lcm, &in);
    if (const std::string rt = ks::lcm_receiver_first(); !rt.empty()) std::fprintf(stderr, "%s: %s\n", kProg, rt.c_str());

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::fprintf(stderr, "%s: task '%s' (%zu EEs, %zu object frames) for %s on %s, LCM %s%s; waiting for FW_STATUS\n",
                 kProg, cfg.task.name.c_str(), cfg.task.task.grasps.size(), cfg.task.task.frames.size(), o.robot->name,
                 o.can.c_str(), url.c_str(), o.autostart ? ", --autostart" : "");

    int status = 0;
    pollfd p[2] = {{bus.fd, POLLIN, 0}, {lcm.getFileno(), POLLIN, 0}};
    while (!stop_requested) {
        const int r = poll(p, 2, gw->tx_pending() ? 1 : 50);
        if (r < 0 && errno != EINTR) {
            std::fprintf(stderr, "%s: error: poll failed: %s\n", kProg, std::strerror(errno));
            status = 1;
            break;
        }
        if (r > 0 && (p[0].revents & (POLLERR | POLLHUP | POLLNVAL))) {
            std::fprintf(stderr, "%s: error: CAN interface %s failed (down or removed?)\n", kProg, o.can.c_str());
            status = 1;
            break;
        }
        ks_can_frame f;
        int got = 0;
        for (int i = 0; i < kCanPerPass && (got = ks_socketcan_recv(&bus, &f)) == 1; i++) gw->on_can(f, ks::mono_us());
        if (got < 0) {
            std::fprintf(stderr, "%s: error: reading %s failed: %s (interface down?)\n", kProg, o.can.c_str(), std::strerror(errno));
            status = 1;
            break;
        }
        // up to kLcmPerPass messages, not one per pass: the gateway's socket also gets its own ~300
        // messages/s (multicast loopback), and one per pass let poses queue behind them (367 ms
        // in the rig: the firmware held on a stale target)
        if (r > 0 && (p[1].revents & POLLIN))
            for (int i = 0; i < kLcmPerPass && lcm.handleTimeout(0) > 0; i++) {
            }
        gw->tick(ks::mono_us());
    }
    if (status == 0) std::fprintf(stderr, "%s: stopping\n%s\n", kProg, gw->status_line().c_str());
    ks_socketcan_close(&bus);
    return status;
}
