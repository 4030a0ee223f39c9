// kinsync-vision: object poses from a camera on LCM OBJECT_POSES (docs/vision.md).
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <opencv2/highgui.hpp>
#include <opencv2/videoio.hpp>

#include "annotate.hpp"
#include "calibrate.hpp"
#include "colour_detector.hpp"
#include "display.hpp"
#include "marker_detector.hpp"
#include "mcast_route.hpp"
#include "mono_clock.hpp"
#include "options.hpp"
#include "pose_filter.hpp"
#include "pose_gate.hpp"
#include "poses_message.hpp"
#include "source.hpp"
#include "status_line.hpp"
#include "vision_error.hpp"

namespace {

constexpr const char *kProg = "kinsync-vision";
constexpr double kAxisM = 0.05;  // --show / --record: axis length drawn per object frame
constexpr int64_t kFilterRestartUs = 500000;  // a longer gap in a frame's poses (a drop-out): its filter starts afresh
constexpr const char *kChanTruth = "VISION_TRUTH";  // the synthetic camera's true poses (docs/vision.md)

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int sig) { g_stop = sig; }

int fail(int status, const std::string &why)
{
    std::fprintf(stderr, "%s: %s\n", kProg, why.c_str());
    return status;
}

// Every object frame's true pose in a synthetic frame, as detections of quality 1.
std::vector<ks::vision::Detection> truth_of(const ks::vision::Frame &f)
{
    std::vector<ks::vision::Detection> out;
    for (size_t i = 0; i < f.truth.size(); i++) {
        ks::vision::Detection d;
        d.frame = int(i);
        d.pose = f.truth[i];
        d.quality = 1.0f;
        out.push_back(d);
    }
    return out;
}

// A bare name (carry) is a shipped task: host/tasks/carry.json.
std::string task_file_of(const std::string &t)
{
    const bool name = t.find('/') == std::string::npos && (t.size() < 5 || t.compare(t.size() - 5, 5, ".json") != 0);
    return name ? ks::task_path(t) : t;
}

std::unique_ptr<ks::vision::Detector> make_detector(const ks::vision::Options &o, const ks::TaskFile &task, const ks::vision::CameraModel &cam)
{
    if (o.detector == "colour") return std::make_unique<ks::vision::ColourDetector>(task, cam);
    return std::make_unique<ks::vision::MarkerDetector>(task, cam, o.tracking);
}

