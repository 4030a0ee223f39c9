#include "image_files.hpp"

#include <algorithm>
#include <cctype>
#include <iterator>

#include "camera_model.hpp"
#include "image_header.hpp"
#include "vision_error.hpp"

namespace ks::vision {

namespace {

const char *const kExtensions[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"};

bool is_image(const std::filesystem::path &p)
{
    std::string e = p.extension().string();
    for (char &c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return std::find(std::begin(kExtensions), std::end(kExtensions), e) != std::end(kExtensions);
}

}  // namespace

const char *const kImageKinds = ".png .jpg .jpeg .bmp .tif .tiff";

std::vector<std::filesystem::path> folder_images(const std::string &dir)
{
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto &e : std::filesystem::directory_iterator(dir, ec))
        if (e.is_regular_file(ec) && is_image(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

cv::Mat read_image(const std::string &path, int flags, cv::Size calibrated)
{
    const cv::Size claimed = image_file_size(path);
    if (!calibrated.empty()) check_image_size(claimed, calibrated);
    if (claimed.width > kMaxImageSide || claimed.height > kMaxImageSide)
        throw Error("image of " + std::to_string(claimed.width) + "x" + std::to_string(claimed.height) + " px: more than " +
                    std::to_string(kMaxImageSide) + " px a side, not read");
    cv::Mat image = cv::imread(path, flags);
    if (image.empty()) throw Error("not an image OpenCV can read (damaged?)");
    return image;
}

}  // namespace ks::vision
