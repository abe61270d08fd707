#pragma once
// ExperimentClock: the common experiment start of all processes, given as CLOCK_REALTIME ns
// (the same number on every host, clocks synchronised), mapped once at construction onto this
// process's CLOCK_MONOTONIC so that deadlines are immune to later realtime steps.
//   t_exp = (monotonic_now - start_mono) s; the realtime and the monotonic view agree to the
//   offset measured at construction (a few us).
#include <cstdint>

namespace teleop::runtime {

std::int64_t monotonic_ns();  ///< CLOCK_MONOTONIC now
std::int64_t realtime_ns();   ///< CLOCK_REALTIME now

class ExperimentClock {
 public:
  /// start_realtime_ns: CLOCK_REALTIME ns of t_exp = 0 (may lie in the past or the future).
  explicit ExperimentClock(std::int64_t start_realtime_ns);

  std::int64_t start_realtime_ns() const { return start_rt_; }
  std::int64_t start_monotonic_ns() const { return start_mono_; }
  /// realtime - monotonic offset measured at construction (ns).
  std::int64_t offset_ns() const { return offset_; }

  /// Experiment time (s) of a CLOCK_MONOTONIC instant.
  double t_of_monotonic(std::int64_t mono_ns) const { return 1e-9 * static_cast<double>(mono_ns - start_mono_); }
  /// Experiment time (s) of a CLOCK_REALTIME stamp (e.g. a remote source stamp).
  double t_of_realtime(std::int64_t rt_ns) const { return 1e-9 * static_cast<double>(rt_ns - start_rt_); }
  /// Experiment time now, from the monotonic clock.
  double now() const { return t_of_monotonic(monotonic_ns()); }
  /// CLOCK_MONOTONIC ns of experiment time t.
  std::int64_t monotonic_of(double t) const;

 private:
  std::int64_t start_rt_, start_mono_, offset_;
};

}  // namespace teleop::runtime
