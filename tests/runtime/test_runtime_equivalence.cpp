// The nodes' per-tick computation (MasterLoopCore, SlaveLoopCore) wired through two DelayLines
// exactly as the simulator wires its channel, with every sample going the nodes' way (the traits
// of master_node / slave_node for the configured controller.type: pack out() into the wire
// message, unpack it with the per-sample checks, the stream's bounds at arrival, offer),
// reproduces ClosedLoopSim step for step: every telemetry value bit for bit and the summaries'
// report keys, for every controller.type this build has. This is what lets the simulator and the
// runtime agree; the runtime only replaces the DelayLines by DDS and channel_shaper.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "master_traits.hpp"
#include "slave_traits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/system/controller_factory.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop/sim/closed_loop_sim.hpp"
#include "teleop/util/seed.hpp"

namespace teleop::runtime {
namespace {


bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }
template <std::size_t K>
bool same(const std::array<double, K>& a, const std::array<double, K>& b) {
  for (std::size_t i = 0; i < K; ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}
template <class V>  // JointVec / ParamVec columns: same length, same bits
bool same(const Eigen::MatrixBase<V>& a, const Eigen::MatrixBase<V>& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a(i), b(i))) return false;
  return true;
}

ExperimentConfig config(const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"run.duration_s=4", "run.window_s=2"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml", sets);
}

// One direction as the nodes carry it: Tx packs the sender's out() into its wire message and
// unpacks it as the receiver's listener does (per-sample checks); the values travel in the
// DelayLine; at release the receiver's stream checks run (as at arrival) and Rx offers them.
template <class Tx, class Rx>
struct WirePath {
  using Values = std::vector<double>;  // Rx::in_width(n) values (a test: the heap is fine here)
  static_assert(std::is_same_v<typename Tx::OutMsg, typename Rx::InMsg>, "one wire type per direction");

  WirePath(const ExperimentConfig& cfg, const DelayProcessConfig& dir, SeedStream delay, SeedStream loss)
      : line(make_delay_process(dir, derive_seed(cfg.run.seed, delay)), make_loss_model(dir, derive_seed(cfg.run.seed, loss)),
             delay_line_capacity(cfg.run.rate_hz, make_delay_process(dir, 0)->max_delay())),
        n(experiment_joints(cfg)), names(Rx::in_names(n)), check(Rx::in_bounds(cfg), lock) {}

  void send(std::uint64_t k, double t, const typename Tx::Core& core) {
    const std::int64_t stamp = static_cast<std::int64_t>(k) * 1'000'000 + 1;  // CLOCK_REALTIME stand-in (ns)
    typename Tx::OutMsg m;
    Tx::fill(m, k, t, stamp, core, n);
    Values v(Rx::in_width(n), 0.0);
    FaultDetail d;
    const SampleFault f = Rx::unpack(m, n, stamp, SampleLimits{}, v.data(), d);
    if (f != SampleFault::kNone && faults++ < 3) ADD_FAILURE() << "tick " << k << ": sample dropped: " << to_string(f);
    line.push(t, t, k, v);
  }
  void release(double t, typename Rx::Core& core) {
    line.release_due(t, [&](const auto& e) {
      FaultDetail d;
      const SampleFault f = check.check(1, e.seq, e.t_send, e.payload.data(), d);
      if (f != SampleFault::kNone && faults++ < 3)
        ADD_FAILURE() << "t=" << t << ": sample of t_exp " << e.t_send << " dropped at arrival: "
                      << describe(f, d, names.data());
      check.accepted(e.seq, e.t_send, e.payload.data());
      Arrival a;
      a.t_exp = e.t_send;
      a.t_send = e.t_send;
      a.t_arrival = t;
      a.seq = e.seq;
      a.width = static_cast<std::uint32_t>(e.payload.size());
      a.values = e.payload.data();
      Rx::offer(core, a, n);
    });
  }

  /// The end marker is released once nothing sent before it is held any more; true once.
  bool end_arrives() {
    if (!ended || end_given || line.in_flight() != 0) return false;
    end_given = true;
    return true;
  }

