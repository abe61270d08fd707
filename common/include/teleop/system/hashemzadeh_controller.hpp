#pragma once
// controller.type = hashemzadeh: the adaptive controller of §6.2 (6.11)-(6.14) on each side, as the
// loop cores see it. Each side tracks the delayed position and velocity of the other (6.12), (6.14);
// the master sends (q_m, qdot_m), the slave (q_s, qdot_s) (link_sample.hpp). edot_p is formed from
// the received velocity, edot_p = e_v (the (1 - Tdot) factor taken as 1; docs/controllers/hashemzadeh.md).
#include "teleop/control/hashemzadeh_law.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/system/side_controller.hpp"

namespace teleop {

/// The law's parameters of one side from controller.hashemzadeh (gamma: gamma_m or gamma_s).
HashemzadehLaw::Params hashemzadeh_params(const HashemzadehConfig& c,
                                                                  const ParamList& gamma);

/// The errors of (6.12), (6.14) of one side from its measured state and the remote sample in use.
HashemzadehLaw::Errors hashemzadeh_errors(const ArmState& arm, const JointVec& q_r,
                                                                  const JointVec& qdot_r);

class HashemzadehMaster final : public MasterController {
 public:
  HashemzadehMaster(const ExperimentConfig& cfg, double dt);
  /// -tau_m, tau_m = u (6.11). rx: the slave's (q_s, qdot_s)(t - T2), or the slave's configured
  /// initial state before the first arrives. Columns: q_d = q_s(t - T2) (the master's reference),
  /// e_pm = q_m - q_d (the project's sign: -(6.12)), theta_m_hat, tau_fb; theta_ext_rx NaN.
  JVec step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  void fill(const ArmState& arm, ForwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override;
  /// --join: the reference before the first q_s is the measured q_m at rest (not slave.q0).
  void start_from(const ArmState& arm) override;

  const ParamVec& theta_m_hat() const { return law_.theta_hat(); }
  /// What the operator is made to feel: tau_m + G(q_m) with the nominal arm's gravity, the part
  /// of the master's command beyond holding the arm up (= tau_hum - M qddot_m - C qdot_m by (6.10)).
  const JVec& tau_fb() const { return tau_fb_; }

 private:
  double dt_;
  ArmModel model_;
  ArmData data_;
  HashemzadehLaw law_;
  JVec q_r0_, qdot_r0_;
  ParamVec theta_nominal_, theta_good_;
  JVec tau_fb_;
  JVec qdot_last_;  // the last finite measured qdot_m, sent when a reading is not finite
};

class HashemzadehSlave final : public SlaveController {
 public:
  HashemzadehSlave(const ExperimentConfig& cfg, double dt);
  /// tau_s = -u (6.11). rx: (reference, qdot_m(t - T1)), or the master's configured initial state
  /// before the first arrives. Columns: theta_s_hat; tau_ext_hat and theta_ext_hat NaN.
  JVec step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  /// Adaptation frozen; the law keeps no other state, so it resumes from wherever the arm is.
  void hold_step(const ArmState& arm, const JVec& q_hold, TelemetryRecord& rec) override;
  void fill(const ArmState& arm, BackwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override;

  const ParamVec& theta_s_hat() const { return law_.theta_hat(); }

 private:
  void record(TelemetryRecord& rec) const;
  double dt_;
  ArmModel model_;
  ArmData data_;
  HashemzadehLaw law_;
  JVec q_r0_, qdot_r0_;
  ParamVec theta_good_;
  JVec q_last_, qdot_last_;  // the last finite measured state, sent when a reading is not finite
};

}  // namespace teleop
