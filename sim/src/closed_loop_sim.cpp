#include "teleop/sim/closed_loop_sim.hpp"

#include <cmath>

#include "teleop/plant/environment.hpp"
#include "teleop/util/seed.hpp"

namespace teleop {

ClosedLoopSim::ClosedLoopSim(const ExperimentConfig& cfg, SimChannelLine line)
    : cfg_(cfg),
      dt_(1.0 / cfg.run.rate_hz),
      n_steps_(static_cast<std::uint64_t>(std::llround(cfg.run.duration_s * cfg.run.rate_hz))),
      decimation_(std::max<std::uint64_t>(1, std::llround(cfg.run.rate_hz / cfg.run.telemetry_rate_hz))),
      master_arm_(SimulatedArm::make_master(cfg)),
      slave_arm_(SimulatedArm::make_slave(cfg, *master_arm_)),  // one Delta(t) for both plants
      master_(cfg, *master_arm_, nullptr),  // the arms are advanced here, together (step())
      slave_(cfg, *slave_arm_, nullptr),
      fwd_(cfg.channel.forward, derive_seed(cfg.run.seed, SeedStream::kForwardDelay),
           derive_seed(cfg.run.seed, SeedStream::kForwardLoss), cfg.run.rate_hz, master_arm_->model().joints(),
           cfg.channel.policy, line),
      bwd_(cfg.channel.backward, derive_seed(cfg.run.seed, SeedStream::kBackwardDelay),
           derive_seed(cfg.run.seed, SeedStream::kBackwardLoss), cfg.run.rate_hz, master_arm_->model().joints(),
           cfg.channel.policy, line),
      rec_(master_arm_->model().joints(), master_arm_->model().base_params()) {}

const TelemetryRecord& ClosedLoopSim::last_record() const {
  if (!rec_joined_) {
    rec_ = *mr_;
    take_slave_columns(rec_, *sr_);
    rec_joined_ = true;
  }
  return rec_;
}

bool ClosedLoopSim::step() {
  if (diverged() || k_ >= n_steps_) return false;
  const double t = this->t();
  double requested = 0.0;

  // Master: what arrived on the backward channel by t, the control period, send q_m(t) (and the
  // controller's forward fields).
  bwd_.release(k_, t, master_);
  if (bwd_end_.arrives(t)) master_.set_input_stream(t, InputStream::kEnded, MasterLoopCore::kInputEndedReason);
  mr_ = &master_.tick(k_);
  if (master_.has_out() && !fwd_end_.ended()) {  // nothing until the arm gave a state that passed
    const ChannelPushResult r = fwd_.push(k_, t, master_.out(), requested);
    if (r == ChannelPushResult::kOverflow) divergence_ = "forward channel overflow";
    if (r == ChannelPushResult::kQueued) fwd_end_.sent(t, requested);  // held by the channel: the end follows it
    fwd_requested_.add(requested);
  }
  if (master_.faulted()) fwd_end_.end(t);  // a safe stop ends the stream (node_run.hpp)

  // Slave: what arrived on the forward channel by t, the control period, send its backward sample
  // (arc: theta_ext_hat(t)).
  fwd_.release(k_, t, slave_);
  if (fwd_end_.arrives(t)) slave_.set_input_stream(t, InputStream::kEnded, SlaveLoopCore::kInputEndedReason);
  sr_ = &slave_.tick(k_);
  if (slave_.has_out() && !bwd_end_.ended()) {
    const ChannelPushResult r = bwd_.push(k_, t, slave_.out(), requested);
    if (r == ChannelPushResult::kOverflow) divergence_ = "backward channel overflow";
    if (r == ChannelPushResult::kQueued) bwd_end_.sent(t, requested);
    bwd_requested_.add(requested);
  }
  if (slave_.faulted()) bwd_end_.end(t);
  // Both plants from t to t + dt with the torques the ticks wrote: the cores of the nodes advance
  // their own arm at the end of the tick; here the two RK4s run at once (the same states bit for bit).
  SimulatedArm::advance_pair(*master_arm_, *slave_arm_, dt_);

  rec_joined_ = false;
  if (divergence_.empty() && (master_.diverged() || slave_.diverged()))
    divergence_ = master_.diverged() ? master_.divergence() : slave_.divergence();
  ++k_;
  return !diverged();
}

void ClosedLoopSim::run(TelemetryWriter* telemetry, const std::function<void(double)>& progress) {
  const std::uint64_t progress_every = static_cast<std::uint64_t>(cfg_.run.rate_hz);
  while (k_ < n_steps_) {
    const std::uint64_t k = k_;
    const bool ok = step();
    if (telemetry && mr_ && (k % decimation_ == 0 || !ok)) telemetry->write(*mr_, *sr_);
    if (!ok) break;
    if (progress && k_ % progress_every == 0) progress(t());
  }
}

nlohmann::json ClosedLoopSim::summary() const {
  nlohmann::json j = {{"duration_s", cfg_.run.duration_s}, {"rate_hz", cfg_.run.rate_hz},
                      {"seed", cfg_.run.seed},             {"window_s", cfg_.run.window_s},
                      {"t_end_s", t()},                    {"steps", k_}};
  j.update(master_.report_json());
  j.update(slave_.report_json());
  j["safety"] = {{"master", master_.safety_json()}, {"slave", slave_.safety_json()}};
  // The channel's part of the delay reports: what was requested, lost (and by which model), and
  // still in flight.
  auto channel = [](nlohmann::json& d, const RunningStats& req, const auto& line) {
    d["requested_mean_s"] = json_number(req.mean());
    d["requested_max_s"] = json_number(req.max());
    d["lost"] = line.lost();
    const LossModel& loss = line.loss_model();
    d["loss_model"] = to_string(loss.kind());
    d["lost_in_outage"] = loss.lost_in_outage();
    if (loss.kind() == LossModelKind::kGilbertElliott) d["bad_state_fraction"] = loss.bad_state_fraction();
    d["in_flight_at_end"] = line.in_flight();
  };
  channel(j["delay_fwd"], fwd_requested_, fwd_);
  channel(j["delay_bwd"], bwd_requested_, bwd_);
  const EnvVec th = Environment(cfg_.environment).theta();
  j["theta_ext_true"] = {th(0), th(1), th(2)};
  j["diverged"] = diverged();
  if (diverged()) j["divergence"] = divergence_;
  j["faulted"] = faulted();
  j["fault"] = faulted() ? nlohmann::json(fault()) : nlohmann::json(nullptr);
  return j;
}

std::string ClosedLoopSim::fault() const {
  if (master_.faulted()) return "master: " + master_.fault();
  if (slave_.faulted()) return "slave: " + slave_.fault();
  return divergence_;  // a channel overflow
}

}  // namespace teleop
