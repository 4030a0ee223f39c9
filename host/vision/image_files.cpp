#include "image_files.hpp"

#include <algorithm>
#include <cctype>
#include <iterator>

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

}  // namespace ks::vision
