#include "teleop/runtime/experiment_clock.hpp"

#include <time.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleop::runtime {

namespace {
std::int64_t read(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
}  // namespace

std::int64_t monotonic_ns() { return read(CLOCK_MONOTONIC); }
std::int64_t realtime_ns() { return read(CLOCK_REALTIME); }

namespace {
// Bracket a realtime read between two monotonic reads; keep the tightest of a few tries.
std::int64_t measure_offset() {
  std::int64_t best_width = -1, offset = 0;
  for (int i = 0; i < 8; ++i) {
    const std::int64_t m0 = monotonic_ns();
    const std::int64_t r = realtime_ns();
    const std::int64_t m1 = monotonic_ns();
    if (best_width < 0 || m1 - m0 < best_width) {
      best_width = m1 - m0;
      offset = r - (m0 + (m1 - m0) / 2);
    }
  }
  return offset;
}
// Measured while the process loads (this file's static initialisation), not at the first stamp.
[[maybe_unused]] const std::int64_t g_offset_at_load = stamp_offset_ns();
}  // namespace

std::int64_t stamp_offset_ns() {
  static const std::int64_t offset = measure_offset();
  return offset;
}

ExperimentClock::ExperimentClock(std::int64_t start_realtime_ns)
    : start_rt_(start_realtime_ns), start_mono_(start_realtime_ns - stamp_offset_ns()) {}

std::int64_t ExperimentClock::monotonic_of(double t) const {
  return start_mono_ + static_cast<std::int64_t>(std::llround(t * 1e9));
}

void check_start_ahead(std::int64_t start_realtime_ns, std::int64_t now_ns) {
  const double ahead_s = seconds_between(start_realtime_ns, now_ns);
  if (ahead_s > kMaxStartAheadS)
    throw std::invalid_argument("--start-at-ns lies " + std::to_string(static_cast<long long>(ahead_s)) +
                                " s in the future, more than 24 h (" +
                                std::to_string(static_cast<long long>(kMaxStartAheadS)) +
                                " s) ahead: give the common start as CLOCK_REALTIME ns shortly after now (date +%s%N)");
}

}  // namespace teleop::runtime
