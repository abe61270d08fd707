#pragma once
// MasterLoopCore: one control period of the master side, used by master_node and by the
// in-process simulator (sim/src/closed_loop_sim.cpp): receive the backward sample (offer; arc:
// theta_ext_hat(t - T2)), read the arm, check it, check the sample in use, the controller's step
// (controller.type: arc = MasterSide, §3.3, 3.12; wave, hashemzadeh, tdpa: issue 7), check what it
// computed, saturate, write the actuator torque (arc: -tau_m, 2.15), record, report, advance the
// simulated plant. No DDS, no clocks: the node supplies k and arrivals.
//
// Safety (issue 6 §1, §2): a non-finite or out-of-bound value in the tick (arm state, received
// theta_ext_hat, target state, torque, estimate), a joint limit (safety.master.*) or a stale arm
// state latches a fault; from that tick on the actuators get the hold torque around the position
// at the fault, G_hat(q) + hold_kp (q_hold - q) - hold_kd qdot (zero if the state is not finite),
// and neither adaptation nor the target advance. Every command is saturated at
// safety.master.tau_max. Only an arm state that passed every check is sent as q_m (after a failed
// one, the last that passed, at rest: published_arm_state.hpp).
//
// Operator side when the backward stream ends or is lost (set_input_stream kEnded/kChannelLost):
// the target impedance keeps running with the last theta_ext_hat received, so the operator still
// moves the master freely and feels the last estimated environment; the core flags this as
// "estimate_stale" (a safety state with its transitions and tick count) until the stream is live
// again. Nothing else changes: the master arm is never held because the slave went away.
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/control/fault_hold_anchor.hpp"
#include "teleop/control/hold_controller.hpp"
#include "teleop/control/torque_limiter.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/delayed_input.hpp"
#include "teleop/system/input_status.hpp"
#include "teleop/system/link_sample.hpp"
#include "teleop/system/peer_epoch.hpp"
#include "teleop/system/published_arm_state.hpp"
#include "teleop/system/safety_supervisor.hpp"
#include "teleop/system/side_controller.hpp"
#include "teleop/system/start_position_check.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {

class MasterLoopCore {
 public:
  using JVec = JointVec;

