#pragma once
// FixedRateLoop: ticks at absolute deadlines deadline_k = start + k * period on CLOCK_MONOTONIC,
// slept to with clock_nanosleep(TIMER_ABSTIME), so the rate never drifts with the work time.
//
// After a stall (the thread woke more than one period late) a loop never "catches up" silently.
// Two policies, both counted:
//  * kRunBackToBack (used by the nodes): every tick k runs, late ones back to back without
//    sleeping, until the loop is on time again. The control core integrates with a fixed dt per
//    step (target impedance, estimator, simulated plant), so skipping a step would put the core's
//    time behind the experiment clock; running it keeps t = k * dt exact. Counted: late_wakeups
//    (ticks started more than one period after their deadline) and max_burst (longest run of them).
//  * kSkip: the ticks whose deadline has passed by more than one period are dropped; the loop
//    resumes at the newest passed deadline. Counted: skipped.
// Also counted: overruns = ticks whose work ended after the next tick's deadline.
#include <atomic>
#include <cstdint>

#include "teleop/runtime/period_stats.hpp"

namespace teleop::runtime {

enum class MissedTickPolicy { kRunBackToBack, kSkip };
const char* to_string(MissedTickPolicy p);

struct LoopTick {
  std::uint64_t k = 0;           ///< tick index: nominal experiment time k * period
  std::int64_t deadline_ns = 0;  ///< CLOCK_MONOTONIC deadline of tick k
  std::int64_t wake_ns = 0;      ///< when the thread really started it
  bool late = false;             ///< wake - deadline > one period
};

class FixedRateLoop {
 public:
  static constexpr std::int64_t kStopPollNs = 50'000'000;  ///< longest sleep slice while `stop` is watched

  /// start_mono_ns: deadline of tick 0. `stop` (may be null) ends wait_next() early when set.
  /// first_k: the first tick run (a node joining a running experiment starts at ceil(now / dt)).
  FixedRateLoop(std::int64_t start_mono_ns, double rate_hz, MissedTickPolicy policy,
                const std::atomic<bool>* stop = nullptr, std::uint64_t first_k = 0);

  /// Sleeps until the next tick's deadline and fills `tick`. Returns false (no tick started) if
  /// `stop` became true. Call end_tick() when the tick's work is done.
  bool wait_next(LoopTick& tick);
  /// Ends the current tick's work; an overrun if now is after the next tick's deadline.
  void end_tick();

  std::int64_t deadline_of(std::uint64_t k) const;
  std::int64_t period_ns() const { return period_ns_; }
  double rate_hz() const { return rate_hz_; }
  MissedTickPolicy policy() const { return policy_; }

  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t late_wakeups() const { return late_; }
  std::uint64_t skipped() const { return skipped_; }
  std::uint64_t max_burst() const { return max_burst_; }
  const PeriodStats& stats() const { return stats_; }
  /// Counters and histograms as the summary's "timing" section (us).
  nlohmann::json timing_json() const;
  /// |period - nominal| (median, p99, p99_9, max, mean, count, log-spaced histogram) with the
  /// late ticks (started > 1 period after their deadline) and their fraction of the ticks.
  nlohmann::json period_error_json() const;

 private:
  std::int64_t start_ns_;
  double rate_hz_;
  std::int64_t period_ns_;
  MissedTickPolicy policy_;
  const std::atomic<bool>* stop_;
  std::uint64_t next_k_ = 0, ticks_ = 0, overruns_ = 0, late_ = 0, skipped_ = 0, burst_ = 0, max_burst_ = 0;
  LoopTick current_;
  bool in_tick_ = false;
  PeriodStats stats_;
};

}  // namespace teleop::runtime
