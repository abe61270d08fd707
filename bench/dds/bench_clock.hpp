#pragma once
// Clocks for the DDS benchmarks: stamps on the nodes' stamp clock and a 1 kHz-style
// absolute-deadline ticker on CLOCK_MONOTONIC.
#include <time.h>

#include <cstdint>

#include "teleop/runtime/experiment_clock.hpp"

namespace teleop::bench {

using runtime::stamp_ns;  // the stamp clock the nodes use (CLOCK_REALTIME's scale, read through CLOCK_MONOTONIC)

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
