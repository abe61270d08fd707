#pragma once
// Slave reference filter H_r(s) = 1 / (Z_r s + 1)^2 on the received q_m(t - T1) (3.4.1, digest C8).
// Per joint, x = [y, v]: ydot = v, vdot = (u - y - 2 Z_r v) / Z_r^2. The output gives the
// delayed master velocity v and acceleration a. Discretised exactly for u held over the step.
// A template on the joint count N (joint_count.hpp); ReferenceFilter is the run-time-sized one.
#include <cmath>
#include <stdexcept>

#include "teleop/joint_count.hpp"

namespace teleop {

template <int N>
class ReferenceFilterT {
 public:
  using JVec = JointVecN<N>;

  /// Z_r > 0 (s), dt > 0 (s). The filter starts at rest at y0 (n entries).
  ReferenceFilterT(double Z_r, double dt, const JVec& y0) : Z_(Z_r), y_(y0), v_(JVec::Zero(y0.size())) {
    if (!(Z_r > 0.0)) throw std::invalid_argument("ReferenceFilter: Z_r must be > 0");
    if (!(dt > 0.0)) throw std::invalid_argument("ReferenceFilter: dt must be > 0");
    // A = [[0, 1], [-1/Z^2, -2/Z]] has the double eigenvalue l = -1/Z, so
    // exp(A dt) = e^{l dt} (I + dt (A - l I)).
    const double l = -1.0 / Z_, e = std::exp(l * dt);
    phi_ << e * (1.0 - dt * l), e * dt,  //
        e * (-dt / (Z_ * Z_)), e * (1.0 + dt * (-2.0 / Z_ - l));
  }

  /// Filtered position y, velocity v and acceleration a for the current input u (before advance).
  const JVec& y() const { return y_; }
  const JVec& v() const { return v_; }
  JVec a(const JVec& u) const { return (u - y_ - 2.0 * Z_ * v_) * inv_Z2_; }

  /// Advance one step with u held: x+ = x_ss + Phi (x - x_ss), x_ss = [u, 0].
  void advance(const JVec& u) {
    for (int j = 0; j < y_.size(); ++j) {
      const double ey = y_(j) - u(j), ev = v_(j);
      y_(j) = u(j) + phi_(0, 0) * ey + phi_(0, 1) * ev;
      v_(j) = phi_(1, 0) * ey + phi_(1, 1) * ev;
    }
  }

 private:
  double Z_, inv_Z2_ = 1.0 / (Z_ * Z_);  // 1 / Z_r^2
  Mat<2, 2> phi_;
  JVec y_, v_;
};

using ReferenceFilter = ReferenceFilterT<kDynamicJoints>;

}  // namespace teleop
