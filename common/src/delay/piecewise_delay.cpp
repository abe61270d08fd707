#include "teleop/delay/piecewise_delay.hpp"

#include <cmath>
#include <string>

#include "param_check.hpp"
#include "random_draw.hpp"

namespace teleop {

PiecewiseDelay::PiecewiseDelay(double min_s, double max_s, double hold_s, std::uint64_t seed)
    : min_s_(min_s), max_s_(max_s), hold_s_(hold_s), rng_(seed) {
  detail::require_bounds("PiecewiseDelay", min_s, max_s);
  if (!std::isfinite(hold_s) || hold_s <= 0.0)
    throw std::invalid_argument("PiecewiseDelay: hold_s must be finite and > 0 (got " +
                                detail::num(hold_s) + ")");
}

double PiecewiseDelay::delay_at(double t_send) {
  detail::require_finite_time("PiecewiseDelay", t_send);
  const double x = std::floor(t_send / hold_s_);
  if (x >= 9.0e18)
    throw std::invalid_argument("PiecewiseDelay: t_send / hold_s too large (" + detail::num(x) + ")");
  const long long k = x < 0.0 ? 0 : static_cast<long long>(x);
  if (k < k_)
    throw std::invalid_argument("PiecewiseDelay: t_send (" + detail::num(t_send) +
                                ") went back to a hold interval already left");
  while (k_ < k) {  // draw every interval in order, skipped ones too, so interval k's value is fixed
    value_ = detail::uniform_draw(rng_, min_s_, max_s_);
    ++k_;
  }
  return value_;
}

}  // namespace teleop
