// kinsync-linksend: a small host-link sender for rig tests. Uploads a paper task's setup, streams its
// object poses (static: the reach to the initial grasp; or moving) stamped in firmware time, starts
// the planner and reports what the firmware's telemetry says.
#include <poll.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "scenarios.hpp"

extern "C" {
#include "ks_link.h"
#include "socketcan.h"
}

namespace {

using Clock = std::chrono::steady_clock;

volatile sig_atomic_t stop_requested = 0;
void on_signal(int) { stop_requested = 1; }

struct Options {
    std::string can, task = "carry", results;
    double rate = 30.0, duration = 20.0;
    bool motion = false, print_start = false;
};

void usage(std::FILE *f)
{
    std::fprintf(f,
                 "usage: kinsync-linksend --can IF [--task NAME] [--rate HZ] [--duration S]\n"
                 "                        [--motion] [--results FILE]\n"
                 "       kinsync-linksend --task NAME --print-start\n"
                 "Waits for the firmware (FW_STATUS), uploads the task setup, streams the task's object poses\n"
                 "(static at the initial grasp unless --motion), sends start, and reports the EE errors each\n"
                 "second; stops after --duration S (default 20) or on SIGINT/SIGTERM, then writes --results.\n"
                 "--print-start prints the task's start joint positions (rad, comma-separated) for\n"
                 "kinsync-jointsim --start, and exits. NAME: a task file host/tasks/NAME.json (carry, the\n"
                 "default, pliers, rudder, wrench; directory $KINSYNC_TASKS when set).\n");
}

int parse(int argc, char **argv, Options &o)
{
    for (int a = 1; a < argc; a++) {
        std::string opt = argv[a];
        if (opt == "--help" || opt == "-h") {
            usage(stdout);
            std::exit(0);
        }
        if (opt == "--motion" || opt == "--print-start") {
            (opt == "--motion" ? o.motion : o.print_start) = true;
            continue;
        }
        if (a + 1 >= argc) {
            std::fprintf(stderr, "kinsync-linksend: %s needs a value\n", opt.c_str());
            return -1;
        }
        std::string v = argv[++a];
        if (opt == "--can") o.can = v;
        else if (opt == "--task") o.task = v;
        else if (opt == "--results") o.results = v;
        else if (opt == "--rate") o.rate = std::atof(v.c_str());
        else if (opt == "--duration") o.duration = std::atof(v.c_str());
        else {
            std::fprintf(stderr, "kinsync-linksend: unknown option '%s'\n", opt.c_str());
            return -1;
        }
    }
    if ((o.can.empty() && !o.print_start) || !(o.rate > 0) || !(o.duration > 0)) {
        std::fprintf(stderr, "kinsync-linksend: --can is required; --rate and --duration must be positive\n");
        return -1;
    }
    return 0;
}

// What the firmware last said, and when we heard it (for firmware-time stamps).
struct Telemetry {
    bool have_status = false;
    ks_link_status status{};
    Clock::time_point status_at;
    std::vector<float> err;
    std::vector<float> gain;
    ks_link_loop loop{};
    unsigned n_status = 0, n_faults = 0;
    ks_link_fault last_fault{};

    uint32_t fw_now() const
    {
        auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - status_at).count();
        return status.time_us + static_cast<uint32_t>(us);
    }

    void take(const ks_can_frame &f)
    {
        ks_link_ee e;
        if (ks_link_dec_status(&f, &status) == 0) {
            have_status = true;
            status_at = Clock::now();
            n_status++;
        } else if (ks_link_dec_ee(&f, &e) == 0) {
            if (e.ee >= err.size()) {
                err.resize(e.ee + 1, NAN);
                gain.resize(e.ee + 1, NAN);
            }
            err[e.ee] = e.err_norm;
            gain[e.ee] = e.gain;
        } else if (ks_link_dec_loop(&f, &loop) == 0) {
        } else if (ks_link_dec_fault(&f, &last_fault) == 0) {
            n_faults++;
        }
    }
};

int send(ks_socketcan *bus, const ks_can_frame &f)
{
    if (ks_socketcan_send(bus, &f) == 0) return 0;
    std::fprintf(stderr, "kinsync-linksend: bus refused frame 0x%03x\n", static_cast<unsigned>(f.id));
    return -1;
}

void send_task(ks_socketcan *bus, const ks::TaskMotion &task)
{
    for (size_t i = 0; i < task.grasps.size(); i++) {
        const ks::Grasp &g = task.grasps[i];
        Eigen::Vector3d rv = ks::rotvec_of(g.offset.linear());
        double v[6] = {g.offset.translation().x(), g.offset.translation().y(), g.offset.translation().z(),
                       rv.x(), rv.y(), rv.z()};
        for (uint8_t field = 0; field < KS_LINK_N_FIELDS; field++) {
            ks_link_task t{static_cast<uint8_t>(i), static_cast<uint8_t>(g.frame), field,
                           static_cast<uint8_t>(task.grasps.size()), static_cast<float>(v[field])};
            ks_can_frame f;
            if (ks_link_enc_task(&f, &t) == 0) send(bus, f);
        }
    }
}

