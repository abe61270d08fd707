#pragma once
// UsHistogram: a preallocated distribution of durations in microseconds, the one histogram kit of
// every program (nodes, shaper, benchmarks). Two views of the same values, both filled by add_ns():
//  * linear bins for the quantiles: 1 us below 10 ms, 100 us from 10 ms to 1 s, one overflow bin;
//  * log-spaced bins for the report: kLogPerDecade per decade from 1 us to 1 s, one bin below 1 us
//    and one at or above 1 s (log_bins_json()).
// Exact count, mean, min and max. add_ns() never allocates (the bins are allocated once).
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace teleop::runtime {

class UsHistogram {
 public:
  static constexpr int kLogPerDecade = 10;
  static constexpr int kLogDecades = 6;                        // 1 us .. 1 s
  static constexpr int kLogBins = kLogPerDecade * kLogDecades + 2;  // + below 1 us, + at or above 1 s

  UsHistogram();
  /// Adds a duration in ns; negative durations are clamped to 0 and counted in negatives().
  void add_ns(std::int64_t ns);
  /// Adds a duration in seconds (rounded to ns); NaN counts as a negative.
  void add_s(double seconds);
  std::uint64_t count() const { return count_; }
  std::uint64_t negatives() const { return negatives_; }
  double mean_us() const;
  double max_us() const { return count_ ? 1e-3 * static_cast<double>(max_ns_) : 0.0; }
  double min_us() const { return count_ ? 1e-3 * static_cast<double>(min_ns_) : 0.0; }
  /// q in [0, 1]: the upper edge (us) of the bin holding the ceil(q * count)-th smallest value,
  /// capped at max_us(); 0 when empty.
  double quantile_us(double q) const;
  /// Values counted in log bin b: [edge(b), edge(b+1)) us, edge(0) = 0, edge(1) = 1 us,
  /// edge(b) = 10^((b-1)/kLogPerDecade) us; the last bin is [1 s, inf).
  std::uint64_t log_count(int b) const { return log_bins_[static_cast<std::size_t>(b)]; }
  static double log_edge_us(int b);
  /// {"edges_us": [kLogBins lower edges], "counts": [kLogBins]}: bin b holds [edges[b], edges[b+1]).
  nlohmann::json log_bins_json() const;

 private:
  static constexpr int kFineBins = 10000;  // [0, 10 ms) in 1 us
  static constexpr int kCoarseBins = 9900; // [10 ms, 1 s) in 100 us
  static int bin_of(std::int64_t ns);
  static int log_bin_of(std::int64_t ns);
  static double upper_edge_us(int bin);
  std::vector<std::uint64_t> bins_;  // kFineBins + kCoarseBins + 1 (overflow)
  std::array<std::uint64_t, kLogBins> log_bins_{};
  std::uint64_t count_ = 0, negatives_ = 0;
  std::int64_t max_ns_ = 0, min_ns_ = 0;
  double sum_us_ = 0.0;
};

}  // namespace teleop::runtime
