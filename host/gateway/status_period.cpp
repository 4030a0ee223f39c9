#include "status_period.hpp"

namespace ks::gw {

StatusPeriod::StatusPeriod(int n_ees) : n_ees_(n_ees) {}

std::optional<kinsync::ks_planner_status_t> StatusPeriod::on_status(const ks_link_status &s, int64_t fw_time_us,
                                                                    int64_t now)
{
    auto prev = close();
    kinsync::ks_planner_status_t &m = msg_;
    m = kinsync::ks_planner_status_t{};
    m.utime = now;
    m.fw_time_us = fw_time_us;
    m.state = static_cast<int8_t>(s.state);
    m.state_name = ks_link_state_name(s.state);
    m.reason = static_cast<int8_t>(s.reason);
    m.reason_name = ks_link_reason_name(s.reason);
    m.fault_node = static_cast<int8_t>(s.fault_node);
    m.method_subbase = s.method_subbase;
    m.network = s.network;
    m.task_ready = s.task_ready;
    m.n_ees = static_cast<int16_t>(n_ees_);
    m.err_norm.assign(static_cast<size_t>(n_ees_), NAN);
    m.gain.assign(static_cast<size_t>(n_ees_), NAN);
    m.winner.assign(static_cast<size_t>(n_ees_), 0);
    open_ = true;
    return prev;
}

void StatusPeriod::on_ee(const ks_link_ee &e)
{
    if (!open_ || e.ee >= n_ees_) return;
    msg_.err_norm[e.ee] = e.err_norm;
    msg_.gain[e.ee] = e.gain;
    msg_.winner[e.ee] = e.winner;
}

std::optional<kinsync::ks_planner_status_t> StatusPeriod::on_loop(const ks_link_loop &l)
{
    loop_ = l;
    return close();
}

std::optional<kinsync::ks_planner_status_t> StatusPeriod::close()
{
    if (!open_) return std::nullopt;
    open_ = false;
    msg_.loop_time_us = loop_.loop_time_us;
    msg_.overruns = loop_.overruns;
    msg_.fw_rx_dropped = loop_.rx_dropped;
    msg_.fw_poses_dropped = loop_.poses_dropped;
    return msg_;
}

}  // namespace ks::gw
