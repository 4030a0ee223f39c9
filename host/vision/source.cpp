// The four sources. Real sources stamp a frame when it arrives (the driver's own delay is not in
// the stamp); the synthetic camera stamps the instant it shows, as an ideal camera would.
#include "source.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "image_files.hpp"
#include "mono_clock.hpp"
#include "task_file.hpp"
#include "vision_error.hpp"

namespace ks::vision {

namespace {

constexpr int kMaxCameraIndex = 255;  // V4L2's /dev/video0 .. /dev/video255

class SyntheticSource : public Source {
public:
    SyntheticSource(const TaskFile &task, const CameraModel &cam, const SyntheticRun &run) : cam_(task, cam, run.render), run_(run) {}

    bool next(Frame &out) override
    {
        if (run_.realtime && t0_ >= 0) skip_late();
        for (;; k_++) {
            const double t = double(k_) / run_.rate_hz;
            if (t >= run_.duration_s) return false;
            if (dropped(t)) continue;
            if (t0_ < 0) t0_ = mono_us() - int64_t(t * 1e6);
            const int64_t stamp = t0_ + int64_t(t * 1e6);
            // rendered ahead, handed out at its capture time: a real camera's image costs the
            // reader nothing, so the render is not in the frame's latency
            cam_.render(t, out);
            if (run_.realtime) sleep_until_us(stamp);
            out.stamp_us = run_.realtime ? stamp : mono_us();
            out.index = k_++;
            return true;
        }
    }
    std::string describe() const override { return "synthetic camera"; }
    int64_t skipped() const override { return skipped_; }

private:
    bool dropped(double t) const
    {
        return std::any_of(run_.dropouts.begin(), run_.dropouts.end(), [t](const auto &d) { return t >= d.first && t < d.second; });
    }
    // A consumer slower than the rate gets the newest frame due, as from a real camera's driver,
    // not every frame late: the ones it missed are skipped (not drop-outs: those were never taken).
    void skip_late()
    {
        const auto due = int64_t(double(mono_us() - t0_) * 1e-6 * run_.rate_hz);  // the newest frame taken by now
        for (; k_ < due; k_++) skipped_ += !dropped(double(k_) / run_.rate_hz);
    }
    SyntheticCamera cam_;
    SyntheticRun run_;
    int64_t k_ = 0, t0_ = -1, skipped_ = 0;
};

// Paces frames of a file or folder at a rate, stamped when each is handed out.
class Pacer {
public:
    explicit Pacer(double rate_hz) : period_us_(int64_t(1e6 / rate_hz)) {}
    int64_t wait()
    {
        const int64_t now = mono_us();
        next_ = next_ == 0 ? now : std::max(next_ + period_us_, now - period_us_);
        sleep_until_us(next_);
        return mono_us();
    }

private:
    int64_t period_us_, next_ = 0;
};

// A camera (live: frames stamped on arrival) or a video file (replayed at replay_hz).
class CaptureSource : public Source {
public:
    CaptureSource(cv::VideoCapture cap, std::string name, std::optional<double> replay_hz) : cap_(std::move(cap)), name_(std::move(name))
    {
        if (replay_hz) pacer_.emplace(*replay_hz);
    }
    bool next(Frame &out) override
    {
        const int64_t stamp = pacer_ ? pacer_->wait() : 0;
        if (!cap_.read(out.image) || out.image.empty()) {
            why_ = pacer_ ? "" : name_ + ": the camera stopped delivering frames (unplugged?)";
            return false;
        }
        out.stamp_us = pacer_ ? stamp : mono_us();
        out.index = k_++;
        return true;
    }
    std::string why() const override { return why_; }
    std::string describe() const override { return name_; }

private:
    cv::VideoCapture cap_;
    std::string name_, why_;
    std::optional<Pacer> pacer_;
    int64_t k_ = 0;
};

class FolderSource : public Source {
public:
    FolderSource(std::vector<std::string> files, std::string dir, double rate_hz, cv::Size calibrated)
        : files_(std::move(files)), dir_(std::move(dir)), pacer_(rate_hz > 0 ? rate_hz : 30.0), calibrated_(calibrated)
    {
    }
    bool next(Frame &out) override
    {
        if (k_ >= files_.size()) return false;
        const std::string &f = files_[k_];
        try {
            out.image = read_image(f, cv::IMREAD_UNCHANGED, calibrated_);
        } catch (const Error &e) {
            why_ = f + ": " + e.what();
            return false;
        }
        if (out.image.depth() != CV_8U) out.image.convertTo(out.image, CV_8U, out.image.depth() == CV_16U ? 1.0 / 256 : 1.0);
        if (out.image.channels() == 4) cv::cvtColor(out.image, out.image, cv::COLOR_BGRA2BGR);
        out.stamp_us = pacer_.wait();
        out.index = int64_t(k_++);
        return true;
    }
    std::string why() const override { return why_; }
    std::string describe() const override { return dir_ + " (" + std::to_string(files_.size()) + " images)"; }

private:
    std::vector<std::string> files_;
    std::string dir_, why_;
    Pacer pacer_;
    cv::Size calibrated_;
    size_t k_ = 0;
};

std::unique_ptr<Source> open_camera(const std::string &spec, int index, const std::string &device)
{
    cv::VideoCapture cap;
    const bool ok = device.empty() ? cap.open(index, cv::CAP_V4L2) : cap.open(device, cv::CAP_V4L2);
    if (!ok || !cap.isOpened())
        throw Error("--source " + spec + ": cannot open the V4L2 camera (" + (device.empty() ? "/dev/video" + std::to_string(index) : device) +
                    "): is it plugged in (ls /dev/video*), in use by another program, or readable by this user (group video)?");
    return std::make_unique<CaptureSource>(std::move(cap), spec, std::nullopt);
}

// A video file, checked by what its header says before a frame is read: its frame size, and its
// own rate when there is no --rate (a rate of 0.01 Hz would replay a frame each 100 s).
std::unique_ptr<Source> open_video(const std::string &spec, double rate_hz, cv::Size calibrated)
{
    cv::VideoCapture cap;
    if (!cap.open(spec) || !cap.isOpened()) throw Error("--source " + spec + ": not a video OpenCV can decode (is it a video file?)");
    try {
        check_image_size(cv::Size(int(cap.get(cv::CAP_PROP_FRAME_WIDTH)), int(cap.get(cv::CAP_PROP_FRAME_HEIGHT))), calibrated);
    } catch (const Error &e) {
        throw Error("--source " + spec + ": " + e.what());
    }
    const double own = cap.get(cv::CAP_PROP_FPS);
    if (rate_hz <= 0 && own > 0 && !(own >= kPoseRateMinHz && own <= kPoseRateMaxHz)) {
        char why[160];
        std::snprintf(why, sizeof why, "the video's own rate is %g frames per second, outside [0.1, 1000]: replay it with --rate HZ", own);
        throw Error("--source " + spec + ": " + why);
    }
    return std::make_unique<CaptureSource>(std::move(cap), spec, rate_hz > 0 ? rate_hz : own > 0 ? own : 30.0);
}

}  // namespace

std::unique_ptr<Source> synthetic_source(const TaskFile &task, const CameraModel &cam, const SyntheticRun &run)
{
    return std::make_unique<SyntheticSource>(task, cam, run);
}

std::unique_ptr<Source> open_source(const std::string &spec, double rate_hz, cv::Size calibrated)
{
    namespace fs = std::filesystem;
    if (spec.rfind("camera:", 0) == 0) {
        const std::string n = spec.substr(7);
        const bool digits = !n.empty() && n.size() <= 3 && std::all_of(n.begin(), n.end(), ::isdigit);
        if (!digits || std::stoi(n) > kMaxCameraIndex)
            throw Error("--source " + spec + ": expected camera:N with N the camera's index, 0 to " + std::to_string(kMaxCameraIndex) +
                        " (0 for /dev/video0)");
        return open_camera(spec, std::stoi(n), "");
    }
    if (spec.rfind("/dev/", 0) == 0) return open_camera(spec, 0, spec);
    std::error_code ec;
    if (fs::is_directory(spec, ec)) {
        std::vector<std::string> files;
        for (const fs::path &f : folder_images(spec)) files.push_back(f.string());
        if (files.empty()) throw Error("--source " + spec + ": no images in this folder (" + kImageKinds + ")");
        return std::make_unique<FolderSource>(std::move(files), spec, rate_hz, calibrated);
    }
    if (!fs::exists(spec, ec))
        throw Error("--source " + spec + ": no such file or folder (expected synthetic, camera:N, /dev/videoN, a video file or a folder of images)");
    return open_video(spec, rate_hz, calibrated);
}

}  // namespace ks::vision
