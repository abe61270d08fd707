#pragma once
// The slave side's control block (3.4, 3.5): reference filter on the received q_m(t - T1),
// environment estimator (3.38 - 3.44) and adaptive robust controller (3.28).
#include "teleop/config/experiment_config.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/control/environment_estimator.hpp"
#include "teleop/control/momentum_observer.hpp"
#include "teleop/control/reference_filter.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/plant/arm_driver.hpp"

namespace teleop {

class SlaveSide {
 public:
  using JVec = JointVec;
  using PVec = ParamVec;

  struct Output {
    JVec tau_s;          ///< controller torque = actuator torque (3.28)
    JVec q_m_rx;         ///< the received q_m(t - T1) in use
    JVec v, a;           ///< filtered derivatives of q_m(t - T1) (H_r)
    JVec e_ps;           ///< q_s - q_m(t - T1) (3.21)
    JVec delta_s;        ///< (3.21, 3.22)
    JVec tau_ext_hat;    ///< (3.41) with the updated estimate
    JVec tau_ext_meas;   ///< what the estimator used: the sensor reading or the observer's output
  };

  SlaveSide(const ExperimentConfig& cfg, double dt);

  /// One control period. q_m_rx: latest received master position (or the ramp towards it after
  /// a safe mode), or nullptr before the first arrives (then the master's configured initial
  /// position is used). Estimate first, then torque.
  Output step(const ArmState& measured, const JVec* q_m_rx);
  /// A period in safe mode (issue 6 §2): adaptation (theta_s_hat) and the estimator
  /// (theta_ext_hat) are frozen; the reference filter is driven by q_ref (the held position) so
  /// that it is at rest there when tracking resumes; the momentum observer keeps integrating.
  void hold_step(const ArmState& measured, const JVec& q_ref);
  /// The torque that actually reached the arm this period (saturated, or the safe torque): the
  /// momentum observer's input for the next period.
  void set_applied_torque(const JVec& tau) { last_tau_s_ = tau; }

  const PVec& theta_s_hat() const { return law_.theta_hat(); }
  const EnvVec& theta_ext_hat() const { return estimator_.theta_hat(); }
  const EnvironmentEstimator& estimator() const { return estimator_; }
  const ArmModel& model() const { return model_; }
  /// Filtered reference velocity (H_r output), for the safety checks.
  JVec filter_v() const { return filter_.v(); }

 private:
  double dt_;
  ArmModel model_;
  JVec K1_;
  JVec q_m0_;
  ReferenceFilter filter_;
  EnvironmentEstimator estimator_;
  AdaptiveRobustLaw law_;
  MeasurementSource source_;
  MomentumObserver observer_;
  JVec last_tau_s_;
};

/// The estimator's constants from the config's estimator section (3.38 - 3.44).
EstimatorParams estimator_params(const EstimatorConfig& c);

}  // namespace teleop
