// Shared by the vision tests: the carry task and the synthetic camera, loaded from the repository.
#pragma once

#include <cmath>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "camera_model.hpp"
#include "detection.hpp"
#include "frame.hpp"
#include "options.hpp"
#include "task_file.hpp"

namespace vt {

inline ks::TaskFile carry() { return ks::load_task_for_robot(ks::task_path("carry")); }
inline ks::vision::CameraModel synthetic_camera() { return ks::vision::load_camera(ks::vision::synthetic_camera_file(), true); }

// Position (m) and rotation (rad) between two poses.
inline double pos_err(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b) { return (a.translation() - b.translation()).norm(); }
inline double rot_err(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b)
{
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Worst errors of a detector's object frame 0 over a sequence of synthetic frames.
struct Errors {
    int frames = 0, detected = 0;
    double pos_max = 0, rot_max = 0, quality_min = 1;

    void add(const std::vector<ks::vision::Detection> &d, const ks::vision::Frame &f)
    {
        frames++;
        if (d.empty()) return;
        detected++;
        pos_max = std::max(pos_max, pos_err(d[0].pose, f.truth[0]));
        rot_max = std::max(rot_max, rot_err(d[0].pose, f.truth[0]));
        quality_min = std::min(quality_min, double(d[0].quality));
    }
};

// A valid PNG of 57 bytes that claims w x h grey px and holds one byte of image data: what a
// hostile file needs to make cv::imread allocate or throw (its chunks: IHDR, IDAT, IEND).
inline std::vector<uint8_t> small_png(uint32_t w, uint32_t h)
{
    std::vector<uint8_t> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    auto put32 = [&b](uint32_t v) {
        for (int i = 3; i >= 0; i--) b.push_back(uint8_t(v >> (8 * i)));
    };
    auto chunk = [&](const char *type, std::vector<uint8_t> data) {
        put32(uint32_t(data.size()));
        const size_t from = b.size();
        b.insert(b.end(), type, type + 4);
        b.insert(b.end(), data.begin(), data.end());
        uint32_t crc = 0xffffffffu;  // CRC-32 (PNG's, zlib's) of the type and data
        for (size_t k = from; k < b.size(); k++) {
            crc ^= b[k];
            for (int bit = 0; bit < 8; bit++) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
        }
        put32(~crc);
    };
    chunk("IHDR", {uint8_t(w >> 24), uint8_t(w >> 16), uint8_t(w >> 8), uint8_t(w), uint8_t(h >> 24), uint8_t(h >> 16), uint8_t(h >> 8),
                   uint8_t(h), 8, 0, 0, 0, 0});
    chunk("IDAT", {0x78, 0x01, 0x01, 0x01, 0x00, 0xfe, 0xff, 0x00, 0x00, 0x01, 0x00, 0x01});  // zlib: one stored byte 0
    chunk("IEND", {});
    return b;
}

inline void write_bytes(const std::string &path, const std::vector<uint8_t> &b)
{
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char *>(b.data()), std::streamsize(b.size()));
}

}  // namespace vt
