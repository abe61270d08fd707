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
    // Joints with the same period and phase as the previous one (the thesis's case) share its sin.
    for (std::size_t j = 0; j < cfg_.amplitude.size(); ++j)
      same_.push_back(j > 0 && cfg_.period_s[j] == cfg_.period_s[j - 1] && cfg_.phase_rad[j] == cfg_.phase_rad[j - 1]);
  }
  /// Delta(t) with one entry per configured joint (n = the lists' length).
  JointVec at(double t) const {
    JointVec d(joints());
    at_into(t, d);
    return d;
  }
  /// The same into d (n entries: JointVec, or Vec<2> in the two-link arm's RK4). The last two
  /// time points are kept: arms that share this Delta (master and slave, one step's t + dt/2 and
  /// t + dt each) evaluate it once per point.
  template <class V>
  void at_into(double t, V& d) const {
    const int n = joints();
    int m = t == memo_t_[0] ? 0 : (t == memo_t_[1] ? 1 : -1);
    if (m < 0) {
      m = memo_next_;
      memo_next_ ^= 1;
      memo_t_[m] = t;
      double s = 0.0;
      for (int j = 0; j < n; ++j) {
        if (!same_[j]) s = sine_[j](w_[j] * t + cfg_.phase_rad[j]);
        memo_[m](j) = cfg_.amplitude[j] * s;
      }
    }
    for (int j = 0; j < d.size(); ++j) d(j) = memo_[m](j);  // d has n entries; Vec<2>: unrolled, no memcpy
  }
  int joints() const { return static_cast<int>(cfg_.amplitude.size()); }

 private:
  DisturbanceConfig cfg_;
  std::vector<double> w_;  // 2 pi / period_s, rad/s
  std::vector<char> same_;  // joint j shares joint j - 1's sin
  // sin of each joint's phase near its last anchor (sincos_near.hpp): within 2 ulp of glibc's sin.
  mutable std::vector<SineNear> sine_;
  mutable double memo_t_[2] = {std::nan(""), std::nan("")};  // the last two t (NaN: none)
  mutable JointVec memo_[2] = {JointVec::Zero(joints()), JointVec::Zero(joints())};
  mutable int memo_next_ = 0;  // the slot the next new t takes
};

}  // namespace teleop
