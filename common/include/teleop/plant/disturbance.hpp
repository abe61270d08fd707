#pragma once
// Modelling error and external disturbance Delta(t) = A sin(2 pi t / T + phase) per joint (4.4).
#include <cmath>
#include <vector>

#include "teleop/plant/plant_params.hpp"
#include "teleop/types.hpp"
#include "teleop/util/sincos_near.hpp"

namespace teleop {

class Disturbance {
 public:
  explicit Disturbance(const DisturbanceConfig& cfg) : cfg_(cfg), sine_(cfg.amplitude.size()) {
    for (double T : cfg_.period_s) w_.push_back(6.283185307179586 / T);
  }
  /// Delta(t) with one entry per configured joint (n = the lists' length).
  JointVec at(double t) const {
    const int n = static_cast<int>(cfg_.amplitude.size());
    JointVec d(n);
    double s_prev = 0.0;
    for (int j = 0; j < n; ++j) {
      // Joints with the same period and phase (the thesis's case) share one sin evaluation.
      const bool same = j > 0 && cfg_.period_s[j] == cfg_.period_s[j - 1] && cfg_.phase_rad[j] == cfg_.phase_rad[j - 1];
      const double s = same ? s_prev : sine_[j](w_[j] * t + cfg_.phase_rad[j]);
      d(j) = cfg_.amplitude[j] * s;
      s_prev = s;
    }
    return d;
  }

 private:
  DisturbanceConfig cfg_;
  std::vector<double> w_;  // 2 pi / period_s, rad/s
  // sin of each joint's phase near its last anchor (sincos_near.hpp): within 2 ulp of glibc's sin.
  mutable std::vector<SineNear> sine_;
};

}  // namespace teleop