int run(const ks::vision::Options &o)
{
    using namespace ks::vision;
    ks::TaskFile task;
    CameraModel cam;
    std::unique_ptr<Detector> detector;
    try {
        task = ks::load_task_for_robot(task_file_of(o.task));
        cam = load_camera(o.calibration.empty() ? synthetic_camera_file() : o.calibration, true);
        detector = make_detector(o, task, cam);
    } catch (const std::exception &e) {  // TaskFileError, Error
        return fail(2, e.what());
    }
    const std::string no_display = o.show ? display_problem() : "";
    if (!no_display.empty()) return fail(2, "--show needs a display (" + no_display + "): --record FILE keeps the annotated frames");
    std::unique_ptr<Source> source;
    try {
        if (o.source == "synthetic") {
            SyntheticRun run;
            run.render = {o.hold, o.noise, o.blur, o.brightness, o.occlusion, o.detector == "colour", o.seed};
            run.rate_hz = o.rate > 0 ? o.rate : task.rate_hz;
            run.duration_s = o.duration >= 0 ? o.duration : o.hold + task.task.duration;
            run.dropouts = o.dropouts;
            source = synthetic_source(task, cam, run);
        } else {
            source = open_source(o.source, o.rate, cam.size);
        }
    } catch (const std::exception &e) {
        return fail(1, e.what());
    }
    const char *env_url = std::getenv("LCM_DEFAULT_URL");
    const std::string url = !o.lcm_url.empty() ? o.lcm_url : env_url ? env_url : "";
    lcm::LCM lcm(url);
    if (!lcm.good()) {
        const std::string why = ks::gw::multicast_diagnosis();
        return fail(1, "LCM cannot start on '" + (url.empty() ? std::string("(LCM's default)") : url) + "': " +
                           (why.empty() ? "check the URL" : "LCM needs a multicast route on lo, and " + why));
    }
    cv::VideoWriter recorder;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::fprintf(stderr, "%s: task '%s' (%zu object frames), %s, %s detector%s, on OBJECT_POSES\n", kProg, task.name.c_str(),
                 task.task.frames.size(), source->describe().c_str(), o.detector.c_str(),
                 o.detector == "markers" ? (o.tracking ? " with tracking" : " on the whole image") : "");

    PoseGate gate(task.vision, task.task.frames.size());
    PoseFilter filter(task.task.frames.size(), kFilterRestartUs);
    StatusLine status(task.task.frames.size());
    int32_t seq = 0, truth_seq = 0;
    const int64_t start = ks::mono_us();
    int64_t next_status = start + 1000000, last_status = start;
    Frame frame;
    // the synthetic camera ends its run itself; other sources run for --duration, or to their end
    const int64_t end = o.duration >= 0 && o.source != "synthetic" ? start + int64_t(o.duration * 1e6) : INT64_MAX;
    while (!g_stop && ks::mono_us() < end) {
        if (!source->next(frame)) {
            if (!source->why().empty()) return fail(1, source->why());
            break;
        }
        if (g_stop) break;  // the signal cut the synthetic camera's wait short: that frame is not taken yet
        DetectStats stats;
        std::vector<Detection> dets;
        try {
            dets = detector->detect(frame, &stats);
        } catch (const Error &e) {
            return fail(1, source->describe() + ": " + e.what());
        }
        size_t flagged = 0;
        for (Detection &d : dets) {
            flagged += !gate.check(d, frame.stamp_us);
            if (o.smooth) filter.update(d, frame.stamp_us);
        }
        const int64_t now = ks::mono_us();
        if (!dets.empty()) {
            const kinsync::ks_object_poses_t m = poses_message(dets, frame.stamp_us, seq++, now);
            lcm.publish("OBJECT_POSES", &m);
        }
        if (!frame.truth.empty()) {  // the synthetic camera: what it showed, for reports and lcm-spy
            kinsync::ks_object_poses_t m = poses_message(truth_of(frame), frame.stamp_us, truth_seq++, now);
            m.source = "synthetic camera";
            lcm.publish(kChanTruth, &m);
        }
        status.frame(now - frame.stamp_us, stats, dets.size(), flagged);
        if (o.show || !o.record.empty()) {
            const cv::Mat img = annotate(frame.image, cam, dets, kAxisM, source->describe() + ", frame " + std::to_string(frame.index));
            if (!o.record.empty() && !recorder.isOpened() &&
                !recorder.open(o.record, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), task.rate_hz, img.size()))
                return fail(1, "--record " + o.record + ": cannot write a video there (an .avi path in a folder that exists?)");
            if (recorder.isOpened()) recorder.write(img);
            if (o.show) {
                cv::imshow(kProg, img);
                if (cv::waitKey(1) == 27) break;  // Esc
            }
        }
        if (now >= next_status) {
            std::fprintf(stderr, "%s\n", status.take(double(now - last_status) * 1e-6, source->skipped()).c_str());
            last_status = now;
            next_status = now + 1000000;
        }
    }
    std::fprintf(stderr, "%s: stopping after %lld frames: %lld without an object, %lld poses flagged, %lld frames unsolved, %lld skipped (late)\n",
                 kProg, (long long)status.frames, (long long)status.no_object, (long long)status.flagged, (long long)status.unsolved,
                 (long long)source->skipped());
    return 0;
}

}  // namespace

int main(int argc, char **argv)
{
    const bool calibrating = argc > 1 && std::strcmp(argv[1], "calibrate") == 0;
    try {
        if (calibrating) return ks::vision::calibrate_main(argc - 1, argv + 1);
        return run(ks::vision::parse_options(argc, argv));
    } catch (const cv::Exception &e) {  // an input no check foresaw: its status and OpenCV's reason, not an abort
        return fail(calibrating ? 2 : 1, "OpenCV failed in " + e.func + ": " + e.err + " (please report it with the input)");
    }
}
