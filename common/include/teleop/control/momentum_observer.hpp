#pragma once
// Generalized-momentum external-torque observer (digest C6, measurement source `observer`):
// with p = M(q) qdot and Mdot = C + C^T (Christoffel form, Property 2),
//   pdot = tau_applied + C^T qdot - D qdot - G - tau_ext + Delta,
//   r = K_o [ p - p(0) - integral(tau_applied + C^T qdot - D qdot - G + r) ],  so  rdot = K_o (Delta - tau_ext - r).
// r tends to Delta - tau_ext, so tau_ext_obs = -r: needs no acceleration and no force sensor, and it
// sees any unmodelled disturbance Delta as part of the interaction torque. D: the linear plant's
// damping (6.8), zero for the two-link arm.
#include "teleop/model/arm_model.hpp"

namespace teleop {

class MomentumObserver {
 public:
  using JVec = JointVec;
  using PVec = ParamVec;

  /// model: the arm (its Christoffel form is used whatever C the controllers use); gain K_o > 0
  /// (1/s); theta: the model parameters the observer trusts.
  MomentumObserver(const ArmModel& model, const PVec& theta, double gain)
      : model_(model.with_coriolis(CoriolisForm::kChristoffel)), data_(model_), theta_(theta), K_(gain),
        p_(JVec::Zero(model.joints())), p0_(p_), integral_(p_), beta_(p_), r_(p_) {}

  /// Update with the state at the end of a period of length dt during which tau_applied acted.
  /// The first call only initialises p(0).
  void update(double dt, const JVec& q, const JVec& qdot, const JVec& tau_applied) {
    p_.noalias() = inertia(model_, data_, q, theta_) * qdot;
    if (!initialised_) {
      p0_ = p_;
      integral_.setZero();
      r_.setZero();
      initialised_ = true;
      return;
    }
    beta_.noalias() = coriolis(model_, data_, q, qdot, theta_).transpose() * qdot;
    beta_ -= gravity(model_, data_, q, theta_);
    beta_ -= damping(model_, data_, qdot, theta_);
    integral_ += dt * (tau_applied + beta_ + r_);
    r_ = K_ * (p_ - p0_ - integral_);
  }

  /// Observed interaction torque with the thesis's sign of tau_ext (2.16).
  JVec tau_ext() const { return -r_; }

 private:
  ArmModel model_;
  ArmData data_;
  PVec theta_;
  double K_;
  bool initialised_ = false;
  JVec p_, p0_, integral_, beta_, r_;
};

}  // namespace teleop
