// urdfgen: reading the URDF (bounded) and writing OUT.c through a temporary, every step checked.
#include "urdfgen.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace urdfgen {

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE *)>;

// How to fix a failed write of OUT.c, by errno.
std::string write_fix(int err)
{
    switch (err) {
    case ENOENT:
    case ENOTDIR: return "create the directory first, or give another OUT.c";
    case EACCES:
    case EPERM:
    case EROFS: return "make the directory writable, or give another OUT.c";
    case ENOSPC:
    case EDQUOT: return "free space on that file system, or give another OUT.c";
    case EFBIG: return "a file size limit (ulimit -f) stops it: raise it, or write elsewhere";
    case EISDIR: return "OUT.c names a directory: give a file name";
    default: return "check the path of OUT.c";
    }
}

}  // namespace

std::string read_file(const std::string &path)
{
    File f(std::fopen(path.c_str(), "rb"), std::fclose);
    if (!f) throw InputError("cannot read file", std::strerror(errno), "check the path");
    std::string text;
    char buf[65536];
    size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
        text.append(buf, got);
        if (text.size() > kMaxUrdfBytes)
            throw InputError("file", "larger than " + std::to_string(kMaxUrdfBytes >> 20) + " MiB",
                             "a URDF names its meshes, it does not hold them: give the robot description");
    }
    if (std::ferror(f.get())) throw InputError("cannot read file", std::strerror(errno), "give a URDF file");
    return text;
}

void write_file(const std::string &path, const std::string &text)
{
    const std::string tmp = path + ".tmp";
    auto fail = [&](const std::string &what, int err) {
        throw WriteError(what + ": " + std::strerror(err) + " (" + write_fix(err) + ")");
    };
    std::FILE *f = std::fopen(tmp.c_str(), "wb");
    if (!f) fail("cannot create its temporary '" + tmp + "'", errno);
    bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
    int err = errno;
    if (std::fclose(f) != 0 && written) {
        written = false;
        err = errno;
    }
    if (!written) {
        std::remove(tmp.c_str());
        fail("cannot write its temporary '" + tmp + "' (removed)", err);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        err = errno;
        std::remove(tmp.c_str());
        fail("cannot rename its temporary '" + tmp + "' (removed) to it", err);
    }
}

}  // namespace urdfgen
