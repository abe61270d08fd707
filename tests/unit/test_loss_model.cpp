// LossModel: Bernoulli draws unchanged, the Gilbert-Elliott chain's stationary loss rate and
// burst lengths, outage windows, determinism, parameter checks, and the same losses through DelayLine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "teleop/delay/delay_line.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/loss_model.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using teleop::test::kDt;

std::vector<char> draw(LossModel m, std::size_t n) {
  std::vector<char> lost(n);
  for (std::size_t i = 0; i < n; ++i) lost[i] = m.lose(static_cast<double>(i) * kDt);
  return lost;
}

TEST(loss_model, BernoulliMakesTheDrawsDelayLineAlwaysMade) {
  // The pre-loss-model DelayLine: one uniform_real_distribution draw per sample when loss > 0.
  const double p = 0.3;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<char> got = draw(LossModel::bernoulli(p, 99), 50'000);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], unit(rng) < p) << "sample " << i;
  const std::vector<char> none = draw(LossModel::bernoulli(0.0, 99), 1000);
  EXPECT_EQ(none, std::vector<char>(1000, 0));
}

TEST(loss_model, GilbertElliottStationaryLossRate) {
  // pi_b = p_gb / (p_gb + p_bg); loss rate = pi_b loss_bad + pi_g loss_good.
  const GilbertElliottParams ge{0.02, 0.1, 0.01, 0.7};
  const double pi_b = ge.p_good_to_bad / (ge.p_good_to_bad + ge.p_bad_to_good), pi_g = 1.0 - pi_b;
  const double expected = pi_b * ge.loss_bad + pi_g * ge.loss_good;
  const std::size_t n = 1'000'000;
  LossModel m = LossModel::gilbert_elliott(ge, 5);
  std::uint64_t lost = 0;
  for (std::size_t i = 0; i < n; ++i) lost += m.lose(static_cast<double>(i) * kDt);
  // Standard error of a Markov-modulated mean: the state's part is correlated with
  // rho = 1 - p_gb - p_bg, integrated autocorrelation (1 + rho) / (1 - rho).
  const double rho = 1.0 - ge.p_good_to_bad - ge.p_bad_to_good, tau = (1.0 + rho) / (1.0 - rho);
  const double var_state = pi_b * pi_g * std::pow(ge.loss_bad - ge.loss_good, 2);
  const double se = std::sqrt((expected * (1.0 - expected) + var_state * (tau - 1.0)) / n);
  EXPECT_NEAR(static_cast<double>(lost) / n, expected, 5.0 * se);
  EXPECT_EQ(m.lost(), lost);
  EXPECT_EQ(m.samples(), n);
  EXPECT_NEAR(m.bad_state_fraction(), pi_b, 5.0 * std::sqrt(pi_b * pi_g * tau / n));
}

TEST(loss_model, MeanBurstLengthIsOneOverPBadToGood) {
  // loss_bad = 1, loss_good = 0: a burst is a stay in the bad state, geometric with mean 1/p_bg;
  // a gap is a stay in the good state, mean 1/p_gb.
  const GilbertElliottParams ge{0.005, 0.02, 0.0, 1.0};
  const std::vector<char> lost = draw(LossModel::gilbert_elliott(ge, 17), 2'000'000);
  std::vector<double> bursts, gaps;
  // Runs between two changes of state; the first (cut by the start) and the last (never closed)
  // are not counted.
  std::size_t run_start = 0;
  bool after_first_change = false;
  for (std::size_t i = 1; i < lost.size(); ++i) {
    if (lost[i] == lost[i - 1]) continue;
    if (after_first_change) (lost[i - 1] ? bursts : gaps).push_back(static_cast<double>(i - run_start));
    after_first_change = true;
    run_start = i;
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  ASSERT_GT(bursts.size(), 1000u);
  ASSERT_GT(gaps.size(), 1000u);
  const double mb = 1.0 / ge.p_bad_to_good, mg = 1.0 / ge.p_good_to_bad;
  // Geometric: sd = sqrt(1 - p) / p; 5 standard errors of the mean.
  EXPECT_NEAR(mean(bursts), mb, 5.0 * std::sqrt(1.0 - ge.p_bad_to_good) * mb / std::sqrt(bursts.size()));
  EXPECT_NEAR(mean(gaps), mg, 5.0 * std::sqrt(1.0 - ge.p_good_to_bad) * mg / std::sqrt(gaps.size()));
}

TEST(loss_model, BernoulliLossHasShortBursts) {
  // The same 20 % loss without memory: bursts have mean 1 / (1 - p) = 1.25, far from GE's 50.
  const std::vector<char> lost = draw(LossModel::bernoulli(0.2, 3), 500'000);
  std::size_t bursts = 0, in_burst = 0;
  for (std::size_t i = 0; i < lost.size(); ++i) {
    in_burst += lost[i];
    bursts += lost[i] && (i == 0 || !lost[i - 1]);
  }
  EXPECT_NEAR(static_cast<double>(in_burst) / bursts, 1.25, 0.02);
}

TEST(loss_model, OutageWindowsDropExactlyTheSamplesInside) {
  const std::vector<OutageWindow> w = {{1.0, 1.5}, {2.0, 2.25}, {2.25, 3.0}};
  LossModel m = LossModel::bernoulli(0.0, 1, w);
  // Half-open: start lost, end kept.
  EXPECT_FALSE(m.lose(0.999));
  EXPECT_TRUE(m.lose(1.0));
  EXPECT_TRUE(m.lose(1.4999));
  EXPECT_FALSE(m.lose(1.5));
  EXPECT_FALSE(m.lose(1.9999));
  EXPECT_TRUE(m.lose(2.0));
  EXPECT_TRUE(m.lose(2.25));  // adjacent windows: no gap
  EXPECT_TRUE(m.lose(2.9999));
  EXPECT_FALSE(m.lose(3.0));
  EXPECT_FALSE(m.lose(1e6));
  EXPECT_EQ(m.lost(), 5u);
  EXPECT_EQ(m.lost_in_outage(), 5u);
}

TEST(loss_model, OutageLeavesTheDrawsOutsideItUnchanged) {
  const GilbertElliottParams ge{0.01, 0.05, 0.02, 0.9};
  const std::vector<OutageWindow> w = {{2.0, 4.0}, {7.5, 7.6}};
  const std::size_t n = 10'000;
  const std::vector<char> plain = draw(LossModel::gilbert_elliott(ge, 8), n);
  LossModel with = LossModel::gilbert_elliott(ge, 8, w);
  std::uint64_t inside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const bool in = (t >= 2.0 && t < 4.0) || (t >= 7.5 && t < 7.6);
    inside += in;
    ASSERT_EQ(with.lose(t), in || plain[i]) << "t = " << t;
  }
  EXPECT_EQ(with.lost_in_outage(), inside);
}

TEST(loss_model, SameSeedSameLossesOtherSeedOthers) {
  const GilbertElliottParams ge{0.02, 0.05, 0.0, 1.0};
  const auto a = draw(LossModel::gilbert_elliott(ge, 42), 20'000);
  EXPECT_EQ(a, draw(LossModel::gilbert_elliott(ge, 42), 20'000));
  EXPECT_NE(a, draw(LossModel::gilbert_elliott(ge, 43), 20'000));
}

TEST(loss_model, BadParametersAreRefusedByName) {
  auto message = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  EXPECT_NE(message([] { LossModel::bernoulli(1.0, 1); }).find("loss"), std::string::npos);
  EXPECT_NE(message([] { LossModel::gilbert_elliott({0.1, 0.0, 0.0, 1.0}, 1); }).find("p_bad_to_good"),
            std::string::npos);
  EXPECT_NE(message([] { LossModel::gilbert_elliott({1.5, 0.5, 0.0, 1.0}, 1); }).find("p_good_to_bad"),
            std::string::npos);
  EXPECT_NE(message([] { LossModel::gilbert_elliott({0.1, 0.5, 1.0, 1.0}, 1); }).find("loss_good"),
            std::string::npos);
  EXPECT_NE(message([] { LossModel::gilbert_elliott({0.1, 0.5, 0.0, NAN}, 1); }).find("loss_bad"),
            std::string::npos);
  EXPECT_NE(message([] { LossModel::bernoulli(0.0, 1, {{2.0, 1.0}}); }).find("outage[0]"), std::string::npos);
  EXPECT_NE(message([] { LossModel::bernoulli(0.0, 1, {{0.0, 2.0}, {1.0, 3.0}}); }).find("outage[1]"),
            std::string::npos);
  EXPECT_NE(message([] { LossModel::bernoulli(0.0, 1, {{0.0, INFINITY}}); }).find("finite"), std::string::npos);
}

TEST(loss_model, DelayLineLosesWhatItsModelDecides) {
  // Through DelayLine (as the simulator and the shaper use it): the samples that never come out
  // are exactly those a standalone model with the same seed loses, and T is drawn regardless.
  DelayProcessConfig c;
  c.kind = DelayProcessConfig::Kind::kUniform;
  c.min_s = 0.0;
  c.max_s = 0.3;
  c.loss_model = LossModelKind::kGilbertElliott;
  c.ge = {0.004, 0.02, 0.01, 0.95};
  c.outage = {{3.0, 5.0}};
  const std::size_t n = 20'000;
  DelayLine<int> line(make_delay_process(c, 1), make_loss_model(c, 2), 2000);
  DelayLine<int> clean(make_delay_process(c, 1), LossModel::bernoulli(0.0, 2), 2000);
  const std::vector<char> expected = draw(make_loss_model(c, 2), n);
  std::vector<char> released(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    double T = 0.0, T_clean = 0.0;
    line.push(t, t, i, 0, &T);
    clean.push(t, t, i, 0, &T_clean);
    ASSERT_EQ(T, T_clean) << "loss consumed a delay draw at sample " << i;
    line.release_due(t, [&](const DelayLine<int>::Entry& e) { released[e.seq] = 1; });
  }
  line.release_due(1e9, [&](const DelayLine<int>::Entry& e) { released[e.seq] = 1; });
  std::uint64_t lost = 0, in_outage = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_NE(released[i], expected[i]) << "sample " << i;
    lost += expected[i];
    const double t = static_cast<double>(i) * kDt;
    in_outage += t >= 3.0 && t < 5.0;
  }
  EXPECT_EQ(line.lost(), lost);
  EXPECT_EQ(line.loss_model().lost_in_outage(), in_outage);
  EXPECT_NEAR(static_cast<double>(in_outage), 2000.0, 1.0);  // 2 s at 1 kHz
  EXPECT_GT(line.loss_model().bad_state_fraction(), 0.0);
}

}  // namespace
}  // namespace teleop
