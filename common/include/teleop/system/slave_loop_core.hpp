#pragma once
// SlaveLoopCore: one control period of the slave side, used by slave_node and by the simulator
// (sim/src/closed_loop_sim.cpp): receive the forward sample (offer; q_m(t - T1) and the scheme's
// fields), read the arm, check it, check the sample in use, the controller's step (controller.type:
// arc = SlaveSide: reference filter, estimator 3.38 - 3.44, controller 3.28; wave, hashemzadeh,
// tdpa: issue 7), check what it computed, saturate, write tau_s, record, report, advance the
// simulated plant. No DDS, no clocks. e_ps = q_s - q_m(t - T1) is recorded the same way for every
// controller (the received q_m travels in every scheme's forward sample).
//
// Safety (issue 6 §1, §2): a non-finite or out-of-bound value in the tick (arm state, received
// q_m, filter, estimates, torque), a joint limit (safety.slave.q_min/q_max/qdot_max) or a stale
// arm state latches a fault; from that tick on the arm gets the hold torque around the position
// at the fault, G_hat(q) + hold_kp (q_hold - q) - hold_kd qdot (zero if the state is not finite),
// and nothing adapts any more. When the input stream ends or is lost (set_input_stream) the slave
// holds the same way with adaptation and estimator frozen (the theta_ext_hat it sends back is the
// frozen one); once the stream is live again and a new sample has been accepted, it tracks again
// with the filter input ramped from the held position to the received one over safety.ramp_s.
// A sample taken into use that is not continuous with the one before it (refused samples came
// between them, or its t_exp is more than safety.reference_gap_s newer than any tracked since the
// last hold: a hole in the stream) does not step the reference: the offset is faded out over
// safety.ramp_s (ReferenceStepFade).
// Every command is saturated at safety.slave.tau_max. Only an arm state that passed every check
// is sent as q_s, qdot_s (after a failed one, the last that passed, at rest: published_arm_state.hpp).
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/control/fault_hold_anchor.hpp"
#include "teleop/control/hold_controller.hpp"
#include "teleop/control/reference_ramp.hpp"
#include "teleop/control/reference_step_fade.hpp"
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

class SlaveLoopCore {
 public:
  using JVec = JointVec;

