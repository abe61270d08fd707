#include "teleop/system/slave_loop_core.hpp"

#include <cmath>

#include "teleop/util/array_eigen.hpp"

#include "teleop/system/divergence.hpp"

namespace teleop {

SlaveLoopCore::SlaveLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm)
    : bound_(cfg.run.divergence_bound),
      dt_(1.0 / cfg.run.rate_hz),
      arm_(arm),
      sim_arm_(sim_arm),
      side_(cfg, dt_),
      input_(cfg.channel.policy),
      report_(cfg.run) {}

bool SlaveLoopCore::offer(double t_send, double sample_delay, const JVec& q_m) {
  return input_.offer(t_send, sample_delay, q_m);
}

const TelemetryRecord& SlaveLoopCore::tick(std::uint64_t k) {
  const double t = static_cast<double>(k) * dt_;
  const ArmState ss = arm_.read();
  const auto so = side_.step(ss, input_.current());
  arm_.write(so.tau_s);  // (3.28)

  rec_.t = t;
  copy_to(rec_.q_s, ss.q);
  copy_to(rec_.q_m_rx, so.q_m_rx);
  copy_to(rec_.e_ps, so.e_ps);
  copy_to(rec_.tau_s, so.tau_s);
  copy_to(rec_.tau_ext, ss.tau_interaction);
  copy_to(rec_.tau_ext_hat, so.tau_ext_hat);
  copy_to(rec_.theta_ext_hat, side_.theta_ext_hat());
  copy_to(rec_.theta_s_hat, side_.theta_s_hat());
  rec_.delay_fwd_sample = input_.last_sample_delay();
  rec_.delay_fwd_eff = input_.age(t);
  report_.observe(rec_, dt_);

  check_divergence(ss);
  if (sim_arm_) sim_arm_->advance(dt_);
  return rec_;
}

void SlaveLoopCore::check_divergence(const ArmState& ss) {
  if (!divergence_.empty()) return;
  const double bound = bound_, t = rec_.t;
  const Eigen::Map<const Vec<kArmJoints>> tau_s(rec_.tau_s.data());
  diverged_entry("q_s", ss.q, t, bound, divergence_) || diverged_entry("qdot_s", ss.qdot, t, bound, divergence_) ||
      diverged_entry("tau_s", tau_s, t, bound, divergence_) ||
      diverged_entry("theta_s_hat", side_.theta_s_hat(), t, bound, divergence_) ||
      diverged_entry("theta_ext_hat", side_.theta_ext_hat(), t, bound, divergence_);
}

nlohmann::json SlaveLoopCore::report_json() const {
  nlohmann::json j = report_.to_json();
  input_.annotate(j["delay_fwd"]);
  return j;
}

}  // namespace teleop
