// kinsync-sim's output files: every write checked; a file that could not be written is removed.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace ks {

// what(): "cannot write PATH: why (fix)" or "cannot create the directory DIR: why (fix)".
struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Creates dir and its parents; throws OutputError.
void make_output_dir(const std::filesystem::path &dir);

// Opens path for writing (truncated); throws OutputError.
std::FILE *open_output(const std::filesystem::path &path);

// Closes f, written to path; when any write to it or the close failed, removes path and throws OutputError.
void close_output(std::FILE *f, const std::filesystem::path &path);

// Writes text to path: open_output, then close_output.
void write_output(const std::filesystem::path &path, const std::string &text);

}  // namespace ks
