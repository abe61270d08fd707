#pragma once
// Per-joint command saturation (issue 6 §1): every torque that reaches an arm is clamped to
// [-tau_max, tau_max] and each clamped joint-tick is counted. A non-finite entry cannot reach the
// arm: it becomes 0 and is counted as well (the caller has already latched a fault for it).
#include <vector>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "teleop/types.hpp"

namespace teleop {

class TorqueLimiter {
 public:
  using JVec = JointVec;

  /// tau_max > 0 per joint (N m).
  explicit TorqueLimiter(const JVec& tau_max)
      : tau_max_(tau_max), saturated_(static_cast<std::size_t>(tau_max.size()), 0),
        non_finite_(static_cast<std::size_t>(tau_max.size()), 0) {
    for (int j = 0; j < tau_max.size(); ++j)
      if (!(tau_max(j) > 0.0) || !std::isfinite(tau_max(j)))
        throw std::invalid_argument("TorqueLimiter: tau_max must be finite and > 0");
  }

  /// sat(tau) per joint; counts the joints that were clamped (or non-finite) this call.
  JVec saturate(const JVec& tau) {
    JVec out(tau.size());
    if (tau.size() == 2 && tau_max_.size() == 2) {  // n = 2, both inside (so finite, NaN fails): unchanged
      const double x0 = tau[0], x1 = tau[1];
      if ((std::fabs(x0) <= tau_max_[0]) & (std::fabs(x1) <= tau_max_[1])) {
        out[0] = x0;
        out[1] = x1;
        return out;
      }
    }
    for (int j = 0; j < tau.size(); ++j) {
      const double x = tau(j), lim = tau_max_(j);
      if (!std::isfinite(x)) {
        out(j) = 0.0;
        ++saturated_[static_cast<std::size_t>(j)];
        ++non_finite_[static_cast<std::size_t>(j)];
      } else if (std::fabs(x) > lim) {
        out(j) = std::copysign(lim, x);
        ++saturated_[static_cast<std::size_t>(j)];
      } else {
        out(j) = x;
      }
    }
    return out;
  }

  const JVec& tau_max() const { return tau_max_; }
  /// Ticks in which joint j was clamped (non-finite ones included).
  const std::vector<std::uint64_t>& saturated() const { return saturated_; }
  const std::vector<std::uint64_t>& non_finite() const { return non_finite_; }

 private:
  JVec tau_max_;
  std::vector<std::uint64_t> saturated_;  // sized at construction, never resized
  std::vector<std::uint64_t> non_finite_;
};

}  // namespace teleop
