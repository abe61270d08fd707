#pragma once
// Master target impedance (3.3, digest 5): M(q_d) qddot_d + C(q_d, qdot_d) qdot_d = tau_hum - tau_env_hat,
// with G_d = 0 and tau_env_hat_j = B_hat qdot_d_j + K_hat q_d_j + C_hat evaluated at the target state.
#include "teleop/model/arm_model.hpp"
#include "teleop/types.hpp"
#include "teleop/util/rk4.hpp"

namespace teleop {

class TargetImpedance {
 public:
  struct State {
    JointVec q_d, qdot_d;  // n entries
  };

  /// theta_nominal: the nominal arm's parameters used for M_d, C_d (P entries); initial: n entries.
  TargetImpedance(const ArmModel& model, const ParamVec& theta_nominal, const State& initial)
      : model_(model), data_(model_), theta_(theta_nominal), state_(initial) {}

  /// Environment torque rebuilt from theta_ext_hat = [B, K, C] at (q_d, qdot_d) (digest 5).
  static JointVec env_torque(const State& s, const EnvVec& theta_ext) {
    return theta_ext(0) * s.qdot_d + theta_ext(1) * s.q_d + JointVec::Constant(s.q_d.size(), theta_ext(2));
  }

  /// qddot_d at a state for the given inputs.
  JointVec acceleration(const State& s, const JointVec& tau_hum, const EnvVec& theta_ext) const {
    return forward_dynamics(model_, data_, s.q_d, s.qdot_d, tau_hum - env_torque(s, theta_ext), theta_,
                            /*with_gravity=*/false);
  }

  /// Advance the target by dt with tau_hum and theta_ext held (RK4).
  void advance(double dt, const JointVec& tau_hum, const EnvVec& theta_ext) {
    const int n = model_.joints();
    if (n == 2) return advance2(dt, tau_hum, theta_ext);
    JointStateVec x(2 * n);  // x = [q_d; qdot_d]
    x << state_.q_d, state_.qdot_d;
    const auto f = [&](double, const JointStateVec& s) {
      JointStateVec d(2 * n);
      d << s.tail(n), acceleration(State{s.head(n), s.tail(n)}, tau_hum, theta_ext);
      return d;
    };
    x = rk4_step(f, 0.0, x, dt);
    state_.q_d = x.head(n);
    state_.qdot_d = x.tail(n);
  }

  const State& state() const { return state_; }

 private:
  // n = 2 (the two-link arm): the same RK4 on a fixed-size [q_d; qdot_d].
  void advance2(double dt, const JointVec& tau_hum, const EnvVec& theta_ext) {
    using X = Vec<4>;
    State s{JointVec(2), JointVec(2)};
    const auto f = [&](double, const X& x) {
      s.q_d << x(0), x(1);
      s.qdot_d << x(2), x(3);
      const JointVec a = acceleration(s, tau_hum, theta_ext);
      return X(x(2), x(3), a(0), a(1));
    };
    const X x = rk4_step(f, 0.0, X(state_.q_d(0), state_.q_d(1), state_.qdot_d(0), state_.qdot_d(1)), dt);
    state_.q_d << x(0), x(1);
    state_.qdot_d << x(2), x(3);
  }

  ArmModel model_;
  mutable ArmData data_;  // workspace of the const evaluations
  ParamVec theta_;
  State state_;
};

}  // namespace teleop
