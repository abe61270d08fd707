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

int UsHistogram::log_bin_of(std::int64_t ns) {
  if (ns < 1000) return 0;                       // below 1 us
  if (ns >= 1'000'000'000LL) return kLogBins - 1;  // 1 s and above
  int b = 1 + static_cast<int>(std::floor(kLogPerDecade * std::log10(1e-3 * static_cast<double>(ns))));
  // log10 rounding at an exact edge: keep the value inside [edge(b), edge(b+1)).
  const double us = 1e-3 * static_cast<double>(ns);
  if (b > 1 && us < log_edge_us(b)) --b;
  if (b < kLogBins - 2 && us >= log_edge_us(b + 1)) ++b;
  return std::clamp(b, 1, kLogBins - 2);
}

double UsHistogram::log_edge_us(int b) {
  if (b <= 0) return 0.0;
  return std::pow(10.0, static_cast<double>(b - 1) / kLogPerDecade);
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
  ++log_bins_[static_cast<std::size_t>(log_bin_of(ns))];
  if (count_ == 0 || ns > max_ns_) max_ns_ = ns;
  if (count_ == 0 || ns < min_ns_) min_ns_ = ns;
  ++count_;
  sum_us_ += 1e-3 * static_cast<double>(ns);
}

void UsHistogram::add_s(double seconds) {
  if (!(seconds >= 0.0)) {  // negative or NaN
    add_ns(-1);
    return;
  }
  add_ns(static_cast<std::int64_t>(std::llround(std::min(seconds, 9e9) * 1e9)));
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

nlohmann::json UsHistogram::log_bins_json() const {
  nlohmann::json edges = nlohmann::json::array(), counts = nlohmann::json::array();
  for (int b = 0; b < kLogBins; ++b) {
    edges.push_back(std::round(log_edge_us(b) * 1000.0) / 1000.0);
    counts.push_back(log_bins_[static_cast<std::size_t>(b)]);
  }
  return {{"edges_us", edges}, {"counts", counts}};
}

}  // namespace teleop::runtime
