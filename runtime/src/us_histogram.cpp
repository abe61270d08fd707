#include "teleop/runtime/us_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::runtime {

UsHistogram::UsHistogram() : bins_(kFineBins + kCoarseBins + 1, 0) {}

int UsHistogram::bin_of(std::int64_t ns) {
  const std::int64_t us = ns / 1000;
  if (us < kFineBins) return static_cast<int>(us);
  const std::int64_t coarse = (us - kFineBins) / 100;
  if (coarse < kCoarseBins) return kFineBins + static_cast<int>(coarse);
  return kFineBins + kCoarseBins;
}

double UsHistogram::upper_edge_us(int bin) {
  if (bin < kFineBins) return bin + 1.0;
  return kFineBins + 100.0 * (bin - kFineBins + 1);
}

void UsHistogram::add_ns(std::int64_t ns) {
  if (ns < 0) {
    ++negatives_;
    ns = 0;
  }
  ++bins_[static_cast<std::size_t>(bin_of(ns))];
  if (count_ == 0 || ns > max_ns_) max_ns_ = ns;
  if (count_ == 0 || ns < min_ns_) min_ns_ = ns;
  ++count_;
  sum_us_ += 1e-3 * static_cast<double>(ns);
}

double UsHistogram::mean_us() const { return count_ ? sum_us_ / static_cast<double>(count_) : 0.0; }

double UsHistogram::quantile_us(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const std::uint64_t rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= rank) {
      if (static_cast<int>(b) == kFineBins + kCoarseBins) return max_us();  // overflow bin: no upper edge
      return std::min(upper_edge_us(static_cast<int>(b)), max_us());
    }
  }
  return max_us();
}

}  // namespace teleop::runtime
