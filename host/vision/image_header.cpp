// The width and height fields of the four image formats kinsync-vision reads, as their
// specifications place them: PNG's IHDR chunk, JPEG's frame header (SOFn), BMP's info header and
// TIFF's first image file directory.
#include "image_header.hpp"

#include <climits>
#include <cstdint>
#include <fstream>
#include <string_view>

#include "vision_error.hpp"

namespace ks::vision {

namespace {

using namespace std::literals;

const char *const kDamaged = "its header is cut short or damaged (a partly written file?)";
constexpr uint64_t kMaxJpegHeader = 4u << 20;  // bytes before a JPEG's frame header (EXIF, ICC, ...: a few 64 kB segments)

// Unsigned integers of 1, 2 or 4 bytes at offsets of a file, in its byte order.
class Fields {
public:
    explicit Fields(const std::string &path) : in_(path, std::ios::binary)
    {
        if (!in_) throw Error("cannot be opened (is it readable by this user?)");
        char b[8] = {};
        in_.read(b, sizeof b);
        head_.assign(b, size_t(in_.gcount()));
        in_.clear();
        at_ = head_.size();
    }
    bool starts_with(std::string_view magic) const { return head_.compare(0, magic.size(), magic) == 0; }
    uint32_t u(uint64_t offset, int n)
    {
        unsigned char b[4];
        if (offset != at_) in_.seekg(std::streamoff(offset));  // a seek empties the stream's buffer: 2 us a byte
        if (!in_.read(reinterpret_cast<char *>(b), n)) throw Error(kDamaged);
        at_ = offset + uint64_t(n);
        uint32_t v = 0;
        for (int i = 0; i < n; i++) v |= uint32_t(b[i]) << (8 * (big_endian ? n - 1 - i : i));
        return v;
    }
    bool big_endian = true;

private:
    std::ifstream in_;
    std::string head_;
    uint64_t at_ = 0;  // where the stream is
};

cv::Size size_of(uint32_t width, uint32_t height)
{
    if (width > INT_MAX || height > INT_MAX) throw Error(kDamaged);
    return {int(width), int(height)};
}

cv::Size png(Fields &f)
{
    if (f.u(12, 4) != 0x49484452) throw Error(kDamaged);  // "IHDR", the first chunk
    return size_of(f.u(16, 4), f.u(20, 4));
}

// The segments up to the frame header: each a marker (0xff, fill bytes 0xff, its code) and, but
// for a few codes, a length that counts itself.
cv::Size jpeg(Fields &f)
{
    for (uint64_t p = 2; p < kMaxJpegHeader;) {
        if (f.u(p++, 1) != 0xff) throw Error(kDamaged);
        uint32_t code = 0xff;
        while (code == 0xff && p < kMaxJpegHeader) code = f.u(p++, 1);
        const bool sof = code >= 0xc0 && code <= 0xcf && code != 0xc4 && code != 0xc8 && code != 0xcc;
        if (sof) return size_of(f.u(p + 5, 2), f.u(p + 3, 2));  // length, precision, height, width
        if (code == 0xd9 || code == 0xda) throw Error("a JPEG without a frame header before its image data: damaged");
        if (code == 0x01 || (code >= 0xd0 && code <= 0xd7)) continue;  // markers without a length
        const uint32_t length = f.u(p, 2);
        if (length < 2) throw Error(kDamaged);
        p += length;
    }
    throw Error("a JPEG without a frame header in its first " + std::to_string(kMaxJpegHeader >> 20) + " MiB: damaged");
}

cv::Size bmp(Fields &f)
{
    f.big_endian = false;
    const uint32_t info = f.u(14, 4);                       // the info header's own size
    if (info == 12) return size_of(f.u(18, 2), f.u(20, 2));  // OS/2's: 16-bit width and height
    if (info < 40) throw Error(kDamaged);
    const uint32_t width = f.u(18, 4), height = f.u(22, 4);
    if (width > INT_MAX) throw Error(kDamaged);
    return size_of(width, height > INT_MAX ? 0u - height : height);  // a negative height: stored top down
}

// ImageWidth (tag 256) and ImageLength (257) of the first directory, each a SHORT (3) or LONG (4).
cv::Size tiff(Fields &f)
{
    const uint32_t dir = f.u(4, 4), entries = f.u(dir, 2);
    uint32_t size[2] = {0, 0};
    for (uint32_t i = 0; i < entries; i++) {
        const uint64_t e = uint64_t(dir) + 2 + 12 * uint64_t(i);
        const uint32_t tag = f.u(e, 2);
        if (tag != 256 && tag != 257) continue;
        const uint32_t type = f.u(e + 2, 2);
        if (type != 3 && type != 4) throw Error(kDamaged);
        size[tag - 256] = f.u(e + 8, type == 3 ? 2 : 4);
    }
    if (!size[0] || !size[1]) throw Error("a TIFF without its width and height: damaged");
    return size_of(size[0], size[1]);
}

}  // namespace

cv::Size image_file_size(const std::string &path)
{
    Fields f(path);
    if (f.starts_with("\x89PNG\r\n\x1a\n"sv)) return png(f);
    if (f.starts_with("\xff\xd8\xff"sv)) return jpeg(f);
    if (f.starts_with("BM"sv)) return bmp(f);
    if (f.starts_with("MM\0*"sv)) return tiff(f);
    if (f.starts_with("II*\0"sv)) {
        f.big_endian = false;
        return tiff(f);
    }
    throw Error("not a PNG, JPEG, BMP or TIFF image (by its first bytes, whatever its name)");
}

}  // namespace ks::vision
