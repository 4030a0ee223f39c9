// kinsync-vision's command line (the run; `calibrate` has its own, calibrate.hpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ks::vision {

struct Options {
    std::string task = "carry";       // a shipped task name or a task file
    std::string source = "synthetic";
    std::string calibration;          // empty: the synthetic camera's file (only with --source synthetic)
    std::string detector = "markers"; // markers | colour
    bool tracking = true;
    bool smooth = true;               // poses through PoseFilter
    double rate = 0;                  // 0: the task's pose rate (synthetic), the file's own rate (video)
    double duration = -1;             // < 0: hold + the task's duration (synthetic), the whole source otherwise
    double hold = 0;                  // synthetic: the start poses first for this long (the reach phase)
    double noise = 2.0, blur = 0.6, brightness = 0.0, occlusion = 0.0;
    std::vector<std::pair<double, double>> dropouts;  // synthetic: [start, end) without frames
    unsigned seed = 1;
    bool show = false;
    std::string record;               // annotated video file
    std::string lcm_url;
};

// Exits with a message and status 2 on a bad option (0 after --help).
Options parse_options(int argc, char **argv);

// The synthetic camera's calibration file shipped with kinsync (host/vision/cameras/).
std::string synthetic_camera_file();

}  // namespace ks::vision
