#pragma once
// The process's clocks. The common experiment start of all processes is given as CLOCK_REALTIME ns
// (the same number on every host, clocks synchronised). Each process maps CLOCK_REALTIME onto its
// CLOCK_MONOTONIC once, when it starts, and from then on reads only CLOCK_MONOTONIC:
//   stamp_ns()  = monotonic_now + offset (the stamp clock: CLOCK_REALTIME's scale, without its steps)
//   t_exp       = (monotonic_now - start_mono) s = (stamp_ns() - start_realtime) s
// Every source stamp a process sends, every age it measures and every deadline it sleeps to reads
// this one mapping, so a step of CLOCK_REALTIME during a run (a VM's clock correction, chrony's
// makestep) moves none of them; NTP/PTP slewing changes both clocks' rate alike and is followed.
#include <cstdint>

namespace teleop::runtime {

std::int64_t monotonic_ns();  ///< CLOCK_MONOTONIC now
std::int64_t realtime_ns();   ///< CLOCK_REALTIME now (read only to measure the mapping: use stamp_ns())
/// CLOCK_REALTIME - CLOCK_MONOTONIC (ns), measured once when the process starts (the tightest of a
/// few bracketed reads, so a preemption between them does not bias it).
std::int64_t stamp_offset_ns();
/// The stamp clock now (ns, CLOCK_REALTIME's scale): CLOCK_MONOTONIC + stamp_offset_ns().
inline std::int64_t stamp_ns() { return monotonic_ns() + stamp_offset_ns(); }
/// CLOCK_MONOTONIC ns of a stamp-clock instant (deadlines given on the stamp clock).
inline std::int64_t monotonic_of_stamp(std::int64_t stamp) { return stamp - stamp_offset_ns(); }
/// (a - b) ns in s, for any two int64 ns values: a stamp from the wire may be anything, and its
/// difference to a local one must not overflow (undefined behaviour). Exact as 1e-9 * (a - b)
/// whenever a - b fits in int64 (every real stamp); beyond that, rounded (far outside any run).
inline double seconds_between(std::int64_t a, std::int64_t b) {
  std::int64_t d = 0;
  if (!__builtin_sub_overflow(a, b, &d)) return 1e-9 * static_cast<double>(d);
  return 1e-9 * (static_cast<double>(a) - static_cast<double>(b));
}

/// The furthest ahead of now a common start may lie: 24 h. A start beyond it is a mistake (a wrong
/// unit, a garbled number), and the process would wait for it without a word.
constexpr double kMaxStartAheadS = 86400.0;

/// The rule of --start-at-ns for every process (the nodes, channel_shaper, fake_arm_driver): throws
/// std::invalid_argument naming --start-at-ns when start_realtime_ns lies more than kMaxStartAheadS
/// after now_ns (the stamp clock).
void check_start_ahead(std::int64_t start_realtime_ns, std::int64_t now_ns = stamp_ns());

class ExperimentClock {
 public:
  /// start_realtime_ns: CLOCK_REALTIME ns of t_exp = 0 (may lie in the past or the future).
  explicit ExperimentClock(std::int64_t start_realtime_ns);

  std::int64_t start_realtime_ns() const { return start_rt_; }
  std::int64_t start_monotonic_ns() const { return start_mono_; }
  /// realtime - monotonic offset: the process's (stamp_offset_ns()).
  std::int64_t offset_ns() const { return stamp_offset_ns(); }

  /// Experiment time (s) of a CLOCK_MONOTONIC instant.
  double t_of_monotonic(std::int64_t mono_ns) const { return 1e-9 * static_cast<double>(mono_ns - start_mono_); }
  /// Experiment time (s) of a CLOCK_REALTIME stamp (e.g. a remote source stamp: any int64).
  double t_of_realtime(std::int64_t rt_ns) const { return seconds_between(rt_ns, start_rt_); }
  /// Experiment time now, from the monotonic clock.
  double now() const { return t_of_monotonic(monotonic_ns()); }
  /// CLOCK_MONOTONIC ns of experiment time t.
  std::int64_t monotonic_of(double t) const;

 private:
  std::int64_t start_rt_, start_mono_;
};

}  // namespace teleop::runtime
