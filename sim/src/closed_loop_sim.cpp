#include "teleop/sim/closed_loop_sim.hpp"

#include "teleop/util/array_eigen.hpp"

#include <cmath>
#include <sstream>

#include "teleop/util/seed.hpp"

namespace teleop {

namespace {

std::size_t channel_capacity(const DelayProcessConfig& c, double rate_hz, std::uint64_t seed) {
  const double max_delay = make_delay_process(c, seed)->max_delay();
  return static_cast<std::size_t>(std::ceil(rate_hz * (max_delay + 1.0))) + 16;
}

}  // namespace

ClosedLoopSim::ClosedLoopSim(const ExperimentConfig& cfg)
    : cfg_(cfg),
      dt_(1.0 / cfg.run.rate_hz),
      n_steps_(static_cast<std::uint64_t>(std::llround(cfg.run.duration_s * cfg.run.rate_hz))),
      decimation_(std::max<std::uint64_t>(1, std::llround(cfg.run.rate_hz / cfg.run.telemetry_rate_hz))),
      master_arm_(SimulatedArm::make_master(cfg)),
      slave_arm_(SimulatedArm::make_slave(cfg)),
      master_(cfg, dt_),
      slave_(cfg, dt_),
      fwd_(make_delay_process(cfg.channel.forward, derive_seed(cfg.run.seed, SeedStream::kForwardDelay)),
           cfg.channel.forward.loss, derive_seed(cfg.run.seed, SeedStream::kForwardLoss),
           channel_capacity(cfg.channel.forward, cfg.run.rate_hz, 0)),
      bwd_(make_delay_process(cfg.channel.backward, derive_seed(cfg.run.seed, SeedStream::kBackwardDelay)),
           cfg.channel.backward.loss, derive_seed(cfg.run.seed, SeedStream::kBackwardLoss),
           channel_capacity(cfg.channel.backward, cfg.run.rate_hz, 0)),
      fwd_rx_(cfg.channel.policy),
      bwd_rx_(cfg.channel.policy),
      master_report_(cfg.run),
      slave_report_(cfg.run) {}

bool ClosedLoopSim::step() {
  if (diverged() || k_ >= n_steps_) return false;
  const double t = this->t();
  const std::uint64_t seq = k_;

  // Master: receive theta_ext_hat(t - T2), control, send q_m(t).
  bwd_.release_due(t, [&](const auto& e) {
    if (bwd_rx_.offer(e.t_send, e.payload)) bwd_last_sample_delay_ = t - e.t_send;
  });
  const ArmState ms = master_arm_->read();
  const auto mo = master_.step(ms, bwd_rx_.has_value() ? &bwd_rx_.value() : nullptr);
  master_arm_->write(mo.tau_actuator);
  double req = 0.0;
  if (fwd_.push(t, t, seq, ms.q, &req) == DelayLine<JVec>::PushResult::kOverflow)
    divergence_ = "forward channel overflow";
  slave_report_.delay_fwd.requested.add(req);

  // Slave: receive q_m(t - T1), estimate, control, send theta_ext_hat(t).
  fwd_.release_due(t, [&](const auto& e) {
    if (fwd_rx_.offer(e.t_send, e.payload)) fwd_last_sample_delay_ = t - e.t_send;
  });
  const ArmState ss = slave_arm_->read();
  const auto so = slave_.step(ss, fwd_rx_.has_value() ? &fwd_rx_.value() : nullptr);
  slave_arm_->write(so.tau_s);
  if (bwd_.push(t, t, seq, slave_.theta_ext_hat(), &req) == DelayLine<EnvVec>::PushResult::kOverflow)
    divergence_ = "backward channel overflow";
  master_report_.delay_bwd.requested.add(req);

  // Record.
  rec_.t = t;
  copy_to(rec_.q_d, mo.q_d);
  copy_to(rec_.q_m, ms.q);
  copy_to(rec_.e_pm, mo.e_pm);
  copy_to(rec_.tau_hum, ms.tau_interaction);
  copy_to(rec_.tau_m, mo.tau_m);
  copy_to(rec_.theta_ext_rx, mo.theta_ext_used);
  copy_to(rec_.theta_m_hat, master_.theta_m_hat());
  rec_.delay_bwd_sample = bwd_last_sample_delay_;
  rec_.delay_bwd_eff = bwd_rx_.age(t);
  copy_to(rec_.q_s, ss.q);
  copy_to(rec_.q_m_rx, so.q_m_rx);
  copy_to(rec_.e_ps, so.e_ps);
  copy_to(rec_.tau_s, so.tau_s);
  copy_to(rec_.tau_ext, ss.tau_interaction);
  copy_to(rec_.tau_ext_hat, so.tau_ext_hat);
  copy_to(rec_.theta_ext_hat, slave_.theta_ext_hat());
  copy_to(rec_.theta_s_hat, slave_.theta_s_hat());
  rec_.delay_fwd_sample = fwd_last_sample_delay_;
  rec_.delay_fwd_eff = fwd_rx_.age(t);
  master_report_.observe(rec_, dt_);
  slave_report_.observe(rec_, dt_);

  check_divergence(ms, ss);
  master_arm_->advance(dt_);
  slave_arm_->advance(dt_);
  ++k_;
  return !diverged();
}

void ClosedLoopSim::check_divergence(const ArmState& ms, const ArmState& ss) {
  if (!divergence_.empty()) return;
  const double bound = cfg_.run.divergence_bound;
  auto bad = [&](const char* name, const auto& v) {
    for (int i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v(i)) || std::fabs(v(i)) > bound) {
        std::ostringstream os;
        os << name << "[" << i + 1 << "] = " << v(i) << " at t = " << t() << " s (bound " << bound << ")";
        divergence_ = os.str();
        return true;
      }
    }
    return false;
  };
  const Eigen::Map<const Vec<kArmJoints>> tau_m(rec_.tau_m.data()), tau_s(rec_.tau_s.data()), q_d(rec_.q_d.data());
  bad("q_m", ms.q) || bad("qdot_m", ms.qdot) || bad("q_s", ss.q) || bad("qdot_s", ss.qdot) || bad("q_d", q_d) ||
      bad("tau_m", tau_m) || bad("tau_s", tau_s) || bad("theta_m_hat", master_.theta_m_hat()) ||
      bad("theta_s_hat", slave_.theta_s_hat()) || bad("theta_ext_hat", slave_.theta_ext_hat());
}

