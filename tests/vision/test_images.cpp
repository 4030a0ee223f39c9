/* Image files read without trusting them (host/vision/image_header.cpp, image_files.cpp): the size
 * in the header of PNG, JPEG, BMP and TIFF files is the size OpenCV decodes, also for files OpenCV
 * did not write (a big-endian TIFF, a top-down BMP, JPEG segments before the frame header); a file
 * that claims a huge image, is cut short or is no image at all is refused by read_image with its
 * reason before anything is decoded. */
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "image_files.hpp"
#include "image_header.hpp"
#include "mono_clock.hpp"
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
using Bytes = std::vector<uint8_t>;

std::string g_dir;

std::string write_bytes(const std::string &name, const Bytes &b)
{
    const std::string path = g_dir + "/" + name;
    vt::write_bytes(path, b);
    return path;
}

void put(Bytes &b, uint32_t v, int n, bool big)
{
    for (int i = 0; i < n; i++) b.push_back(uint8_t(v >> (8 * (big ? n - 1 - i : i))));
}

// What read_image (or image_file_size) throws for path ("" when it reads).
std::string error_of(const std::string &path, cv::Size calibrated = {})
{
    try {
        read_image(path, cv::IMREAD_UNCHANGED, calibrated);
    } catch (const Error &e) {
        return e.what();
    }
    return "";
}

// An uncompressed 8-bit grey TIFF of w x h px in either byte order, ImageWidth and ImageLength
// given as type (3 SHORT or 4 LONG).
Bytes grey_tiff(bool big, int w, int h, uint32_t type)
{
    Bytes b = big ? Bytes{'M', 'M', 0, 42} : Bytes{'I', 'I', 42, 0};
    put(b, 8, 4, big);  // the first directory right after the header
    const uint32_t data = 8 + 2 + 9 * 12 + 4;
    const uint32_t entries[][3] = {{256, type, uint32_t(w)}, {257, type, uint32_t(h)}, {258, 3, 8}, {259, 3, 1}, {262, 3, 1},
                                   {273, 4, data},           {277, 3, 1},              {278, 4, uint32_t(h)}, {279, 4, uint32_t(w * h)}};
    put(b, 9, 2, big);
    for (const auto &e : entries) {
        put(b, e[0], 2, big);
        put(b, e[1], 2, big);
        put(b, 1, 4, big);
        if (e[1] == 3) {
            put(b, e[2], 2, big);  // a SHORT sits in the first two bytes of the value field
            put(b, 0, 2, big);
        } else {
            put(b, e[2], 4, big);
        }
    }
    put(b, 0, 4, big);  // no next directory
    for (int i = 0; i < w * h; i++) b.push_back(uint8_t(i));
    return b;
}

// An 8-bit grey BMP of w x h px with a palette, rows stored top down (negative height).
Bytes top_down_bmp(int w, int h)
{
    const uint32_t row = uint32_t(w + 3) / 4 * 4, offset = 14 + 40 + 256 * 4;
    Bytes b = {'B', 'M'};
    put(b, offset + row * uint32_t(h), 4, false);
    put(b, 0, 4, false);
    put(b, offset, 4, false);
    // size, width, height, planes (1) and bits per pixel (8) in one, compression, image size, px/m, palette
    for (uint32_t v : {40u, uint32_t(w), uint32_t(-h), 1u | (8u << 16), 0u, row * uint32_t(h), 2835u, 2835u, 256u, 0u}) put(b, v, 4, false);
    for (int i = 0; i < 256; i++) b.insert(b.end(), {uint8_t(i), uint8_t(i), uint8_t(i), 0});
    b.resize(offset + row * uint32_t(h), 0x80);
    return b;
}

void check_size(const std::string &path, int w, int h)
{
    const cv::Size claimed = image_file_size(path);
    const cv::Mat decoded = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (claimed != cv::Size(w, h) || decoded.size() != cv::Size(w, h))
        std::printf("%s: header %dx%d, OpenCV %dx%d, want %dx%d\n", path.c_str(), claimed.width, claimed.height, decoded.cols, decoded.rows, w, h);
    assert_true(claimed == cv::Size(w, h) && decoded.size() == cv::Size(w, h));
    assert_true(read_image(path, cv::IMREAD_UNCHANGED, cv::Size(w, h)).size() == cv::Size(w, h));
}

// OpenCV's own files in each format, at two sizes (width and height swapped would show).
void header_sizes_of_opencv_files(void **)
{
    for (const cv::Size s : {cv::Size(64, 48), cv::Size(321, 7)}) {
        cv::Mat img(s, CV_8UC3, cv::Scalar(20, 140, 250));
        cv::putText(img, "k", cv::Point(1, s.height - 1), cv::FONT_HERSHEY_SIMPLEX, 0.2, cv::Scalar(0, 0, 0));
        for (const char *ext : {".png", ".jpg", ".bmp", ".tif"}) {
            const std::string path = g_dir + "/opencv_" + std::to_string(s.width) + ext;
            assert_true(cv::imwrite(path, img));
            check_size(path, s.width, s.height);
        }
    }
}

