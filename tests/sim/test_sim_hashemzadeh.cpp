// controller.type = hashemzadeh (§6.2) through ClosedLoopSim: the loop cores, the channel and the
// safety layer of every controller. Case 1 (sine) and Case 2 (square), and a step of tau_hum, each
// with the default channel (independent per-sample delays uniform in [0, 2] s) and with the smooth
// delay process (0-2 s, |dT/dt| <= 0.5). Every period of every run is checked against bounds stated
// from the scheme (docs/controllers/hashemzadeh.md):
// - no fault, every column the scheme fills finite, the ones it has no meaning for NaN;
// - |e_ps| <= 0.01 rad: the adaptation holds the two arms together (measured max 1.4e-3);
// - |q_m| <= 5e-3 rad: the adaptation's integral action (corner ~ Gamma g^2 / K ~ 1300 rad/s) takes
//   the +-1 N m of tau_hum into g_hat_m, so the master hardly moves (measured max 1.7e-3);
// - |tau| <= 40 N m on joint 1, 15 N m on joint 2, below safety.tau_max (no saturation): gravity at
//   q ~ 0 (24.5, 2.5 N m) + Delta (3) + tau_hum (1) + K_Delta (3) + the coupling of (6.13).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "closed_loop_run.hpp"
#include "unit_shared.hpp"

using namespace teleop;

namespace {
struct Extremes {
  double e_ps = 0.0, q_m = 0.0, tau_m[2] = {0.0, 0.0}, tau_s[2] = {0.0, 0.0};
  bool finite = true, nan_where_none = true, faulted = false;
  long ticks = 0;
};

template <class A>
bool all_finite(const A& a) {
  return std::all_of(a.begin(), a.end(), [](double x) { return std::isfinite(x); });
}
template <class A>
bool all_nan(const A& a) {
  return std::all_of(a.begin(), a.end(), [](double x) { return std::isnan(x); });
}

Extremes run(const std::string& config, std::vector<std::string> sets) {
  sets.push_back("controller.type=hashemzadeh");
  ClosedLoopSim sim(test::load_shipped(config, sets));
  Extremes x;
  while (sim.steps_done() < sim.total_steps() && sim.step()) {
    const TelemetryRecord& r = sim.last_record();
    ++x.ticks;
    x.finite = x.finite && all_finite(r.e_ps) && all_finite(r.tau_m) && all_finite(r.tau_s) && all_finite(r.tau_fb) &&
               all_finite(r.theta_m_hat) && all_finite(r.theta_s_hat) && all_finite(r.q_d) && all_finite(r.e_pm);
    x.nan_where_none = x.nan_where_none && all_nan(r.theta_ext_rx) && all_nan(r.theta_ext_hat) && all_nan(r.tau_ext_hat);
    for (int j = 0; j < 2; ++j) {
      x.e_ps = std::max(x.e_ps, std::fabs(r.e_ps[j]));
      x.q_m = std::max(x.q_m, std::fabs(r.q_m[j]));
      x.tau_m[j] = std::max(x.tau_m[j], std::fabs(r.tau_m[j]));
      x.tau_s[j] = std::max(x.tau_s[j], std::fabs(r.tau_s[j]));
    }
  }
  x.faulted = sim.faulted();
  return x;
}

void expect_bounds(const Extremes& x, long ticks) {
  EXPECT_FALSE(x.faulted);
  EXPECT_EQ(x.ticks, ticks);
  EXPECT_TRUE(x.finite);
  EXPECT_TRUE(x.nan_where_none);
  EXPECT_LE(x.e_ps, 0.01);
  EXPECT_LE(x.q_m, 5e-3);
  EXPECT_LE(x.tau_m[0], 40.0);
  EXPECT_LE(x.tau_m[1], 15.0);
  EXPECT_LE(x.tau_s[0], 40.0);
  EXPECT_LE(x.tau_s[1], 15.0);
}

using teleop::test::kSmooth;
std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
const std::vector<std::string> k60s{"run.duration_s=60", "run.window_s=20"};
const std::vector<std::string> kStep{"human.kind=step", "human.step_time_s=1"};
}  // namespace

TEST(SimHashemzadeh, Case1SineUniformDelays) { expect_bounds(run("case1_sine.yaml", k60s), 60000); }
TEST(SimHashemzadeh, Case1SineSmoothDelays) { expect_bounds(run("case1_sine.yaml", with(k60s, kSmooth)), 60000); }
TEST(SimHashemzadeh, Case2SquareUniformDelays) { expect_bounds(run("case2_square.yaml", k60s), 60000); }
TEST(SimHashemzadeh, Case2SquareSmoothDelays) { expect_bounds(run("case2_square.yaml", with(k60s, kSmooth)), 60000); }
TEST(SimHashemzadeh, StepUniformDelays) { expect_bounds(run("case1_sine.yaml", with(k60s, kStep)), 60000); }
TEST(SimHashemzadeh, StepSmoothDelays) { expect_bounds(run("case1_sine.yaml", with(with(k60s, kStep), kSmooth)), 60000); }

TEST(SimHashemzadeh, SummaryHasTheSameKeysAsArc) {
  const auto h = test::run_to_end(test::load_shipped("case1_sine.yaml", with(k60s, {"controller.type=hashemzadeh"})));
  const auto a = test::run_to_end(test::load_shipped("case1_sine.yaml", k60s));
  for (const auto& [key, value] : a.items()) EXPECT_TRUE(h.contains(key)) << key;
  EXPECT_FALSE(h["faulted"].get<bool>());
  EXPECT_LT(test::max_of(h["e_ps_rms"]), 2e-3);
}