  /// `arm` is read and written every tick; `sim_arm` (null for an external arm, or for simulated arms
  /// the caller advances itself: the simulator's SimulatedArm::advance_pair) is advanced by dt after
  /// each tick.
  MasterLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm);
  MasterLoopCore(const MasterLoopCore&) = delete;
  MasterLoopCore& operator=(const MasterLoopCore&) = delete;

  /// A backward sample sent at t_send (its nominal experiment time) has arrived;
  /// sample_delay = arrival - send (s). Returns true if it became the one in use.
  bool offer(double t_send, double sample_delay, const BackwardSample& s);
  /// The same, the sample written in place by fill(BackwardSample&) only if it is taken into use (the
  /// simulator's packed samples: a stale one is never unpacked).
  template <class Fill>
  bool offer_with(double t_send, double sample_delay, Fill&& fill) {
    return input_.offer_with(t_send, sample_delay, fill);
  }
  /// n arrivals the simulator's NewestDelayLine dropped at push, due now: stale (DelayedInput::count_stale).
  void count_stale(std::uint64_t n) { input_.count_stale(n); }
  /// arc's backward sample: theta_ext_hat only.
  bool offer(double t_send, double sample_delay, const EnvVec& theta_ext_hat);
  /// Tick k, t = k dt. Returns the row (master columns filled; the slave's stay NaN).
  const TelemetryRecord& tick(std::uint64_t k);
  /// The state of the backward stream, set by the node before tick k whenever it changes
  /// (idempotent). kEnded / kChannelLost: estimate_stale; kLive: normal. `reason` is copied.
  void set_input_stream(double t, InputStream s, const char* reason);
  /// The reason of kEnded at the backward stream's end marker (the node and the simulator alike).
  static constexpr const char* kInputEndedReason = "slave stream ended (end-of-stream marker)";

  /// Before the first tick of a restart into the running experiment (--join, master_node/README.md):
  /// the first arm state that passes the checks is not compared with master.q0; the scheme starts
  /// from it at rest instead (MasterController::start_from: arc's target impedance).
  void join();

  double dt() const { return dt_; }
  /// q_m as sent: measured at the last tick, or the last measurement that passed every check.
  const JVec& q_m() const { return out_.q; }
  /// What the master sends after the last tick (q_m and the controller's fields), if has_out().
  const ForwardSample& out() const { return out_; }
  /// False until an arm state has passed every check: until then there is no sample to send.
  bool has_out() const { return published_.known(); }
  ControllerType controller_type() const { return type_; }
  const MasterController& controller() const { return *ctrl_; }
  /// Divergence (the simulator's rule: non-finite or above run.divergence_bound): the run stops.
  bool diverged() const { return safety_.diverged(); }
  const std::string& divergence() const { return safety_.diverged() ? safety_.fault() : kNoFault; }
  /// Any latched fault (divergence, joint limit, stale arm state): the run ends with kExitFault.
  bool faulted() const { return safety_.faulted(); }
  const std::string& fault() const { return safety_.fault(); }
  /// estimate_stale or fault.
  bool in_safe_mode() const { return safety_.state() != SafetyState::kNormal; }
  bool estimate_stale() const { return safety_.state() == SafetyState::kEstimateStale; }
  InputStream input_stream() const { return stream_; }
  std::uint64_t transitions() const { return safety_.transitions(); }
  const SafetyTransition& last_transition() const { return safety_.last_transition(); }
  const SafetySupervisor& safety() const { return safety_; }
  const TorqueLimiter& limiter() const { return limiter_; }
  const LatestSampleReceiver<BackwardSample>& receiver() const { return input_.receiver(); }
  const RunningStats& sample_delay() const { return input_.sample_delay(); }
  /// The supervisor's keys plus stream, estimate_stale_ticks, saturated_ticks, tau_max.
  nlohmann::json safety_json() const;
  /// MasterReport keys (delay_bwd with effective and per-sample delays, dropped_stale) and "safety".
  nlohmann::json report_json() const;

 private:
  static const std::string kNoFault;
  static const ArmStateNames kArmStateNames;  // the measured values in fault messages
  JVec track(double t, const ArmState& ms);  // normal mode: the controller's step and the checks
  JVec fault_torque(const ArmState& ms);     // the fault hold around the last position that passed
  void record(double t, const ArmState& ms, const JVec& tau_actuator, const JVec& tau_applied);

  double bound_;  // run.divergence_bound
  double dt_;
  int n_;  // the arm model's joints: every per-joint vector below has n_ entries
  ArmDriver& arm_;
  SimulatedArm* sim_arm_;
  ControllerType type_;
  std::unique_ptr<MasterController> ctrl_;
  DelayedInput<BackwardSample> input_;
  MasterReport report_;
  TelemetryRecord rec_;
  ForwardSample out_;
  double energy_ = 0.0;  // E_m
  // safety
  ArmStateLimits limits_;  // safety.master, run.divergence_bound, safety.driver_deadline_periods
  TorqueLimiter limiter_;
  HoldController hold_;
  SafetySupervisor safety_;
  InputStream stream_ = InputStream::kLive;
  std::uint64_t rx_checked_ = 0;  // the receiver's accepted() when the sample in use passed its checks
  std::uint64_t stale_ticks_ = 0;
  FaultHoldAnchor fault_anchor_;  // the fault hold's position
  StartPositionCheck start_;      // the first state near master.q0 (safety.start_tolerance_rad)
  bool join_pending_ = false;     // --join: the scheme starts from the first state that passes
  bool join_epoch_pending_ = false;  // --join: the first tick starts the received stream's epoch wait
  PeerEpoch epoch_;               // the received stream's incarnation (tdpa's energy observers, arc's estimate blend)
  PublishedArmState published_;   // the arm state out_ is filled from
};

}  // namespace teleop
