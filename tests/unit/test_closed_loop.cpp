// Closed-loop runs of the in-process simulator (thesis 4.5, 4.6; digest 5, 9).
#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop_run.hpp"

using teleop::ClosedLoopSim;
using teleop::ExperimentConfig;

namespace {
ExperimentConfig load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return teleop::test::load_shipped(name, sets);
}
nlohmann::json run(const ExperimentConfig& cfg) { return teleop::test::run_to_end(cfg); }
using teleop::test::max_of;
}  // namespace

TEST(ClosedLoop, Case1WithUpToTwoSecondDelaysConverges) {
  // Long enough for theta_ext_hat to converge (K_hat has a time constant of tens of seconds).
  const auto s = run(load("case1_sine.yaml", {"run.duration_s=300", "run.window_s=20"}));
  ASSERT_FALSE(s["diverged"].get<bool>()) << s.dump(2);
  // Final-window tracking: the sgn ripple on joint 2 is ~1e-3 rad (digest 10); q itself is ~1e-2 rad.
  EXPECT_LT(max_of(s["e_pm_rms"]), 2e-3);
  EXPECT_LT(max_of(s["e_ps_rms"]), 2e-3);
  EXPECT_LT(max_of(s["e_pm_max_abs"]), 5e-3);
  EXPECT_LT(max_of(s["e_ps_max_abs"]), 5e-3);
  // theta_ext_hat near [4.5, 100, -0.2].
  EXPECT_NEAR(s["theta_ext_final"][0].get<double>(), 4.5, 0.2);
  EXPECT_NEAR(s["theta_ext_final"][1].get<double>(), 100.0, 2.0);
  EXPECT_NEAR(s["theta_ext_final"][2].get<double>(), -0.2, 0.02);
  // The delays really were up to 2 s per sample, while the effective delay is small (digest 9).
  EXPECT_GT(s["delay_fwd"]["requested_max_s"].get<double>(), 1.9);
  EXPECT_LT(s["delay_fwd"]["effective_mean_s"].get<double>(), 0.2);
}

TEST(ClosedLoop, Case1DesiredTrajectoryBandMatchesThesisOnceConverged) {
  // Thesis 4.5: q_d between -0.008 and 0.01205 rad = (tau_hum - C) / K with G_d = 0.
  const auto s = run(load("case1_sine.yaml", {"run.duration_s=600", "run.window_s=20"}));
  ASSERT_FALSE(s["diverged"].get<bool>());
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(s["q_d_range"][j][0].get<double>(), (-1.0 + 0.2) / 100.0, 3e-4) << "joint " << j + 1;
    EXPECT_NEAR(s["q_d_range"][j][1].get<double>(), (1.0 + 0.2) / 100.0, 3e-4) << "joint " << j + 1;
  }
}

// The printed sign runs away within a second; the safety layer stops it (a joint-velocity limit
// or the divergence bound, whichever trips first) and the run ends as a fault.
TEST(ClosedLoop, PrintedAdaptiveLawSignRunsAwayAndIsStopped) {
  const auto s = run(load("case1_sine.yaml", {"run.duration_s=10", "run.window_s=5", "master.adaptive_law=printed"}));
  EXPECT_TRUE(s["faulted"].get<bool>());
  EXPECT_LT(s["safety"]["master"]["fault"]["t"].get<double>(), 1.0);
}

TEST(ClosedLoop, PrintedSlaveAdaptiveLawSignRunsAwayAndIsStopped) {
  const auto s = run(load("case1_sine.yaml", {"run.duration_s=10", "run.window_s=5", "slave.adaptive_law=printed"}));
  EXPECT_TRUE(s["faulted"].get<bool>());
  EXPECT_LT(s["safety"]["slave"]["fault"]["t"].get<double>(), 1.0);
}

TEST(ClosedLoop, PrintedSignWithoutJointLimitsStillDiverges) {
  // With the velocity and position limits out of the way, the divergence bound stops the run as before.
  const auto s = run(load("case1_sine.yaml", {"run.duration_s=10", "run.window_s=5", "master.adaptive_law=printed",
                                              "safety.master.qdot_max=1e9", "safety.slave.qdot_max=1e9",
                                              "safety.master.q_min=-1e9", "safety.master.q_max=1e9",
                                              "safety.slave.q_min=-1e9", "safety.slave.q_max=1e9",
                                              // no driver here; hold_damped must fit tau_max up to qdot_max
                                              "safety.driver_damping=0"}));
  EXPECT_TRUE(s["diverged"].get<bool>());
  EXPECT_LT(s["t_end_s"].get<double>(), 10.0);
}

TEST(ClosedLoop, DeterministicForASeedAndDifferentForAnother) {
  const auto a = run(load("case1_sine.yaml", {"run.duration_s=20", "run.window_s=5"}));
  const auto b = run(load("case1_sine.yaml", {"run.duration_s=20", "run.window_s=5"}));
  const auto c = run(load("case1_sine.yaml", {"run.duration_s=20", "run.window_s=5", "run.seed=99"}));
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_NE(a["delay_fwd"].dump(), c["delay_fwd"].dump());
}

TEST(ClosedLoop, Case2SquareInputStaysStable) {
  const auto s = run(load("case2_square.yaml", {"run.duration_s=120", "run.window_s=20"}));
  ASSERT_FALSE(s["diverged"].get<bool>());
  EXPECT_LT(max_of(s["e_ps_rms"]), 5e-3);
}

TEST(ClosedLoop, LongSmoothDelayKeepsOrderAndReportsLongEffectiveDelay) {
  const auto s = run(load("delay200.yaml", {"run.duration_s=300", "run.window_s=20"}));
  ASSERT_FALSE(s["diverged"].get<bool>());
  // The smooth process keeps order: nothing arrives stale, and the effective delay is long.
  EXPECT_EQ(s["delay_fwd"]["dropped_stale"].get<int>(), 0);
  EXPECT_GT(s["delay_fwd"]["effective_mean_s"].get<double>(), 10.0);
}
