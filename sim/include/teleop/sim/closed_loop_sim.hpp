#pragma once
// The whole closed loop in one process: the master side's and the slave side's loop cores (the
// same per-tick computation master_node and slave_node run) joined by the two delay channels
// that channel_shaper implements in the runtime. Deterministic for a seed, faster than real time.
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/sim/sim_channel.hpp"
#include "teleop/sim/stream_end_marker.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {

class ClosedLoopSim {
 public:
  using JVec = JointVec;
  /// `line`: kDelayLine runs both channels on DelayLine whatever the receiver policy (the
  /// reference tests compare the default with).
  explicit ClosedLoopSim(const ExperimentConfig& cfg, SimChannelLine line = SimChannelLine::kByPolicy);

  /// One control period at t = step_index * dt. Returns false once a state diverged (the
  /// simulator's rule); after any other fault (a joint limit: safe stop) the run goes on with
  /// the faulted side holding and sending nothing more, its peer holding (slave) or keeping the
  /// last estimate (master) from the end marker's arrival on, and ends with faulted() true.
  bool step();
  /// Run to the configured duration (or divergence), streaming decimated rows to `telemetry`
  /// (may be null) and calling `progress(t)` once per simulated second (may be empty).
  void run(TelemetryWriter* telemetry, const std::function<void(double)>& progress = {});

  /// Summary keys of both sides plus the run and channel keys, "safety": {master, slave} and
  /// faulted/fault; wall_s/realtime_factor are added by the caller that measured them.
  nlohmann::json summary() const;

  double t() const { return static_cast<double>(k_) * dt_; }
  std::uint64_t steps_done() const { return k_; }
  std::uint64_t total_steps() const { return n_steps_; }
  bool diverged() const { return !divergence_.empty(); }
  const std::string& divergence() const { return divergence_; }
  /// A side latched a fault (divergence included): teleop_sim exits with kExitFault.
  bool faulted() const { return diverged() || master_.faulted() || slave_.faulted(); }
  /// "" or the first side's fault message ("master: ..." / "slave: ...").
  std::string fault() const;
  /// The two loop cores, for tests that drive the stream state (set_input_stream) in process;
  /// the simulator's streams are live until a side's fault ends its stream, as in the nodes
  /// (StreamEndMarker).
  MasterLoopCore& master_core() { return master_; }
  SlaveLoopCore& slave_core() { return slave_; }
  const MasterLoopCore& master_core() const { return master_; }
  const SlaveLoopCore& slave_core() const { return slave_; }
  /// n and P of the arm model: the telemetry's per-joint and theta column counts.
  int joints() const { return rec_.joints(); }
  int params() const { return rec_.params(); }
  /// Both sides' columns of the last step (joined on demand: the loop itself writes telemetry
  /// from the two cores' rows by reference).
  const TelemetryRecord& last_record() const;

 private:
  ExperimentConfig cfg_;
  double dt_;
  std::uint64_t n_steps_, k_ = 0, decimation_;
  std::unique_ptr<SimulatedArm> master_arm_, slave_arm_;
  MasterLoopCore master_;
  SlaveLoopCore slave_;
  SimChannel<ForwardSample> fwd_;   // T1: q_m and the controller's forward fields
  SimChannel<BackwardSample> bwd_;  // T2: arc's theta_ext_hat, or the controller's backward fields
  RunningStats fwd_requested_, bwd_requested_;
  StreamEndMarker fwd_end_, bwd_end_;  // a faulted side's stream ends at its fault (stream_end_marker.hpp)
  const TelemetryRecord *mr_ = nullptr, *sr_ = nullptr;  // the cores' rows of the last step
  mutable TelemetryRecord rec_;                          // last_record(): both sides joined
  mutable bool rec_joined_ = true;
  std::string divergence_;
};

}  // namespace teleop