// Files OpenCV did not write: both TIFF byte orders and field types, a top-down BMP, and a JPEG
// with fill bytes and extra segments (a comment, an application segment) before its frame header.
void header_sizes_of_other_files(void **)
{
    check_size(write_bytes("be_short.tif", grey_tiff(true, 40, 30, 3)), 40, 30);
    check_size(write_bytes("be_long.tif", grey_tiff(true, 40, 30, 4)), 40, 30);
    check_size(write_bytes("le_short.tif", grey_tiff(false, 33, 5, 3)), 33, 5);
    check_size(write_bytes("top_down.bmp", top_down_bmp(37, 11)), 37, 11);
    std::vector<uchar> jpg;
    assert_true(cv::imencode(".jpg", cv::Mat(17, 29, CV_8UC1, cv::Scalar(90)), jpg));
    Bytes b = {0xff, 0xd8, 0xff, 0xfe, 0, 7, 'h', 'e', 'l', 'l', 'o', 0xff, 0xff, 0xff, 0xe5, 0, 4, 1, 2};
    b.insert(b.end(), jpg.begin() + 2, jpg.end());  // after OpenCV's own SOI
    check_size(write_bytes("segments.jpg", b), 29, 17);
}

// The reproducer: 57 bytes claiming 100000x100000 px, which cv::imread answered with an exception
// that aborted kinsync-vision; below OpenCV's own limit (30000x30000) it allocates first.
void huge_claims_refused(void **)
{
    const std::string huge = write_bytes("huge.png", vt::small_png(100000, 100000));
    assert_string_equal(error_of(huge, cv::Size(640, 480)).c_str(),
                        "image of 100000x100000 px, but the calibration is for 640x480: calibrate at this size (docs/vision.md)");
    assert_string_equal(error_of(huge).c_str(), "image of 100000x100000 px: more than 16384 px a side, not read");
    const std::string big = write_bytes("big.png", vt::small_png(30000, 30000));
    assert_string_equal(error_of(big).c_str(), "image of 30000x30000 px: more than 16384 px a side, not read");
    const std::string over = write_bytes("over.png", vt::small_png(0x80000000u, 4));
    assert_string_equal(error_of(over).c_str(), "its header is cut short or damaged (a partly written file?)");
    // the right size claimed, one byte of its rows there: OpenCV decodes nothing
    assert_string_equal(error_of(write_bytes("empty.png", vt::small_png(640, 480)), cv::Size(640, 480)).c_str(),
                        "not an image OpenCV can read (damaged?)");
}

void damaged_files_refused(void **)
{
    const char *cut = "its header is cut short or damaged (a partly written file?)";
    Bytes png = vt::small_png(64, 48);
    png.resize(20);  // before IHDR's height
    assert_string_equal(error_of(write_bytes("cut.png", png)).c_str(), cut);
    assert_string_equal(error_of(write_bytes("text.png", {'h', 'e', 'l', 'l', 'o', '\n'})).c_str(),
                        "not a PNG, JPEG, BMP or TIFF image (by its first bytes, whatever its name)");
    assert_string_equal(error_of(write_bytes("empty.jpg", {})).c_str(), "not a PNG, JPEG, BMP or TIFF image (by its first bytes, whatever its name)");
    assert_string_equal(error_of(write_bytes("no_sof.jpg", {0xff, 0xd8, 0xff, 0xd9})).c_str(),
                        "a JPEG without a frame header before its image data: damaged");
    assert_string_equal(error_of(write_bytes("cut.jpg", {0xff, 0xd8, 0xff, 0xe0, 0x40, 0})).c_str(), cut);
    Bytes fill = {0xff, 0xd8};  // fill bytes, read one by one: with a seek each, 4 MiB of them took 9 s
    fill.resize(5 << 20, 0xff);
    const int64_t t0 = ks::mono_us();
    assert_string_equal(error_of(write_bytes("fill.jpg", fill)).c_str(), "a JPEG without a frame header in its first 4 MiB: damaged");
    const double took = double(ks::mono_us() - t0) * 1e-6;
    std::printf("4 MiB of fill bytes read in %.2f s\n", took);
    assert_true(took < 3.0);  // 0.25 s under the sanitizers, 9 s with a seek a byte
    Bytes tif = grey_tiff(false, 8, 8, 3);
    tif[10] = 0x7f;  // the directory's first tag, ImageWidth, becomes another one
    assert_string_equal(error_of(write_bytes("no_width.tif", tif)).c_str(), "a TIFF without its width and height: damaged");
    Bytes bmp = top_down_bmp(8, 8);
    bmp[14] = 20;  // an info header too short to hold the size
    assert_string_equal(error_of(write_bytes("short_info.bmp", bmp)).c_str(), cut);
    assert_string_equal(error_of(g_dir + "/none.png").c_str(), "cannot be opened (is it readable by this user?)");
}

}  // namespace

int main()
{
    char tmpl[] = "/tmp/kinsync-images-XXXXXX";
    g_dir = mkdtemp(tmpl);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(header_sizes_of_opencv_files),
        cmocka_unit_test(header_sizes_of_other_files),
        cmocka_unit_test(huge_claims_refused),
        cmocka_unit_test(damaged_files_refused),
    };
    const int r = cmocka_run_group_tests(tests, nullptr, nullptr);
    std::system(("rm -rf " + g_dir).c_str());
    return r;
}
