#pragma once
// The master side's control block (3.3): target impedance -> q_d, adaptive robust controller (3.12).
// Pure: the caller passes the measured arm state and the latest received theta_ext_hat.
#include "teleop/config/experiment_config.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/control/target_impedance.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/plant/arm_driver.hpp"

namespace teleop {

class MasterSide {
 public:
  using JVec = JointVec;
  using PVec = ParamVec;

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
  MasterSide(const ExperimentConfig& cfg, double dt);

  /// One control period at the measured state; theta_ext_rx is the latest received estimate or
  /// nullptr before the first arrives (then theta_ext_hat(0) is used). Advances the target to t + dt.
  Output step(const ArmState& measured, const EnvVec* theta_ext_rx);

  const PVec& theta_m_hat() const { return law_.theta_hat(); }
  const TargetImpedance::State& target() const { return target_.state(); }
  const ArmModel& model() const { return model_; }

 private:
  double dt_;
  ArmModel model_;
  JVec K1_;
  EnvVec theta_ext0_;
  TargetImpedance target_;
  AdaptiveRobustLaw law_;
};

/// Gains of one side's adaptive robust law from its config section (shared by master and slave).
AdaptiveRobustLaw::Gains make_law_gains(const ArmControllerConfig& c);
/// theta_hat(0): the configured one, or the true theta of the arm.
ParamVec initial_theta_hat(const ArmControllerConfig& c, const ArmConfig& arm);

}  // namespace teleop
