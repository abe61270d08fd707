#include "teleop/delay/smooth_delay.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "param_check.hpp"
#include "random_draw.hpp"

namespace teleop {

SmoothDelay::SmoothDelay(double min_s, double max_s, double max_rate, std::uint64_t seed)
    : min_s_(min_s), max_s_(max_s), max_rate_(max_rate), rng_(seed) {
  detail::require_bounds("SmoothDelay", min_s, max_s);
  if (!(max_rate > 0.0 && max_rate < 1.0))
    throw std::invalid_argument("SmoothDelay: max_rate must be in (0, 1) (got " +
                                detail::num(max_rate) + ")");
  v0_ = target_ = detail::uniform_draw(rng_, min_s_, max_s_);  // T(0); first segment drawn lazily
}

void SmoothDelay::next_segment() {
  t0_ = t1_;
  v0_ = target_;
  target_ = detail::uniform_draw(rng_, min_s_, max_s_);
  const double rate = detail::uniform_draw(rng_, 0.2 * max_rate_, max_rate_);
  slope_ = target_ >= v0_ ? rate : -rate;
  t1_ = t0_ + std::abs(target_ - v0_) / rate;
}

double SmoothDelay::delay_at(double t_send) {
  detail::require_finite_time("SmoothDelay", t_send);
  if (min_s_ == max_s_) return min_s_;  // degenerate: no segment would ever have length
  const double t = std::max(t_send, 0.0);
  if (t < t0_)
    throw std::invalid_argument("SmoothDelay: t_send (" + detail::num(t_send) +
                                ") is earlier than the current segment start (" +
                                detail::num(t0_) + ")");
  while (t >= t1_) next_segment();
  const double v = v0_ + slope_ * (t - t0_);
  return std::clamp(v, std::min(v0_, target_), std::max(v0_, target_));  // rounding only
}

}  // namespace teleop
