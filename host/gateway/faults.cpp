#include "faults.hpp"

#include <cstdio>

namespace ks::gw {

namespace {

kinsync::ks_fault_t event(const char *source, int64_t now)
{
    kinsync::ks_fault_t f{};
    f.utime = now;
    f.source = source;
    return f;
}

std::string node_text(uint8_t node)
{
    return node ? ", drive node " + std::to_string(node) : std::string();
}

}  // namespace

const char *emcy_class(uint16_t code)
{
    switch (code >> 8) {
    case 0x00: return "error reset or no error";
    case 0x10: return "generic error";
    case 0x20: case 0x21: case 0x22: case 0x23: return "current";
    case 0x30: case 0x31: case 0x32: case 0x33: return "voltage";
    case 0x40: case 0x41: case 0x42: return "temperature";
    case 0x50: return "device hardware";
    case 0x60: case 0x61: case 0x62: case 0x63: return "device software";
    case 0x70: return "additional modules";
    case 0x80: case 0x81: case 0x82: case 0x83: case 0x84: case 0x85: case 0x86: case 0x87: return "monitoring";
    case 0x90: return "external error";
    case 0xF0: return "additional functions";
    case 0xFF: return "device specific";
    default: return "unassigned class";
    }
}

kinsync::ks_fault_t fault_from_fw(const ks_link_fault &x, int64_t now)
{
    auto f = event("firmware", now);
    f.reason = static_cast<int8_t>(x.reason);
    f.reason_name = ks_link_reason_name(x.reason);
    f.node = static_cast<int8_t>(x.node);
    f.emcy_code = x.emcy_code;
    f.detail = x.detail;
    char b[64];
    std::snprintf(b, sizeof b, ", EMCY 0x%04X", static_cast<unsigned>(x.emcy_code));
    f.text = "firmware hold: " + f.reason_name + node_text(x.node) + (x.emcy_code ? b : "") + " (period " +
             std::to_string(x.detail) + ")";
    return f;
}

kinsync::ks_fault_t fault_from_state(const ks_link_status &s, int64_t now)
{
    auto f = event("firmware", now);
    f.reason = static_cast<int8_t>(s.reason);
    f.reason_name = ks_link_reason_name(s.reason);
    f.node = static_cast<int8_t>(s.fault_node);
    f.text = "firmware entered FAULT: " + f.reason_name + node_text(s.fault_node);
    return f;
}

kinsync::ks_fault_t fault_from_emcy(uint8_t node, const ks_emcy &e, int64_t now)
{
    auto f = event("drive", now);
    f.reason_name = "emcy";
    f.node = static_cast<int8_t>(node);
    f.emcy_code = e.code;
    f.detail = e.reg;
    char b[160];
    std::snprintf(b, sizeof b, "drive node %u EMCY 0x%04X (%s), error register 0x%02X", static_cast<unsigned>(node),
                  static_cast<unsigned>(e.code), emcy_class(e.code), static_cast<unsigned>(e.reg));
    f.text = b;
    return f;
}

kinsync::ks_fault_t fault_from_gateway(const std::string &kind, int64_t count, const std::string &text, int64_t now)
{
    auto f = event("gateway", now);
    f.reason_name = kind;
    f.detail = count;
    f.text = text;
    return f;
}

}  // namespace ks::gw
