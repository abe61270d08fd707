// The nodes' per-tick computation (MasterLoopCore, SlaveLoopCore) wired through two DelayLines
// exactly as the simulator wires its channel reproduces ClosedLoopSim step for step: every
// telemetry value bit for bit and the summaries' report keys. This is what lets the simulator
// and the runtime agree; the runtime only replaces the DelayLines by DDS and channel_shaper.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "teleop/config/config_loader.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop/sim/closed_loop_sim.hpp"
#include "teleop/util/seed.hpp"

namespace teleop::runtime {
namespace {

using JVec = Vec<kArmJoints>;

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }
template <std::size_t K>
bool same(const std::array<double, K>& a, const std::array<double, K>& b) {
  for (std::size_t i = 0; i < K; ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

ExperimentConfig config(const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"run.duration_s=4", "run.window_s=2"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml", sets);
}

std::size_t capacity(const DelayProcessConfig& c, double rate) {
  return delay_line_capacity(rate, make_delay_process(c, 0)->max_delay());
}

// Both node cores and the simulator's channel: DelayLines with the simulator's seeds, released at
// the tick time (the channel_shaper's job in the runtime).
struct NodePair {
  explicit NodePair(const ExperimentConfig& cfg)
      : dt(1.0 / cfg.run.rate_hz),
        m_arm(SimulatedArm::make_master(cfg)),
        s_arm(SimulatedArm::make_slave(cfg)),
        master(cfg, *m_arm, m_arm.get()),
        slave(cfg, *s_arm, s_arm.get()),
        fwd(make_delay_process(cfg.channel.forward, derive_seed(cfg.run.seed, SeedStream::kForwardDelay)),
            make_loss_model(cfg.channel.forward, derive_seed(cfg.run.seed, SeedStream::kForwardLoss)),
            capacity(cfg.channel.forward, cfg.run.rate_hz)),
        bwd(make_delay_process(cfg.channel.backward, derive_seed(cfg.run.seed, SeedStream::kBackwardDelay)),
            make_loss_model(cfg.channel.backward, derive_seed(cfg.run.seed, SeedStream::kBackwardLoss)),
            capacity(cfg.channel.backward, cfg.run.rate_hz)) {}

  void tick(std::uint64_t k) {
    const double t = static_cast<double>(k) * dt;
    // The master node's tick: what arrived on the backward channel, then the control period.
    bwd.release_due(t, [&](const auto& e) { master.offer(e.t_send, t - e.t_send, e.payload); });
    mr = &master.tick(k);
    fwd.push(t, t, k, master.q_m());
    // The slave node's tick.
    fwd.release_due(t, [&](const auto& e) { slave.offer(e.t_send, t - e.t_send, e.payload); });
    sr = &slave.tick(k);
    bwd.push(t, t, k, slave.theta_ext_hat());
  }

  double dt;
  std::unique_ptr<SimulatedArm> m_arm, s_arm;
  MasterLoopCore master;
  SlaveLoopCore slave;
  DelayLine<JVec> fwd;
  DelayLine<EnvVec> bwd;
  const TelemetryRecord *mr = nullptr, *sr = nullptr;
};

void expect_equivalent(const ExperimentConfig& cfg) {
  ClosedLoopSim sim(cfg);
  NodePair nodes(cfg);
  std::uint64_t mismatches = 0, k = 0;
  for (; k < sim.total_steps(); ++k) {
    ASSERT_TRUE(sim.step());
    nodes.tick(k);
    const TelemetryRecord &r = sim.last_record(), &mr = *nodes.mr, &sr = *nodes.sr;
    const bool ok = same(r.t, mr.t) && same(r.q_d, mr.q_d) && same(r.q_m, mr.q_m) && same(r.e_pm, mr.e_pm) &&
                    same(r.tau_hum, mr.tau_hum) && same(r.tau_m, mr.tau_m) && same(r.theta_ext_rx, mr.theta_ext_rx) &&
                    same(r.theta_m_hat, mr.theta_m_hat) && same(r.delay_bwd_sample, mr.delay_bwd_sample) &&
                    same(r.delay_bwd_eff, mr.delay_bwd_eff) && same(r.q_s, sr.q_s) && same(r.q_m_rx, sr.q_m_rx) &&
                    same(r.e_ps, sr.e_ps) && same(r.tau_s, sr.tau_s) && same(r.tau_ext, sr.tau_ext) &&
                    same(r.tau_ext_hat, sr.tau_ext_hat) && same(r.theta_ext_hat, sr.theta_ext_hat) &&
                    same(r.theta_s_hat, sr.theta_s_hat) && same(r.delay_fwd_sample, sr.delay_fwd_sample) &&
                    same(r.delay_fwd_eff, sr.delay_fwd_eff);
    if (!ok && mismatches++ < 3) ADD_FAILURE() << "step " << k << " differs from the simulator";
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(k, 4000u);
  EXPECT_FALSE(nodes.master.diverged());
  EXPECT_FALSE(nodes.slave.diverged());

  const nlohmann::json s = sim.summary(), mj = nodes.master.report_json(), sj = nodes.slave.report_json();
  for (const char* key : {"e_pm_rms", "e_pm_max_abs", "e_pm_settle_s", "q_d_range", "theta_m_final",
                          "theta_ext_rx_final", "tau_m_peak"})
    EXPECT_EQ(s[key], mj[key]) << key;
  for (const char* key : {"e_ps_rms", "e_ps_max_abs", "e_ps_settle_s", "q_s_range", "theta_ext_final",
                          "theta_s_final", "tau_s_peak"})
    EXPECT_EQ(s[key], sj[key]) << key;
  for (const char* key : {"effective_mean_s", "effective_max_s", "dropped_stale"}) {
    EXPECT_EQ(s["delay_fwd"][key], sj["delay_fwd"][key]) << "delay_fwd." << key;
    EXPECT_EQ(s["delay_bwd"][key], mj["delay_bwd"][key]) << "delay_bwd." << key;
  }
}

TEST(NodeCoresMatchSimulator, UniformDelaysWithReordering) { expect_equivalent(config({})); }

TEST(NodeCoresMatchSimulator, SmoothDelaysLossAndLatestArrivalPolicy) {
  expect_equivalent(config({"channel.forward.process=smooth", "channel.forward.max_s=0.5",
                            "channel.backward.process=piecewise", "channel.backward.max_s=0.3",
                            "channel.forward.loss=0.2", "channel.policy=latest_arrival", "run.seed=7"}));
}

TEST(NodeCoresMatchSimulator, GilbertElliottLossAndOutage) {
  // Bursty loss both ways (mean burst 50 samples, 20 % average) and a 1 s outage of the forward
  // direction inside the 4 s run.
  expect_equivalent(config({"channel.forward.loss_model=gilbert_elliott", "channel.forward.ge.p_good_to_bad=0.005",
                            "channel.forward.ge.p_bad_to_good=0.02", "channel.forward.outage=[[1.5,2.5]]",
                            "channel.backward.loss_model=gilbert_elliott", "channel.backward.ge.p_good_to_bad=0.005",
                            "channel.backward.ge.p_bad_to_good=0.02", "run.seed=3"}));
}

TEST(NodeCoresMatchSimulator, RunAwayIsStoppedLikeTheSimulator) {
  // The printed adaptive law runs away (digest C3): a safety check stops it (a joint-velocity
  // limit or the divergence bound). The node core of the side that tripped latches the same
  // fault at the same step, with the simulator's message.
  const ExperimentConfig cfg = config({"master.adaptive_law=printed", "slave.adaptive_law=printed",
                                       "run.duration_s=120", "run.window_s=10"});
  ClosedLoopSim sim(cfg);
  NodePair nodes(cfg);
  std::uint64_t k = 0;
  for (; k < sim.total_steps(); ++k) {
    const bool ok = sim.step();
    nodes.tick(k);
    ASSERT_EQ(sim.faulted(), nodes.master.faulted() || nodes.slave.faulted()) << "step " << k;
    ASSERT_EQ(sim.diverged(), nodes.master.diverged() || nodes.slave.diverged()) << "step " << k;
    if (!ok || sim.faulted()) break;
  }
  ASSERT_TRUE(sim.faulted()) << "the printed law was not stopped in 120 s: pick another run-away setting";
  EXPECT_GE(k, 10u) << "stopped at once: " << sim.fault();  // a real run-away, not a bad start
  const std::string why = sim.fault();
  const bool master_side = why.rfind("master: ", 0) == 0;
  ASSERT_TRUE(master_side || why.rfind("slave: ", 0) == 0) << why;
  EXPECT_EQ(why, master_side ? "master: " + nodes.master.fault() : "slave: " + nodes.slave.fault());
  if (master_side) {
    EXPECT_EQ(sim.divergence(), nodes.master.divergence());
  }
}

}  // namespace
}  // namespace teleop::runtime
