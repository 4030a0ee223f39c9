// COMMAND (ks_command_t) -> LINK_COMMAND: only the fields the command uses are carried (set_mode:
// method and network; set_param: param and value), and the result must pass ks_link_command_check.
#pragma once

#include <string>

extern "C" {
#include "ks_link.h"
}

namespace ks::gw {

// Decodes and checks one COMMAND message. True with out set when the firmware can act on it; false
// with why set ("COMMAND: ...", for a decode failure only when explain_decode) otherwise. decoded tells
// a decode failure from a refused command.
bool command_from_lcm(const void *data, int len, ks_link_command &out, std::string &why, bool &decoded,
                      bool explain_decode = true);

}  // namespace ks::gw
