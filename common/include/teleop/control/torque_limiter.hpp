#pragma once
// Per-joint command bounds (issue 6 §1): every torque that reaches an arm is clamped to
// [-tau_max, tau_max] and each clamped joint-tick is counted. A non-finite entry cannot reach the
// arm: it becomes 0 and is counted as well (the caller has already latched a fault for it).
//
// With a cutoff f_c (libfranka's cutoff_frequency) each command is first low-pass filtered from the
// last one written, y = g x + (1 - g) y_last, g = dt / (dt + 1 / (2 pi f_c)) (libfranka's
// lowpassFilter), after the clamp and before the rate bound.
//
// Its rate, as libfranka's limitRate bounds a torque command's: a command that steps more than
// tau_rate_max dt from the last one written is counted (rate_over_ticks) and, with limit_rate, moved
// to last +- tau_rate_max dt. Both bounds hold at once: the rate limit moves between two values
// inside [-tau_max, tau_max]. The first command, and the first after a tick that wrote none
// (no_command), has no last one: the arm was under its driver's own action (brakes, its deadline
// action), which the node does not see, so it is bounded by tau_max alone. Counting it from zero
// instead made the thesis's Case 1 fault within 0.2-0.3 s at 1000 N m/s: gravity's 24.5 N m took
// 25 ms to build up, the arm sagged, and the loop never recovered (measured in the simulator).
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "teleop/types.hpp"

namespace teleop {

class TorqueLimiter {
 public:
  using JVec = JointVec;

  /// tau_max > 0 per joint (N m); no rate bound (nothing counted as over it).
  explicit TorqueLimiter(const JVec& tau_max)
      : TorqueLimiter(tau_max, JVec::Constant(tau_max.size(), std::numeric_limits<double>::infinity()), false, 1.0) {}

  /// tau_rate_max > 0 per joint (N m/s, +inf: none), dt > 0 the period (s); limit_rate: enforce it,
  /// else only count the steps above it; cutoff_hz: 0 no filter, else > 0.
  TorqueLimiter(const JVec& tau_max, const JVec& tau_rate_max, bool limit_rate, double dt, double cutoff_hz = 0.0)
      : tau_max_(tau_max), saturated_(static_cast<std::size_t>(tau_max.size()), 0),
        non_finite_(static_cast<std::size_t>(tau_max.size()), 0), tau_rate_max_(tau_rate_max),
        step_max_(tau_rate_max * dt), last_(JVec::Zero(tau_max.size())), step_seen_(JVec::Zero(tau_max.size())),
        rate_over_(static_cast<std::size_t>(tau_max.size()), 0), dt_(dt), limit_rate_(limit_rate),
        cutoff_hz_(cutoff_hz), cutoff_gain_(cutoff_hz > 0.0 ? dt / (dt + 1.0 / (2.0 * kPi * cutoff_hz)) : 1.0) {
    for (int j = 0; j < tau_max.size(); ++j)
      if (!(tau_max(j) > 0.0) || !std::isfinite(tau_max(j)))
        throw std::invalid_argument("TorqueLimiter: tau_max must be finite and > 0");
    if (tau_rate_max.size() != tau_max.size())
      throw std::invalid_argument("TorqueLimiter: tau_rate_max must have one entry per joint");
    for (int j = 0; j < tau_rate_max.size(); ++j)
      if (!(tau_rate_max(j) > 0.0)) throw std::invalid_argument("TorqueLimiter: tau_rate_max must be > 0");
    if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("TorqueLimiter: dt must be finite and > 0");
    if (!(cutoff_hz >= 0.0) || !std::isfinite(cutoff_hz))
      throw std::invalid_argument("TorqueLimiter: cutoff_hz must be 0 (no filter) or finite and > 0");
  }

