// FAULTS events (ks_fault_t): firmware holds (FW_FAULT) and its entry into FAULT, drive EMCYs, and the
// gateway's own problems. The gateway fills seq.
#pragma once

#include <cstdint>
#include <string>

#include "kinsync/ks_fault_t.hpp"

extern "C" {
#include "ks_cia.h"
#include "ks_link.h"
}

namespace ks::gw {

// CiA 301 error-code class of an EMCY code, from its high byte ("current", "temperature", ...).
const char *emcy_class(uint16_t code);

kinsync::ks_fault_t fault_from_fw(const ks_link_fault &x, int64_t now);
// The firmware entered FAULT (no FW_FAULT is sent then): from its FW_STATUS.
kinsync::ks_fault_t fault_from_state(const ks_link_status &s, int64_t now);
kinsync::ks_fault_t fault_from_emcy(uint8_t node, const ks_emcy &e, int64_t now);
// A gateway event of kind `kind` (a reject name, "tx_queue_full", ...), `count` such events so far.
kinsync::ks_fault_t fault_from_gateway(const std::string &kind, int64_t count, const std::string &text, int64_t now);

}  // namespace ks::gw
