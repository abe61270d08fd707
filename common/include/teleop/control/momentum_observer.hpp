#pragma once
// Generalized-momentum external-torque observer (digest C6, measurement source `observer`):
// with p = M(q) qdot and Mdot = C + C^T (Christoffel form, Property 2),
//   pdot = tau_applied + C^T qdot - G - tau_ext + Delta,
//   r = K_o [ p - p(0) - integral(tau_applied + C^T qdot - G + r) ],  so  rdot = K_o (Delta - tau_ext - r).
// r tends to Delta - tau_ext, so tau_ext_obs = -r: needs no acceleration and no force sensor, and it
// sees any unmodelled disturbance Delta as part of the interaction torque.
#include "teleop/model/two_link_arm.hpp"

namespace teleop {

class MomentumObserver {
 public:
  using JVec = TwoLinkArm::JVec;
  using PVec = TwoLinkArm::PVec;

  /// gain K_o > 0 (1/s); theta: the model parameters the observer trusts.
  MomentumObserver(double g, const PVec& theta, double gain) : model_(g, CoriolisForm::kChristoffel), theta_(theta), K_(gain) {}

  /// Update with the state at the end of a period of length dt during which tau_applied acted.
  /// The first call only initialises p(0).
  void update(double dt, const JVec& q, const JVec& qdot, const JVec& tau_applied) {
    const JVec p = model_.inertia(q, theta_) * qdot;
    if (!initialised_) {
      p0_ = p;
      integral_.setZero();
      r_.setZero();
      initialised_ = true;
      return;
    }
    const JVec beta = model_.coriolis(q, qdot, theta_).transpose() * qdot - model_.gravity(q, theta_);
    integral_ += dt * (tau_applied + beta + r_);
    r_ = K_ * (p - p0_ - integral_);
  }

  /// Observed interaction torque with the thesis's sign of tau_ext (2.16).
  JVec tau_ext() const { return -r_; }

 private:
  TwoLinkArm model_;
  PVec theta_;
  double K_;
  bool initialised_ = false;
  JVec p0_ = JVec::Zero(), integral_ = JVec::Zero(), r_ = JVec::Zero();
};

}  // namespace teleop
