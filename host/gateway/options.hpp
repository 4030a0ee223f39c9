// kinsync-gateway's command line.
#pragma once

#include <string>

extern "C" {
#include "ks_model.h"
}

namespace ks::gw {

struct Options {
    std::string can, robot_name, task, lcm_url;
    const ks_model *robot = nullptr;
    bool autostart = false, help = false;
    int pose_timeout_ms = 200;  // the firmware's --pose-timeout: --autostart's "poses flow" allows no longer gap
};

// The --help text.
std::string usage_text();

// Parses argv. True with o filled (o.help: print usage_text and exit 0); false with err set to one line
// naming the option and what is wrong (exit 2).
bool parse_options(int argc, const char *const *argv, Options &o, std::string &err);

}  // namespace ks::gw
