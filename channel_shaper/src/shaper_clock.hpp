#pragma once
// The shaper's time base: experiment time t = (stamp - start) s, on the process's stamp clock
// (runtime/experiment_clock.hpp: CLOCK_REALTIME's scale, read through CLOCK_MONOTONIC, so a realtime
// step during a run moves neither the arrivals, the releases nor the deadlines the release thread
// sleeps to).
#include <cmath>
#include <cstdint>

#include "teleop/runtime/experiment_clock.hpp"

namespace teleop::shaper {

using runtime::stamp_ns;

/// Experiment time (s) of a stamp-clock instant (or a source stamp: any int64), given the common start.
inline double exp_time(std::int64_t stamp, std::int64_t start_ns) { return runtime::seconds_between(stamp, start_ns); }

/// Stamp-clock ns of experiment time t.
inline std::int64_t stamp_of(double t, std::int64_t start_ns) {
  return start_ns + static_cast<std::int64_t>(std::llround(t * 1e9));
}

}  // namespace teleop::shaper