  DelayLine<Values> line;
  bool ended = false, end_given = false;  // the sender's fault ended its stream; the marker arrived
  WriterLock lock;
  int n;
  node::ValueNames names;
  StreamCheck check;
  std::uint64_t faults = 0;
};

// Both node cores and the simulator's channel: DelayLines with the simulator's seeds, released at
// the tick time (the channel_shaper's job in the runtime).
template <class M, class S>
struct NodePair {
  explicit NodePair(const ExperimentConfig& cfg)
      : dt(1.0 / cfg.run.rate_hz),
        m_arm(SimulatedArm::make_master(cfg)),
        s_arm(SimulatedArm::make_slave(cfg)),
        master(cfg, *m_arm, m_arm.get()),
        slave(cfg, *s_arm, s_arm.get()),
        fwd(cfg, cfg.channel.forward, SeedStream::kForwardDelay, SeedStream::kForwardLoss),
        bwd(cfg, cfg.channel.backward, SeedStream::kBackwardDelay, SeedStream::kBackwardLoss) {}

  // A faulted core's stream ends at its fault tick (node_run.hpp: END_OF_STREAM behind that tick's
  // sample), and the shaper releases the marker behind everything it holds.
  void tick(std::uint64_t k) {
    const double t = static_cast<double>(k) * dt;
    // The master node's tick: what arrived on the backward channel, then the control period.
    bwd.release(t, master);
    if (bwd.end_arrives()) master.set_input_stream(t, InputStream::kEnded, MasterLoopCore::kInputEndedReason);
    mr = &master.tick(k);
    if (!fwd.ended) fwd.send(k, t, master);
    fwd.ended = fwd.ended || master.faulted();
    // The slave node's tick.
    fwd.release(t, slave);
    if (fwd.end_arrives()) slave.set_input_stream(t, InputStream::kEnded, SlaveLoopCore::kInputEndedReason);
    sr = &slave.tick(k);
    if (!bwd.ended) bwd.send(k, t, slave);
    bwd.ended = bwd.ended || slave.faulted();
  }
  std::uint64_t wire_faults() const { return fwd.faults + bwd.faults; }

  double dt;
  std::unique_ptr<SimulatedArm> m_arm, s_arm;
  MasterLoopCore master;
  SlaveLoopCore slave;
  WirePath<M, S> fwd;
  WirePath<S, M> bwd;
  const TelemetryRecord *mr = nullptr, *sr = nullptr;
};

/// f(NodePair<master traits, slave traits>&) with the wire types of cfg's controller.type, as the
/// nodes pick them (MasterSideTraits::with_traits, SlaveSideTraits::with_traits).
template <class F>
void with_nodes(const ExperimentConfig& cfg, F&& f) {
  node::with_links(cfg.controller.type, [&](auto links) {
    using L = decltype(links);
    NodePair<node::MasterSideTraits::For<L>, node::SlaveSideTraits::For<L>> nodes(cfg);
    f(nodes);
  });
}

void expect_equivalent(const ExperimentConfig& cfg) {
  with_nodes(cfg, [&](auto& nodes) {
    ClosedLoopSim sim(cfg);
    std::uint64_t mismatches = 0, k = 0;
    for (; k < sim.total_steps(); ++k) {
      ASSERT_TRUE(sim.step()) << "the simulator stopped at step " << k << ": " << sim.fault();
      nodes.tick(k);
      const TelemetryRecord &r = sim.last_record(), &mr = *nodes.mr, &sr = *nodes.sr;
      const bool ok =
          same(r.t, mr.t) && same(r.q_d, mr.q_d) && same(r.q_m, mr.q_m) && same(r.e_pm, mr.e_pm) &&
          same(r.tau_hum, mr.tau_hum) && same(r.tau_m, mr.tau_m) && same(r.theta_ext_rx, mr.theta_ext_rx) &&
          same(r.theta_m_hat, mr.theta_m_hat) && same(r.delay_bwd_sample, mr.delay_bwd_sample) &&
          same(r.delay_bwd_eff, mr.delay_bwd_eff) && same(r.qdot_m, mr.qdot_m) && same(r.tau_fb, mr.tau_fb) &&
          same(r.E_m, mr.E_m) && same(r.q_s, sr.q_s) && same(r.q_m_rx, sr.q_m_rx) && same(r.e_ps, sr.e_ps) &&
          same(r.tau_s, sr.tau_s) && same(r.tau_ext, sr.tau_ext) && same(r.tau_ext_hat, sr.tau_ext_hat) &&
          same(r.theta_ext_hat, sr.theta_ext_hat) && same(r.theta_s_hat, sr.theta_s_hat) &&
          same(r.delay_fwd_sample, sr.delay_fwd_sample) && same(r.delay_fwd_eff, sr.delay_fwd_eff) &&
          same(r.qdot_s, sr.qdot_s) && same(r.E_s, sr.E_s);
      if (!ok && mismatches++ < 3) ADD_FAILURE() << "step " << k << " differs from the simulator";
    }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_EQ(nodes.wire_faults(), 0u) << "samples the simulator carries were dropped on the wire path";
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
  });
}

