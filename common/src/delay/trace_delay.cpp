#include "teleop/delay/trace_delay.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "param_check.hpp"

namespace teleop {

TraceDelay::TraceDelay(std::vector<double> t, std::vector<double> delay)
    : t_(std::move(t)), d_(std::move(delay)) {
  if (t_.empty() || d_.empty())
    throw std::invalid_argument("TraceDelay: trace_t and trace_delay must be non-empty");
  if (t_.size() != d_.size())
    throw std::invalid_argument("TraceDelay: trace_t has " + std::to_string(t_.size()) +
                                " points but trace_delay has " + std::to_string(d_.size()));
  for (std::size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i]))
      throw std::invalid_argument("TraceDelay: trace_t[" + std::to_string(i) + "] is not finite");
    if (i > 0 && !(t_[i] > t_[i - 1]))
      throw std::invalid_argument("TraceDelay: trace_t must be strictly increasing (trace_t[" +
                                  std::to_string(i) + "] = " + detail::num(t_[i]) +
                                  " after " + detail::num(t_[i - 1]) + ")");
    if (!std::isfinite(d_[i]) || d_[i] < 0.0)
      throw std::invalid_argument("TraceDelay: trace_delay[" + std::to_string(i) +
                                  "] must be finite and >= 0 (got " + detail::num(d_[i]) + ")");
  }
  max_delay_ = *std::max_element(d_.begin(), d_.end());
}

double TraceDelay::delay_at(double t_send) {
  detail::require_finite_time("TraceDelay", t_send);
  if (t_send <= t_.front()) return d_.front();
  if (t_send >= t_.back()) return d_.back();
  if (t_send < t_[i_])  // went back: find the segment again
    i_ = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t_send) - t_.begin()) - 1;
  while (t_send >= t_[i_ + 1]) ++i_;
  const double a = (t_send - t_[i_]) / (t_[i_ + 1] - t_[i_]);
  return d_[i_] + a * (d_[i_ + 1] - d_[i_]);
}

}  // namespace teleop
