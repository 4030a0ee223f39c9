#include "tx_queue.hpp"

namespace ks::gw {

bool TxQueue::push(const ks_can_frame &f)
{
    if (q_.size() >= cap_) return false;
    q_.push_back(f);
    return true;
}

int64_t TxQueue::flush(const std::function<bool(const ks_can_frame &)> &send)
{
    int64_t n = 0;
    while (!q_.empty() && send(q_.front())) {
        q_.pop_front();
        n++;
    }
    return n;
}

}  // namespace ks::gw
