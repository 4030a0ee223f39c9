#include "command.hpp"

#include <cstdio>

#include "kinsync/ks_command_t.hpp"
#include "lcm_msg.hpp"

namespace ks::gw {

bool command_from_lcm(const void *data, int len, ks_link_command &out, std::string &why, bool &decoded,
                      bool explain_decode)
{
    kinsync::ks_command_t m{};
    decoded = lcm_decode(data, len, m, explain_decode ? &why : nullptr);
    char b[400];
    if (!decoded) {
        if (!explain_decode) return false;
        std::snprintf(b, sizeof b, "COMMAND: %d bytes do not decode as ks_command_t: %s", len, why.c_str());
        why = b;
        return false;
    }
    ks_link_command c{};
    c.command = static_cast<uint8_t>(m.command);
    if (m.command == KS_LINK_CMD_SET_MODE) {
        c.method = static_cast<uint8_t>(m.method);
        c.network = static_cast<uint8_t>(m.network);
        if (m.method < 0 || m.network < 0) c.method = 0xFF;  // negative: refused by the check below
    } else if (m.command == KS_LINK_CMD_SET_PARAM) {
        c.param = static_cast<uint8_t>(m.param < 0 ? 0 : m.param);
        c.value = m.value;
    }
    ks_can_frame f;
    if (m.command < 0 || ks_link_command_check(&c) != 0 || ks_link_enc_command(&f, &c) != 0) {
        std::snprintf(b, sizeof b,
                      "COMMAND: the firmware cannot act on command %d (method %d, network %d, param %d, value %g)",
                      m.command, m.method, m.network, m.param, static_cast<double>(m.value));
        why = b;
        return false;
    }
    out = c;
    return true;
}

}  // namespace ks::gw
