#include "teleop/system/master_loop_core.hpp"

#include <cmath>

#include "actuator_power.hpp"
#include "teleop/report/row_columns.hpp"
#include "teleop/system/controller_factory.hpp"
#include "teleop/util/array_eigen.hpp"

namespace teleop {

const std::string MasterLoopCore::kNoFault;
const ArmStateNames MasterLoopCore::kArmStateNames{"q_m", "qdot_m", "tau_hum"};

MasterLoopCore::MasterLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm)
    : bound_(cfg.run.divergence_bound),
      dt_(1.0 / cfg.run.rate_hz),
      n_(experiment_joints(cfg)),
      arm_(arm),
      sim_arm_(sim_arm),
      type_(cfg.controller.type),
      ctrl_(make_master_controller(cfg, dt_)),
      input_(cfg.channel.policy),
      report_(cfg.run, n_),
      rec_(n_, arm_model(cfg.arm).base_params()),
      out_(n_),
      limits_(ArmStateLimits::from(cfg.safety.master, cfg)),
      limiter_(to_joint_vec(cfg.safety.master.tau_max), to_joint_vec(cfg.safety.master.tau_rate_max),
               cfg.safety.master.limit_rate, dt_, cfg.safety.master.tau_cutoff_hz),
      hold_(to_joint_vec(cfg.safety.hold_kp), to_joint_vec(cfg.safety.hold_kd), cfg.run.divergence_bound),
      safety_(cfg.safety.fault_log_ticks, TelemetrySide::kMaster, dt_, n_, rec_.params()),
      start_("q_m_start", to_joint_vec(cfg.master.q0), cfg.safety.start_tolerance_rad),
      published_(n_) {}

bool MasterLoopCore::offer(double t_send, double sample_delay, const BackwardSample& s) {
  return input_.offer(t_send, sample_delay, s);
}

bool MasterLoopCore::offer(double t_send, double sample_delay, const EnvVec& theta_ext_hat) {
  BackwardSample s(n_);
  s.theta_ext = theta_ext_hat;
  return offer(t_send, sample_delay, s);
}

void MasterLoopCore::join() {
  start_.skip();
  join_pending_ = true;
  join_epoch_pending_ = true;
}

void MasterLoopCore::set_input_stream(double t, InputStream s, const char* reason) {
  if (s == stream_) return;
  stream_ = s;
  if (s == InputStream::kEnded) {  // a new sender may follow: its bookkeeping starts again (peer_epoch.hpp)
    epoch_.peer_ended(input_.receiver().accepted());
    ctrl_->peer_epoch_ended();
  }
  safety_.transition(t, s == InputStream::kLive ? SafetyState::kNormal : SafetyState::kEstimateStale, reason);
}

MasterLoopCore::JVec MasterLoopCore::track(double t, const ArmState& ms) {
  const BackwardSample* rx = input_.current();
  // Every field of the sample in use (those a scheme does not send are zero), once per accepted
  // sample: one that passed stays good (the bounds are fixed), a bad one latches at its first tick.
  const std::uint64_t accepted = input_.receiver().accepted();
  if (rx && accepted != rx_checked_ && (safety_.check_finite_bound(t, "theta_ext_rx", rx->theta_ext, bound_) ||
             safety_.check_finite_bound(t, "q_s_rx", rx->q, bound_) ||
             safety_.check_finite_bound(t, "qdot_s_rx", rx->qdot, bound_) ||
             safety_.check_finite_bound(t, "v_m", rx->w, bound_) ||
             safety_.check_finite_bound(t, "F_s_rx", rx->effort, bound_) ||
             safety_.check_finite_bound(t, "E_s_rx", rx->energy, bound_)))
    return JVec::Zero(n_);
  rx_checked_ = accepted;
  if (rx && epoch_.begins(input_.receiver())) ctrl_->peer_epoch_begins(*rx, epoch_.cause());
  TickChecks checks(safety_, t, bound_);
  return ctrl_->step(ms, rx, checks, rec_);
}

