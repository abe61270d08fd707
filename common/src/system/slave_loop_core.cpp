#include "teleop/system/slave_loop_core.hpp"

#include <cmath>
#include <cstdio>

#include "actuator_power.hpp"
#include "teleop/report/row_columns.hpp"
#include "teleop/system/controller_factory.hpp"
#include "teleop/util/array_eigen.hpp"

namespace teleop {

const std::string SlaveLoopCore::kNoFault;
const ArmStateNames SlaveLoopCore::kArmStateNames{"q_s", "qdot_s", "tau_ext"};

SlaveLoopCore::SlaveLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm)
    : bound_(cfg.run.divergence_bound),
      dt_(1.0 / cfg.run.rate_hz),
      n_(experiment_joints(cfg)),
      arm_(arm),
      sim_arm_(sim_arm),
      type_(cfg.controller.type),
      ctrl_(make_slave_controller(cfg, dt_)),
      q_m0_(to_joint_vec(cfg.master.q0)),
      input_(cfg.channel.policy),
      report_(cfg.run, n_),
      rec_(n_, arm_model(cfg.arm).base_params()),  // theta columns: the adapted theta_b
      out_(n_),
      limits_(ArmStateLimits::from(cfg.safety.slave, cfg)),
      q_m_min_(to_joint_vec(cfg.safety.master.q_min)),
      q_m_max_(to_joint_vec(cfg.safety.master.q_max)),
      limiter_(to_joint_vec(cfg.safety.slave.tau_max), to_joint_vec(cfg.safety.slave.tau_rate_max),
               cfg.safety.slave.limit_rate, dt_, cfg.safety.slave.tau_cutoff_hz),
      hold_(to_joint_vec(cfg.safety.hold_kp), to_joint_vec(cfg.safety.hold_kd), cfg.run.divergence_bound),
      ramp_(cfg.safety.ramp_s),
      safety_(cfg.safety.fault_log_ticks, TelemetrySide::kSlave, dt_, n_, rec_.params()),
      start_("q_s_start", to_joint_vec(cfg.master.q0), cfg.safety.start_tolerance_rad),
      published_(n_),
      q_hold_(JVec::Zero(n_)),
      q_ref_(JVec::Zero(n_)),
      fade_(cfg.safety.ramp_s),
      gap_s_(cfg.safety.reference_gap_s) {}

bool SlaveLoopCore::offer(double t_send, double sample_delay, const ForwardSample& s) {
  return input_.offer(t_send, sample_delay, s);
}

bool SlaveLoopCore::offer(double t_send, double sample_delay, const JVec& q_m) {
  ForwardSample s(n_);
  s.q = q_m;
  return offer(t_send, sample_delay, s);
}

void SlaveLoopCore::set_input_stream(double t, InputStream s, const char* reason) {
  if (s == stream_) return;
  stream_ = s;
  if (s == InputStream::kEnded) {  // a new sender may follow: its bookkeeping starts again (peer_epoch.hpp)
    epoch_.peer_ended(input_.receiver().accepted());
    ctrl_->peer_epoch_ended();
  }
  if (safety_.faulted()) return;  // the fault hold is final
  if (s != InputStream::kLive) {
    resume_pending_ = false;
    ramp_.stop();
    end_tracking();
    if (safety_.state() != SafetyState::kSafeHold) hold_set_ = false;  // hold where the arm is at entry
    safety_.transition(t, SafetyState::kSafeHold, reason);
  } else if (safety_.state() == SafetyState::kSafeHold) {
    resume_pending_ = true;  // leave at the first sample accepted from now on
    accepted_at_resume_ = input_.receiver().accepted();
    std::snprintf(resume_reason_.data(), resume_reason_.size(), "%s", reason ? reason : "");
  }
}

void SlaveLoopCore::join() {
  start_.skip();
  join_pending_ = true;
}

