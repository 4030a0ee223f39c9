// The images of a folder, for the folder source and for calibrate.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ks::vision {

extern const char *const kImageKinds;  // ".png .jpg .jpeg .bmp .tif .tiff", for messages

// The image files of dir (by extension, any case), in name order; empty if none or no such folder.
std::vector<std::filesystem::path> folder_images(const std::string &dir);

}  // namespace ks::vision
