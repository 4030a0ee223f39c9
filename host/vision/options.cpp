#include "options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "task_file.hpp"

#ifndef KS_VISION_DIR
#define KS_VISION_DIR "host/vision"
#endif

namespace ks::vision {

namespace {

const char *const kUsage =
    "usage: kinsync-vision [--task NAME|FILE] [--source SRC] [--calibration FILE] [--detector markers|colour]\n"
    "                      [--tracking on|off] [--smooth on|off] [--rate HZ] [--duration S] [--hold S] [--show] [--record FILE]\n"
    "                      [--noise SIGMA] [--blur SIGMA] [--brightness A] [--occlusion F] [--dropout START:LEN]\n"
    "                      [--seed N] [--lcm URL]\n"
    "       kinsync-vision calibrate --help\n"
    "Finds the object frames of the task (default carry) in each camera frame and publishes them on LCM\n"
    "channel OBJECT_POSES (source \"vision\"), stamped with the frame's capture time. A status line each second.\n"
    "  --source SRC       synthetic (default: renders the task's markers moving as kinsync-taskgen moves them),\n"
    "                     camera:N or /dev/videoN (V4L2), a video file, or a folder of images\n"
    "  --calibration FILE OpenCV calibration YAML with camera_pose (docs/vision.md); default with the synthetic\n"
    "                     camera: host/vision/cameras/synthetic.yaml; required for every other source\n"
    "  --detector D       markers (ArUco, full pose; default) or colour (colour balls, the paper's approach)\n"
    "  --tracking on|off  markers: search near the last detection first (default on)\n"
    "  --smooth on|off    publish each frame's poses through a constant-velocity filter (default on)\n"
    "  --rate HZ          synthetic: frames per second (default: the task's pose_rate); file/folder: replay rate\n"
    "  --duration S       stop after S s (default: synthetic: hold + the task's duration; else the whole source)\n"
    "  --hold S           synthetic: the start poses for S s first, as kinsync-taskgen --hold (default 0)\n"
    "  --show             a window with the image and the detected frames' axes\n"
    "  --record FILE      the annotated frames as a video (.avi: MJPG)\n"
    "  synthetic camera:  --noise SIGMA (grey levels, default 2), --blur SIGMA (px, default 0.6),\n"
    "                     --brightness A (gain 1 + A sin(2 pi t / 4 s), default 0), --occlusion F (0..1 of each\n"
    "                     frame's first marker hidden, default 0), --dropout START:LEN (no frames for LEN s from\n"
    "                     START s; repeatable), --seed N\n"
    "  --lcm URL          LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)\n"
    "Exit status: 0 done, 1 a source or LCM failed, 2 a bad option, task or calibration file.\n";

[[noreturn]] void bad(const std::string &why)
{
    std::fprintf(stderr, "kinsync-vision: %s\n%s", why.c_str(), kUsage);
    std::exit(2);
}

double number(const std::string &opt, const std::string &v, double lo, double hi, const char *expected)
{
    char *end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi) bad(opt + " takes " + expected + ", not '" + v + "'");
    return x;
}

unsigned seed(const std::string &v)
{
    const double x = number("--seed", v, 0, 4294967295.0, "an integer in [0, 4294967295]");
    if (x != std::floor(x)) bad("--seed takes an integer in [0, 4294967295], not '" + v + "'");
    return unsigned(x);
}

std::pair<double, double> dropout(const std::string &v)
{
    const size_t c = v.find(':');
    if (c == std::string::npos) bad("--dropout takes START:LEN (seconds), not '" + v + "'");
    const double start = number("--dropout START", v.substr(0, c), 0, 1e7, "a time in [0, 1e7] s");
    const double len = number("--dropout LEN", v.substr(c + 1), 0, 1e7, "a length in [0, 1e7] s");
    return {start, start + len};
}

}  // namespace

Options parse_options(int argc, char **argv)
{
    Options o;
    for (int a = 1; a < argc; a++) {
        const std::string opt = argv[a];
        if (opt == "--help" || opt == "-h") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        }
        if (opt == "--show") {
            o.show = true;
            continue;
        }
        if (a + 1 >= argc) bad(opt.rfind("--", 0) == 0 ? opt + " needs a value" : "unexpected argument '" + opt + "'");
        const std::string v = argv[++a];
        if (opt == "--task") o.task = v;
        else if (opt == "--source") o.source = v;
        else if (opt == "--calibration") o.calibration = v;
        else if (opt == "--detector") {
            if (v != "markers" && v != "colour") bad("--detector takes markers or colour, not '" + v + "'");
            o.detector = v;
        } else if (opt == "--tracking" || opt == "--smooth") {
            if (v != "on" && v != "off") bad(opt + " takes on or off, not '" + v + "'");
            (opt == "--tracking" ? o.tracking : o.smooth) = v == "on";
        } else if (opt == "--rate") o.rate = number(opt, v, ks::kPoseRateMinHz, ks::kPoseRateMaxHz, "a rate in [0.1, 1000] Hz");
        else if (opt == "--duration") o.duration = number(opt, v, 0, 1e7, "a number of seconds in [0, 1e7]");
        else if (opt == "--hold") o.hold = number(opt, v, 0, 1e7, "a number of seconds in [0, 1e7]");
        else if (opt == "--noise") o.noise = number(opt, v, 0, 100, "a standard deviation in [0, 100] grey levels");
        else if (opt == "--blur") o.blur = number(opt, v, 0, 20, "a blur sigma in [0, 20] px");
        else if (opt == "--brightness") o.brightness = number(opt, v, 0, 0.9, "an amplitude in [0, 0.9]");
        else if (opt == "--occlusion") o.occlusion = number(opt, v, 0, 1, "a fraction in [0, 1]");
        else if (opt == "--dropout") o.dropouts.push_back(dropout(v));
        else if (opt == "--seed") o.seed = seed(v);
        else if (opt == "--record") o.record = v;
        else if (opt == "--lcm") o.lcm_url = v;
        else bad("unknown option '" + opt + "'");
    }
    if (o.source != "synthetic" && o.calibration.empty())
        bad("--source " + o.source + " needs --calibration FILE: the camera's intrinsics and pose (docs/vision.md, kinsync-vision calibrate)");
    return o;
}

std::string synthetic_camera_file() { return std::string(KS_VISION_DIR) + "/cameras/synthetic.yaml"; }

}  // namespace ks::vision