SlaveLoopCore::JVec SlaveLoopCore::track(double t, const ArmState& ss) {
  const ForwardSample* rx = input_.current();
  // Every field of the sample in use (those a scheme does not send are zero), once per accepted
  // sample: one that passed stays good (the bounds are fixed), a bad one latches at its first tick.
  const std::uint64_t accepted = input_.receiver().accepted();
  if (rx && accepted != rx_checked_ && (safety_.check_finite_bound(t, "q_m_rx", rx->q, bound_) ||
             safety_.check_range(t, "q_m_rx", rx->q, q_m_min_, q_m_max_) ||
             safety_.check_finite_bound(t, "qdot_m_rx", rx->qdot, bound_) ||
             safety_.check_finite_bound(t, "u_s", rx->w, bound_) ||
             safety_.check_finite_bound(t, "E_m_rx", rx->energy, bound_)))
    return JVec::Zero(n_);
  rx_checked_ = accepted;
  if (rx && epoch_.begins(input_.receiver())) ctrl_->peer_epoch_begins(*rx, epoch_.cause());
  // The received q_m, or the ramp towards it after a hold, with the step of a sample that is not
  // continuous with the one before it faded out (a copy only while a ramp or a fade runs).
  const bool fresh = rx && accepted != in_use_accepted_;
  const ForwardSample* in_use = rx;
  if (rx && (ramp_.active() || fade_.active() || fresh)) {
    const bool ramped = ramp_.active();
    if (ramped) ramp_ref_.q = ramp_.blend(t, rx->q);
    const JVec& x = ramped ? ramp_ref_.q : rx->q;
    if (fresh) begin_sample(t, x);
    if (ramped || fade_.active()) {
      const JVec r = fade_.apply(t, x);
      ramp_ref_ = *rx;
      ramp_ref_.q = r;
      in_use = &ramp_ref_;
    }
  }
  set_column(q_ref_, in_use ? in_use->q : q_m0_);
  set_column_difference(rec_.e_ps, ss.q, q_ref_);  // (3.21), the reference in use
  TickChecks checks(safety_, t, bound_);
  return ctrl_->step(ss, in_use, checks, rec_);
}

void SlaveLoopCore::begin_sample(double t, const JVec& x) {
  const double stamp = input_.receiver().stamp();  // its t_exp
  if (has_in_use_) {
    // A hole in the stream: newer than every sample tracked since the hold by more than the gap
    // (channel.policy latest_arrival takes older ones as they come: reordering is what it studies).
    const double gap = stamp - newest_stamp_;
    if (gap > gap_max_s_) gap_max_s_ = gap;
    const bool refused = refused_pending_, far = gap > gap_s_;
    if (refused || far) {
      fade_.start(t, q_ref_, x);  // q_ref_: the filter input of the last tick
      ++(refused ? fades_after_refusal_ : fades_after_gap_);
      last_fade_t_ = t;
      const double offset = fade_.offset().cwiseAbs().maxCoeff();
      if (offset > fade_offset_max_) fade_offset_max_ = offset;
    }
  }
  refused_pending_ = false;
  if (!has_in_use_ || stamp > newest_stamp_) newest_stamp_ = stamp;
  has_in_use_ = true;
  in_use_accepted_ = input_.receiver().accepted();
}

void SlaveLoopCore::end_tracking() {
  fade_.stop();
  has_in_use_ = false;
  refused_pending_ = false;  // the next sample is taken with the ramp from the hold
}

SlaveLoopCore::JVec SlaveLoopCore::fault_torque(const ArmState& ss) {
  // From the faulting tick on: hold at the last position that passed the checks (zero torque while
  // there is none, or for a reading nothing can be computed from).
  const JVec* q_hold = fault_anchor_.hold(published_.last_passed_q());
  if (q_hold) q_ref_ = *q_hold;
  copy_to(rec_.e_ps, ss.q - q_ref_);
  if (!q_hold) return JVec::Zero(n_);
  return hold_.torque(ss.q, ss.qdot, *q_hold, ctrl_->gravity_hat(ss.q));
}

