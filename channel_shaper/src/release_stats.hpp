#pragma once
// LatencyHistogram: bounded-memory distribution of non-negative durations (release error
// release - due, or one-way latency) with exact count/mean/max and percentiles at 1 us
// resolution below 10 ms and 100 us resolution up to 1 s (values above fall in the last bin).
#include <cstdint>
#include <vector>

namespace teleop::shaper {

class LatencyHistogram {
 public:
  LatencyHistogram();
  /// Adds a duration in seconds; negative values are clamped to 0 and counted in negatives().
  void add(double seconds);
  std::uint64_t count() const { return count_; }
  std::uint64_t negatives() const { return negatives_; }
  double mean_us() const;
  double max_us() const { return count_ ? max_us_ : 0.0; }
  /// q in [0, 1]: upper edge of the bin holding the ceil(q * count)-th smallest value (us).
  double quantile_us(double q) const;

 private:
  static constexpr int kFineBins = 10000;    // [0, 10 ms) in 1 us
  static constexpr int kCoarseBins = 9900;   // [10 ms, 1 s) in 100 us
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0, negatives_ = 0;
  double sum_us_ = 0.0, max_us_ = 0.0;
};

/// Running mean and max of a value (e.g. the requested delay T(t_send)).
struct RunningStat {
  std::uint64_t n = 0;
  double sum = 0.0, max = 0.0;
  void add(double x) {
    if (n == 0 || x > max) max = x;
    sum += x;
    ++n;
  }
  double mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
};

}  // namespace teleop::shaper
