/* Task files (host/tasks/NAME.json) and their parser (host/common/task_file.cpp):
 * - every shipped file loads for its robot, with planner parameters the core accepts;
 * - a table of broken files, each with one defect, each gives its exact message (file, field, expected);
 * - the loaded carry task equals the values tools/sim/scenarios.cpp had in code before the task
 *   files (written out here), its EE targets checked against an own Rodrigues formula. */
#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "task_file.hpp"

extern "C" {
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

std::string g_dir;  // scratch directory of the broken files

// A valid task on dual_arm_13 that the broken files differ from by one edit each.
const char *kBase = R"({
  "name": "t",
  "robot": "dual_arm_13",
  "frames": [
    {"start": {"position": [0, -0.3, 0], "rotvec": [0, 0, 0]},
     "motion": {"axis": [0, 0, -1], "rot_rate": 0.01, "lin_vel": [0.003, 0, 0], "period": 3.0}},
    {"start": {"position": [0.1, -0.3, 0], "quaternion": [1, 0, 0, 0]}}
  ],
  "ees": [
    {"frame": 0, "grasp": {"position": [0.1, -0.3, 0], "rotvec": [1.2, -1.2, -1.2]}},
    {"frame": 1, "grasp": {"position": [-0.1, -0.3, 0.001], "quaternion": [0.5, 0.5, -0.5, -0.5]}}
  ],
  "start": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3],
  "duration": 6.0,
  "pose_rate": 30,
  "reach": {"tol": 0.001, "periods_max": 20000},
  "sim": {"mu": 0.005, "lambda": 0.01, "dt": 0.05, "char_length": 0.001, "subbase_gain": 5.0,
          "network": {"eta": 0.03, "c": 2.0, "sigma": 1e-5, "delta": 1e-5}},
  "firmware": {"method": "subbase", "network": true, "mu": 0.02, "lambda": 0.01, "subbase_gain": 0.2, "network_eta": 0.03},
  "vision": {"dictionary": "DICT_4X4_50",
             "markers": [{"id": 3, "frame": 1, "size": 0.04, "at": {"position": [0, 0, 0.01], "rotvec": [0.5, 0, 0]}}],
             "blobs": [{"frame": 0, "hsv_low": [0, 150, 100], "hsv_high": [8, 255, 255], "diameter": 0.02, "at": [0.1, 0, 0]}]}
})";

// Writes text to <g_dir>/name.json and returns the path.
std::string write_file(const std::string &name, const std::string &text)
{
    std::string path = g_dir + "/" + name + ".json";
    std::ofstream(path) << text;
    return path;
}

// The message load_task_for_robot throws for path ("" when it loads).
std::string error_of(const std::string &path)
{
    try {
        ks::load_task_for_robot(path);
    } catch (const ks::TaskFileError &e) {
        return e.what();
    }
    return "";
}

// Rotation of rotation vector rv by Rodrigues' formula (the test's own, not Eigen's AngleAxis).
Eigen::Matrix3d rodrigues(const Eigen::Vector3d &rv)
{
    double th = rv.norm();
    Eigen::Vector3d k = rv / th;
    Eigen::Matrix3d kx;
    kx << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
    return Eigen::Matrix3d::Identity() * std::cos(th) + std::sin(th) * kx + (1 - std::cos(th)) * k * k.transpose();
}

void assert_pose(const Eigen::Isometry3d &got, const Eigen::Vector3d &p, const Eigen::Matrix3d &r)
{
    assert_true((got.translation() - p).norm() < 1e-12);
    assert_true((got.linear() - r).norm() < 1e-12);
}

void shipped_files_load(void **)
{
    for (const char *name : {"carry", "pliers", "rudder", "wrench"}) {
        std::string path = ks::task_path(name);
        std::string err = error_of(path);
        if (!err.empty()) std::printf("%s\n", err.c_str());
        assert_string_equal(err.c_str(), "");
        ks::TaskFile t = ks::load_task_for_robot(path);
        assert_string_equal(t.name.c_str(), name);
        assert_int_equal(t.start.size(), 13);
        assert_int_equal(t.task.grasps.size(), 2);
        assert_int_equal(ks_params_check(&t.sim_params), KS_OK);
        ks_params fw = t.sim_params;  // the firmware gains in the planner's own check
        fw.mu = t.firmware.mu;
        fw.lambda = t.firmware.lambda;
        fw.net.eta = t.firmware.network_eta;
        for (float &g : fw.subbase_gain) g = t.firmware.subbase_gain;
        assert_int_equal(ks_params_check(&fw), KS_OK);
    }
}

