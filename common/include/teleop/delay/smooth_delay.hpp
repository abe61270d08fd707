#pragma once
// Smooth T(t) in [min_s, max_s] with |dT/dt| <= max_rate < 1, so t + T(t) is strictly increasing
// and the channel keeps order (digest section 9). Random-waypoint path: start at a seeded uniform
// value at t = 0, draw a target uniform in [min_s, max_s] and a rate uniform in
// [0.2*max_rate, max_rate], move linearly to the target, repeat. The path is generated in order as
// t advances, so T is a function of t alone (independent of call spacing). Times before 0 hold T(0).
#include <cstdint>
#include <random>

#include "teleop/delay/delay_process.hpp"

namespace teleop {

class SmoothDelay final : public DelayProcess {
 public:
  /// Throws std::invalid_argument unless 0 <= min_s <= max_s (finite) and 0 < max_rate < 1.
  SmoothDelay(double min_s, double max_s, double max_rate, std::uint64_t seed);
  /// Throws std::invalid_argument if t_send is not finite or earlier than the current segment.
  double delay_at(double t_send) override;
  double max_delay() const override { return max_s_; }

 private:
  void next_segment();
  double min_s_, max_s_, max_rate_;
  std::mt19937_64 rng_;
  double t0_ = 0.0, v0_ = 0.0;      ///< segment start: time and delay
  double t1_ = 0.0, target_ = 0.0;  ///< segment end: time and delay (the waypoint)
  double slope_ = 0.0;              ///< dT/dt on this segment, |slope_| <= max_rate_
};

}  // namespace teleop
