// The size an image file claims in its header, read without decoding the image: a file of 200
// bytes can claim 100000x100000 px, which cv::imread refuses by throwing or, below its own limit
// of 2^30 px, allocates (up to 8 GiB for 16-bit RGBA) before it finds the data missing.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace ks::vision {

// The width and height in the header of the PNG, JPEG, BMP or TIFF file at path (told by its first
// bytes, as OpenCV tells them, not by its name). Throws Error (without the path) when it is none of
// these, or its header is cut short or damaged.
cv::Size image_file_size(const std::string &path);

}  // namespace ks::vision