void base_file_loads(void **)
{
    ks::TaskFile t = ks::load_task_for_robot(write_file("base", kBase));
    assert_int_equal(t.task.frames.size(), 2);
    assert_true(t.task.frames[1].period == 0.0);  // no motion: a fixed frame
    Eigen::Matrix3d r;  // quaternion (0.5, 0.5, -0.5, -0.5) worked out by hand
    r << 0, 0, -1, -1, 0, 0, 0, 1, 0;
    assert_pose(t.task.target(1, 0.0), Eigen::Vector3d(-0.1, -0.3, 0.001), r);
    assert_pose(t.task.target(1, 2.0), Eigen::Vector3d(-0.1, -0.3, 0.001), r);
    assert_pose(t.task.target(0, 0.0), Eigen::Vector3d(0.1, -0.3, 0), rodrigues(Eigen::Vector3d(1.2, -1.2, -1.2)));
    assert_true(t.firmware.method == KS_METHOD_SUBBASE && t.firmware.network);
    assert_true(t.firmware.subbase_gain == 0.2f && t.firmware.mu == 0.02f);
    // vision: the marker on frame 1, its pose; speed limits twice the motion's plus 0.05 m/s, 0.2 rad/s
    assert_true(t.vision.present);
    assert_string_equal(t.vision.dictionary.c_str(), "DICT_4X4_50");
    assert_int_equal(t.vision.markers.size(), 1);
    assert_int_equal(t.vision.markers[0].id, 3);
    assert_int_equal(t.vision.markers[0].frame, 1);
    assert_pose(t.vision.markers[0].at, Eigen::Vector3d(0, 0, 0.01), rodrigues(Eigen::Vector3d(0.5, 0, 0)));
    assert_int_equal(t.vision.blobs.size(), 1);
    assert_true(t.vision.blobs[0].diameter == 0.02 && t.vision.blobs[0].hsv_high.x() == 8);
    assert_true(std::fabs(t.vision.max_speed[0] - (2 * 0.003 + 0.05)) < 1e-12 && t.vision.max_speed[1] == 0.05);
    assert_true(std::fabs(t.vision.max_rot_speed[0] - (2 * 0.01 + 0.2)) < 1e-12 && t.vision.max_rot_speed[1] == 0.2);
}

struct Broken {
    const char *what, *from, *to;  // one edit of kBase: the first occurrence of `from` becomes `to`
    const char *message;            // what() after "<path>: "
};