  /// The command to write: sat(tau) per joint, filtered (a cutoff), then (limit_rate) within
  /// tau_rate_max dt of the last one; counts the joints clamped (or non-finite) and those that
  /// stepped above the rate bound.
  JVec limit(const JVec& tau) {
    JVec out(tau.size());
    if (tau.size() == 2 && tau_max_.size() == 2) {  // n = 2, both inside (so finite, NaN fails)
      const double x0 = tau[0], x1 = tau[1];
      if ((std::fabs(x0) <= tau_max_[0]) & (std::fabs(x1) <= tau_max_[1])) {
        const double a0 = std::fabs(x0 - last_[0]), a1 = std::fabs(x1 - last_[1]);
        const bool over0 = a0 > step_max_[0], over1 = a1 > step_max_[1];
        if (!(limit_rate_ & (over0 | over1)) & (cutoff_gain_ == 1.0)) {  // written as it is (no filter; the steps only counted)
          if (has_last_) {
            rate_over_[0] += over0;
            rate_over_[1] += over1;
            if (a0 > step_seen_[0]) step_seen_[0] = a0;
            if (a1 > step_seen_[1]) step_seen_[1] = a1;
          }
          has_last_ = true;
          out[0] = last_[0] = x0;
          out[1] = last_[1] = x1;
          return out;
        }
      }
    }
    for (int j = 0; j < tau.size(); ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const double x = tau(j), lim = tau_max_(j);
      double y = x;
      if (!std::isfinite(x)) {
        y = 0.0;
        ++saturated_[jj];
        ++non_finite_[jj];
      } else if (std::fabs(x) > lim) {
        y = std::copysign(lim, x);
        ++saturated_[jj];
      }
      if (has_last_) {
        y = cutoff_gain_ * y + (1.0 - cutoff_gain_) * last_(j);  // libfranka's lowpassFilter
        const double d = y - last_(j);
        if (std::fabs(d) > step_max_(j)) {
          ++rate_over_[jj];
          if (limit_rate_) y = last_(j) + std::copysign(step_max_(j), d);
        }
        const double a = std::fabs(y - last_(j));
        if (a > step_seen_(j)) step_seen_(j) = a;
      }
      out(j) = last_(j) = y;
    }
    has_last_ = true;
    return out;
  }

  /// This tick wrote no command (withheld): the next one has no last command to step from.
  void no_command() { has_last_ = false; }

  const JVec& tau_max() const { return tau_max_; }
  const JVec& tau_rate_max() const { return tau_rate_max_; }
  bool limit_rate() const { return limit_rate_; }
  /// The filter's cutoff (Hz, 0: none) and its g (1: none).
  double cutoff_hz() const { return cutoff_hz_; }
  double cutoff_gain() const { return cutoff_gain_; }
  /// Ticks in which joint j was clamped (non-finite ones included).
  const std::vector<std::uint64_t>& saturated() const { return saturated_; }
  const std::vector<std::uint64_t>& non_finite() const { return non_finite_; }
  /// Ticks in which joint j's command (clamped and filtered) stepped more than tau_rate_max dt from the
  /// last: moved to the bound with limit_rate, written as it was without.
  const std::vector<std::uint64_t>& rate_over() const { return rate_over_; }
  /// The largest |tau[k] - tau[k-1]| / dt between consecutive commands written (N m/s).
  JVec rate_seen_max() const { return step_seen_ / dt_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  JVec tau_max_;
  std::vector<std::uint64_t> saturated_;  // sized at construction, never resized
  std::vector<std::uint64_t> non_finite_;
  JVec tau_rate_max_;
  JVec step_max_;   // tau_rate_max dt
  JVec last_;       // the last command written (while has_last_)
  JVec step_seen_;  // the largest |step| written
  std::vector<std::uint64_t> rate_over_;
  double dt_;
  bool limit_rate_;
  bool has_last_ = false;  // a command was written last tick
  double cutoff_hz_;
  double cutoff_gain_;  // dt / (dt + 1 / (2 pi f_c)); 1: no filter
};

}  // namespace teleop
