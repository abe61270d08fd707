#include "teleop/system/master_loop_core.hpp"

#include <cmath>

#include "teleop/util/array_eigen.hpp"

#include "teleop/system/divergence.hpp"

namespace teleop {

MasterLoopCore::MasterLoopCore(const ExperimentConfig& cfg, ArmDriver& arm, SimulatedArm* sim_arm)
    : bound_(cfg.run.divergence_bound),
      dt_(1.0 / cfg.run.rate_hz),
      arm_(arm),
      sim_arm_(sim_arm),
      side_(cfg, dt_),
      input_(cfg.channel.policy),
      report_(cfg.run) {}

bool MasterLoopCore::offer(double t_send, double sample_delay, const EnvVec& theta_ext_hat) {
  return input_.offer(t_send, sample_delay, theta_ext_hat);
}

const TelemetryRecord& MasterLoopCore::tick(std::uint64_t k) {
  const double t = static_cast<double>(k) * dt_;
  const ArmState ms = arm_.read();
  const auto mo = side_.step(ms, input_.current());
  arm_.write(mo.tau_actuator);  // -tau_m (2.15)
  q_m_ = ms.q;

  rec_.t = t;
  copy_to(rec_.q_d, mo.q_d);
  copy_to(rec_.q_m, ms.q);
  copy_to(rec_.e_pm, mo.e_pm);
  copy_to(rec_.tau_hum, ms.tau_interaction);
  copy_to(rec_.tau_m, mo.tau_m);
  copy_to(rec_.theta_ext_rx, mo.theta_ext_used);
  copy_to(rec_.theta_m_hat, side_.theta_m_hat());
  rec_.delay_bwd_sample = input_.last_sample_delay();
  rec_.delay_bwd_eff = input_.age(t);
  report_.observe(rec_, dt_);

  check_divergence(ms);
  if (sim_arm_) sim_arm_->advance(dt_);
  return rec_;
}

void MasterLoopCore::check_divergence(const ArmState& ms) {
  if (!divergence_.empty()) return;
  const double bound = bound_, t = rec_.t;
  const Eigen::Map<const Vec<kArmJoints>> tau_m(rec_.tau_m.data()), q_d(rec_.q_d.data());
  // The simulator's order, restricted to the master's values.
  diverged_entry("q_m", ms.q, t, bound, divergence_) || diverged_entry("qdot_m", ms.qdot, t, bound, divergence_) ||
      diverged_entry("q_d", q_d, t, bound, divergence_) || diverged_entry("tau_m", tau_m, t, bound, divergence_) ||
      diverged_entry("theta_m_hat", side_.theta_m_hat(), t, bound, divergence_);
}

nlohmann::json MasterLoopCore::report_json() const {
  nlohmann::json j = report_.to_json();
  input_.annotate(j["delay_bwd"]);
  return j;
}

}  // namespace teleop
