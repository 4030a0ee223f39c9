// LCM's receive thread (created by the first subscribe, with the caller's scheduling policy and
// priority) and the caller's loop would share one real-time priority: SCHED_FIFO never shares a
// CPU between equals, so a busy loop keeps the receive thread waiting and messages queue behind
// it (poses forwarded 450 ms late in the rig, docs/rig.md). Called after the first subscribe,
// this puts the calling thread one priority below, so a datagram preempts the loop at once.
#pragma once

#include <string>

namespace ks {

// What it did, for the log ("" when the caller is not real-time; else a line naming the priorities
// or why they could not change).
std::string lcm_receiver_first();

}  // namespace ks
