// The ArUco dictionary a task's vision section names, checked against its markers.
#pragma once

#include <opencv2/aruco.hpp>
#include <string>

#include "task_file.hpp"

namespace ks::vision {

// OpenCV's predefined dictionary of that name (DICT_4X4_50, ...), nullptr if there is none.
cv::Ptr<cv::aruco::Dictionary> dictionary_named(const std::string &name);
// Every name dictionary_named knows, for messages.
std::string dictionary_names();

// OpenCV's predefined dictionary task.vision.dictionary, every marker id checked to be in it;
// throws Error naming the task file and field (an unknown name lists the known ones).
cv::Ptr<cv::aruco::Dictionary> task_dictionary(const TaskFile &task);

}  // namespace ks::vision
