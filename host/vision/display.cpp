#include "display.hpp"

#include <cstdlib>
#include <xcb/xcb.h>

namespace ks::vision {

std::string display_problem()
{
    const char *name = std::getenv("DISPLAY");
    if (!name || !*name) return "$DISPLAY is not set";
    int screen = 0;  // asked for, as Qt does: only then does xcb check that the server has it
    xcb_connection_t *c = xcb_connect(name, &screen);
    const int error = xcb_connection_has_error(c);
    xcb_disconnect(c);
    const std::string display = std::string("$DISPLAY '") + name + "'";
    if (error == 0) return "";
    if (error == XCB_CONN_CLOSED_PARSE_ERR) return display + " is not a display name like :0";
    if (error == XCB_CONN_CLOSED_INVALID_SCREEN) return display + ": that X server has no such screen";
    return display + ": no X server to connect to there, or this user may not";
}

}  // namespace ks::vision
