#pragma once
// Wave-variable teleoperation (§6.1) behind the loop cores' interface: WaveMaster encodes u_m
// from qdot_m and the received v_m and applies -F_m to its arm (the operator feels F_m);
// WaveSlave decodes u_s into a velocity command tracked by a local velocity loop and returns v_s.
// On the two_link plant both sides add G(q) of the nominal arm (controller.wave.gravity_compensation).
#include "teleop/control/wave_transform.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/system/side_controller.hpp"

namespace teleop {


class WaveMaster final : public MasterController {
 public:
  WaveMaster(const ExperimentConfig& cfg, double dt);
  JVec step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  /// Sends u_m of this period's step; zero in a period without a step (fault hold): nothing is
  /// put into the channel while the master does not track.
  void fill(const ArmState& arm, ForwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override { return gravity_(q); }

  /// The port's last output (F_m, u_m) and the velocity it was computed from, for energy checks.
  const WaveMasterPort::Output& port() const { return out_; }
  const JVec& port_velocity() const { return qdot_; }

 private:
  WaveMasterPort port_;
  NominalGravity gravity_;
  WaveMasterPort::Output out_;
  JVec qdot_;
  mutable bool stepped_ = false;
};

class WaveSlave final : public SlaveController {
 public:
  WaveSlave(const ExperimentConfig& cfg, double dt);
  JVec step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  /// Safe hold: the port stops tracking and terminates the channel with its impedance (v_s = 0).
  void hold_step(const ArmState& arm, const JVec& q_hold, TelemetryRecord& rec) override;
  void fill(const ArmState& arm, BackwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override { return gravity_(q); }

  /// The port's last output (qdot_sd, F_s, v_s), for energy checks (zero after a hold period).
  const WaveSlavePort::Output& port() const { return out_; }

 private:
  WaveSlavePort port_;
  NominalGravity gravity_;
  WaveSlavePort::Output out_;
};

}  // namespace teleop
