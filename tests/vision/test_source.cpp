/* The synthetic camera's real-time pacing (host/vision/source.cpp): frames at their capture times
 * k / rate; a consumer slower than the rate gets the newest frame taken, the ones it missed
 * counted as skipped (late), drop-outs not counted. A video file checked when opened: its frame
 * size against the calibration's, its own rate when there is no --rate. */
#include <unistd.h>

#include <opencv2/videoio.hpp>

#include "mono_clock.hpp"
#include "source.hpp"
#include "vision_error.hpp"
#include "vision_fixture.hpp"

#include <csetjmp>
#include <cstdarg>
#include <cstddef>

extern "C" {
/* last: cmocka's fail() macro would clash with the C++ headers */
#include <cmocka.h>
}

namespace {

using namespace ks::vision;

constexpr double kRate = 20.0;
constexpr int64_t kPeriodUs = 50000;

std::unique_ptr<Source> camera(double duration_s, std::vector<std::pair<double, double>> dropouts = {}, double rate = kRate)
{
    SyntheticRun run;
    run.rate_hz = rate;
    run.duration_s = duration_s;
    run.dropouts = std::move(dropouts);
    static const ks::TaskFile task = vt::carry();
    static const CameraModel cam = vt::synthetic_camera();
    return synthetic_source(task, cam, run);
}

// A prompt consumer gets every frame, one period apart, none skipped (at 5 Hz: a render under the
// sanitizers on a loaded machine stays well within a period), and none before its capture time
// (frames are rendered ahead).
void every_frame_when_prompt(void **)
{
    auto src = camera(1.2, {}, 5.0);
    Frame f;
    int64_t first = 0;
    for (int k = 0; k < 6; k++) {
        assert_true(src->next(f));
        assert_true(ks::mono_us() >= f.stamp_us);
        if (k == 0) first = f.stamp_us;
        assert_int_equal(f.index, k);
        assert_int_equal(f.stamp_us - first, k * 200000);
    }
    assert_false(src->next(f));  // 1.2 s at 5 Hz: 6 frames
    assert_int_equal(src->skipped(), 0);
}

// A consumer that sleeps 3.5 periods per frame gets the newest frame taken when it asks (never one
// more than a period old then); the frames between are skipped and counted.
void newest_frame_when_late(void **)
{
    auto src = camera(3.0);
    Frame f;
    assert_true(src->next(f));
    int64_t last_index = f.index, gaps = 0;
    for (int k = 0; k < 5; k++) {
        usleep(3 * kPeriodUs + kPeriodUs / 2);
        const int64_t asked = ks::mono_us();
        assert_true(src->next(f));
        assert_true(f.stamp_us > asked - kPeriodUs);
        assert_true(f.index - last_index >= 3);  // 3.5 periods passed at least
        gaps += f.index - last_index - 1;
        last_index = f.index;
    }
    assert_int_equal(src->skipped(), gaps);
}

// Frames of a drop-out were never taken: a late consumer skips only the others.
void dropouts_not_skipped(void **)
{
    auto src = camera(1.0, {{0.1, 0.3}});  // frames 2, 3, 4, 5 missing
    Frame f;
    assert_true(src->next(f));
    assert_int_equal(f.index, 0);
    usleep(8 * kPeriodUs + kPeriodUs / 2);  // frame 8 is the newest taken now (or a later one)
    const int64_t asked = ks::mono_us();
    assert_true(src->next(f));
    assert_true(f.stamp_us > asked - kPeriodUs);
    assert_true(f.index >= 8);
    assert_int_equal(src->skipped(), f.index - 1 - 4);  // 1 .. index-1 without the drop-out's 4
}

// An MJPG video of 3 frames of `size` at `fps` frames per second (what its header says).
std::string video(const std::string &name, cv::Size size, double fps)
{
    const std::string path = "/tmp/kinsync-source-" + std::to_string(getpid()) + "-" + name;
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size);
    assert_true(w.isOpened());
    for (int k = 0; k < 3; k++) w.write(cv::Mat(size, CV_8UC3, cv::Scalar(40 * k, 90, 200)));
    return path;
}

std::string open_error(const std::string &path, double rate_hz, cv::Size calibrated)
{
    try {
        open_source(path, rate_hz, calibrated);
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

void video_checked_when_opened(void **)
{
    const cv::Size size(64, 48);
    const std::string small = video("small.avi", size, 30);
    assert_string_equal(open_error(small, 0, cv::Size(640, 480)).c_str(),
                        ("--source " + small + ": image of 64x48 px, but the calibration is for 640x480: calibrate at this size (docs/vision.md)").c_str());
    // its own rate of 0.05 Hz would replay a frame each 20 s
    const std::string slow = video("slow.avi", size, 0.05);
    assert_string_equal(open_error(slow, 0, size).c_str(),
                        ("--source " + slow + ": the video's own rate is 0.05 frames per second, outside [0.1, 1000]: replay it with --rate HZ").c_str());
    auto src = open_source(slow, 20, size);
    Frame f;
    for (int k = 0; k < 3; k++) {
        assert_true(src->next(f));
        assert_true(f.image.size() == size);
    }
    assert_false(src->next(f));
    assert_string_equal(src->why().c_str(), "");  // the end of the file, not a failure
    std::remove(small.c_str());
    std::remove(slow.c_str());
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_frame_when_prompt),
        cmocka_unit_test(newest_frame_when_late),
        cmocka_unit_test(dropouts_not_skipped),
        cmocka_unit_test(video_checked_when_opened),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
