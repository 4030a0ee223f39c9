// Host CLOCK_MONOTONIC in microseconds, the clock of every pose stamp and LCM utime, and sleeping
// until such a time.
#pragma once

#include <cstdint>

namespace ks {

int64_t mono_us();
void sleep_until_us(int64_t t);  // returns early on a signal (EINTR): callers check their stop flag

}  // namespace ks
