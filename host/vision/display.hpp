// Whether --show can open its window. OpenCV's highgui (Qt 5 on its xcb platform) aborts the
// process when it cannot connect to the X display, so the connection is tried first, with xcb too.
#pragma once

#include <string>

namespace ks::vision {

// "" when $DISPLAY names an X display this user can connect to, else why not.
std::string display_problem();

}  // namespace ks::vision
