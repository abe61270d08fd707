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
  JointVec torque(double t) const {
    JointVec tau(joints());
    torque_into(t, tau);
    return tau;
  }
  /// The same into tau (n entries: JointVec, or Vec<2> in the two-link arm's RK4).
  template <class V>
  void torque_into(double t, V& tau) const;
  /// torque_into at two times (RK4's t + dt/2 and t + dt) in one pass over the joints: the same
  /// values, each joint's sine at ta before tb as two torque_into calls take them.
  template <class V>
  void torque_into2(double ta, double tb, V& tau_a, V& tau_b) const;
  int joints() const { return static_cast<int>(cfg_.amplitude.size()); }

 private:
  double csv_at(double t, int j) const;  // the replay's linear interpolation, held outside its span

  HumanInputConfig cfg_;
  std::vector<double> w_;  // 2 pi / period_s, rad/s
  // sin(w t) of each joint near its last anchor (sincos_near.hpp): within 2 ulp of glibc's sin.
  mutable std::vector<SineNear> sine_;
};

template <class V>
void HumanOperator::torque_into(double t, V& tau) const {
  using Kind = HumanInputConfig::Kind;
  const int n = joints();
  const double* a = cfg_.amplitude.data();
  const double* off = cfg_.offset.data();
  switch (cfg_.kind) {  // once per call, the joints' loop inside
    case Kind::kSine:
      for (int j = 0; j < n; ++j) tau(j) = a[j] * sine_[j](w_[j] * t) + off[j];
      break;
    case Kind::kSquare:
      for (int j = 0; j < n; ++j) {
        const double s = sine_[j](w_[j] * t);
        tau(j) = a[j] * ((s > 0.0) - (s < 0.0)) + off[j];
      }
      break;
    case Kind::kStep:
      for (int j = 0; j < n; ++j) tau(j) = (t >= cfg_.step_time_s[j] ? a[j] : 0.0) + off[j];
      break;
    case Kind::kZero:
      for (int j = 0; j < n; ++j) tau(j) = 0.0;
      break;
    case Kind::kCsv:
      for (int j = 0; j < n; ++j) tau(j) = csv_at(t, j) + off[j];
      break;
  }
}

template <class V>
void HumanOperator::torque_into2(double ta, double tb, V& tau_a, V& tau_b) const {
  using Kind = HumanInputConfig::Kind;
  const bool square = cfg_.kind == Kind::kSquare;
  if (!square && cfg_.kind != Kind::kSine) {
    torque_into(ta, tau_a);
    torque_into(tb, tau_b);
    return;
  }
  const int n = joints();
  const double* a = cfg_.amplitude.data();
  const double* off = cfg_.offset.data();
  const auto wave = [square](double s) { return square ? static_cast<double>((s > 0.0) - (s < 0.0)) : s; };
  for (int j = 0; j < n; ++j) {
    SineNear& sine = sine_[j];
    const double sa = sine(w_[j] * ta), sb = sine(w_[j] * tb);
    tau_a(j) = a[j] * wave(sa) + off[j];
    tau_b(j) = a[j] * wave(sb) + off[j];
  }
}

}  // namespace teleop
