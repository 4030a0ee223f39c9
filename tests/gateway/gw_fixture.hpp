// Shared fixture of the gateway tests: a task built in code for dual_arm_13, a Gateway whose callbacks
// record what it sends and publishes, and builders of the frames and messages it is fed (with the
// firmware's own encoders and the generated LCM types, never the gateway's code).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "gateway.hpp"
#include "kinsync/ks_command_t.hpp"
#include "kinsync/ks_ee_state_t.hpp"
#include "kinsync/ks_fault_t.hpp"
#include "kinsync/ks_joint_state_t.hpp"
#include "kinsync/ks_object_poses_t.hpp"
#include "kinsync/ks_planner_status_t.hpp"

extern "C" {
#include "ks_cia.h"
#include "ks_link.h"
#include "ks_robots.h"
}

namespace gwt {

inline const ks_model *robot() { return ks_robot_find("dual_arm_13"); }

// Two object frames; EE 0 follows frame 1 and EE 1 frame 0 (so a frame/EE mix-up shows), with grasps
// that have both a translation and a rotation.
inline ks::TaskFile task()
{
    ks::TaskFile t;
    t.path = "test-task.json";
    t.name = "test";
    t.robot = "dual_arm_13";
    t.task.frames.resize(2);
    ks::Grasp g0, g1;
    g0.frame = 1;
    g0.offset = Eigen::Translation3d(0.11, -0.02, 0.03) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized());
    g1.frame = 0;
    g1.offset = Eigen::Translation3d(-0.12, 0.01, 0.0) * Eigen::AngleAxisd(2.9, Eigen::Vector3d(-1, 0.5, 0.3).normalized());
    t.task.grasps = {g0, g1};
    t.firmware.method = KS_METHOD_TRADITIONAL;
    t.firmware.network = false;
    t.firmware.mu = 0.031f;
    t.firmware.lambda = 0.0125f;
    t.firmware.subbase_gain = 0.25f;
    t.firmware.network_eta = 0.045f;
    return t;
}

// What the gateway did, channel by channel.
struct Capture {
    std::vector<ks_can_frame> sent;
    std::vector<std::pair<std::string, std::vector<uint8_t>>> published;
    std::vector<std::string> log;
    int accept = -1;  // frames the bus takes before it refuses (-1: all)
    bool publish_ok = true;  // what LCM answers to a publish

    ks::gw::GatewayIo io()
    {
        ks::gw::GatewayIo io;
        io.send_can = [this](const ks_can_frame &f) {
            if (accept == 0) return false;
            if (accept > 0) accept--;
            sent.push_back(f);
            return true;
        };
        io.publish = [this](const char *ch, const std::vector<uint8_t> &b) {
            published.emplace_back(ch, b);
            return publish_ok;
        };
        io.log = [this](const std::string &l) { log.push_back(l); };
        return io;
    }

    // Every message published on channel, decoded; a message that does not decode fails the test.
    template <class T>
    std::vector<T> take(const std::string &channel, bool *all_decoded = nullptr) const
    {
        std::vector<T> out;
        bool ok = true;
        for (const auto &p : published) {
            if (p.first != channel) continue;
            T m;
            ok = ok && m.decode(p.second.data(), 0, static_cast<int>(p.second.size())) == static_cast<int>(p.second.size());
            out.push_back(m);
        }
        if (all_decoded) *all_decoded = ok;
        return out;
    }

    void clear()
    {
        sent.clear();
        published.clear();
        log.clear();
    }
};

inline ks::gw::GatewayConfig config(bool autostart = false)
{
    ks::gw::GatewayConfig c;
    c.robot = robot();
    c.task = task();
    c.autostart = autostart;
    return c;
}

inline ks_can_frame status_frame(uint8_t state, bool task_ready, uint32_t time_us, uint8_t reason = 0, uint8_t node = 0)
{
    ks_link_status s{state, reason, node, true, true, task_ready, time_us};
    ks_can_frame f{};
    ks_link_enc_status(&f, &s);
    return f;
}

inline ks_can_frame ee_frame(uint8_t ee, bool winner, float gain, float err)
{
    ks_link_ee e{ee, winner, gain, err};
    ks_can_frame f{};
    ks_link_enc_ee(&f, &e);
    return f;
}

inline ks_can_frame loop_frame(uint16_t loop_us, uint16_t overruns, uint16_t rx_dropped, uint16_t poses_dropped)
{
    ks_link_loop l{loop_us, overruns, rx_dropped, poses_dropped};
    ks_can_frame f{};
    ks_link_enc_loop(&f, &l);
    return f;
}

inline ks_can_frame pdo_frame(uint32_t base, uint8_t node, uint16_t word, int32_t pos)
{
    ks_pdo p{word, pos};
    ks_can_frame f{};
    ks_enc_pdo(&f, base, node, &p);
    return f;
}

inline ks_can_frame sync_frame()
{
    ks_can_frame f{};
    ks_enc_sync(&f);
    return f;
}

inline kinsync::ks_object_frame_t object_frame(int id, int64_t stamp, const Eigen::Vector3d &p, const Eigen::Quaterniond &q,
                                               float quality = 1.0f)
{
    kinsync::ks_object_frame_t f{};
    f.id = id;
    f.stamp_us = stamp;
    for (int c = 0; c < 3; c++) f.position[c] = p[c];
    f.orientation[0] = q.w();
    f.orientation[1] = q.x();
    f.orientation[2] = q.y();
    f.orientation[3] = q.z();
    f.quality = quality;
    return f;
}

inline std::vector<uint8_t> poses_msg(int32_t seq, const std::vector<kinsync::ks_object_frame_t> &frames,
                                      const std::string &source = "test")
{
    kinsync::ks_object_poses_t m{};
    m.utime = 0;
    m.seq = seq;
    m.source = source;
    m.n_frames = static_cast<int16_t>(frames.size());
    m.frames = frames;
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
}

inline std::vector<uint8_t> command_msg(int8_t command, int8_t method = 0, int8_t network = 0, int8_t param = 0,
                                        float value = 0.0f)
{
    kinsync::ks_command_t m{};
    m.seq = 0;
    m.command = command;
    m.method = method;
    m.network = network;
    m.param = param;
    m.value = value;
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
}

inline void feed(ks::gw::Gateway &g, const char *channel, const std::vector<uint8_t> &b, int64_t now)
{
    g.on_lcm(channel, b.data(), static_cast<int>(b.size()), now);
}

}  // namespace gwt
