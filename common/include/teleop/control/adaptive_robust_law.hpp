#pragma once
// The adaptive robust feedback shared by the master (3.12, 3.17) and slave (3.28) controllers,
// in the thesis's sign of the regressor, Y_th = -Y ((3.10); Y of arm_model.hpp):
//   delta = qdot - qdot_o                                  (3.1, 3.22)
//   theta_hat_dot = +Gamma Y_th^T delta  (resolved sign; digest C3; printed: -Gamma Y_th^T delta)
//   u = Y_th theta_hat + K2 delta + Kd sgn(delta)
// Master: tau_m = u + tau_hum. Slave: tau_s = -u + tau_ext_hat. Sized by the model: n joints and
// P_b = model.base_params() adapted parameters, theta_hat the base parameters theta_b
// (model.base().reduce(theta)) and Y_th = -Y_b = -Y[:, base().columns] (Y theta = Y_b theta_b).
// For two_link and linear the base set is the whole theta in order.
// A template on the joint count N (joint_count.hpp): AdaptiveRobustLawT<2> is the two-link arm on
// fixed-size types, AdaptiveRobustLaw = AdaptiveRobustLawT<kDynamicJoints> any arm.
#include <optional>

#include "teleop/control/box_projection.hpp"
#include "teleop/control/options.hpp"
#include "teleop/joint_count.hpp"
#include "teleop/model/arm_eval.hpp"

namespace teleop {

/// The law's gains as configured (run-time sized, n and P_b entries).
struct AdaptiveRobustGains {
  JointVec K2, Kd;          // n entries
  ParamVec gamma;           // diagonal of Gamma, P_b entries
  double boundary_layer = 0.0;
  AdaptiveLawSign sign = AdaptiveLawSign::kResolved;
  UpdateOrder order = UpdateOrder::kUpdateFirst;
  std::optional<ArmParamBox> projection;  // bounds on theta_hat (digest 10)
};

template <int N>
class AdaptiveRobustLawT {
 public:
  using Gains = AdaptiveRobustGains;
  using JVec = JointVecN<N>;
  using PVec = ParamVecN<N>;

  struct Output {
    JVec u;        // Y_th theta_hat + K2 delta + Kd sgn(delta)
    JVec delta;    // delta = qdot - qdot_o
  };

  /// theta_hat0: P_b base parameters. Throws std::invalid_argument if a gain or theta_hat0 does not
  /// have the model's size (n, P_b), or N = 2 and the model is not the two-link arm.
  AdaptiveRobustLawT(const ArmModel& model, const Gains& gains, const ParamVec& theta_hat0);

  /// One control period of length dt at the measured state (q, qdot) with the reference
  /// velocity qdot_o and acceleration qddot_o. Updates theta_hat (before or after the torque,
  /// per gains.order) and returns u.
  Output step(const JVec& q, const JVec& qdot, const JVec& qdot_o, const JVec& qddot_o, double dt);

  const PVec& theta_hat() const { return theta_hat_; }
  const Gains& gains() const { return gains_; }
  const ArmModel& model() const { return arm_.model(); }

 private:
  void adapt(const JVec& delta, double dt);
  void feedback(const JVec& delta, JVec& u) const;

  ArmEval<N> arm_;
  Gains gains_;
  JVec K2_, Kd_;            // gains_ at N
  PVec gamma_, lo_, hi_;    // lo_, hi_: the projection box, if any
  PVec theta_hat_, rate_;
  RegressorMatN<N> Y_th_;  // -Y_b (3.10)
};

using AdaptiveRobustLaw = AdaptiveRobustLawT<kDynamicJoints>;
extern template class AdaptiveRobustLawT<kTwoLinkN>;
extern template class AdaptiveRobustLawT<kDynamicJoints>;

}  // namespace teleop