const Broken kBroken[] = {
    {"syntax", "\"duration\": 6.0,", "\"duration\": 6.0",
     "not valid JSON: parse error at line 15, column 13: syntax error while parsing object - unexpected string literal; "
     "expected '}'"},
    {"duplicate", "\"duration\": 6.0,", "\"duration\": 6.0, \"duration\": 7.0,",
     "duration: key given twice; expected each key once per object"},
    {"nested duplicate", "\"position\": [-0.1, -0.3, 0.001],", "\"position\": [-0.1, -0.3, 0.001], \"position\": [0, 0, 0],",
     "ees[1].grasp.position: key given twice; expected each key once per object"},
    {"unknown key", "\"duration\":", "\"durations\":",
     "durations: unknown key; expected one of name, description, robot, frames, ees, start, duration, pose_rate, "
     "reach, sim, firmware, vision, couplings"},
    {"motion profile", "\"period\": 3.0}", "\"period\": 3.0, \"profile\": \"sine\"}",
     "frames[0].motion.profile: expected a motion profile \"triangle\", \"minjerk\" or \"cosine\", got \"sine\""},
    {"coupling of a missing frame", "\"ees\": [", "\"couplings\": [[0, 2]], \"ees\": [",
     "couplings[0][1]: expected an object frame id 0..1, got 2"},
    {"frame in two couplings", "\"ees\": [", "\"couplings\": [[0, 1], [1, 0]], \"ees\": [",
     "couplings[1][0]: expected an object frame id 0..1 that no other coupling names (each frame is in one object), got 1"},
    {"coupling of one frame", "\"ees\": [", "\"couplings\": [[0]], \"ees\": [",
     "couplings[0]: expected a coupling: an array of 2..2 frame ids, got an array of 1 value"},
    {"unknown nested key", "{\"frame\": 0, \"grasp\"", "{\"frame\": 0, \"gras\"",
     "ees[0].gras: unknown key; expected one of frame, grasp"},
    {"missing key", "\"pose_rate\": 30,", "", "pose_rate: missing; expected a pose rate in [0.1, 1000] (Hz)"},
    {"wrong type", "\"duration\": 6.0", "\"duration\": \"6\"", "duration: expected a task duration in (0, 1e7] (s), got \"6\""},
    {"out of range", "\"mu\": 0.005", "\"mu\": 1.5", "sim.mu: expected a gain mu in (0, 1), got 1.5"},
    {"overflow", "[-0.1, -0.3, 0.001]", "[-0.1, -0.3, 1e999]",
     "ees[1].grasp.position[2]: expected a finite number, got '1e999' (beyond the double range)"},
    {"beyond float", "\"char_length\": 0.001", "\"char_length\": 1e300",
     "sim.char_length: expected a characteristic length > 0 (m), got 1e+300 (beyond the float range)"},
    {"float underflow", "\"char_length\": 0.001", "\"char_length\": 1e-50",
     "sim.char_length: expected a characteristic length > 0 (m), got 1e-50"},
    {"element type", "[-0.1, -0.3, 0.001]", "[-0.1, null, 0.001]",
     "ees[1].grasp.position[1]: expected a finite number, got null"},
    {"count", "[-0.1, -0.3, 0.001]", "[-0.1, -0.3]",
     "ees[1].grasp.position: expected a position [x, y, z] (m), got an array of 2 values"},
    {"start length", "1.2, 1.3]", "1.2]",
     "start: expected an array of 13 joint positions (the robot's joints, rad), got an array of 12 values"},
    {"EE count", "\"quaternion\": [0.5, 0.5, -0.5, -0.5]}}", "\"quaternion\": [0.5, 0.5, -0.5, -0.5]}}, {}",
     "ees: expected an array of 2 EEs (the robot's EE count), got an array of 3 values"},
    {"frame id", "{\"frame\": 1,", "{\"frame\": 2,", "ees[1].frame: expected an object frame id 0..1, got 2"},
    {"frame id type", "{\"frame\": 1,", "{\"frame\": 1.0,", "ees[1].frame: expected an object frame id 0..1, got 1.0"},
    {"quaternion norm", "[0.5, 0.5, -0.5, -0.5]", "[0.5, 0.5, -0.5, 0.5001]",
     "ees[1].grasp.quaternion: expected a unit quaternion [w, x, y, z] (norm 1 within 1e-6), got norm 1.00005"},
    {"degrees", "\"rotvec\": [1.2, -1.2, -1.2]", "\"rotvec\": [90, 0, 0]",
     "ees[0].grasp.rotvec: expected a rotation vector of angle <= pi (rad, not degrees), got angle 90"},
    {"both rotations", "\"rotvec\": [1.2, -1.2, -1.2]", "\"rotvec\": [1.2, -1.2, -1.2], \"quaternion\": [1, 0, 0, 0]",
     "ees[0].grasp: expected exactly one of rotvec [rx, ry, rz] (rad) or quaternion [w, x, y, z], got both"},
    {"no rotation", ", \"quaternion\": [1, 0, 0, 0]}}", "}}",
     "frames[1].start: expected exactly one of rotvec [rx, ry, rz] (rad) or quaternion [w, x, y, z], got neither"},
    {"axis norm", "\"axis\": [0, 0, -1]", "\"axis\": [0, 0, -2]",
     "frames[0].motion.axis: expected a unit axis [x, y, z] (norm 1 within 1e-6), got norm 2"},
    {"period", "\"period\": 3.0", "\"period\": 0",
     "frames[0].motion.period: expected a period > 0 (s; leave out motion for a fixed frame), got 0"},
    {"method", "\"method\": \"subbase\"", "\"method\": \"sub-base\"",
     "firmware.method: expected a method \"traditional\" or \"subbase\", got \"sub-base\""},
    {"network flag", "\"network\": true", "\"network\": \"yes\"",
     "firmware.network: expected true or false (the competitive network on or off), got \"yes\""},
    {"integer", "\"periods_max\": 20000", "\"periods_max\": 20000.5",
     "reach.periods_max: expected a period count 1..10000000, got 20000.5"},
    {"name", "\"name\": \"t\"", "\"name\": \"Carry!\"",
     "name: expected a name of lower-case letters, digits and _, got \"Carry!\""},
    {"robot", "\"dual_arm_13\"", "\"dual_arm_14\"",
     "robot: expected a robot of firmware/robots/ (dual_arm_13, three_arm_15), got \"dual_arm_14\""},
    {"joint limit", "[0.1, 0.2,", "[7, 0.2,",
     "start[0]: expected a position within the limits [-6.28319, 6.28319] of joint j1, got 7"},
    {"network params", "\"sigma\": 1e-5", "\"sigma\": -1e-5", "sim.network.sigma: expected a sigma > 0, got -1e-05"},
    {"marker frame", "\"id\": 3, \"frame\": 1", "\"id\": 3, \"frame\": 2", "vision.markers[0].frame: expected an object frame id 0..1, got 2"},
    {"marker size", "\"size\": 0.04", "\"size\": 0", "vision.markers[0].size: expected a marker side in (0, 1] (m, the black square), got 0"},
    {"marker id twice", "{\"id\": 3,", "{\"id\": 3, \"frame\": 0, \"size\": 0.04, \"at\": {\"position\": [0, 0, 0], \"rotvec\": [0, 0, 0]}}, {\"id\": 3,",
     "vision.markers[1]: expected a marker id not used twice, got id 3 again"},
    {"marker pose", "\"rotvec\": [0.5, 0, 0]", "\"rotvec\": [5, 0, 0]",
     "vision.markers[0].at.rotvec: expected a rotation vector of angle <= pi (rad, not degrees), got angle 5"},
    {"hsv range", "\"hsv_high\": [8, 255, 255]", "\"hsv_high\": [8, 255, 300]",
     "vision.blobs[0].hsv_high: expected an HSV colour [h, s, v] (h 0..180, s and v 0..255, OpenCV's ranges), got [8, 255, 300]"},
    {"hsv order", "\"hsv_low\": [0, 150, 100]", "\"hsv_low\": [10, 150, 100]",
     "vision.blobs[0].hsv_high: expected an HSV colour at or above hsv_low [10, 150, 100] in each channel, got [8, 255, 255]"},
    {"vision key", "\"markers\": [{", "\"markers\": [], \"m\": [{",
     "vision.m: unknown key; expected one of dictionary, markers, blobs, max_speed, max_rot_speed"},
    {"nothing to see",
     "\"markers\": [{\"id\": 3, \"frame\": 1, \"size\": 0.04, \"at\": {\"position\": [0, 0, 0.01], \"rotvec\": [0.5, 0, 0]}}],\n"
     "             \"blobs\": [{\"frame\": 0, \"hsv_low\": [0, 150, 100], \"hsv_high\": [8, 255, 255], \"diameter\": 0.02, \"at\": [0.1, 0, 0]}]",
     "\"markers\": []", "vision: expected at least one marker or colour blob, got none"},
    {"pose rate too low", "\"pose_rate\": 30", "\"pose_rate\": 1e-30", "pose_rate: expected a pose rate in [0.1, 1000] (Hz), got 1e-30"},
    {"duration too long", "\"duration\": 6.0", "\"duration\": 1e30", "duration: expected a task duration in (0, 1e7] (s), got 1e+30"},
    {"max speed", "\"dictionary\": \"DICT_4X4_50\",", "\"dictionary\": \"DICT_4X4_50\", \"max_speed\": -1,",
     "vision.max_speed: expected a speed > 0 (m/s), got -1"},
    // a control character: "dual_arm_13\u0000junk" is dual_arm_13 to every C string
    {"NUL in a string", "\"dual_arm_13\"", "\"dual_arm_13\\u0000junk\"",
     "robot: expected text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), got \"dual_arm_13\\u0000junk\""},
    {"newline in a string", "\"name\": \"t\",", "\"name\": \"t\", \"description\": \"two\\nlines\",",
     "description: expected text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), got \"two\\nlines\""},
    {"DEL in a string", "\"DICT_4X4_50\"", "\"DICT_4X4_50\x7f\"",
     "vision.dictionary: expected text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), got \"DICT_4X4_50\\u007f\""},
    {"C1 control in a string", "\"subbase\"", "\"subbase\\u0085\"",
     "firmware.method: expected text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), got \"subbase\\u0085\""},
    {"control in a key", "\"pose_rate\":", "\"pose\\u0000rate\":",
     "expected keys of text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), got key \"pose\\u0000rate\""},
    {"control in a nested key", "\"tol\":", "\"t\\u0001ol\":",
     "reach: expected keys of text without control characters (U+0000..U+001F, U+007F..U+009F: remove them), got key \"t\\u0001ol\""},
};

