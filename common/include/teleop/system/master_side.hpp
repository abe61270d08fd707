#pragma once
// The master side's control block (3.3): target impedance -> q_d, adaptive robust controller (3.12).
// Pure: the caller passes the measured arm state and the latest received theta_ext_hat. A template
// on the joint count N (joint_count.hpp), instantiated in master_side.cpp for 2 and kDynamicJoints.
#include "teleop/config/experiment_config.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/control/step_ramp.hpp"
#include "teleop/control/target_impedance.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/plant/arm_driver.hpp"

namespace teleop {

template <int N>
class MasterSideT {
 public:
  using JVec = JointVecN<N>;
  using PVec = ParamVecN<N>;
  using Target = TargetImpedanceT<N>;

  struct Output {
    JVec tau_m;           ///< controller torque (3.12)
    JVec tau_actuator;    ///< what the actuators apply: -tau_m (2.15)
    JVec q_d, qdot_d, qddot_d;  ///< target state at the step's time
    JVec e_pm;            ///< q_m - q_d (3.2)
    JVec delta_m;         ///< (3.1)
    JVec tau_env_hat;     ///< environment torque rebuilt at the target state (digest 5)
    EnvVec theta_ext_used;  ///< the estimate the target used this step
  };

  /// dt = 1 / rate: the fixed control period.
  MasterSideT(const ExperimentConfig& cfg, double dt);

  /// One control period at the measured q_m, qdot_m, tau_hum; theta_ext_rx is the latest received
  /// estimate or nullptr before the first arrives (then theta_ext_hat(0) is used). Advances the
  /// target to t + dt.
  Output step(const JVec& q, const JVec& qdot, const JVec& tau_hum, const EnvVec* theta_ext_rx);
  /// The same from an arm reading (n entries).
  Output step(const ArmState& measured, const EnvVec* theta_ext_rx) {
    return step(to_n<N>(measured.q), to_n<N>(measured.qdot), to_n<N>(measured.tau_interaction), theta_ext_rx);
  }

  /// A --join: the target impedance starts at rest at the measured q (instead of master.q0), and
  /// the environment torque it feels fades in over safety.ramp_s (env_fade_).
  void start_from(const JVec& q) {
    target_.reset({q, JVec::Zero(q.size())});
    env_fade_.start();
  }

  /// The next estimate comes from a new estimator (a restarted slave's, from estimator.theta0):
  /// the target uses theta_used + s (theta_ext_rx - theta_used) with s = min(1, i / ramp) at the i-th
  /// step from here, theta_used the estimate it used last, instead of a step in the environment
  /// torque the operator feels.
  void blend_estimate() {
    blend_from_ = last_used_;
    blend_.start();
  }

  const PVec& theta_m_hat() const { return law_.theta_hat(); }
  const typename Target::State& target() const { return target_.state(); }
  const ArmModel& model() const { return model_; }

 private:
  double dt_;
  ArmModel model_;
  JVec K1_;
  EnvVec theta_ext0_;
  Target target_;
  AdaptiveRobustLawT<N> law_;
  // After a --join: tau_env_hat = s tau_env_hat(theta_ext_hat) with s = min(1, i / ramp) at the
  // join's i-th step. At rest where the arm is, the target would otherwise feel at once an
  // environment torque nothing balances (K_hat q + C_hat against the operator's tau_hum) and be
  // pulled away with only B_hat's damping.
  StepRamp env_fade_;
  // blend_estimate(): from blend_from_ to the received estimate over safety.ramp_s.
  StepRamp blend_;
  EnvVec last_used_, blend_from_;  // the estimate the target used last (before a join's fade-in)
};

using MasterSide = MasterSideT<kDynamicJoints>;
extern template class MasterSideT<kTwoLinkN>;
extern template class MasterSideT<kDynamicJoints>;

/// Gains of one side's adaptive robust law from its config section (shared by master and slave).
AdaptiveRobustLaw::Gains make_law_gains(const ArmControllerConfig& c);
/// theta_hat(0): the configured one, or the true theta of the arm.
ParamVec initial_theta_hat(const ArmControllerConfig& c, const ArmConfig& arm);

}  // namespace teleop
