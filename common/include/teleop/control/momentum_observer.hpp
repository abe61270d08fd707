#pragma once
// Generalized-momentum external-torque observer (digest C6, measurement source `observer`):
// with p = M(q) qdot and Mdot = C + C^T (Christoffel form, Property 2),
//   pdot = tau_applied + C^T qdot - D qdot - G - tau_ext + Delta,
//   r = K_o [ p - p(0) - integral(tau_applied + C^T qdot - D qdot - G + r) ],  so  rdot = K_o (Delta - tau_ext - r).
// r tends to Delta - tau_ext, so tau_ext_obs = -r: needs no acceleration and no force sensor, and it
// sees any unmodelled disturbance Delta as part of the interaction torque. D: the linear plant's
// damping (6.8), zero for the two-link arm.
// A template on the joint count N (joint_count.hpp); MomentumObserver is the run-time-sized one.
#include "teleop/joint_count.hpp"
#include "teleop/model/arm_eval.hpp"

namespace teleop {

template <int N>
class MomentumObserverT {
 public:
  using JVec = JointVecN<N>;
  using PVec = ParamVecN<N>;

  /// model: the arm (its Christoffel form is used whatever C the controllers use); gain K_o > 0
  /// (1/s); theta: the model parameters the observer trusts.
  MomentumObserverT(const ArmModel& model, const ParamVec& theta, double gain)
      : arm_(model.with_coriolis(CoriolisForm::kChristoffel)), theta_(theta), K_(gain),
        p_(JVec::Zero(model.joints())), p0_(p_), integral_(p_), beta_(p_), r_(p_) {}

  /// Update with the state at the end of a period of length dt during which tau_applied acted.
  /// The first call only initialises p(0).
  void update(double dt, const JVec& q, const JVec& qdot, const JVec& tau_applied) {
    p_.noalias() = arm_.inertia(q, theta_) * qdot;
    if (!initialised_) {
      p0_ = p_;
      integral_.setZero();
      r_.setZero();
      initialised_ = true;
      return;
    }
    beta_.noalias() = arm_.coriolis(q, qdot, theta_).transpose() * qdot;
    beta_ -= arm_.gravity(q, theta_);
    beta_ -= arm_.damping(qdot, theta_);
    integral_ += dt * (tau_applied + beta_ + r_);
    r_ = K_ * (p_ - p0_ - integral_);
  }

  /// Observed interaction torque with the thesis's sign of tau_ext (2.16).
  JVec tau_ext() const { return -r_; }

 private:
  ArmEval<N> arm_;
  PVec theta_;
  double K_;
  bool initialised_ = false;
  JVec p_, p0_, integral_, beta_, r_;
};

using MomentumObserver = MomentumObserverT<kDynamicJoints>;

}  // namespace teleop
