// PLANNER_STATUS from the firmware's telemetry of one period: FW_STATUS opens it, FW_EE (RUN and HOLD
// only) fill the EE columns, FW_LOOP closes it. EE columns without an FW_EE this period are NaN
// (err_norm, gain) and false (winner); a period whose FW_LOOP is lost is closed by the next FW_STATUS
// with the last FW_LOOP values. The gateway fills seq and its own counters (gw_*).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "kinsync/ks_planner_status_t.hpp"

extern "C" {
#include "ks_link.h"
}

namespace ks::gw {

class StatusPeriod {
public:
    explicit StatusPeriod(int n_ees);

    // FW_STATUS received at host time now, with its TimeUs unwrapped. Returns the previous period if it
    // was still open.
    std::optional<kinsync::ks_planner_status_t> on_status(const ks_link_status &s, int64_t fw_time_us, int64_t now);
    // FW_EE of EE e.ee (< n_ees, checked by the caller).
    void on_ee(const ks_link_ee &e);
    // FW_LOOP: closes the open period, if any.
    std::optional<kinsync::ks_planner_status_t> on_loop(const ks_link_loop &l);

private:
    std::optional<kinsync::ks_planner_status_t> close();

    int n_ees_;
    bool open_ = false;
    kinsync::ks_planner_status_t msg_;
    ks_link_loop loop_{};
};

}  // namespace ks::gw
