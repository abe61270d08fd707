#pragma once
// PeriodStats: timing of a fixed-rate loop, preallocated (no allocation per tick):
//   period   = wake-up k - wake-up k-1 (the period the loop really ran at),
//   period error = |period - nominal| (set_nominal_ns(); the nodes' and the bare loop's jitter),
//   lateness = wake-up k - deadline k (how late the thread started tick k),
//   work     = end of tick k's work - wake-up k,
//   stalls   = periods longer than 10 ms (one count per stall, however many ticks it ate).
#include <cstdint>

#include <nlohmann/json.hpp>

#include "teleop/runtime/us_histogram.hpp"

namespace teleop::runtime {

class PeriodStats {
 public:
  static constexpr std::int64_t kStallNs = 10'000'000;  ///< 10 ms

  /// The nominal period; without it (0) no period error is recorded.
  void set_nominal_ns(std::int64_t period_ns) { nominal_ns_ = period_ns; }
  void add_wake(std::int64_t deadline_ns, std::int64_t wake_ns);
  void add_work(std::int64_t wake_ns, std::int64_t end_ns) { work_.add_ns(end_ns - wake_ns); }

  const UsHistogram& period() const { return period_; }
  const UsHistogram& period_error() const { return period_error_; }
  const UsHistogram& lateness() const { return lateness_; }
  const UsHistogram& work() const { return work_; }
  std::uint64_t stalls() const { return stalls_; }

  /// {median, p99, p99_9, max, mean, count} in us of one histogram; with_bins adds "histogram"
  /// (UsHistogram::log_bins_json: log-spaced bins from 1 us to 1 s, counts).
  static nlohmann::json summary_json(const UsHistogram& h, bool with_bins = false);

 private:
  UsHistogram period_, period_error_, lateness_, work_;
  std::int64_t nominal_ns_ = 0, last_wake_ns_ = 0;
  bool has_last_ = false;
  std::uint64_t stalls_ = 0;
};

}  // namespace teleop::runtime
