#pragma once
// The adaptive robust feedback shared by the master (3.12, 3.17) and slave (3.28) controllers:
//   delta = qdot - qdot_o                                  (3.1, 3.22)
//   theta_hat_dot = +Gamma Y^T delta  (resolved sign; digest C3; printed: -Gamma Y^T delta)
//   u = Y theta_hat + K2 delta + Kd sgn(delta)
// Master: tau_m = u + tau_hum. Slave: tau_s = -u + tau_ext_hat.
#include <optional>

#include "teleop/config/experiment_config.hpp"
#include "teleop/control/box_projection.hpp"
#include "teleop/control/sign_function.hpp"
#include "teleop/model/arm_model.hpp"

namespace teleop {

template <int N, int P>
class AdaptiveRobustLaw {
 public:
  using Model = ArmModel<N, P>;
  using JVec = Vec<N>;
  using PVec = Vec<P>;

  struct Gains {
    JVec K2, Kd;
    PVec gamma;               // diagonal of Gamma
    double boundary_layer = 0.0;
    AdaptiveLawSign sign = AdaptiveLawSign::kResolved;
    UpdateOrder order = UpdateOrder::kUpdateFirst;
    std::optional<ParamBox<P>> projection;  // bounds on theta_hat (digest 10)
  };

  struct Output {
    JVec u;        // Y theta_hat + K2 delta + Kd sgn(delta)
    JVec delta;    // delta = qdot - qdot_o
  };

  AdaptiveRobustLaw(const Model& model, const Gains& gains, const PVec& theta_hat0)
      : model_(model), gains_(gains), theta_hat_(theta_hat0) {}

  /// One control period of length dt at the measured state (q, qdot) with the reference
  /// velocity qdot_o and acceleration qddot_o. Updates theta_hat (before or after the torque,
  /// per gains.order) and returns u.
  Output step(const JVec& q, const JVec& qdot, const JVec& qdot_o, const JVec& qddot_o, double dt) {
    const auto Y = model_.regressor(q, qdot, qdot_o, qddot_o);  // (3.10)
    Output out;
    out.delta = qdot - qdot_o;
    if (gains_.order == UpdateOrder::kUpdateFirst) {
      adapt(Y, out.delta, dt);
      out.u = feedback(Y, out.delta);
    } else {
      out.u = feedback(Y, out.delta);
      adapt(Y, out.delta, dt);
    }
    return out;
  }

  const PVec& theta_hat() const { return theta_hat_; }
  const Gains& gains() const { return gains_; }

 private:
  void adapt(const Mat<N, P>& Y, const JVec& delta, double dt) {
    const double s = gains_.sign == AdaptiveLawSign::kResolved ? 1.0 : -1.0;
    PVec rate = s * gains_.gamma.cwiseProduct(Y.transpose() * delta);  // (3.17), sign per C3
    if (gains_.projection) {
      const Mat<P, P> Gamma = gains_.gamma.asDiagonal();
      rate = project_box<P>(theta_hat_, rate, Gamma, *gains_.projection);  // Proj(Gamma Y^T delta)
      theta_hat_ += dt * rate;
      clip_to_box<P>(theta_hat_, *gains_.projection);
    } else {
      theta_hat_ += dt * rate;
    }
  }

  JVec feedback(const Mat<N, P>& Y, const JVec& delta) const {
    JVec sw;
    for (int i = 0; i < N; ++i) sw(i) = robust_switch(delta(i), gains_.boundary_layer);
    return Y * theta_hat_ + gains_.K2.cwiseProduct(delta) + gains_.Kd.cwiseProduct(sw);
  }

  const Model& model_;
  Gains gains_;
  PVec theta_hat_;
};

}  // namespace teleop