  /// As MasterLoopCore's: `sim_arm` (null for an external arm, or for one the caller advances) is
  /// advanced by dt after each tick.
  SlaveLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm);
  SlaveLoopCore(const SlaveLoopCore&) = delete;
  SlaveLoopCore& operator=(const SlaveLoopCore&) = delete;

  /// A forward sample sent at t_send (nominal experiment time) has arrived; sample_delay = arrival - send.
  bool offer(double t_send, double sample_delay, const ForwardSample& s);
  /// The same, the sample written in place by fill(ForwardSample&) only if it is taken into use (the
  /// simulator's packed samples: a stale one is never unpacked).
  template <class Fill>
  bool offer_with(double t_send, double sample_delay, Fill&& fill) {
    return input_.offer_with(t_send, sample_delay, fill);
  }
  /// n arrivals the simulator's NewestDelayLine dropped at push, due now: stale (DelayedInput::count_stale).
  void count_stale(std::uint64_t n) { input_.count_stale(n); }
  /// The wire checks refused forward samples since the last one offered (the node's
  /// runtime::Arrival::after_refusal, before offering the next): the next sample taken into use is
  /// not continuous with the one in use, and its step is faded out (ReferenceStepFade).
  void input_refused() { refused_pending_ = true; }
  /// arc's forward sample: q_m only.
  bool offer(double t_send, double sample_delay, const JVec& q_m);
  /// Tick k, t = k dt. Returns the row (slave columns filled; the master's stay NaN).
  const TelemetryRecord& tick(std::uint64_t k);
  /// The state of the forward stream, set by the node before tick k whenever it changes
  /// (idempotent). kEnded / kChannelLost: safe hold; kLive: back to tracking after the next
  /// accepted sample. `reason` is copied (up to 95 characters). t = experiment time.
  void set_input_stream(double t, InputStream s, const char* reason);
  /// The reason of kEnded at the forward stream's end marker (the node and the simulator alike).
  static constexpr const char* kInputEndedReason = "master stream ended (end-of-stream marker)";

  /// Before the first tick of a restart into the running experiment (--join, master_node/README.md):
  /// the first arm state is not compared with master.q0; from the first tick the slave holds where
  /// the arm is (safe hold, adaptation and estimator frozen) until a q_m is accepted, then ramps its
  /// reference from there to the received q_m over safety.ramp_s, as after a stream's return.
  void join();

  double dt() const { return dt_; }
  /// What the slave sends after the last tick (arc: theta_ext_hat, frozen in safe mode; q_s, qdot_s
  /// only from an arm state that passed every check), if has_out().
  const BackwardSample& out() const { return out_; }
  /// False until an arm state has passed every check: until then there is no sample to send.
  bool has_out() const { return published_.known(); }
  /// arc: theta_ext_hat after the last tick (3.38).
  const EnvVec& theta_ext_hat() const { return out_.theta_ext; }
  ControllerType controller_type() const { return type_; }
  const SlaveController& controller() const { return *ctrl_; }
  /// The reference-filter input of the last tick: q_m(t - T1), the ramp towards it, or the hold.
  const JVec& reference_input() const { return q_ref_; }
  /// Divergence (the simulator's rule: non-finite or above run.divergence_bound): the run stops.
  bool diverged() const { return safety_.diverged(); }
  const std::string& divergence() const { return safety_.diverged() ? safety_.fault() : kNoFault; }
  /// Any latched fault (divergence, joint limit, stale arm state): the run ends with kExitFault.
  bool faulted() const { return safety_.faulted(); }
  const std::string& fault() const { return safety_.fault(); }
  bool in_safe_mode() const { return safety_.state() != SafetyState::kNormal; }
  InputStream input_stream() const { return stream_; }
  std::uint64_t transitions() const { return safety_.transitions(); }
  const SafetyTransition& last_transition() const { return safety_.last_transition(); }
  const SafetySupervisor& safety() const { return safety_; }
  const TorqueLimiter& limiter() const { return limiter_; }
  const LatestSampleReceiver<ForwardSample>& receiver() const { return input_.receiver(); }
  const RunningStats& sample_delay() const { return input_.sample_delay(); }
  /// Samples taken into use whose step was faded out, after refusals and after a gap in t_exp.
  std::uint64_t fades_after_refusal() const { return fades_after_refusal_; }
  std::uint64_t fades_after_gap() const { return fades_after_gap_; }
  /// When the last fade began (0 before the first).
  double last_fade_t() const { return last_fade_t_; }
  /// The supervisor's keys plus stream, saturated_ticks, tau_max, ramp_active, reference_fades.
  nlohmann::json safety_json() const;
  /// SlaveReport keys (delay_fwd with effective and per-sample delays, dropped_stale) and "safety".
  nlohmann::json report_json() const;

 private:
  static const std::string kNoFault;
  static const ArmStateNames kArmStateNames;  // the measured values in fault messages
  JVec track(double t, const ArmState& ss);  // normal mode: the controller's step and the checks
  JVec safe_hold_torque(const ArmState& ss);  // safe hold (input stream ended or lost), adaptation frozen
  JVec fault_torque(const ArmState& ss);      // the fault hold around the last position that passed
  void begin_sample(double t, const JVec& x);  // a new sample in use (input x): fade its step if not continuous
  void end_tracking();                         // entering a hold: the next sample comes with the ramp
  void record(double t, const ArmState& ss, const JVec& tau_cmd, const JVec& tau_applied);

  double bound_;  // run.divergence_bound
  double dt_;
  int n_;  // the arm model's joints: every per-joint vector below has n_ entries
  ArmDriver& arm_;
  SimulatedArm* sim_arm_;
  ControllerType type_;
  std::unique_ptr<SlaveController> ctrl_;
  JVec q_m0_;                            // the reference before the first sample: master.q0
  DelayedInput<ForwardSample> input_;
  SlaveReport report_;
  TelemetryRecord rec_;
  BackwardSample out_;
  double energy_ = 0.0;                  // E_s
  // safety
  ArmStateLimits limits_;                // safety.slave, run.divergence_bound, driver deadline
  JVec q_m_min_, q_m_max_;               // safety.master: the range of a received q_m
  TorqueLimiter limiter_;
  HoldController hold_;
  ReferenceRamp ramp_;
  SafetySupervisor safety_;
  InputStream stream_ = InputStream::kLive;
  std::uint64_t rx_checked_ = 0;  // the receiver's accepted() when the sample in use passed its checks
  bool resume_pending_ = false;          // live again: leave the hold at the next accepted sample
  std::uint64_t accepted_at_resume_ = 0;
  std::array<char, 96> resume_reason_{};
  bool hold_set_ = false;
  FaultHoldAnchor fault_anchor_;  // the fault hold's position
  StartPositionCheck start_;      // the first state near master.q0 (safety.start_tolerance_rad)
  bool join_pending_ = false;     // --join: the first tick enters the hold where the arm is
  PeerEpoch epoch_;               // the received stream's incarnation (tdpa's energy observers, arc's estimate blend)
  PublishedArmState published_;   // the arm state out_'s q_s, qdot_s are filled from
  JVec q_hold_, q_ref_;
  ForwardSample ramp_ref_;  // the sample in use with q on the ramp or the fade (while one runs)
  // A sample not continuous with the one before it. Last: in the middle these members shifted the
  // hot ones' layout, and a closed-loop step took 17 % longer (BM_ClosedLoopStep 650 against 555 ns).
  ReferenceStepFade fade_;               // a sample not continuous with the one before it
  double gap_s_;                         // safety.reference_gap_s
  bool refused_pending_ = false;         // refused samples since the one in use (input_refused)
  bool has_in_use_ = false;              // a sample was tracked since the last hold
  double newest_stamp_ = 0.0;            // the newest t_exp tracked since then
  std::uint64_t in_use_accepted_ = 0;    // the receiver's accepted() when it came into use
  std::uint64_t fades_after_refusal_ = 0, fades_after_gap_ = 0;
  double gap_max_s_ = 0.0;               // the largest advance of that newest t_exp by one sample
  double last_fade_t_ = 0.0;             // when the last fade started
  double fade_offset_max_ = 0.0;         // the largest |r_prev - x(t0)| on any joint of any fade (rad)
};

}  // namespace teleop