void broken_files(void **)
{
    const std::string base = kBase;
    int n = 0, bad = 0;
    for (const Broken &b : kBroken) {
        size_t at = base.find(b.from);
        assert_true(at != std::string::npos);  // the table must edit something
        std::string text = base;
        text.replace(at, std::string(b.from).size(), b.to);
        std::string path = write_file("broken" + std::to_string(n++), text);
        std::string want = path + ": " + b.message, got = error_of(path);
        if (got != want) {
            std::printf("%s:\n  want %s\n  got  %s\n", b.what, want.c_str(), got.c_str());
            bad++;
        }
    }
    std::printf("broken files: %d of %zu give the expected message\n", n - bad, sizeof kBroken / sizeof *kBroken);
    assert_int_equal(bad, 0);
}

// Text that is not a control character is kept as it is: U+00A1 and U+00B2 start with the byte 0xc2
// as the C1 controls U+0080..U+009F do.
void plain_text_accepted(void **)
{
    std::string text = kBase;
    const std::string name = "\"name\": \"t\",";
    text.replace(text.find(name), name.size(), "\"name\": \"t\", \"description\": \"\u00a1carry \\u00e9 0.5 m/s\u00b2!\",");
    ks::TaskFile t = ks::load_task_for_robot(write_file("plain", text));
    assert_string_equal(t.description.c_str(), "\u00a1carry \u00e9 0.5 m/s\u00b2!");
}

