// Frames waiting for the bus. A CAN interface queues only a few frames (txqueuelen, 10 by default on
// real adapters) and refuses the rest, while one task upload is 5 + 6 x EEs frames back to back: what
// the socket refuses waits here, in order, and is retried on the next flush.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>

extern "C" {
#include "ks_can.h"
}

namespace ks::gw {

class TxQueue {
public:
    explicit TxQueue(size_t capacity = 512) : cap_(capacity) {}

    // Queues f; false (f dropped) when the queue is full.
    bool push(const ks_can_frame &f);
    // Sends queued frames in order until send refuses one (it stays first); returns the number sent.
    int64_t flush(const std::function<bool(const ks_can_frame &)> &send);
    size_t size() const { return q_.size(); }

private:
    size_t cap_;
    std::deque<ks_can_frame> q_;
};

}  // namespace ks::gw