void send_poses(ks_socketcan *bus, const ks::TaskMotion &task, double tau, uint32_t stamp, uint8_t seq)
{
    for (size_t k = 0; k < task.frames.size(); k++) {
        Eigen::Isometry3d x = task.frames[k].at(tau);
        Eigen::Vector3d rv = ks::rotvec_of(x.linear());
        ks_link_pose p{};
        p.frame_id = static_cast<uint8_t>(k);
        p.seq = seq;
        for (int c = 0; c < 3; c++) {
            p.p[c] = static_cast<float>(x.translation()[c]);
            p.rv[c] = static_cast<float>(rv[c]);
        }
        p.stamp_us = stamp;
        p.quality = 255;
        ks_can_frame f[4];
        if (ks_link_enc_pose(f, &p) == 0)
            for (auto &fr : f) send(bus, fr);
    }
}

void send_command(ks_socketcan *bus, uint8_t command)
{
    ks_link_command c{command, 0, 0, 0, 0.0f};
    ks_can_frame f;
    if (ks_link_enc_command(&f, &c) == 0) send(bus, f);
}

}  // namespace

int main(int argc, char **argv)
{
    Options o;
    if (parse(argc, argv, o) != 0) return 2;
    ks::Scenario task;
    try {
        task = ks::task_scenario(ks::task_path(o.task));
    } catch (const ks::TaskFileError &e) {
        std::fprintf(stderr, "kinsync-linksend: task '%s': %s\n", o.task.c_str(), e.what());
        return 2;
    }
    const ks::Scenario *sc = &task;
    if (o.print_start) {
        for (size_t j = 0; j < sc->start.size(); j++) std::printf("%s%.6g", j ? "," : "", sc->start[j]);
        std::printf("\n");
        return 0;
    }
    char why[256];
    static ks_socketcan bus;
    if (ks_socketcan_open(&bus, o.can.c_str(), why, sizeof why) != 0) {
        std::fprintf(stderr, "kinsync-linksend: %s\n", why);
        return 1;
    }
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    Telemetry tm;
    auto t0 = Clock::now(), next_pose = t0, next_report = t0, started_at = t0;
    bool started = false, task_sent = false;
    uint8_t seq = 0;
    const auto pose_period = std::chrono::microseconds(static_cast<long>(1e6 / o.rate));
    while (!stop_requested && std::chrono::duration<double>(Clock::now() - t0).count() < o.duration) {
        pollfd p{bus.fd, POLLIN, 0};
        poll(&p, 1, 2);
        ks_can_frame f;
        while (ks_socketcan_recv(&bus, &f) == 1) tm.take(f);
        auto now = Clock::now();
        if (!tm.have_status) continue;  // firmware not heard yet: its clock is unknown
        if (!task_sent && tm.status.state == KS_LINK_STATE_READY) {
            send_task(&bus, sc->task);
            task_sent = true;
        }
        if (now >= next_pose) {
            double tau = (o.motion && started) ? std::chrono::duration<double>(now - started_at).count() : 0.0;
            send_poses(&bus, sc->task, tau, tm.fw_now(), seq++);
            next_pose += pose_period;
        }
        if (!started && task_sent && tm.status.task_ready && tm.status.state == KS_LINK_STATE_READY) {
            send_command(&bus, KS_LINK_CMD_START);
            started = true;
            started_at = now;
        }
        if (now >= next_report) {
            std::fprintf(stderr, "linksend: t=%.1f s state %s reason %s errors", std::chrono::duration<double>(now - t0).count(),
                         ks_link_state_name(tm.status.state), ks_link_reason_name(tm.status.reason));
            for (float e : tm.err) std::fprintf(stderr, " %.6g", e);
            std::fprintf(stderr, "\n");
            next_report += std::chrono::seconds(1);
        }
    }
    if (!o.results.empty()) {
        std::ofstream r(o.results);
        r << "{\"state\": \"" << ks_link_state_name(tm.status.state) << "\", \"reason\": \""
          << ks_link_reason_name(tm.status.reason) << "\", \"fault_node\": " << int(tm.status.fault_node)
          << ", \"status_frames\": " << tm.n_status << ", \"fault_frames\": " << tm.n_faults << ", \"started\": "
          << (started ? "true" : "false") << ", \"err_norm\": [";
        for (size_t i = 0; i < tm.err.size(); i++) r << (i ? ", " : "") << (std::isfinite(tm.err[i]) ? tm.err[i] : -1.0f);
        r << "], \"loop_time_us\": " << tm.loop.loop_time_us << ", \"overruns\": " << tm.loop.overruns
          << ", \"rx_dropped\": " << tm.loop.rx_dropped << ", \"poses_dropped\": " << tm.loop.poses_dropped << "}\n";
    }
    return 0;
}
