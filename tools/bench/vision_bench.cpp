// make bench, vision part: kinsync-vision's marker detector on the synthetic camera at 640x480
// (noise 2 grey levels, blur 0.6 px, the shipped camera's distortion), the carry task at 0.3, 0.5
// and 1 m: per-frame latency (image in -> poses ready: detection, pose gate, message) as median
// and 99th percentile, and the pose error against the rendered truth, for the whole-image search
// and for tracking on the same frames, in one run (the ratio is the comparison).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "marker_detector.hpp"
#include "options.hpp"
#include "pose_gate.hpp"
#include "poses_message.hpp"
#include "synthetic.hpp"

namespace {

using namespace ks::vision;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 300;  // 10 s of the carry motion at 30 Hz

struct Series {
    std::vector<double> latency_ms, pos_mm, rot_deg;
    int missed = 0;
};

double pct(std::vector<double> v, double p)
{
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(p / 100.0 * double(v.size())))];
}

void measure(MarkerDetector &det, PoseGate &gate, const Frame &f, Series &s)
{
    const auto t0 = Clock::now();
    std::vector<Detection> d = det.detect(f, nullptr);
    for (Detection &x : d) gate.check(x, f.stamp_us);
    const kinsync::ks_object_poses_t m = poses_message(d, f.stamp_us, 0, f.stamp_us);
    s.latency_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (m.frames.empty()) {
        s.missed++;
        return;
    }
    s.pos_mm.push_back((d[0].pose.translation() - f.truth[0].translation()).norm() * 1e3);
    s.rot_deg.push_back(Eigen::AngleAxisd(d[0].pose.linear().transpose() * f.truth[0].linear()).angle() * 180 / M_PI);
}

}  // namespace

int main()
{
    const ks::TaskFile task = ks::load_task_for_robot(ks::task_path("carry"));
    const CameraModel base = load_camera(synthetic_camera_file(), true);
    std::printf("kinsync-vision: marker detector on the synthetic camera, 640x480, noise 2, blur 0.6 px, carry task,\n"
                "%d frames per distance (10 s of motion at 30 Hz); latency = image in to OBJECT_POSES message ready\n\n", kFrames);
    std::printf("%-8s %-12s %12s %10s %12s %12s %12s %12s %7s\n", "distance", "search", "latency med", "p99", "pos med mm",
                "pos max mm", "rot med deg", "rot max deg", "missed");
    double render_sum = 0;
    for (double d : {0.3, 0.5, 1.0}) {
        const CameraModel cam = camera_at(base, task.task.frames[0].start.translation(), d);
        SyntheticOptions opt;
        opt.seed = 3;
        SyntheticCamera sc(task, cam, opt);
        MarkerDetector full(task, cam, false), tracking(task, cam, true);
        PoseGate gate_full(task.vision, task.task.frames.size()), gate_tracking(task.vision, task.task.frames.size());
        Series sf, st;
        for (int k = 0; k < kFrames; k++) {
            Frame f;
            const auto t0 = Clock::now();
            sc.render(k / 30.0, f);
            render_sum += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            f.stamp_us = int64_t(k) * 33333;
            measure(full, gate_full, f, sf);
            measure(tracking, gate_tracking, f, st);
        }
        for (const auto &[name, s] : {std::pair<const char *, Series &>{"whole image", sf}, {"tracking", st}})
            std::printf("%-8.1f %-12s %9.2f ms %7.2f ms %12.2f %12.2f %12.3f %12.3f %7d\n", d, name, pct(s.latency_ms, 50),
                        pct(s.latency_ms, 99), pct(s.pos_mm, 50), pct(s.pos_mm, 100), pct(s.rot_deg, 50), pct(s.rot_deg, 100), s.missed);
        std::printf("%-8.1f tracking / whole image, median latency: %.2f\n", d, pct(st.latency_ms, 50) / pct(sf.latency_ms, 50));
    }
    std::printf("\nsynthetic camera: %.2f ms per 640x480 frame rendered (mean)\n", render_sum / (3 * kFrames));
    return 0;
}
