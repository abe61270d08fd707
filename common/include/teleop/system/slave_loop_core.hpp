#pragma once
// SlaveLoopCore: one control period of the slave side, used by slave_node and by the simulator
// (sim/src/closed_loop_sim.cpp): receive q_m(t - T1) (offer), read the arm, SlaveSide::step
// (reference filter, estimator 3.38 - 3.44, controller 3.28), write tau_s, record, report, check
// divergence, advance the simulated plant. No DDS, no clocks.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/delayed_input.hpp"
#include "teleop/system/slave_side.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {

class SlaveLoopCore {
 public:
  using JVec = Vec<kArmJoints>;

  SlaveLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm);

  /// q_m sent at t_send (nominal experiment time) has arrived; sample_delay = arrival - send.
  bool offer(double t_send, double sample_delay, const JVec& q_m);
  /// Tick k, t = k dt. Returns the row (slave columns filled; the master's stay NaN).
  const TelemetryRecord& tick(std::uint64_t k);

  double dt() const { return dt_; }
  /// theta_ext_hat after the last tick (3.38): what the node sends back.
  const EnvVec& theta_ext_hat() const { return side_.theta_ext_hat(); }
  bool diverged() const { return !divergence_.empty(); }
  const std::string& divergence() const { return divergence_; }
  const LatestSampleReceiver<JVec>& receiver() const { return input_.receiver(); }
  const RunningStats& sample_delay() const { return input_.sample_delay(); }
  /// SlaveReport keys (delay_fwd with effective and per-sample delays, dropped_stale).
  nlohmann::json report_json() const;

 private:
  void check_divergence(const ArmState& ss);

  double bound_;  // run.divergence_bound
  double dt_;
  ArmDriver& arm_;
  SimulatedArm* sim_arm_;
  SlaveSide side_;
  DelayedInput<JVec> input_;
  SlaveReport report_;
  TelemetryRecord rec_;
  std::string divergence_;
};

}  // namespace teleop
