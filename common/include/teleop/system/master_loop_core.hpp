#pragma once
// MasterLoopCore: one control period of the master side, used by master_node and by the
// in-process simulator (sim/src/closed_loop_sim.cpp): receive theta_ext_hat(t - T2) (offer), read the
// arm, MasterSide::step (3.12), write the actuator torque -tau_m (2.15), record, report, check
// divergence, advance the simulated plant. No DDS, no clocks: the node supplies k and arrivals.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/delayed_input.hpp"
#include "teleop/system/master_side.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {

class MasterLoopCore {
 public:
  using JVec = Vec<kArmJoints>;

  /// `arm` is read and written every tick; `sim_arm` (null for an external arm) is advanced by
  /// dt after each tick, as the simulator does.
  MasterLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm);

  /// An estimate theta_ext_hat sent at t_send (its nominal experiment time) has arrived;
  /// sample_delay = arrival - send (s). Returns true if it became the one in use.
  bool offer(double t_send, double sample_delay, const EnvVec& theta_ext_hat);
  /// Tick k, t = k dt. Returns the row (master columns filled; the slave's stay NaN).
  const TelemetryRecord& tick(std::uint64_t k);

  double dt() const { return dt_; }
  const JVec& q_m() const { return q_m_; }  ///< measured at the last tick: what the node sends
  bool diverged() const { return !divergence_.empty(); }
  const std::string& divergence() const { return divergence_; }
  const LatestSampleReceiver<EnvVec>& receiver() const { return input_.receiver(); }
  const RunningStats& sample_delay() const { return input_.sample_delay(); }
  /// MasterReport keys (delay_bwd with effective and per-sample delays, dropped_stale).
  nlohmann::json report_json() const;

 private:
  void check_divergence(const ArmState& ms);

  double bound_;  // run.divergence_bound
  double dt_;
  ArmDriver& arm_;
  SimulatedArm* sim_arm_;
  MasterSide side_;
  DelayedInput<EnvVec> input_;
  MasterReport report_;
  TelemetryRecord rec_;
  JVec q_m_ = JVec::Zero();
  std::string divergence_;
};

}  // namespace teleop
