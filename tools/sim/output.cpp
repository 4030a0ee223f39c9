#include "output.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

namespace ks {

namespace {

[[noreturn]] void fail(const std::string &what, int err)
{
    const char *fix = err == ENOSPC || err == EDQUOT || err == EFBIG ? "a disk or a size limit is full: free space, or give another --out DIR"
                                                                      : "give --out a directory you can write";
    throw OutputError(what + ": " + std::strerror(err) + " (" + fix + ")");
}

}  // namespace

void make_output_dir(const std::filesystem::path &dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) fail("cannot create the directory " + dir.string(), ec.value());
}

std::FILE *open_output(const std::filesystem::path &path)
{
    std::FILE *f = std::fopen(path.c_str(), "w");
    if (!f) fail("cannot write " + path.string(), errno);
    return f;
}

void close_output(std::FILE *f, const std::filesystem::path &path)
{
    // ferror: an earlier write failed (its errno is the last one set: each later write failed again)
    bool failed = std::fflush(f) != 0 || std::ferror(f);
    int err = errno;
    if (std::fclose(f) != 0 && !failed) {
        failed = true;
        err = errno;
    }
    if (!failed) return;
    std::remove(path.c_str());
    fail("cannot write " + path.string() + " (removed)", err != 0 ? err : EIO);
}

void write_output(const std::filesystem::path &path, const std::string &text)
{
    std::FILE *f = open_output(path);
    std::fputs(text.c_str(), f);
    close_output(f, path);
}

}  // namespace ks