const TelemetryRecord& SlaveLoopCore::tick(std::uint64_t k) {
  const double t = static_cast<double>(k) * dt_;
  const ArmState ss = arm_.read();
  const bool passed = !safety_.check_arm_state(t, ss, limits_, kArmStateNames);
  published_.observe(ss, passed);
  if (passed) start_.check(safety_, t, ss.q);  // the first state: near master.q0, else a fault hold where it is
  if (join_pending_) {  // --join: hold where the arm is; leave at the first sample accepted, with the ramp
    join_pending_ = false;
    epoch_.joined(t, input_.receiver().accepted());  // what was received so far may be the predecessor's
    ctrl_->peer_epoch_ended();
    hold_set_ = false;
    end_tracking();
    safety_.transition(t, SafetyState::kSafeHold, "joined a running experiment: hold until a q_m arrives");
    resume_pending_ = stream_ == InputStream::kLive;  // else set_input_stream(kLive) arms it
    accepted_at_resume_ = input_.receiver().accepted();
    std::snprintf(resume_reason_.data(), resume_reason_.size(), "%s", "the first q_m after the join");
  }
  // Not faulted here: this tick's arm state passed every check (finite q, qdot).
  const bool state_ok = !safety_.faulted();
  if (state_ok && resume_pending_ && input_.receiver().accepted() > accepted_at_resume_) {
    resume_pending_ = false;
    safety_.transition(t, SafetyState::kNormal, resume_reason_.data());
    if (hold_set_) ramp_.start(t, q_hold_);  // from the held position to the live one over safety.ramp_s
  }

  JVec tau_cmd = !state_ok ? fault_torque(ss) : safety_.state() == SafetyState::kSafeHold ? safe_hold_torque(ss)
                                                                                         : track(t, ss);
  if (state_ok && safety_.faulted()) tau_cmd = fault_torque(ss);  // track latched a fault
  const bool withheld = safety_.withhold_command(ss, limits_);  // a stale state: no command at all
  // safety.slave.tau_max, tau_rate_max; a withheld tick writes nothing: the next has no last to step from
  if (withheld) limiter_.no_command();
  const JVec tau_applied = withheld ? JVec::Zero(n_) : limiter_.limit(tau_cmd);
  if (!withheld) arm_.write(tau_applied);
  ctrl_->set_applied_torque(tau_applied);
  ctrl_->fill(published_.state(), out_);  // q_s, qdot_s: only a state that passed (published_arm_state.hpp)
  if (double power; system_detail::finite_power(tau_applied, ss.qdot, power)) energy_ += power * dt_;
  record(t, ss, tau_cmd, tau_applied);
  if (sim_arm_) sim_arm_->advance(dt_);
  return rec_;
}

SlaveLoopCore::JVec SlaveLoopCore::safe_hold_torque(const ArmState& ss) {
  if (!hold_set_) q_hold_ = ss.q;
  hold_set_ = true;
  ctrl_->hold_step(ss, q_hold_, rec_);  // adaptation and estimator frozen
  q_ref_ = q_hold_;
  copy_to(rec_.e_ps, ss.q - q_hold_);
  return hold_.torque(ss.q, ss.qdot, q_hold_, ctrl_->gravity_hat(ss.q));
}

void SlaveLoopCore::record(double t, const ArmState& ss, const JVec& tau_cmd, const JVec& tau_applied) {
  rec_.t = t;
  set_column(rec_.q_s, ss.q);
  set_column(rec_.qdot_s, ss.qdot);
  set_column(rec_.q_m_rx, q_ref_);
  set_column(rec_.tau_s, tau_cmd);
  set_column(rec_.tau_ext, ss.tau_interaction);
  rec_.E_s = energy_;
  rec_.delay_fwd_sample = input_.last_sample_delay();
  rec_.delay_fwd_eff = input_.age(t);
  report_.observe(rec_, dt_);
  safety_.end_tick(rec_, ss, tau_applied);
}

nlohmann::json SlaveLoopCore::safety_json() const {
  nlohmann::json j = safety_.to_json(limiter_, limits_);
  j["stream"] = to_string(stream_);
  j["ramp_active"] = ramp_.active();
  j["reference_fades"] = {{"after_refusal", fades_after_refusal_},
                          {"after_gap", fades_after_gap_},
                          {"gap_s", gap_s_},
                          {"gap_max_s", gap_max_s_},
                          {"offset_max_rad", fade_offset_max_},
                          {"last_t", fades_after_refusal_ + fades_after_gap_ > 0 ? nlohmann::json(last_fade_t_) : nlohmann::json()},
                          {"active", fade_.active()}};
  return j;
}

nlohmann::json SlaveLoopCore::report_json() const {
  nlohmann::json j = report_.to_json(rec_);  // rec_: the row observed last
  input_.annotate(j["delay_fwd"]);
  j["safety"] = safety_json();
  return j;
}

}  // namespace teleop
