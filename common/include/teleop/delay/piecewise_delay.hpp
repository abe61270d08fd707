#pragma once
// Piecewise-constant T(t): a new uniform draw in [min_s, max_s] for each interval
// [k*hold_s, (k+1)*hold_s), k = 0, 1, ... The value of interval k depends only on k and the seed
// (intervals are drawn lazily in order, skipped ones included). Times before 0 belong to interval 0.
#include <cstdint>
#include <random>

#include "teleop/delay/delay_process.hpp"

namespace teleop {

class PiecewiseDelay final : public DelayProcess {
 public:
  /// Throws std::invalid_argument unless 0 <= min_s <= max_s (finite) and hold_s > 0 (finite).
  PiecewiseDelay(double min_s, double max_s, double hold_s, std::uint64_t seed);
  /// Throws std::invalid_argument if t_send is not finite or falls in an interval already left.
  double delay_at(double t_send) override;
  double max_delay() const override { return max_s_; }

 private:
  double min_s_, max_s_, hold_s_;
  std::mt19937_64 rng_;
  long long k_ = -1;     ///< index of the interval whose value is held (-1: none drawn yet)
  double value_ = 0.0;   ///< T for interval k_
};

}  // namespace teleop
