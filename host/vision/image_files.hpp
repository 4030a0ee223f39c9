// The images of a folder, for the folder source and for calibrate.
#pragma once

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace ks::vision {

extern const char *const kImageKinds;  // ".png .jpg .jpeg .bmp .tif .tiff", for messages

// The image files of dir (by extension, any case), in name order; empty if none or no such folder.
std::vector<std::filesystem::path> folder_images(const std::string &dir);

// The image at path as cv::imread(path, flags) decodes it, but only once the size its header claims
// (image_file_size) is checked: `calibrated` when given, else at most kMaxImageSide a side; a small
// file claiming 100000x100000 px is refused before anything is allocated. Throws Error saying why
// (without the path).
cv::Mat read_image(const std::string &path, int flags, cv::Size calibrated = {});

}  // namespace ks::vision
