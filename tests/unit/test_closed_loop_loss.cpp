// Closed-loop runs of the simulator under sample loss (issue 6 section 4 "Loss"): independent
// 30 % loss both ways, Gilbert-Elliott bursts (mean 50 samples, 20 % average) and a 2 s outage.
// The bound on the final window is relative to the loss-free run of the same seed, per joint.
// The receiver holds the newest sample (digest 9), so loss only lengthens the effective delay
// (measured, Case 1 seed 1: mean 0.055 s loss-free, 0.066-0.077 s with loss; max 0.19 s, 0.5 s
// in 50-sample bursts, 2.03 s across the outage), still inside the 0-2 s delays the loop is built
// for (§4.5), so the final-window tracking barely moves: measured e_ps rms ratios to the loss-free
// run are 0.98-1.15. kLossFactor = 1.5 leaves three times that change as margin.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "closed_loop_run.hpp"

namespace teleop {
namespace {

using test::max_of;

constexpr double kLossFactor = 1.5;   // final-window e_ps rms against the loss-free run
constexpr double kCase1Bound = 2e-3;  // rad, the loss-free Case 1 bound (sgn ripple, digest 10)

const std::vector<std::string> kLong = {"run.duration_s=300", "run.window_s=20"};  // theta_ext_hat converges

nlohmann::json run(const std::vector<std::string>& extra, const char* config = "case1_sine.yaml") {
  std::vector<std::string> sets = kLong;
  sets.insert(sets.end(), extra.begin(), extra.end());
  return test::run_to_end(test::load_shipped(config, sets));
}

const nlohmann::json& loss_free() {
  static const nlohmann::json s = run({});
  return s;
}

void expect_converged_like_loss_free(const nlohmann::json& s) {
  ASSERT_FALSE(s["diverged"].get<bool>()) << s.dump(2);
  for (int j = 0; j < 2; ++j) {
    const double ref = loss_free()["e_ps_rms"][j].get<double>();
    EXPECT_LT(s["e_ps_rms"][j].get<double>(), kLossFactor * ref) << "joint " << j + 1 << ", loss-free " << ref;
  }
  EXPECT_LT(max_of(s["e_ps_rms"]), kCase1Bound);
  EXPECT_LT(max_of(s["e_pm_rms"]), kCase1Bound);
  // theta_ext_hat still reaches the environment [4.5, 100, -0.2] (as in the loss-free test).
  EXPECT_NEAR(s["theta_ext_final"][1].get<double>(), 100.0, 2.0);
}

double lost_fraction(const nlohmann::json& s, const char* dir) {
  return s[dir]["lost"].get<double>() / s["steps"].get<double>();
}

TEST(ClosedLoopLoss, LossFreeReferenceConverges) {
  const nlohmann::json& s = loss_free();
  ASSERT_FALSE(s["diverged"].get<bool>());
  EXPECT_EQ(s["delay_fwd"]["lost"], 0u);
  EXPECT_EQ(s["delay_fwd"]["loss_model"], "bernoulli");
  EXPECT_FALSE(s["delay_fwd"].contains("bad_state_fraction"));
  EXPECT_LT(max_of(s["e_ps_rms"]), kCase1Bound);
  // The thesis's Case 1 never reaches safety.reference_gap_s: every q_m is taken as it comes.
  const auto& fades = s["safety"]["slave"]["reference_fades"];
  EXPECT_EQ(fades["after_gap"], 0u) << fades.dump();
  EXPECT_LT(fades["gap_max_s"].get<double>(), 0.5 * fades["gap_s"].get<double>()) << fades.dump();
}

TEST(ClosedLoopLoss, IndependentThirtyPercentBothWays) {
  const auto s = run({"channel.forward.loss=0.3", "channel.backward.loss=0.3"});
  // 300 000 samples: a binomial count within 5 standard deviations (0.0042).
  EXPECT_NEAR(lost_fraction(s, "delay_fwd"), 0.3, 0.005);
  EXPECT_NEAR(lost_fraction(s, "delay_bwd"), 0.3, 0.005);
  expect_converged_like_loss_free(s);
}

TEST(ClosedLoopLoss, GilbertElliottBurstsOfFiftySamples) {
  const auto s = run({"channel.forward.loss_model=gilbert_elliott", "channel.forward.ge.p_good_to_bad=0.005",
                      "channel.forward.ge.p_bad_to_good=0.02", "channel.backward.loss_model=gilbert_elliott",
                      "channel.backward.ge.p_good_to_bad=0.005", "channel.backward.ge.p_bad_to_good=0.02"});
  for (const char* dir : {"delay_fwd", "delay_bwd"}) {
    SCOPED_TRACE(dir);
    EXPECT_EQ(s[dir]["loss_model"], "gilbert_elliott");
    // pi_b = 0.2; the state is correlated, integrated autocorrelation (1 + rho) / (1 - rho) = 79
    // with rho = 1 - p_gb - p_bg: 5 standard errors are sqrt(0.16 * 79 / 300000) * 5 = 0.032.
    EXPECT_NEAR(s[dir]["bad_state_fraction"].get<double>(), 0.2, 0.035);
    EXPECT_DOUBLE_EQ(lost_fraction(s, dir), s[dir]["bad_state_fraction"].get<double>());  // loss_bad 1, good 0
  }
  expect_converged_like_loss_free(s);
}

TEST(ClosedLoopLoss, TwoSecondOutageBothWaysRecovers) {
  // The outage ends 8 s before the final window [280, 300] s.
  // With reference_gap_s below the outage, so that the q_m after it is faded in (once).
  const auto s = run({"channel.forward.outage=[[270,272]]", "channel.backward.outage=[[270,272]]",
                      "safety.reference_gap_s=1"});
  for (const char* dir : {"delay_fwd", "delay_bwd"}) {
    EXPECT_NEAR(s[dir]["lost_in_outage"].get<double>(), 2000.0, 1.0) << dir;  // 2 s at 1 kHz
    EXPECT_EQ(s[dir]["lost"], s[dir]["lost_in_outage"]) << dir;
  }
  // The q_m after the outage is 2 s newer than the one before: its step is faded out, once, and
  // the run converges as the loss-free one does.
  const auto& fades = s["safety"]["slave"]["reference_fades"];
  EXPECT_EQ(fades["after_gap"], 1u) << fades.dump();
  EXPECT_GT(fades["gap_max_s"].get<double>(), 2.0) << fades.dump();
  expect_converged_like_loss_free(s);
}

TEST(ClosedLoopLoss, BurstyLossConfigCase) {
  // config/bursty_loss.yaml as shipped (GE both ways, outage [30, 32) s), run long enough to converge.
  const nlohmann::json s = run({}, "bursty_loss.yaml");
  EXPECT_NEAR(s["delay_fwd"]["lost_in_outage"].get<double>(), 2000.0, 1.0);
  expect_converged_like_loss_free(s);
}

}  // namespace
}  // namespace teleop
