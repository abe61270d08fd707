#pragma once
// Modelling error and external disturbance Delta(t) = A sin(2 pi t / T + phase) per joint (4.4).
#include <cmath>

#include "teleop/config/experiment_config.hpp"
#include "teleop/types.hpp"

namespace teleop {

class Disturbance {
 public:
  explicit Disturbance(const DisturbanceConfig& cfg) : cfg_(cfg) {}
  Vec<kArmJoints> at(double t) const {
    Vec<kArmJoints> d;
    for (int j = 0; j < kArmJoints; ++j)
      d(j) = cfg_.amplitude[j] * std::sin(6.283185307179586 * t / cfg_.period_s[j] + cfg_.phase_rad[j]);
    return d;
  }

 private:
  DisturbanceConfig cfg_;
};

}  // namespace teleop
