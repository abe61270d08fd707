#pragma once
// Human operator torque tau_hum(t) (4.1, digest 3): sine, square, step, zero or a CSV replay.
#include "teleop/plant/plant_params.hpp"
#include "teleop/types.hpp"

namespace teleop {

class HumanOperator {
 public:
  explicit HumanOperator(const HumanInputConfig& cfg);
  /// tau_hum at time t (s since the experiment start).
  /// n entries, n = the configured lists' length.
  JointVec torque(double t) const;

 private:
  HumanInputConfig cfg_;
};

}  // namespace teleop
