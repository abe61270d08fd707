#pragma once
// Streaming statistics of a scalar signal: count, mean, min, max, rms, variance (Welford).
// NaN samples are ignored for the statistics and counted in nan_count(). Header-only, no allocation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace teleop {

class RunningStats {
 public:
  void add(double x) {
    if (std::isnan(x)) {
      ++nan_count_;
      return;
    }
    ++n_;
    const double inv_n = 1.0 / static_cast<double>(n_);
    const double d = x - mean_;
    mean_ += d * inv_n;
    m2_ += d * (x - mean_);                // Welford: sum of squared deviations
    mean_sq_ += (x * x - mean_sq_) * inv_n;  // running mean of x^2, for rms
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }

  void reset() { *this = RunningStats{}; }

  /// Number of non-NaN samples.
  std::uint64_t count() const { return n_; }
  /// Number of NaN samples ignored.
  std::uint64_t nan_count() const { return nan_count_; }
  /// The following return NaN when count() == 0.
  double mean() const { return n_ ? mean_ : nan(); }
  double min() const { return n_ ? min_ : nan(); }
  double max() const { return n_ ? max_ : nan(); }
  double rms() const { return n_ ? std::sqrt(mean_sq_) : nan(); }
  /// Population variance (divides by count()).
  double variance() const { return n_ ? m2_ / static_cast<double>(n_) : nan(); }
  double stddev() const { return std::sqrt(variance()); }

 private:
  static double nan() { return std::numeric_limits<double>::quiet_NaN(); }
  std::uint64_t n_ = 0, nan_count_ = 0;
  double mean_ = 0.0, m2_ = 0.0, mean_sq_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace teleop
