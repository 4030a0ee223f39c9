// JOINT_STATE from the joint bus of one SYNC period: the drives' TPDO1 (statusword, position actual)
// and the firmware's RPDO1 (target position) after a SYNC. Published only once every drive has
// reported at least once; a drive without a TPDO1 this period keeps its last position, velocity 0 and
// drive_state "no_feedback". Velocities are differences of a drive's successive positions over the
// times of their periods. command is NaN until the firmware's first RPDO1 to that drive.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "kinsync/ks_joint_state_t.hpp"

extern "C" {
#include "ks_cia.h"
#include "ks_model.h"
}

namespace ks::gw {

class JointPeriod {
public:
    explicit JointPeriod(const ks_model *m);

    // A SYNC at host time now opens a period.
    void on_sync(int64_t now);
    // TPDO1 / RPDO1 of drive node (1..n_joints, checked by the caller).
    void on_tpdo(uint8_t node, const ks_pdo &p);
    void on_rpdo(uint8_t node, const ks_pdo &p);
    bool open() const { return open_; }
    // Host time of the open period's SYNC.
    int64_t sync_at() const { return sync_at_; }
    // Closes the open period at host time t (its SYNC instant). The message (seq unset), or nothing when
    // no period is open or some drive has never reported.
    std::optional<kinsync::ks_joint_state_t> close(int64_t t);
    // Joint positions of the last published period (rad or m).
    const std::vector<double> &positions() const { return pos_; }

private:
    const ks_model *m_;
    bool open_ = false;
    int64_t sync_at_ = 0;
    std::vector<bool> seen_, fresh_;     // ever reported; reported in this period
    std::vector<int32_t> counts_;        // position actual of this period's TPDO1
    std::vector<uint16_t> status_;
    std::vector<double> pos_, cmd_;
    std::vector<int64_t> pos_at_;        // period time of pos_
};

}  // namespace ks::gw