MasterLoopCore::JVec MasterLoopCore::fault_torque(const ArmState& ms) {
  // From the faulting tick on: hold at the last position that passed the checks (zero torque while
  // there is none, or for a reading nothing can be computed from).
  const JVec* q_hold = fault_anchor_.hold(published_.last_passed_q());
  if (!q_hold) return JVec::Zero(n_);
  return hold_.torque(ms.q, ms.qdot, *q_hold, ctrl_->gravity_hat(ms.q));
}

const TelemetryRecord& MasterLoopCore::tick(std::uint64_t k) {
  const double t = static_cast<double>(k) * dt_;
  const ArmState ms = arm_.read();
  const bool passed = !safety_.check_arm_state(t, ms, limits_, kArmStateNames);
  published_.observe(ms, passed);
  if (join_epoch_pending_) {  // --join: what was received so far may be the predecessor's (peer_epoch.hpp)
    join_epoch_pending_ = false;
    epoch_.joined(t, input_.receiver().accepted());
    ctrl_->peer_epoch_ended();
  }
  if (passed && join_pending_) {  // --join: the target starts where the arm is, at rest
    ctrl_->start_from(ms);
    join_pending_ = false;
  }
  if (passed) start_.check(safety_, t, ms.q);  // the first state: near master.q0, else a fault hold where it is
  // Not faulted here: this tick's arm state passed every check (finite q, qdot).
  const bool state_ok = !safety_.faulted();
  JVec tau_act = state_ok ? track(t, ms) : fault_torque(ms);
  if (state_ok && safety_.faulted()) tau_act = fault_torque(ms);  // track latched a fault
  if (safety_.state() == SafetyState::kEstimateStale) ++stale_ticks_;
  const bool withheld = safety_.withhold_command(ms, limits_);  // a stale state: no command at all
  // safety.master.tau_max, tau_rate_max; a withheld tick writes nothing: the next has no last to step from
  if (withheld) limiter_.no_command();
  const JVec tau_applied = withheld ? JVec::Zero(n_) : limiter_.limit(tau_act);
  if (!withheld) arm_.write(tau_applied);
  set_column(out_.q, published_.state().q);  // q_m: only a state that passed (published_arm_state.hpp)
  ctrl_->fill(published_.state(), out_);
  if (double power; system_detail::finite_power(tau_applied, ms.qdot, power)) energy_ += power * dt_;
  record(t, ms, tau_act, tau_applied);
  if (sim_arm_) sim_arm_->advance(dt_);
  return rec_;
}

void MasterLoopCore::record(double t, const ArmState& ms, const JVec& tau_act, const JVec& tau_applied) {
  rec_.t = t;
  if (safety_.faulted()) ctrl_->record_frozen(ms, rec_);  // e.g. arc's target, frozen where it was
  set_column(rec_.q_m, ms.q);
  set_column(rec_.qdot_m, ms.qdot);
  set_column(rec_.tau_hum, ms.tau_interaction);
  set_column_negated(rec_.tau_m, tau_act);  // the command before saturation, as tau_m (2.15)
  rec_.E_m = energy_;
  rec_.delay_bwd_sample = input_.last_sample_delay();
  rec_.delay_bwd_eff = input_.age(rec_.t);
  report_.observe(rec_, dt_);
  safety_.end_tick(rec_, ms, tau_applied);
}

nlohmann::json MasterLoopCore::safety_json() const {
  nlohmann::json j = safety_.to_json(limiter_, limits_);
  j["stream"] = to_string(stream_);
  j["estimate_stale"] = safety_.state() == SafetyState::kEstimateStale;
  j["estimate_stale_ticks"] = stale_ticks_;
  return j;
}

nlohmann::json MasterLoopCore::report_json() const {
  nlohmann::json j = report_.to_json(rec_);  // rec_: the row observed last
  input_.annotate(j["delay_bwd"]);
  j["safety"] = safety_json();
  return j;
}

}  // namespace teleop
