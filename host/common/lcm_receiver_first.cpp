#include "lcm_receiver_first.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace ks {

std::string lcm_receiver_first()
{
    int policy = 0;
    sched_param sp{};
    if (pthread_getschedparam(pthread_self(), &policy, &sp) != 0) return "cannot read the scheduling policy";
    if (policy != SCHED_FIFO && policy != SCHED_RR) return "";
    const int was = sp.sched_priority;
    if (was <= sched_get_priority_min(policy)) return "at the lowest real-time priority: LCM's receive thread shares it";
    sp.sched_priority = was - 1;
    if (const int e = pthread_setschedparam(pthread_self(), policy, &sp); e != 0)
        return std::string("cannot lower the loop's priority: ") + std::strerror(e);
    return "loop at real-time priority " + std::to_string(was - 1) + ", LCM's receive thread at " + std::to_string(was);
}

}  // namespace ks