// Every byte of a file is read: nlohmann ends its input at a NUL, and a file may be endless.
void whole_file_bytes(void **)
{
    const std::string nul = g_dir + "/nul.json";
    std::ofstream(nul) << kBase << std::string("\0junk", 5);
    assert_string_equal(error_of(nul).c_str(), (nul + ": not valid JSON: a NUL byte at line 23, column 2; expected text (is it the right file?)").c_str());
    const std::string big = write_file("big", std::string(kBase) + std::string((1 << 20) - std::string(kBase).size() + 1, ' '));
    assert_string_equal(error_of(big).c_str(),
                        (big + ": larger than 1048576 bytes; expected a hand-written JSON file of a few kB (is it the right file?)").c_str());
    assert_string_equal(error_of("/dev/zero").c_str(),
                        "/dev/zero: larger than 1048576 bytes; expected a hand-written JSON file of a few kB (is it the right file?)");
    assert_string_equal(error_of(g_dir).c_str(), (g_dir + ": cannot read: Is a directory").c_str());
    const std::string deep = write_file("deep", "{\"name\": " + std::string(40, '[') + std::string(40, ']') + "}");
    std::string at = "name";  // the 33rd level: the root object, then the 32nd array in the 31 around it
    for (int i = 0; i < 31; i++) at += "[0]";
    assert_string_equal(error_of(deep).c_str(),
                        (deep + ": " + at + ": nested deeper than 32 levels (objects and arrays in each other); is it the right file?").c_str());
}

