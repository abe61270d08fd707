#pragma once
// controller.type arc: the thesis's scheme as a side controller (side_controller.hpp).
// ArcMaster: target impedance -> q_d and the adaptive robust law (§3.3, (3.12)); sends q_m.
// ArcSlave: reference filter, environment estimator and adaptive robust law (§3.4, §3.5, (3.28));
// sends theta_ext_hat. Each is a template on the joint count N (joint_count.hpp): make_arc_master /
// make_arc_slave pick N = 2 for the two-link arm (fixed-size types) and kDynamicJoints otherwise.
#include <memory>

#include "teleop/system/master_side.hpp"
#include "teleop/system/side_controller.hpp"
#include "teleop/system/slave_side.hpp"

namespace teleop {

class ArcMaster : public MasterController {
 public:
  /// theta_m_hat after the last step.
  virtual ParamVec theta_m_hat() const = 0;
};

class ArcSlave : public SlaveController {
 public:
  /// theta_s_hat after the last step.
  virtual ParamVec theta_s_hat() const = 0;
};

template <int N>
class ArcMasterT final : public ArcMaster {
 public:
  ArcMasterT(const ExperimentConfig& cfg, double dt);
  JVec step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  void fill(const ArmState& arm, ForwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override;
  void record_frozen(const ArmState& arm, TelemetryRecord& rec) const override;
  void start_from(const ArmState& arm) override { side_.start_from(to_n<N>(arm.q)); }
  /// A restarted slave's estimator starts again from estimator.theta0: blend to it (MasterSideT::blend_estimate).
  void peer_epoch_begins(const BackwardSample& /*rx*/, EpochCause cause) override {
    if (cause == EpochCause::kPeerRestarted) side_.blend_estimate();
  }
  ParamVec theta_m_hat() const override { return side_.theta_m_hat(); }
  const MasterSideT<N>& side() const { return side_; }

 private:
  MasterSideT<N> side_;
  typename MasterSideT<N>::PVec theta_good_;  // theta_m_hat of the last period that passed the checks (G_hat)
};

template <int N>
class ArcSlaveT final : public ArcSlave {
 public:
  ArcSlaveT(const ExperimentConfig& cfg, double dt);
  JVec step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  void hold_step(const ArmState& arm, const JVec& q_hold, TelemetryRecord& rec) override;
  void set_applied_torque(const JVec& tau) override { side_.set_applied_torque(tau); }
  void fill(const ArmState& arm, BackwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override;
  ParamVec theta_s_hat() const override { return side_.theta_s_hat(); }
  const SlaveSideT<N>& side() const { return side_; }

 private:
  SlaveSideT<N> side_;
  typename SlaveSideT<N>::PVec theta_good_;  // theta_s_hat of the last period that passed the checks (G_hat)
};

extern template class ArcMasterT<kTwoLinkN>;
extern template class ArcMasterT<kDynamicJoints>;
extern template class ArcSlaveT<kTwoLinkN>;
extern template class ArcSlaveT<kDynamicJoints>;

/// The arc controllers of an experiment: N = 2 for arm.model two_link, kDynamicJoints otherwise.
std::unique_ptr<ArcMaster> make_arc_master(const ExperimentConfig& cfg, double dt);
std::unique_ptr<ArcSlave> make_arc_slave(const ExperimentConfig& cfg, double dt);

/// G_hat(q) of the arm model for an estimate; NaN when the estimate is not finite, so the
/// hold drops the gravity term (HoldController).
JointVec gravity_of_estimate(const ArmModel& model, const JointVec& q, const ParamVec& theta);

}  // namespace teleop
