#include "teleop/system/slave_loop_core.hpp"

#include <cmath>
#include <cstdio>

#include "teleop/util/array_eigen.hpp"

namespace teleop {

const std::string SlaveLoopCore::kNoFault;

SlaveLoopCore::SlaveLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm)
    : bound_(cfg.run.divergence_bound),
      dt_(1.0 / cfg.run.rate_hz),
      arm_(arm),
      sim_arm_(sim_arm),
      side_(cfg, dt_),
      input_(cfg.channel.policy),
      report_(cfg.run),
      limits_(ArmStateLimits::from(cfg.safety.slave, cfg)),
      q_m_min_(to_vec(cfg.safety.master.q_min)),
      q_m_max_(to_vec(cfg.safety.master.q_max)),
      limiter_(to_vec(cfg.safety.slave.tau_max)),
      hold_(side_.model(), to_vec(cfg.safety.hold_kp), to_vec(cfg.safety.hold_kd)),
      ramp_(cfg.safety.ramp_s),
      safety_(cfg.safety.fault_log_ticks, TelemetrySide::kSlave, dt_),
      theta_good_(side_.theta_s_hat()) {}

bool SlaveLoopCore::offer(double t_send, double sample_delay, const JVec& q_m) {
  return input_.offer(t_send, sample_delay, q_m);
}

void SlaveLoopCore::set_input_stream(double t, InputStream s, const char* reason) {
  if (s == stream_) return;
  stream_ = s;
  if (safety_.faulted()) return;  // the fault hold is final
  if (s != InputStream::kLive) {
    resume_pending_ = false;
    ramp_.stop();
    if (safety_.state() != SafetyState::kSafeHold) hold_set_ = false;  // hold where the arm is at entry
    safety_.transition(t, SafetyState::kSafeHold, reason);
  } else if (safety_.state() == SafetyState::kSafeHold) {
    resume_pending_ = true;  // leave at the first sample accepted from now on
    accepted_at_resume_ = input_.receiver().accepted();
    std::snprintf(resume_reason_.data(), resume_reason_.size(), "%s", reason ? reason : "");
  }
}

SlaveLoopCore::JVec SlaveLoopCore::track(double t, const ArmState& ss) {
  const JVec* rx = input_.current();
  if (rx && (safety_.check_finite_bound(t, "q_m_rx", *rx, bound_) ||
             safety_.check_range(t, "q_m_rx", *rx, q_m_min_, q_m_max_)))
    return JVec::Zero();
  JVec q_ref;
  if (rx) q_ref = ramp_.blend(t, *rx);  // the received q_m, or the ramp towards it after a hold
  const auto so = side_.step(ss, rx ? &q_ref : nullptr);
  q_ref_ = so.q_m_rx;
  tau_ext_hat_ = so.tau_ext_hat;
  copy_to(rec_.e_ps, so.e_ps);
  // What the step computed, in the simulator's divergence order, before anything is written.
  if (safety_.check_finite_bound(t, "tau_s", so.tau_s, bound_) ||
      safety_.check_finite_bound(t, "theta_s_hat", side_.theta_s_hat(), bound_) ||
      safety_.check_finite_bound(t, "theta_ext_hat", side_.theta_ext_hat(), bound_) ||
      safety_.check_finite_bound(t, "v", side_.filter_v(), bound_))
    return JVec::Zero();
  theta_good_ = side_.theta_s_hat();
  return so.tau_s;  // (3.28)
}

const TelemetryRecord& SlaveLoopCore::tick(std::uint64_t k) {
  const double t = static_cast<double>(k) * dt_;
  const ArmState ss = arm_.read();
  safety_.check_arm_state(t, ss, limits_, {"q_s", "qdot_s", "tau_ext"});
  if (!safety_.faulted() && resume_pending_ && input_.receiver().accepted() > accepted_at_resume_) {
    resume_pending_ = false;
    safety_.transition(t, SafetyState::kNormal, resume_reason_.data());
    if (hold_set_) ramp_.start(t, q_hold_);  // from the held position to the live one over safety.ramp_s
  }

  JVec tau_cmd = JVec::Zero();
  if (!safety_.faulted() && safety_.state() == SafetyState::kSafeHold) {
    if (!hold_set_) q_hold_ = ss.q;
    hold_set_ = true;
    side_.hold_step(ss, q_hold_);  // adaptation and estimator frozen
    q_ref_ = q_hold_;
    tau_ext_hat_ = side_.estimator().torque_estimate(ss.q, ss.qdot);
    copy_to(rec_.e_ps, ss.q - q_hold_);
    tau_cmd = hold_.torque(ss.q, ss.qdot, q_hold_, theta_good_);
  } else if (!safety_.faulted()) {
    tau_cmd = track(t, ss);
  }
  if (safety_.faulted()) {  // from the faulting tick on: hold where the arm was (zero if not finite)
    if (!fault_hold_set_ || !q_fault_.allFinite()) q_fault_ = ss.q;  // the first finite position
    fault_hold_set_ = true;
    q_ref_ = q_fault_;
    copy_to(rec_.e_ps, ss.q - q_fault_);
    tau_cmd = hold_.torque(ss.q, ss.qdot, q_fault_, theta_good_);
  }
  const JVec tau_applied = limiter_.saturate(tau_cmd);  // safety.slave.tau_max
  arm_.write(tau_applied);
  side_.set_applied_torque(tau_applied);
  record(t, ss, tau_cmd, tau_applied);
  if (sim_arm_) sim_arm_->advance(dt_);
  return rec_;
}

void SlaveLoopCore::record(double t, const ArmState& ss, const JVec& tau_cmd, const JVec& tau_applied) {
  rec_.t = t;
  copy_to(rec_.q_s, ss.q);
  copy_to(rec_.q_m_rx, q_ref_);
  copy_to(rec_.tau_s, tau_cmd);
  copy_to(rec_.tau_ext, ss.tau_interaction);
  copy_to(rec_.tau_ext_hat, tau_ext_hat_);
  copy_to(rec_.theta_ext_hat, side_.theta_ext_hat());
  copy_to(rec_.theta_s_hat, side_.theta_s_hat());
  rec_.delay_fwd_sample = input_.last_sample_delay();
  rec_.delay_fwd_eff = input_.age(t);
  report_.observe(rec_, dt_);
  safety_.end_tick(rec_, ss, tau_applied);
}

nlohmann::json SlaveLoopCore::safety_json() const {
  nlohmann::json j = safety_.to_json(limiter_);
  j["stream"] = to_string(stream_);
  j["ramp_active"] = ramp_.active();
  return j;
}

nlohmann::json SlaveLoopCore::report_json() const {
  nlohmann::json j = report_.to_json();
  input_.annotate(j["delay_fwd"]);
  j["safety"] = safety_json();
  return j;
}

}  // namespace teleop
