#pragma once
// The whole closed loop in one process: master arm + master side, forward delay channel, slave arm +
// slave side, backward delay channel. Deterministic for a seed, as fast as the CPU allows.
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/delay/receiver.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/master_side.hpp"
#include "teleop/system/slave_side.hpp"

namespace teleop {

class ClosedLoopSim {
 public:
  using JVec = Vec<kArmJoints>;
  explicit ClosedLoopSim(const ExperimentConfig& cfg);

  /// One control period at t = step_index * dt. Returns false once a state diverged.
  bool step();
  /// Run to the configured duration (or divergence), streaming decimated rows to `telemetry`
  /// (may be null) and calling `progress(t)` about once per simulated second (may be empty).
  void run(TelemetryWriter* telemetry, const std::function<void(double)>& progress = {});

  /// Summary keys of the issue (per-side keys plus run keys); wall_s/realtime_factor are added by
  /// the caller that measured them.
  nlohmann::json summary() const;

  double t() const { return static_cast<double>(k_) * dt_; }
  std::uint64_t steps_done() const { return k_; }
  std::uint64_t total_steps() const { return n_steps_; }
  bool diverged() const { return !divergence_.empty(); }
  const std::string& divergence() const { return divergence_; }
  const TelemetryRecord& last_record() const { return rec_; }

 private:
  void check_divergence(const ArmState& ms, const ArmState& ss);

  ExperimentConfig cfg_;
  double dt_;
  std::uint64_t n_steps_, k_ = 0, decimation_;
  std::unique_ptr<SimulatedArm> master_arm_, slave_arm_;
  MasterSide master_;
  SlaveSide slave_;
  DelayLine<JVec> fwd_;    // q_m, T1
  DelayLine<EnvVec> bwd_;  // theta_ext_hat, T2
  LatestSampleReceiver<JVec> fwd_rx_;
  LatestSampleReceiver<EnvVec> bwd_rx_;
  double fwd_last_sample_delay_ = TelemetryRecord::kNaN, bwd_last_sample_delay_ = TelemetryRecord::kNaN;
  MasterReport master_report_;
  SlaveReport slave_report_;
  TelemetryRecord rec_;
  std::string divergence_;
};

}  // namespace teleop
