// The "vision" section of a task file (docs/vision.md), read field by field with json_fields.
#include <cstdio>
#include <set>
#include <string>

#include "task_fields.hpp"

namespace ks {

namespace {

using jsonf::Field;
using jsonf::Object;

// Defaults of the speed limits: twice the frame's own motion, plus what a hand-moved object or a
// change of the task may add.
constexpr double kSpeedMargin = 2.0, kSpeedExtra = 0.05, kRotSpeedExtra = 0.2;  // -, m/s, rad/s

int read_frame_id(const Field &f, size_t n_frames)
{
    const long n = static_cast<long>(n_frames);
    return int(f.integer(0, n - 1, "an object frame id 0.." + std::to_string(n - 1)));
}

MarkerSpec read_marker(const Field &f, size_t n_frames)
{
    Object o = f.object("a marker {id, frame, size, at}", {"id", "frame", "size", "at"});
    MarkerSpec m;
    m.id = int(o.req("id").integer(0, 1023, "a marker id 0..1023 (of the dictionary)"));
    m.frame = read_frame_id(o.req("frame"), n_frames);
    m.size = o.req("size").number("a marker side in (0, 1] (m, the black square)", [](double x) { return x > 0 && x <= 1; });
    m.at = read_task_pose(o.req("at"));
    return m;
}

std::string text(const Eigen::Vector3d &c)
{
    char b[96];
    std::snprintf(b, sizeof b, "[%g, %g, %g]", c.x(), c.y(), c.z());
    return b;
}

Eigen::Vector3d read_hsv(const Field &f)
{
    const std::string what = "an HSV colour [h, s, v] (h 0..180, s and v 0..255, OpenCV's ranges)";
    Eigen::Vector3d c = f.vec3(what);
    if (c.x() < 0 || c.x() > 180 || c.y() < 0 || c.y() > 255 || c.z() < 0 || c.z() > 255) f.fail(what, text(c));
    return c;
}

BlobSpec read_blob(const Field &f, size_t n_frames)
{
    Object o = f.object("a colour blob {frame, hsv_low, hsv_high, diameter, at}", {"frame", "hsv_low", "hsv_high", "diameter", "at"});
    BlobSpec b;
    b.frame = read_frame_id(o.req("frame"), n_frames);
    b.hsv_low = read_hsv(o.req("hsv_low"));
    Field hi = o.req("hsv_high");
    b.hsv_high = read_hsv(hi);
    if ((b.hsv_high.array() < b.hsv_low.array()).any())
        hi.fail("an HSV colour at or above hsv_low " + text(b.hsv_low) + " in each channel", text(b.hsv_high));
    b.diameter = o.req("diameter").number("a blob diameter in (0, 1] (m)", [](double x) { return x > 0 && x <= 1; });
    b.at = o.req("at").vec3("a blob centre [x, y, z] in its object frame (m)");
    return b;
}

}  // namespace

TaskVision read_task_vision(const Field &f, const std::vector<FrameMotion> &frames)
{
    Object o = f.object("vision settings {dictionary, markers, blobs, max_speed, max_rot_speed}",
                        {"dictionary", "markers", "blobs", "max_speed", "max_rot_speed"});
    TaskVision v;
    v.present = true;
    v.dictionary = o.req("dictionary").string("an OpenCV ArUco dictionary name, e.g. \"DICT_4X4_50\"");
    std::set<int> ids;
    if (auto mf = o.opt("markers"))
        for (const Field &m : mf->array(0, 64, "an array of at most 64 markers")) {
            v.markers.push_back(read_marker(m, frames.size()));
            if (!ids.insert(v.markers.back().id).second) m.fail("a marker id not used twice", "id " + std::to_string(v.markers.back().id) + " again");
        }
    if (auto bf = o.opt("blobs"))
        for (const Field &b : bf->array(0, 64, "an array of at most 64 colour blobs")) v.blobs.push_back(read_blob(b, frames.size()));
    if (v.markers.empty() && v.blobs.empty()) f.fail("at least one marker or colour blob", "none");
    auto speed = o.opt("max_speed"), rot = o.opt("max_rot_speed");
    const double given = speed ? speed->number("a speed > 0 (m/s)", [](double x) { return x > 0; }) : 0;
    const double given_rot = rot ? rot->number("a rotation speed > 0 (rad/s)", [](double x) { return x > 0; }) : 0;
    for (const FrameMotion &m : frames) {
        const bool moves = m.period > 0;
        v.max_speed.push_back(speed ? given : kSpeedMargin * (moves ? m.lin_vel.norm() : 0.0) + kSpeedExtra);
        v.max_rot_speed.push_back(rot ? given_rot : kSpeedMargin * (moves ? std::abs(m.rot_rate) : 0.0) + kRotSpeedExtra);
    }
    return v;
}

}  // namespace ks
