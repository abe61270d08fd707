#pragma once
// CLOCK_REALTIME helpers: the shaper's time base is experiment time t = (realtime - start) s.
#include <time.h>

#include <cmath>
#include <cstdint>

namespace teleop::shaper {

inline std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// Experiment time (s) of a CLOCK_REALTIME stamp, given the common start.
inline double exp_time(std::int64_t stamp_ns, std::int64_t start_ns) {
  return static_cast<double>(stamp_ns - start_ns) * 1e-9;
}

/// CLOCK_REALTIME ns of experiment time t.
inline std::int64_t realtime_of(double t, std::int64_t start_ns) {
  return start_ns + static_cast<std::int64_t>(std::llround(t * 1e9));
}

}  // namespace teleop::shaper
