#include "options.hpp"

#include <cstdlib>

#include "ks_robots.h"

namespace ks::gw {

namespace {

std::string robot_names()
{
    std::string s;
    for (const ks_model *const *m = ks_robots; *m; m++) s += std::string(s.empty() ? "" : " ") + (*m)->name;
    return s;
}

}  // namespace

std::string usage_text()
{
    return "usage: kinsync-gateway --can IF --robot NAME --task FILE [--lcm URL] [--autostart] [--pose-timeout MS]\n"
           "                      [--help]\n"
           "Joins LCM and the kinsync CAN bus: uploads the task's grasps and planner settings to the firmware,\n"
           "forwards OBJECT_POSES and COMMAND to it, and publishes PLANNER_STATUS, JOINT_STATE, EE_STATE and\n"
           "FAULTS from its telemetry and the drives' PDOs. Every input is checked; rejects are counted and\n"
           "reported (FAULTS, PLANNER_STATUS, a status line on stderr each second).\n"
           "\n"
           "  --can IF      CAN interface (vcan0 in the rig, can0 on a real bus)\n"
           "  --robot NAME  robot model: " + robot_names() + "\n"
           "  --task FILE   task file: object frames, grasps, firmware gains (a bare name such as carry\n"
           "                is the shipped host/tasks/carry.json)\n"
           "  --lcm URL     LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)\n"
           "  --autostart   send start once the firmware holds the task and poses flow\n"
           "  --pose-timeout MS\n"
           "                the firmware's pose timeout (its --pose-timeout; default 200, 1..10000): poses\n"
           "                flow for --autostart while no gap between them is longer\n"
           "  --help        this text\n"
           "\n"
           "Exit status: 0 after SIGINT or SIGTERM; 1 when CAN or LCM cannot start or the bus fails; 2 for bad\n"
           "options or a task file that cannot be used.\n";
}

bool parse_options(int argc, const char *const *argv, Options &o, std::string &err)
{
    for (int a = 1; a < argc; a++) {
        const std::string opt = argv[a];
        if (opt == "--help" || opt == "-h") {
            o.help = true;
            return true;
        }
        if (opt == "--autostart") {
            o.autostart = true;
            continue;
        }
        if (opt == "--pose-timeout") {
            const char *v = a + 1 < argc ? argv[++a] : "";
            char *end;
            const long ms = std::strtol(v, &end, 10);
            if (!*v || *end || ms < 1 || ms > 10000) {
                err = "--pose-timeout takes a whole number of ms from 1 to 10000, not '" + std::string(v) + "'";
                return false;
            }
            o.pose_timeout_ms = int(ms);
            continue;
        }
        std::string *value = opt == "--can" ? &o.can : opt == "--robot" ? &o.robot_name : opt == "--task" ? &o.task
                           : opt == "--lcm" ? &o.lcm_url : nullptr;
        if (!value) {
            err = opt.rfind("-", 0) == 0 ? "unknown option '" + opt + "'" : "unexpected argument '" + opt + "'";
            return false;
        }
        if (a + 1 >= argc || std::string(argv[a + 1]).empty()) {
            err = "option " + opt + " needs a value";
            return false;
        }
        *value = argv[++a];
    }
    const char *missing = o.can.empty() ? "--can IF" : o.robot_name.empty() ? "--robot NAME" : o.task.empty() ? "--task FILE" : nullptr;
    if (missing) {
        err = std::string(missing) + " is required";
        return false;
    }
    o.robot = ks_robot_find(o.robot_name.c_str());
    if (!o.robot) {
        err = "unknown robot '" + o.robot_name + "' (robots: " + robot_names() + ")";
        return false;
    }
    return true;
}

}  // namespace ks::gw
