#pragma once
// Clocks for the DDS benchmarks: CLOCK_REALTIME stamps (as the nodes use) and a 1 kHz-style
// absolute-deadline ticker on CLOCK_MONOTONIC.
#include <time.h>

#include <cstdint>

namespace teleop::bench {

inline std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// Sleeps until successive absolute deadlines `period_ns` apart (no drift).
class Ticker {
 public:
  explicit Ticker(std::int64_t period_ns) : period_ns_(period_ns) { clock_gettime(CLOCK_MONOTONIC, &next_); }
  void wait() {
    next_.tv_nsec += period_ns_;
    while (next_.tv_nsec >= 1000000000L) {
      next_.tv_nsec -= 1000000000L;
      ++next_.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr);
  }

 private:
  std::int64_t period_ns_;
  timespec next_;
};

}  // namespace teleop::bench
