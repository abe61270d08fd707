#pragma once
// Human operator torque tau_hum(t) (4.1, digest 3): sine, square, step, zero or a CSV replay.
#include <vector>

#include "teleop/plant/plant_params.hpp"
#include "teleop/types.hpp"
#include "teleop/util/sincos_near.hpp"

namespace teleop {

class HumanOperator {
 public:
  explicit HumanOperator(const HumanInputConfig& cfg);
  /// tau_hum at time t (s since the experiment start).
  /// n entries, n = the configured lists' length.
  JointVec torque(double t) const;

 private:
  HumanInputConfig cfg_;
  std::vector<double> w_;  // 2 pi / period_s, rad/s
  // sin(w t) of each joint near its last anchor (sincos_near.hpp): within 2 ulp of glibc's sin.
  mutable std::vector<SineNear> sine_;
};

}  // namespace teleop
