// kinsync-vision calibrate: camera intrinsics and distortion from images of a chessboard or a
// ChArUco board, written as OpenCV's calibration YAML (camera_model.hpp). docs/vision.md.
#pragma once

#include <cstdio>
#include <string>

#include <opencv2/core.hpp>

#include "camera_model.hpp"

namespace ks::vision {

// The board of --board: chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT.
struct BoardSpec {
    bool charuco = false;
    cv::Size size;           // chessboard: inner corners; ChArUco: squares
    double square_m = 0.0;   // square side
    double marker_m = 0.0;   // ChArUco: marker side (< square_m)
    std::string dictionary;  // ChArUco: an OpenCV predefined dictionary, DICT_4X4_50, ...
};

// Parses a --board value; throws Error saying what is wrong and the form expected.
BoardSpec parse_board(const std::string &spec);

// "chessboard 9x6 0.025 m", "charuco 7x5 0.04 m marker 0.03 m DICT_4X4_50" (the file's board key).
std::string board_text(const BoardSpec &b);

struct Calibration {
    CameraModel camera;    // no camera_pose
    CalibrationInfo info;  // n_images: the views of the board used
    size_t n_files = 0;    // images in the folder
};

// Finds the board (from parse_board) in every image of dir (.png .jpg .jpeg .bmp .tif .tiff, name order), one line
// per image on log, and calibrates (5 distortion coefficients). Throws Error on bad input: dir
// missing or without images, images of different sizes, fewer than 5 views of the board.
Calibration calibrate_images(const BoardSpec &board, const std::string &dir, std::FILE *log);

// argv[0] is "calibrate". Exit status: 0 written, 1 cannot write, 2 bad options or too few views.
int calibrate_main(int argc, char **argv);

}  // namespace ks::vision