/// Parameter: controller.type.
class NodeCoresMatchSimulator : public ::testing::TestWithParam<const char*> {
 protected:
  ExperimentConfig typed(std::vector<std::string> sets) const {
    sets.push_back(std::string("controller.type=") + GetParam());
    return config(sets);
  }
};

// Skips the test when this build's controller factory has no controller of the type.
#define SKIP_UNLESS_BUILT(cfg)                                                                 \
  do {                                                                                         \
    try {                                                                                      \
      (void)make_master_controller(cfg, 1.0 / (cfg).run.rate_hz);                              \
      (void)make_slave_controller(cfg, 1.0 / (cfg).run.rate_hz);                               \
    } catch (const std::invalid_argument& e) {                                                 \
      GTEST_SKIP() << "controller.type=" << GetParam() << " is not in this build: " << e.what(); \
    }                                                                                          \
  } while (0)

TEST_P(NodeCoresMatchSimulator, UniformDelaysWithReordering) {
  const ExperimentConfig cfg = typed({});
  SKIP_UNLESS_BUILT(cfg);
  expect_equivalent(cfg);
}

TEST_P(NodeCoresMatchSimulator, SmoothDelaysLossAndLatestArrivalPolicy) {
  const ExperimentConfig cfg =
      typed({"channel.forward.process=smooth", "channel.forward.max_s=0.5", "channel.backward.process=piecewise",
             "channel.backward.max_s=0.3", "channel.forward.loss=0.2", "channel.policy=latest_arrival", "run.seed=7"});
  SKIP_UNLESS_BUILT(cfg);
  expect_equivalent(cfg);
}

TEST_P(NodeCoresMatchSimulator, GilbertElliottLossAndOutage) {
  // Bursty loss both ways (mean burst 50 samples, 20 % average) and a 1 s outage of the forward
  // direction inside the 4 s run.
  const ExperimentConfig cfg =
      typed({"channel.forward.loss_model=gilbert_elliott", "channel.forward.ge.p_good_to_bad=0.005",
             "channel.forward.ge.p_bad_to_good=0.02", "channel.forward.outage=[[1.5,2.5]]",
             "channel.backward.loss_model=gilbert_elliott", "channel.backward.ge.p_good_to_bad=0.005",
             "channel.backward.ge.p_bad_to_good=0.02", "run.seed=3"});
  SKIP_UNLESS_BUILT(cfg);
  expect_equivalent(cfg);
}

INSTANTIATE_TEST_SUITE_P(EveryControllerType, NodeCoresMatchSimulator,
                         ::testing::Values("arc", "wave", "hashemzadeh", "tdpa"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(NodeCoresMatchSimulatorArc, RunAwayIsStoppedLikeTheSimulator) {
  // The printed adaptive law runs away (digest C3): a safety check stops it (a joint-velocity
  // limit or the divergence bound). The node core of the side that tripped latches the same
  // fault at the same step, with the simulator's message.
  const ExperimentConfig cfg = config({"master.adaptive_law=printed", "slave.adaptive_law=printed",
                                       "run.duration_s=120", "run.window_s=10"});
  ClosedLoopSim sim(cfg);
  using Arc = node::Links<node::MasterStateLink, node::EnvEstimateLink>;
  NodePair<node::MasterSideTraits::For<Arc>, node::SlaveSideTraits::For<Arc>> nodes(cfg);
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
