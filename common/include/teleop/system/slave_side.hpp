#pragma once
// The slave side's control block (3.4, 3.5): reference filter on the received q_m(t - T1),
// environment estimator (3.38 - 3.44) and adaptive robust controller (3.28). A template on the
// joint count N (joint_count.hpp), instantiated in slave_side.cpp for 2 and kDynamicJoints.
#include "teleop/config/experiment_config.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/control/environment_estimator.hpp"
#include "teleop/control/momentum_observer.hpp"
#include "teleop/control/reference_filter.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/plant/arm_driver.hpp"

namespace teleop {

template <int N>
class SlaveSideT {
 public:
  using JVec = JointVecN<N>;
  using JMask = JointMaskN<N>;
  using PVec = ParamVecN<N>;

  struct Output {
    JVec tau_s;          ///< controller torque = actuator torque (3.28)
    JVec q_m_rx;         ///< the received q_m(t - T1) in use
    JVec v, a;           ///< filtered derivatives of q_m(t - T1) (H_r)
    JVec e_ps;           ///< q_s - q_m(t - T1) (3.21)
    JVec delta_s;        ///< (3.21, 3.22)
    JVec tau_ext_hat;    ///< (3.41) with the updated estimate
    JVec tau_ext_meas;   ///< what the estimator used: the sensor reading or the observer's output
  };

  SlaveSideT(const ExperimentConfig& cfg, double dt);

  /// One control period at the measured q_s, qdot_s, tau_ext (sensor) and contact flags. q_m_rx:
  /// latest received master position (or the ramp towards it after a safe mode), or nullptr before
  /// the first arrives (then the master's configured initial position is used). Estimate first,
  /// then torque.
  Output step(const JVec& q, const JVec& qdot, const JVec& tau_ext, const JMask& in_contact, const JVec* q_m_rx);
  /// The same from an arm reading (n entries).
  Output step(const ArmState& s, const JointVec* q_m_rx) {
    if (!q_m_rx) return step(to_n<N>(s.q), to_n<N>(s.qdot), to_n<N>(s.tau_interaction), mask(s.in_contact), nullptr);
    const JVec q_m = to_n<N>(*q_m_rx);
    return step(to_n<N>(s.q), to_n<N>(s.qdot), to_n<N>(s.tau_interaction), mask(s.in_contact), &q_m);
  }
  /// A period in safe mode (issue 6 §2): adaptation (theta_s_hat) and the estimator
  /// (theta_ext_hat) are frozen; the reference filter is driven by q_ref (the held position) so
  /// that it is at rest there when tracking resumes; the momentum observer (estimator.source
  /// observer) keeps integrating.
  void hold_step(const ArmState& measured, const JointVec& q_ref);
  /// The torque that actually reached the arm this period (saturated, or the safe torque): the
  /// momentum observer's input for the next period.
  void set_applied_torque(const JointVec& tau) { last_tau_s_ = to_n<N>(tau); }

  const PVec& theta_s_hat() const { return law_.theta_hat(); }
  const EnvVec& theta_ext_hat() const { return estimator_.theta_hat(); }
  const EnvironmentEstimator& estimator() const { return estimator_; }
  const ArmModel& model() const { return model_; }
  /// Filtered reference velocity (H_r output), for the safety checks.
  const JVec& filter_v() const { return filter_.v(); }

 private:
  static JMask mask(const JointMask& m) {
    if constexpr (N == kDynamicJoints) return m;
    else return JMask(m(0), m(1));
  }
  double dt_;
  ArmModel model_;
  JVec K1_;
  JVec q_m0_;
  ReferenceFilterT<N> filter_;
  EnvironmentEstimator estimator_;
  AdaptiveRobustLawT<N> law_;
  MeasurementSource source_;
  MomentumObserverT<N> observer_;  // source observer only (with a sensor nothing reads it)
  JVec last_tau_s_;
};

using SlaveSide = SlaveSideT<kDynamicJoints>;
extern template class SlaveSideT<kTwoLinkN>;
extern template class SlaveSideT<kDynamicJoints>;

/// The estimator's constants from the config's estimator section (3.38 - 3.44).
EstimatorParams estimator_params(const EstimatorConfig& c);

}  // namespace teleop
