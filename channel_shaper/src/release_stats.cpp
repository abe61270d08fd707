#include "release_stats.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::shaper {

LatencyHistogram::LatencyHistogram() : bins_(kFineBins + kCoarseBins + 1, 0) {}

void LatencyHistogram::add(double seconds) {
  if (!(seconds >= 0.0)) {  // also NaN
    ++negatives_;
    seconds = 0.0;
  }
  const double us = seconds * 1e6;
  std::size_t bin;
  if (us < kFineBins) {
    bin = static_cast<std::size_t>(us);
  } else {
    const double coarse = (us - kFineBins) / 100.0;
    bin = kFineBins + static_cast<std::size_t>(std::min(coarse, static_cast<double>(kCoarseBins)));
  }
  ++bins_[bin];
  ++count_;
  sum_us_ += us;
  max_us_ = std::max(max_us_, us);
}

double LatencyHistogram::mean_us() const { return count_ ? sum_us_ / static_cast<double>(count_) : 0.0; }

double LatencyHistogram::quantile_us(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen >= rank) {
      if (b + 1 == bins_.size()) return max_us_;  // the open-ended last bin
      const double upper = b < static_cast<std::size_t>(kFineBins)
                               ? static_cast<double>(b + 1)
                               : kFineBins + 100.0 * static_cast<double>(b - kFineBins + 1);
      return std::min(upper, max_us_);  // never report more than the exact maximum
    }
  }
  return max_us_;
}

}  // namespace teleop::shaper