void ClosedLoopSim::run(TelemetryWriter* telemetry, const std::function<void(double)>& progress) {
  const std::uint64_t progress_every = static_cast<std::uint64_t>(cfg_.run.rate_hz);
  while (k_ < n_steps_) {
    const std::uint64_t k = k_;
    const bool ok = step();
    if (telemetry && (k % decimation_ == 0 || !ok)) telemetry->write(rec_);
    if (!ok) break;
    if (progress && k_ % progress_every == 0) progress(t());
  }
}

nlohmann::json ClosedLoopSim::summary() const {
  nlohmann::json j = {{"duration_s", cfg_.run.duration_s}, {"rate_hz", cfg_.run.rate_hz},
                      {"seed", cfg_.run.seed},             {"window_s", cfg_.run.window_s},
                      {"t_end_s", t()},                    {"steps", k_}};
  j.update(master_report_.to_json());
  j.update(slave_report_.to_json());
  j["delay_fwd"]["lost"] = fwd_.lost();
  j["delay_fwd"]["dropped_stale"] = fwd_rx_.dropped_stale() + fwd_rx_.dropped_duplicate();
  j["delay_fwd"]["in_flight_at_end"] = fwd_.in_flight();
  j["delay_bwd"]["lost"] = bwd_.lost();
  j["delay_bwd"]["dropped_stale"] = bwd_rx_.dropped_stale() + bwd_rx_.dropped_duplicate();
  j["delay_bwd"]["in_flight_at_end"] = bwd_.in_flight();
  const Environment env(cfg_.environment);
  j["theta_ext_true"] = {env.theta()(0), env.theta()(1), env.theta()(2)};
  j["diverged"] = diverged();
  if (diverged()) j["divergence"] = divergence_;
  return j;
}

}  // namespace teleop
