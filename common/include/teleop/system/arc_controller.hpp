#pragma once
// controller.type arc: the thesis's scheme as a side controller (side_controller.hpp).
// ArcMaster: target impedance -> q_d and the adaptive robust law (§3.3, (3.12)); sends q_m.
// ArcSlave: reference filter, environment estimator and adaptive robust law (§3.4, §3.5, (3.28));
// sends theta_ext_hat.
#include "teleop/system/master_side.hpp"
#include "teleop/system/side_controller.hpp"
#include "teleop/system/slave_side.hpp"

namespace teleop {

class ArcMaster final : public MasterController {
 public:
  ArcMaster(const ExperimentConfig& cfg, double dt);
  JVec step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  void fill(const ArmState& arm, ForwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override;
  void record_frozen(const ArmState& arm, TelemetryRecord& rec) const override;
  const MasterSide& side() const { return side_; }

 private:
  MasterSide side_;
  MasterSide::PVec theta_good_;  // theta_m_hat of the last period that passed the checks (G_hat)
};

class ArcSlave final : public SlaveController {
 public:
  ArcSlave(const ExperimentConfig& cfg, double dt);
  JVec step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  void hold_step(const ArmState& arm, const JVec& q_hold, TelemetryRecord& rec) override;
  void set_applied_torque(const JVec& tau) override { side_.set_applied_torque(tau); }
  void fill(const ArmState& arm, BackwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override;
  const SlaveSide& side() const { return side_; }

 private:
  SlaveSide side_;
  SlaveSide::PVec theta_good_;  // theta_s_hat of the last period that passed the checks (G_hat)
};

/// G_hat(q) of the arm model for an estimate; NaN when the estimate is not finite, so the
/// hold drops the gravity term (HoldController).
JointVec gravity_of_estimate(const ArmModel& model, const JointVec& q, const ParamVec& theta);

}  // namespace teleop
