// The safety layer inside the simulator (issue 6 §1, §2, §5): the default experiments neither
// saturate nor fault; a stream end driven in process holds the slave and is reported with its
// times; a safe stop runs to the end and is reported as a fault, not a divergence, and ends the
// faulted side's stream.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "teleop/config/config_loader.hpp"
#include "teleop/sim/closed_loop_sim.hpp"

namespace teleop {
namespace {

ExperimentConfig load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/" + name, sets);
}

void expect_untouched(const std::string& name, const std::vector<std::string>& sets) {
  ClosedLoopSim sim(load(name, sets));
  sim.run(nullptr);
  const auto s = sim.summary();
  EXPECT_FALSE(s["faulted"].get<bool>()) << name << ": " << s["fault"];
  for (const char* side : {"master", "slave"}) {
    const auto& j = s["safety"][side];
    EXPECT_EQ(j["state"], "normal") << name << " " << side;
    EXPECT_EQ(j["transitions_total"], 0) << name << " " << side;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(j["saturated_ticks"][i], 0) << name << " " << side << " joint " << i + 1;
      // The peak stays inside the limit with a margin (case2_square's slave joint 2, 37 of 50 N m,
      // is the closest), not just under it.
      const auto& peak = s[std::string(side) == "master" ? "tau_m_peak" : "tau_s_peak"][i];
      EXPECT_LT(1.25 * peak.get<double>(), j["tau_max"][i].get<double>()) << name << " " << side;
    }
  }
}

TEST(SimulatorSafety, DefaultExperimentsNeitherSaturateNorFault) {
  expect_untouched("case1_sine.yaml", {"run.duration_s=60"});
  expect_untouched("case2_square.yaml", {"run.duration_s=60"});
  expect_untouched("mismatch_5pct.yaml", {"run.duration_s=60"});
  expect_untouched("delay200.yaml", {});
}

TEST(SimulatorSafety, StreamEndHoldsTheSlaveAndResumes) {
  ClosedLoopSim sim(load("case1_sine.yaml", {"run.duration_s=20", "run.window_s=5"}));
  auto steps = [&](double until) {
    while (sim.t() < until - 1e-9) ASSERT_TRUE(sim.step());
  };
  steps(5.0);
  sim.slave_core().set_input_stream(sim.t(), InputStream::kEnded, "test: master stream ended");
  sim.master_core().set_input_stream(sim.t(), InputStream::kChannelLost, "test: slave estimate lost");
  const auto theta = sim.last_record().theta_s_hat;
  steps(8.0);
  EXPECT_TRUE(sim.slave_core().in_safe_mode());
  EXPECT_TRUE(sim.master_core().estimate_stale());
  EXPECT_EQ(std::memcmp(theta.data(), sim.last_record().theta_s_hat.data(), sizeof(double) * 5), 0);
  sim.slave_core().set_input_stream(sim.t(), InputStream::kLive, "test: live");
  sim.master_core().set_input_stream(sim.t(), InputStream::kLive, "test: live");
  steps(20.0);
  const auto s = sim.summary();
  EXPECT_FALSE(s["faulted"].get<bool>());
  const auto& sl = s["safety"]["slave"];
  EXPECT_EQ(sl["transitions_total"], 2);
  EXPECT_NEAR(sl["transitions"][0]["t"].get<double>(), 5.0, 1e-9);
  // Samples keep arriving in the simulator: the hold ends with the first one accepted after 8 s
  // (newer than the one in use: within the effective delay, tenths of a second).
  const double t_leave = sl["transitions"][1]["t"].get<double>();
  EXPECT_GE(t_leave, 8.0);
  EXPECT_LT(t_leave, 8.5);
  EXPECT_NEAR(sl["safe_mode_s"].get<double>(), t_leave - 5.0, 1.5e-3);
  EXPECT_EQ(s["safety"]["master"]["estimate_stale_ticks"], 3000);
  // Tracking recovered after the ramp.
  for (int j = 0; j < 2; ++j) EXPECT_LT(s["e_ps_max_abs"][j].get<double>(), 5e-3);
}

TEST(SimulatorSafety, SafeStopRunsToTheEndAndIsAFaultNotADivergence) {
  ClosedLoopSim sim(load("case1_sine.yaml", {"run.duration_s=5", "run.window_s=2", "safety.slave.qdot_max=0.001"}));
  sim.run(nullptr);
  const auto s = sim.summary();
  EXPECT_TRUE(sim.faulted());
  EXPECT_FALSE(sim.diverged());
  EXPECT_DOUBLE_EQ(s["t_end_s"].get<double>(), 5.0);
  EXPECT_EQ(s["safety"]["slave"]["state"], "fault");
  EXPECT_EQ(s["fault"].get<std::string>().rfind("slave: qdot_s[", 0), 0u) << s["fault"];
  EXPECT_EQ(s["safety"]["slave"]["fault"]["kind"], "limit");
  EXPECT_FALSE(s["safety"]["slave"]["fault_log"].is_null());
}

// A safe stop ends the faulted side's stream, as in the nodes (node_run.hpp end_stream_at_fault):
// the fault tick's sample is its last, and the peer learns it behind the samples in flight, at
// the fault time + the constant delay: the slave then holds for the rest of the run (and does not
// stop itself following a master that only holds), the master keeps the last estimate.
void expect_stream_ended_at_fault(const char* side) {
  const bool master = std::strcmp(side, "master") == 0;
  const double delay = master ? 0.3 : 0.1;
  ClosedLoopSim sim(load("case1_sine.yaml",
                         {"run.duration_s=8", "run.window_s=2", "channel.forward.process=constant",
                          "channel.forward.value_s=0.3", "channel.backward.process=constant",
                          "channel.backward.value_s=0.1", std::string("safety.") + side + ".q_max=[0.008, 2.9]"}));
  sim.run(nullptr);
  const auto s = sim.summary();
  const char* peer = master ? "slave" : "master";
  const auto& f = s["safety"][side];
  ASSERT_EQ(f["state"], "fault") << s["fault"];
  const double t_f = f["fault"]["t"].get<double>();
  EXPECT_GT(t_f, 0.3);
  EXPECT_LT(t_f, 4.0);
  const auto& p = s["safety"][peer];
  EXPECT_FALSE(p["faulted"].get<bool>()) << p["fault"];
  ASSERT_EQ(p["transitions_total"], 1) << p["transitions"];
  const auto& tr = p["transitions"][0];
  EXPECT_EQ(tr["to"], master ? "safe_hold" : "estimate_stale");
  EXPECT_EQ(tr["reason"], master ? SlaveLoopCore::kInputEndedReason : MasterLoopCore::kInputEndedReason);
  EXPECT_NEAR(tr["t"].get<double>(), t_f + delay, 1.5e-3);  // behind the fault tick's sample
  EXPECT_NEAR(p["safe_mode_s"].get<double>(), 8.0 - (t_f + delay), 1.5e-3);  // to the end of the run
}

TEST(SimulatorSafety, AMastersSafeStopEndsItsStreamAndTheSlaveHolds) { expect_stream_ended_at_fault("master"); }
TEST(SimulatorSafety, ASlavesSafeStopEndsItsStreamAndTheMasterKeepsTheLastEstimate) {
  expect_stream_ended_at_fault("slave");
}

}  // namespace
}  // namespace teleop
