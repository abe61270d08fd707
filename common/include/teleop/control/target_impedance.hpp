#pragma once
// Master target impedance (3.3, digest 5): M(q_d) qddot_d + C(q_d, qdot_d) qdot_d = tau_hum - tau_env_hat,
// with G_d = 0 and tau_env_hat_j = B_hat qdot_d_j + K_hat q_d_j + C_hat evaluated at the target state.
// A template on the joint count N (joint_count.hpp); TargetImpedance is the run-time-sized one.
#include "teleop/joint_count.hpp"
#include "teleop/model/arm_eval.hpp"
#include "teleop/util/rk4.hpp"

namespace teleop {

template <int N>
class TargetImpedanceT {
 public:
  using JVec = JointVecN<N>;
  using PVec = ParamVecN<N>;
  struct State {
    JVec q_d, qdot_d;  // n entries
  };

  /// theta_nominal: the nominal arm's parameters used for M_d, C_d (P entries); initial: n entries.
  TargetImpedanceT(const ArmModel& model, const ParamVec& theta_nominal, const State& initial)
      : arm_(model), theta_(theta_nominal), state_(initial) {}

  /// Environment torque rebuilt from theta_ext_hat = [B, K, C] at (q_d, qdot_d) (digest 5).
  static JVec env_torque(const State& s, const EnvVec& theta_ext) {
    return theta_ext(0) * s.qdot_d + theta_ext(1) * s.q_d + JVec::Constant(s.q_d.size(), theta_ext(2));
  }

  /// qddot_d at a state for the given inputs.
  JVec acceleration(const State& s, const JVec& tau_hum, const EnvVec& theta_ext) const {
    return arm_.forward_dynamics(s.q_d, s.qdot_d, tau_hum - env_torque(s, theta_ext), theta_, /*with_gravity=*/false);
  }

  /// The same at a state near the last acceleration() call's (RK4's stages; ArmEval::forward_dynamics_near).
  JVec acceleration_near(const State& s, const JVec& tau_hum, const EnvVec& theta_ext) const {
    return arm_.forward_dynamics_near(s.q_d, s.qdot_d, tau_hum - env_torque(s, theta_ext), theta_,
                                      /*with_gravity=*/false);
  }

  /// Advance the target by dt with tau_hum and theta_ext held (RK4).
  void advance(double dt, const JVec& tau_hum, const EnvVec& theta_ext) {
    advance(dt, tau_hum, theta_ext, acceleration(state_, tau_hum, theta_ext));
  }
  /// The same, with qddot_now = acceleration(state(), tau_hum, theta_ext) already evaluated (RK4's k1),
  /// the last acceleration() call: the stages' trigonometry follows from that call's (sincos_near.hpp).
  void advance(double dt, const JVec& tau_hum, const EnvVec& theta_ext, const JVec& qddot_now) {
    const int n = static_cast<int>(state_.q_d.size());
    const auto f = [&](double, const X& x) {
      const State s{head(x, n), tail(x, n)};
      return join(s.qdot_d, acceleration_near(s, tau_hum, theta_ext));
    };
    const X x = rk4_step_from(f, 0.0, join(state_.q_d, state_.qdot_d), dt, join(state_.qdot_d, qddot_now));
    state_.q_d = head(x, n);
    state_.qdot_d = tail(x, n);
  }

  const State& state() const { return state_; }
  /// The target restarted at a state (a --join: at rest at the measured q_m).
  void reset(const State& s) { state_ = s; }

 private:
  // x = [q_d; qdot_d], 2 n entries.
  using X = Eigen::Matrix<double, N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N, 1, Eigen::ColMajor,
                          N == Eigen::Dynamic ? 2 * kMaxJoints : 2 * N, 1>;
  static X join(const JVec& a, const JVec& b) {
    X x;
    if constexpr (N == Eigen::Dynamic) x.resize(a.size() + b.size());
    x << a, b;
    return x;
  }
  static JVec head(const X& x, int n) {
    if constexpr (N == Eigen::Dynamic) return x.head(n);
    else return x.template head<N>();
  }
  static JVec tail(const X& x, int n) {
    if constexpr (N == Eigen::Dynamic) return x.tail(n);
    else return x.template tail<N>();
  }

  mutable ArmEval<N> arm_;  // workspace of the const evaluations
  PVec theta_;
  State state_;
};

using TargetImpedance = TargetImpedanceT<kDynamicJoints>;

}  // namespace teleop
