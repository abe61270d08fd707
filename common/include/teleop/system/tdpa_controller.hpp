#pragma once
// Time-domain passivity approach on the delayed two-port of a position-force teleoperator
// (Ryu, Kwon, Hannaford, IEEE TRA 2004; TDPN: Ryu, Artigas, Preusche, Mechatronics 2010; Artigas
// et al., IROS 2010 for the drift term; docs/controllers/tdpa.md). The observed two-port is the
// channel: its master port is the master arm (effort F_m, the force the operator feels, velocity
// qdot_m: impedance causality, series PC), its slave port the velocity channel's output into the
// slave's PD coupling (velocity v_r of the coupling's reference q_r, effort F_s: admittance
// causality, parallel PC). The PD between q_r and q_s is a passive spring-damper outside it.
// Each side keeps its port's E^in / E^out (port_energy.hpp) and sends E^in; its passivity
// controller (passivity_controller.hpp) keeps its E^out within the other side's received E^in.
#include <cstdint>

#include "teleop/control/energy_epoch.hpp"
#include "teleop/control/passivity_controller.hpp"
#include "teleop/control/port_energy.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/system/side_controller.hpp"

namespace teleop {

class TdpaMaster final : public MasterController {
 public:
  TdpaMaster(const ExperimentConfig& cfg, double dt);
  /// The actuator torque -tau_m, tau_m = F_m - G(q_m), F_m = F_s(received) + alpha_m qdot_m;
  /// writes tau_fb = F_m.
  JVec step(const ArmState& arm, const BackwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  /// qdot = qdot_m, energy = E_m^in (q set by the core).
  void fill(const ArmState& arm, ForwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override { return gravity_(q); }
  /// E_s^in stops counting, E_m^out counts from here (control/energy_epoch.hpp).
  void peer_epoch_ended() override { epoch_.suspend(energy_.out()); }
  /// E_s^in counts from its value in rx.
  void peer_epoch_begins(const BackwardSample& rx, EpochCause) override { epoch_.begin(rx.energy); }

  const PortEnergy& energy() const { return energy_; }
  /// W_m = E_s^in(received) - E_m^out before this period, both within the epoch (energy_epoch.hpp)
  const JVec& observed() const { return observed_; }
  const JVec& alpha() const { return alpha_; }
  std::uint64_t saturated() const { return saturated_; }  ///< joint-periods where alpha hit alpha_max

 private:
  NominalGravity gravity_;
  JVec damping_;  // controller.tdpa.master_damping
  PassivityController pc_;
  PortEnergy energy_;
  EnergyEpoch epoch_;
  JVec e_prev_, q_prev_;
  JVec observed_, alpha_;
  std::uint64_t saturated_ = 0;
  bool connected_ = false;  ///< e_prev_ was applied over the period that ends now
};

class TdpaSlave final : public SlaveController {
 public:
  TdpaSlave(const ExperimentConfig& cfg, double dt);
  /// v_d = qdot_m + (K_p / K_d)(q_m - q_r) from the received motion, v_r = lambda v_d (parallel PC),
  /// F_s = K_p (q_r - q_s) + K_d (v_r - qdot_s), tau_s = F_s + G(q_s), q_r advanced by v_r dt.
  /// Before the first sample v_d = 0: the coupling holds q_s at its start.
  JVec step(const ArmState& arm, const ForwardSample* rx, TickChecks& checks, TelemetryRecord& rec) override;
  /// The reference waits at q_hold (the coupling at rest there); no work is booked in a hold.
  void hold_step(const ArmState& arm, const JVec& q_hold, TelemetryRecord& rec) override;
  /// effort = F_s, energy = E_s^in, q, qdot = q_s, qdot_s.
  void fill(const ArmState& arm, BackwardSample& out) const override;
  JVec gravity_hat(const JVec& q) const override { return gravity_(q); }
  /// E_m^in stops counting, E_s^out counts from here (control/energy_epoch.hpp).
  void peer_epoch_ended() override { epoch_.suspend(energy_.out()); }
  /// E_m^in counts from its value in rx.
  void peer_epoch_begins(const ForwardSample& rx, EpochCause) override { epoch_.begin(rx.energy); }

  const PortEnergy& energy() const { return energy_; }
  /// W_s = E_m^in(received) - E_s^out before this period, both within the epoch (energy_epoch.hpp)
  const JVec& observed() const { return observed_; }
  const JVec& reference() const { return q_r_; }      ///< q_r, advanced to the end of the period
  const JVec& lambda() const { return lambda_; }

 private:
  JVec kp_, kd_, drift_;
  NominalGravity gravity_;
  ParallelPassivityController pc_;
  PortEnergy energy_;
  EnergyEpoch epoch_;
  JVec q_r_, f_s_;
  JVec observed_, lambda_;
  double dt_;
  bool started_ = false;  ///< q_r_ has been set from a measured q_s
};

}  // namespace teleop
