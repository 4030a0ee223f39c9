// What kinsync-vision's readers and sources throw: a message for people that names the file or
// device, the field and the fix, e.g. "cam.yaml: camera_matrix: missing; ...".
#pragma once

#include <stdexcept>

namespace ks::vision {

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace ks::vision
