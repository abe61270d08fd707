#pragma once
// UsHistogram: a preallocated distribution of durations in microseconds. 1 us bins below 10 ms,
// 100 us bins from 10 ms to 1 s, one overflow bin above; exact count, mean and max. add() never
// allocates (the bins are allocated once, at construction).
#include <cstdint>
#include <vector>

namespace teleop::runtime {

class UsHistogram {
 public:
  UsHistogram();
  /// Adds a duration in ns; negative durations are clamped to 0 and counted in negatives().
  void add_ns(std::int64_t ns);
  std::uint64_t count() const { return count_; }
  std::uint64_t negatives() const { return negatives_; }
  double mean_us() const;
  double max_us() const { return count_ ? 1e-3 * static_cast<double>(max_ns_) : 0.0; }
  double min_us() const { return count_ ? 1e-3 * static_cast<double>(min_ns_) : 0.0; }
  /// q in [0, 1]: the upper edge (us) of the bin holding the ceil(q * count)-th smallest value,
  /// capped at max_us(); 0 when empty.
  double quantile_us(double q) const;

 private:
  static constexpr int kFineBins = 10000;  // [0, 10 ms) in 1 us
  static constexpr int kCoarseBins = 9900; // [10 ms, 1 s) in 100 us
  static int bin_of(std::int64_t ns);
  static double upper_edge_us(int bin);
  std::vector<std::uint64_t> bins_;  // kFineBins + kCoarseBins + 1 (overflow)
  std::uint64_t count_ = 0, negatives_ = 0;
  std::int64_t max_ns_ = 0, min_ns_ = 0;
  double sum_us_ = 0.0;
};

}  // namespace teleop::runtime
