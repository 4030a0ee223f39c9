#include "dictionary.hpp"

#include <iterator>
#include <string>

#include "vision_error.hpp"

namespace ks::vision {

namespace {

// OpenCV's predefined dictionaries, at their PREDEFINED_DICTIONARY_NAME values.
const char *const kDictionaries[] = {
    "DICT_4X4_50",         "DICT_4X4_100",       "DICT_4X4_250",       "DICT_4X4_1000",      "DICT_5X5_50",
    "DICT_5X5_100",        "DICT_5X5_250",       "DICT_5X5_1000",      "DICT_6X6_50",        "DICT_6X6_100",
    "DICT_6X6_250",        "DICT_6X6_1000",      "DICT_7X7_50",        "DICT_7X7_100",       "DICT_7X7_250",
    "DICT_7X7_1000",       "DICT_ARUCO_ORIGINAL", "DICT_APRILTAG_16h5", "DICT_APRILTAG_25h9", "DICT_APRILTAG_36h10",
    "DICT_APRILTAG_36h11",
};
static_assert(std::size(kDictionaries) == cv::aruco::DICT_APRILTAG_36h11 + 1, "one name per OpenCV dictionary");

}  // namespace

cv::Ptr<cv::aruco::Dictionary> dictionary_named(const std::string &name)
{
    for (size_t i = 0; i < std::size(kDictionaries); i++)
        if (name == kDictionaries[i]) return cv::aruco::getPredefinedDictionary(int(i));
    return nullptr;
}

std::string dictionary_names()
{
    std::string s;
    for (const char *n : kDictionaries) s += std::string(s.empty() ? "" : ", ") + n;
    return s;
}

cv::Ptr<cv::aruco::Dictionary> task_dictionary(const TaskFile &task)
{
    const TaskVision &v = task.vision;
    if (!v.present) throw Error(task.path + ": vision: missing; the task names no markers or colour balls (docs/vision.md)");
    const cv::Ptr<cv::aruco::Dictionary> d = dictionary_named(v.dictionary);
    if (!d)
        throw Error(task.path + ": vision.dictionary: expected one of OpenCV's ArUco dictionaries (" + dictionary_names() + "), got \"" +
                    v.dictionary + "\"");
    for (size_t i = 0; i < v.markers.size(); i++)
        if (v.markers[i].id >= d->bytesList.rows)
            throw Error(task.path + ": vision.markers[" + std::to_string(i) + "].id: marker " + std::to_string(v.markers[i].id) +
                        " is not in " + v.dictionary + " (ids 0.." + std::to_string(d->bytesList.rows - 1) + ")");
    return d;
}

}  // namespace ks::vision