void whole_file_errors(void **)
{
    std::string missing = g_dir + "/none.json";
    assert_string_equal(error_of(missing).c_str(), (missing + ": cannot read: No such file or directory").c_str());
    std::string arr = write_file("array", "[1, 2]");
    assert_string_equal(error_of(arr).c_str(), (arr + ": expected a task object (docs/tasks.md), got an array of 2 values").c_str());
    // sizes given by the caller instead of the robot
    std::string base = write_file("sizes", kBase);
    try {
        ks::load_task_file(base, 7, 2);
        fail_msg("7 joints accepted");
    } catch (const ks::TaskFileError &e) {
        assert_string_equal(e.what(), (base + ": start: expected an array of 7 joint positions (the robot's joints, rad), "
                                              "got an array of 13 values").c_str());
    }
}

// The smooth motion profiles retime the triangle's path: the same ends and midpoint of each half period,
// at rest at the start and at each reversal (finite differences), faster in between by their peak ratio.
void motion_profiles(void **)
{
    ks::FrameMotion tri;
    tri.rot_rate = 0.02;
    tri.lin_vel = Eigen::Vector3d(0.004, 0, 0);
    tri.period = 4.0;
    const double h = 1e-6;
    for (ks::MotionProfile p : {ks::MotionProfile::MinJerk, ks::MotionProfile::Cosine}) {
        ks::FrameMotion sm = tri;
        sm.profile = p;
        for (double tau : {0.0, 1.0, 2.0, 3.0, 4.0, 6.0})  // the half period's ends and midpoints
            assert_true((sm.at(tau).translation() - tri.at(tau).translation()).norm() < 1e-12);
        for (double rev : {0.0, 2.0, 4.0}) {  // at rest where the triangle starts or reverses
            const double v = (sm.at(rev + h).translation() - sm.at(std::max(0.0, rev - h)).translation()).norm() / (2 * h);
            assert_true(v < 1e-6);
        }
        const double peak = (sm.at(1.0 + h).translation() - sm.at(1.0 - h).translation()).norm() / (2 * h);
        const double want = (p == ks::MotionProfile::MinJerk ? 1.875 : M_PI / 2) * 0.004;
        assert_true(std::fabs(peak - want) < 1e-6);
    }
    ks::MotionProfile q;
    assert_true(ks::parse_motion_profile("minjerk", q) && q == ks::MotionProfile::MinJerk);
    assert_false(ks::parse_motion_profile("Triangle", q));
}

// The sync method's groups: EEs on one frame hold one object, EEs on coupled frames too, a lone EE none.
void ee_groups(void **)
{
    ks::TaskFile t = ks::load_task_for_robot(write_file("groups", kBase));
    assert_true(t.task.ee_groups() == std::vector<int>({0, 0}));  // two frames, no coupling
    t.task.couplings = {{0, 1}};
    assert_true(t.task.ee_groups() == std::vector<int>({1, 1}));
    assert_true(ks::load_task_for_robot(ks::task_path("carry")).task.ee_groups() == std::vector<int>({1, 1}));
    assert_true(ks::load_task_for_robot(ks::task_path("pliers")).task.ee_groups() == std::vector<int>({1, 1}));
    assert_true(ks::load_task_for_robot(ks::task_path("wrench")).task.ee_groups() == std::vector<int>({0, 0}));
    t.task.holds = false;  // a frame that only places targets
    assert_true(t.task.ee_groups() == std::vector<int>({0, 0}));
}

