#pragma once
// Master target impedance (3.3, digest 5): M(q_d) qddot_d + C(q_d, qdot_d) qdot_d = tau_hum - tau_env_hat,
// with G_d = 0 and tau_env_hat_j = B_hat qdot_d_j + K_hat q_d_j + C_hat evaluated at the target state.
#include "teleop/model/arm_model.hpp"
#include "teleop/types.hpp"
#include "teleop/util/rk4.hpp"

namespace teleop {

template <int N, int P>
class TargetImpedance {
 public:
  using Model = ArmModel<N, P>;
  using JVec = Vec<N>;
  using PVec = Vec<P>;

  struct State {
    JVec q_d = JVec::Zero(), qdot_d = JVec::Zero();
  };

  /// theta_nominal: the nominal arm's parameters used for M_d, C_d.
  TargetImpedance(const Model& model, const PVec& theta_nominal, const State& initial)
      : model_(model), theta_(theta_nominal), state_(initial) {}

  /// Environment torque rebuilt from theta_ext_hat = [B, K, C] at (q_d, qdot_d) (digest 5).
  static JVec env_torque(const State& s, const EnvVec& theta_ext) {
    return theta_ext(0) * s.qdot_d + theta_ext(1) * s.q_d + JVec::Constant(theta_ext(2));
  }

  /// qddot_d at a state for the given inputs.
  JVec acceleration(const State& s, const JVec& tau_hum, const EnvVec& theta_ext) const {
    return model_.forward_dynamics(s.q_d, s.qdot_d, tau_hum - env_torque(s, theta_ext), theta_, /*with_gravity=*/false);
  }

  /// Advance the target by dt with tau_hum and theta_ext held (RK4).
  void advance(double dt, const JVec& tau_hum, const EnvVec& theta_ext) {
    using X = Vec<2 * N>;  // x = [q_d; qdot_d]
    X x;
    x << state_.q_d, state_.qdot_d;
    const auto f = [&](double, const X& s) {
      X d;
      d << s.template tail<N>(), acceleration(State{s.template head<N>(), s.template tail<N>()}, tau_hum, theta_ext);
      return d;
    };
    x = rk4_step(f, 0.0, x, dt);
    state_.q_d = x.template head<N>();
    state_.qdot_d = x.template tail<N>();
  }

  const State& state() const { return state_; }

 private:
  const Model& model_;
  PVec theta_;
  State state_;
};

}  // namespace teleop
