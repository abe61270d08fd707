#include "teleop/runtime/period_stats.hpp"

namespace teleop::runtime {

void PeriodStats::add_wake(std::int64_t deadline_ns, std::int64_t wake_ns) {
  lateness_.add_ns(wake_ns - deadline_ns);
  if (has_last_) {
    const std::int64_t p = wake_ns - last_wake_ns_;
    period_.add_ns(p);
    if (nominal_ns_ > 0) period_error_.add_ns(p > nominal_ns_ ? p - nominal_ns_ : nominal_ns_ - p);
    if (p > kStallNs) ++stalls_;
  }
  last_wake_ns_ = wake_ns;
  has_last_ = true;
}

nlohmann::json PeriodStats::summary_json(const UsHistogram& h, bool with_bins) {
  nlohmann::json j = {{"median", h.quantile_us(0.5)}, {"p99", h.quantile_us(0.99)}, {"p99_9", h.quantile_us(0.999)},
                      {"max", h.max_us()},            {"mean", h.mean_us()},        {"count", h.count()}};
  if (with_bins) j["histogram"] = h.log_bins_json();
  return j;
}

}  // namespace teleop::runtime