// tools/sim/scenarios.cpp before the task files: carry = dual_arm_task("carry", 5.0, centre, t1, t2, grasp)
void carry_equals_old_values(void **)
{
    ks::TaskFile t = ks::load_task_for_robot(ks::task_path("carry"));
    assert_string_equal(t.robot.c_str(), "dual_arm_13");
    const ks_params &p = t.sim_params;
    assert_true(p.mu == 0.005f && p.lambda == 0.01f && p.dt == 0.05f && p.char_length == 1e-3f);
    for (float g : p.subbase_gain) assert_true(g == 5.0f);
    assert_true(p.net.eta == 0.03f && p.net.c == 2.0f && p.net.sigma == 1e-5f && p.net.delta == 1e-5f);
    assert_true(t.reach_periods_max == 20000 && t.reach_tol == 1e-3f && t.task.duration == 10.0 && t.rate_hz == 30.0);
    // start: the grasp posture, 0.1 rad away on every joint, alternating sign, in float as before
    const float grasp[13] = {-2.0f, 1.97f, 0.0f, -1.76f, -0.01f, 0.22f, 0.01f, -0.33f, 0.01f, 0.47f, 0.0f, 2.58f, -3.14f};
    for (int j = 0; j < 13; j++) assert_true(t.start[size_t(j)] == grasp[j] + ((j % 2) ? -0.1f : 0.1f));
    assert_int_equal(t.task.frames.size(), 1);
    const ks::FrameMotion &f = t.task.frames[0];
    assert_pose(f.start, Eigen::Vector3d(-1.5e-3, -342.7e-3, -0.85e-3), Eigen::Matrix3d::Identity());
    assert_true(f.period == 5.0 && std::fabs(f.rot_rate - 0.0005 / 0.05) < 1e-15);
    assert_true((f.axis - Eigen::Vector3d(0, 0, -1)).norm() == 0.0);
    assert_true((f.lin_vel - Eigen::Vector3d(0.15e-3 / 0.05, 0, 0)).norm() < 1e-15);
    const Eigen::Matrix3d rg = rodrigues(Eigen::Vector3d(1.2092, -1.2092, -1.2092));
    assert_true(t.task.grasps[0].frame == 0 && t.task.grasps[1].frame == 0);
    assert_pose(t.task.target(0, 0.0), Eigen::Vector3d(115.841e-3, -342.7e-3, -0.85e-3), rg);
    assert_pose(t.task.target(1, 0.0), Eigen::Vector3d(-118.841e-3, -342.7e-3, -0.85e-3), rg);
}

// The other two paper tasks' starts: the same float arithmetic as before, where the files carry digits
// like 3.2199998.
void paper_starts_equal_old_values(void **)
{
    const float pliers[13] = {-2.64f, -2.92f, 0.0f, -2.31f, 0.01f, 0.01f, -0.01f, -1.13f, -0.03f, 1.48f, 0.0f, 1.72f, 3.12f};
    const float rudder[13] = {-1.68f, 0.94f, -0.89f, -0.69f, 1.68f, -0.62f, -1.02f, 0.22f, -0.01f, 0.18f, 0.0f, 2.64f, 3.14f};
    ks::TaskFile tp = ks::load_task_for_robot(ks::task_path("pliers"));
    ks::TaskFile tr = ks::load_task_for_robot(ks::task_path("rudder"));
    for (int j = 0; j < 13; j++) {
        float d = (j % 2) ? -0.1f : 0.1f;
        assert_true(tp.start[size_t(j)] == pliers[j] + d);
        assert_true(tr.start[size_t(j)] == rudder[j] + d);
    }
    assert_true(tp.task.grasps[0].frame == 0 && tp.task.grasps[1].frame == 1);  // one handle each
    assert_true(tp.task.frames[0].axis.z() == -1.0 && tp.task.frames[1].axis.z() == 1.0);
}

}  // namespace

int main(void)
{
    char tmpl[] = "/tmp/ks-taskfile-XXXXXX";
    if (!mkdtemp(tmpl)) return 1;
    g_dir = tmpl;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shipped_files_load),   cmocka_unit_test(base_file_loads),
        cmocka_unit_test(broken_files),         cmocka_unit_test(plain_text_accepted),
        cmocka_unit_test(whole_file_bytes),     cmocka_unit_test(whole_file_errors),
        cmocka_unit_test(carry_equals_old_values), cmocka_unit_test(motion_profiles), cmocka_unit_test(ee_groups), cmocka_unit_test(paper_starts_equal_old_values),
    };
    int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
    std::string rm = "rm -rf " + g_dir;
    if (std::system(rm.c_str()) != 0) return 1;
    return rc;
}
