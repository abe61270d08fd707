// Delay processes T(t) (thesis 2.8, 4.4, 5.3; digest section 9): bounds, reproducibility,
// distribution, hold structure, rate bound and order preservation, trace interpolation, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "teleop/delay/constant_delay.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/piecewise_delay.hpp"
#include "teleop/delay/smooth_delay.hpp"
#include "teleop/delay/trace_delay.hpp"
#include "teleop/delay/uniform_delay.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using Kind = DelayProcessConfig::Kind;
using teleop::test::kDt;  // 1 kHz send rate
using teleop::test::kInf;
using teleop::test::kNaN;

DelayProcessConfig constant_cfg(double v) {
  DelayProcessConfig c;
  c.kind = Kind::kConstant;
  c.value_s = v;
  return c;
}
DelayProcessConfig range_cfg(Kind kind, double lo, double hi) {
  DelayProcessConfig c;
  c.kind = kind;
  c.min_s = lo;
  c.max_s = hi;
  return c;
}
DelayProcessConfig piecewise_cfg(double lo, double hi, double hold) {
  auto c = range_cfg(Kind::kPiecewise, lo, hi);
  c.hold_s = hold;
  return c;
}
DelayProcessConfig smooth_cfg(double lo, double hi, double rate) {
  auto c = range_cfg(Kind::kSmooth, lo, hi);
  c.max_rate = rate;
  return c;
}
DelayProcessConfig trace_cfg(std::vector<double> t, std::vector<double> d) {
  DelayProcessConfig c;
  c.kind = Kind::kTrace;
  c.trace_t = std::move(t);
  c.trace_delay = std::move(d);
  return c;
}

/// f() must throw std::invalid_argument whose message contains `needle`.
template <class F>
void expect_invalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not mention '" << needle << "'";
  }
}

/// T sampled at t = i * step_ms * 1e-3, i = 0..n-1 (the same t values bit for bit for any caller
/// using the same integer milliseconds).
std::vector<double> sample(DelayProcess& p, std::size_t n, long step_ms = 1) {
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = p.delay_at(static_cast<double>(i * step_ms) * kDt);
  return out;
}

struct BoundCase {
  const char* name;
  DelayProcessConfig cfg;
  double lo, hi;
};

TEST(delay_process, EveryKindStaysInItsBoundsOverAMillionSamples) {
  const std::vector<BoundCase> cases = {
      {"constant", constant_cfg(0.3), 0.3, 0.3},
      {"uniform", range_cfg(Kind::kUniform, 0.1, 2.0), 0.1, 2.0},
      {"piecewise", piecewise_cfg(0.1, 2.0, 0.5), 0.1, 2.0},
      {"smooth", smooth_cfg(0.1, 2.0, 0.5), 0.1, 2.0},
      {"smooth200", smooth_cfg(0.0, 200.0, 0.5), 0.0, 200.0},
      {"trace", trace_cfg({0.0, 100.0, 400.0, 900.0}, {0.2, 1.7, 0.05, 1.0}), 0.05, 1.7},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    auto p = make_delay_process(c.cfg, 7);
    EXPECT_EQ(p->max_delay(), c.hi);
    const auto v = sample(*p, 1'000'000);
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    EXPECT_GE(*mn, c.lo);
    EXPECT_LE(*mx, c.hi);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
  }
}

TEST(delay_process, SameSeedReproducesAndAnotherSeedDiffers) {
  for (const auto& cfg : {range_cfg(Kind::kUniform, 0.0, 2.0), piecewise_cfg(0.0, 2.0, 0.5),
                          smooth_cfg(0.0, 2.0, 0.5)}) {
    SCOPED_TRACE(to_string(cfg.kind));
    auto a = make_delay_process(cfg, 42), b = make_delay_process(cfg, 42),
         c = make_delay_process(cfg, 43);
    const auto va = sample(*a, 100'000), vb = sample(*b, 100'000), vc = sample(*c, 100'000);
    EXPECT_EQ(va, vb);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < va.size(); ++i) differ += va[i] != vc[i];
    EXPECT_GT(differ, va.size() / 2) << "seed 43 should give a different path";
  }
}

TEST(delay_process, UniformMeanVarianceAndHistogramMatchTheory) {
  const double a = 0.5, b = 2.5;
  const std::size_t n = 1'000'000;
  UniformDelay p(a, b, 2024);
  const auto v = sample(p, n);
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / n;
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double var = ss / n;
  const double w = b - a;
  const double var_theory = w * w / 12.0;
  // 5-sigma tolerances: sd(mean) = w/sqrt(12 n); var(s^2) ~ (mu4 - sigma^4)/n, mu4 = w^4/80.
  EXPECT_NEAR(mean, (a + b) / 2.0, 5.0 * w / std::sqrt(12.0 * n));
  EXPECT_NEAR(var, var_theory, 5.0 * std::sqrt((std::pow(w, 4) / 80.0 - var_theory * var_theory) / n));
  // Ten equal bins, each binomial(n, 0.1) within 5 sigma.
  std::vector<std::size_t> bins(10, 0);
  for (double x : v) ++bins[std::min<std::size_t>(9, static_cast<std::size_t>((x - a) / w * 10.0))];
  for (std::size_t k = 0; k < bins.size(); ++k)
    EXPECT_NEAR(static_cast<double>(bins[k]), n * 0.1, 5.0 * std::sqrt(n * 0.1 * 0.9)) << "bin " << k;
}

TEST(delay_process, PiecewiseIsConstantInsideEachHoldAndChangesAcrossHolds) {
  const double hold = 0.25;
  PiecewiseDelay p(0.0, 2.0, hold, 5);
  const auto v = sample(p, 200'000);  // 200 s, 800 intervals
  long k_prev = -1;
  double held = kNaN;
  std::size_t intervals = 0, changes = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const long k = static_cast<long>(std::floor(static_cast<double>(i) * kDt / hold));
    if (k != k_prev) {
      if (k_prev >= 0) changes += v[i] != held;
      ++intervals;
      held = v[i];
      k_prev = k;
    } else {
      ASSERT_EQ(v[i], held) << "value changed inside hold interval " << k << " at i = " << i;
    }
  }
  EXPECT_EQ(intervals, 800u);
  EXPECT_EQ(changes, intervals - 1) << "a continuous draw should differ from the previous one";
}

TEST(delay_process, PiecewiseValueDependsOnlyOnTheIntervalNotTheCallPattern) {
  const double hold = 0.1;
  PiecewiseDelay every1(0.0, 2.0, hold, 11), every7(0.0, 2.0, hold, 11), sparse(0.0, 2.0, hold, 11);
  const auto v1 = sample(every1, 100'000, 1);
  const auto v7 = sample(every7, 100'000 / 7, 7);
  for (std::size_t j = 0; j < v7.size(); ++j) ASSERT_EQ(v7[j], v1[7 * j]) << "t = " << 7 * j << " ms";
  // Query only the middle of every tenth interval: skipped intervals must not shift the values.
  for (long m = 0; m < 100; ++m) {
    const long i_ms = (10 * m) * 100 + 50;  // interval 10m, 50 ms into it
    ASSERT_EQ(sparse.delay_at(static_cast<double>(i_ms) * kDt), v1[i_ms]) << "interval " << 10 * m;
  }
}

void check_smooth_rate_and_order(double lo, double hi, double r, std::uint64_t seed) {
  SmoothDelay p(lo, hi, r, seed);
  const std::size_t n = 1'000'000;
  const auto v = sample(p, n);
  double max_slope = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double t1 = static_cast<double>(i - 1) * kDt, t2 = static_cast<double>(i) * kDt;
    ASSERT_LE(std::abs(v[i] - v[i - 1]), r * (t2 - t1) + 1e-12) << "rate bound broken at i = " << i;
    ASSERT_GT(t2 + v[i], t1 + v[i - 1]) << "t + T(t) not increasing at i = " << i;
    max_slope = std::max(max_slope, std::abs(v[i] - v[i - 1]) / (t2 - t1));
  }
  EXPECT_GT(max_slope, 0.5 * r) << "the path should use rates up to near max_rate";
}

TEST(delay_process, SmoothRespectsTheRateBoundAndKeepsOrder) {
  check_smooth_rate_and_order(0.0, 2.0, 0.5, 1);
  check_smooth_rate_and_order(0.0, 200.0, 0.5, 2);
  check_smooth_rate_and_order(0.5, 1.5, 0.95, 3);
}

TEST(delay_process, SmoothCoversMostOfItsRange) {
  SmoothDelay p(0.0, 2.0, 0.5, 9);
  const auto v = sample(p, 1'000'000);  // 1000 s, a few hundred waypoints
  const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
  EXPECT_LT(*mn, 0.05 * 2.0);
  EXPECT_GT(*mx, 0.95 * 2.0);
}

TEST(delay_process, SmoothDelay200SpendsTimeNearBothBoundsAndAveragesTheMidpoint) {
  // delay200: [0, 200] s, r = 0.5, sampled once a second for 10^6 s (thousands of waypoints).
  SmoothDelay p(0.0, 200.0, 0.5, 2026);
  const std::size_t n = 1'000'000;
  double sum = 0.0;
  std::size_t high = 0, low = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double T = p.delay_at(static_cast<double>(i));
    sum += T;
    high += T > 180.0;
    low += T < 20.0;
  }
  EXPECT_NEAR(sum / n, 100.0, 10.0);
  EXPECT_GT(static_cast<double>(high) / n, 0.01) << "should really reach the upper bound";
  EXPECT_GT(static_cast<double>(low) / n, 0.01);
}

TEST(delay_process, SmoothIsAFunctionOfTimeWhateverTheCallSpacing) {
  SmoothDelay every1(0.0, 2.0, 0.5, 17), every7(0.0, 2.0, 0.5, 17), sparse(0.0, 2.0, 0.5, 17);
  const auto v1 = sample(every1, 300'000, 1);
  const auto v7 = sample(every7, 300'000 / 7, 7);
  for (std::size_t j = 0; j < v7.size(); ++j) ASSERT_EQ(v7[j], v1[7 * j]) << "t = " << 7 * j << " ms";
  for (long i_ms = 0; i_ms < 300'000; i_ms += 13'731)
    ASSERT_EQ(sparse.delay_at(static_cast<double>(i_ms) * kDt), v1[i_ms]) << "t = " << i_ms << " ms";
}

TEST(delay_process, TraceInterpolatesLinearlyExactAtKnotsAndHoldsOutside) {
  const std::vector<double> kt = {1.0, 2.0, 4.0, 4.5, 10.0};
  const std::vector<double> kd = {0.5, 1.5, 0.25, 3.0, 3.0};
  TraceDelay p(kt, kd);
  EXPECT_EQ(p.max_delay(), 3.0);
  // Independent reference: barycentric form on a linearly searched segment.
  auto reference = [&](double t) {
    if (t <= kt.front()) return kd.front();
    if (t >= kt.back()) return kd.back();
    std::size_t i = 0;
    while (!(t >= kt[i] && t < kt[i + 1])) ++i;
    const double h = kt[i + 1] - kt[i];
    return kd[i] * (kt[i + 1] - t) / h + kd[i + 1] * (t - kt[i]) / h;
  };
  for (long i_ms = -2000; i_ms <= 12'000; ++i_ms) {
    const double t = static_cast<double>(i_ms) * kDt;
    ASSERT_NEAR(p.delay_at(t), reference(t), 1e-12) << "t = " << t;
  }
  TraceDelay fresh(kt, kd);
  for (std::size_t i = 0; i < kt.size(); ++i) EXPECT_EQ(fresh.delay_at(kt[i]), kd[i]) << "knot " << i;
  EXPECT_EQ(fresh.delay_at(-100.0), kd.front());  // going back is allowed for a trace
  EXPECT_EQ(fresh.delay_at(1e6), kd.back());
  // Random query order gives the same values as the reference (cursor re-search).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 11.0);
  for (int k = 0; k < 10'000; ++k) {
    const double t = u(rng);
    ASSERT_NEAR(fresh.delay_at(t), reference(t), 1e-12) << "t = " << t;
  }
}

TEST(delay_process, SinglePointTraceIsConstant) {
  TraceDelay p({5.0}, {0.7});
  EXPECT_EQ(p.delay_at(0.0), 0.7);
  EXPECT_EQ(p.delay_at(5.0), 0.7);
  EXPECT_EQ(p.delay_at(50.0), 0.7);
  EXPECT_EQ(p.max_delay(), 0.7);
}

TEST(delay_process, ConstructorsRejectBadParametersNamingTheField) {
  expect_invalid([] { ConstantDelay{-0.1}; }, "value_s");
  expect_invalid([] { ConstantDelay{kNaN}; }, "value_s");
  expect_invalid([] { UniformDelay(2.0, 1.0, 0); }, "min_s");
  expect_invalid([] { UniformDelay(-1.0, 1.0, 0); }, "min_s");
  expect_invalid([] { UniformDelay(0.0, kInf, 0); }, "max_s");
  expect_invalid([] { PiecewiseDelay(0.0, 1.0, 0.0, 0); }, "hold_s");
  expect_invalid([] { PiecewiseDelay(0.0, 1.0, -1.0, 0); }, "hold_s");
  expect_invalid([] { PiecewiseDelay(0.0, 1.0, kNaN, 0); }, "hold_s");
  expect_invalid([] { PiecewiseDelay(1.0, 0.5, 1.0, 0); }, "min_s");
  expect_invalid([] { SmoothDelay(0.0, 1.0, 0.0, 0); }, "max_rate");
  expect_invalid([] { SmoothDelay(0.0, 1.0, 1.0, 0); }, "max_rate");
  expect_invalid([] { SmoothDelay(0.0, 1.0, -0.5, 0); }, "max_rate");
  expect_invalid([] { SmoothDelay(0.0, 1.0, kNaN, 0); }, "max_rate");
  expect_invalid([] { SmoothDelay(0.0, kNaN, 0.5, 0); }, "max_s");
  expect_invalid([] { TraceDelay({}, {}); }, "non-empty");
  expect_invalid([] { TraceDelay({0.0, 1.0, 2.0}, {0.1, 0.2}); }, "trace_delay");
  expect_invalid([] { TraceDelay({0.0, 1.0, 1.0}, {0.1, 0.2, 0.3}); }, "strictly increasing");
  expect_invalid([] { TraceDelay({0.0, 2.0, 1.0}, {0.1, 0.2, 0.3}); }, "strictly increasing");
  expect_invalid([] { TraceDelay({0.0, kInf}, {0.1, 0.2}); }, "trace_t[1]");
  expect_invalid([] { TraceDelay({0.0, 1.0}, {0.1, -0.2}); }, "trace_delay[1]");
  expect_invalid([] { TraceDelay({0.0, 1.0}, {kNaN, 0.2}); }, "trace_delay[0]");
  expect_invalid([] { make_delay_process(trace_cfg({}, {}), 0); }, "trace");
  expect_invalid([] { make_delay_process(range_cfg(Kind::kUniform, 3.0, 1.0), 0); }, "min_s");
}

TEST(delay_process, TimeMustBeFiniteAndNotGoBackForStatefulProcesses) {
  PiecewiseDelay pw(0.0, 1.0, 0.5, 1);
  SmoothDelay sm(0.0, 1.0, 0.5, 1);
  TraceDelay tr({0.0, 1.0}, {0.1, 0.2});
  expect_invalid([&] { pw.delay_at(kNaN); }, "t_send");
  expect_invalid([&] { sm.delay_at(kInf); }, "t_send");
  expect_invalid([&] { tr.delay_at(kNaN); }, "t_send");
  pw.delay_at(10.0);
  sm.delay_at(100.0);
  EXPECT_NO_THROW(pw.delay_at(10.1));  // same hold interval
  expect_invalid([&] { pw.delay_at(2.0); }, "t_send");
  expect_invalid([&] { sm.delay_at(0.0); }, "t_send");
}

TEST(delay_process, FactoryBuildsEachKindWithItsBound) {
  EXPECT_EQ(make_delay_process(constant_cfg(0.4), 0)->max_delay(), 0.4);
  EXPECT_EQ(make_delay_process(constant_cfg(0.4), 0)->delay_at(3.0), 0.4);
  EXPECT_EQ(make_delay_process(range_cfg(Kind::kUniform, 0.0, 2.0), 0)->max_delay(), 2.0);
  EXPECT_EQ(make_delay_process(piecewise_cfg(0.0, 3.0, 1.0), 0)->max_delay(), 3.0);
  EXPECT_EQ(make_delay_process(smooth_cfg(0.0, 200.0, 0.5), 0)->max_delay(), 200.0);
  EXPECT_EQ(make_delay_process(trace_cfg({0.0, 1.0}, {0.3, 0.9}), 0)->max_delay(), 0.9);
  // A degenerate range is a constant, for every random kind.
  for (auto cfg : {range_cfg(Kind::kUniform, 0.8, 0.8), piecewise_cfg(0.8, 0.8, 0.1),
                   smooth_cfg(0.8, 0.8, 0.5)}) {
    auto p = make_delay_process(cfg, 1);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(p->delay_at(i * kDt), 0.8) << to_string(cfg.kind);
  }
}

TEST(delay_process, KindNames) {
  EXPECT_STREQ(to_string(Kind::kConstant), "constant");
  EXPECT_STREQ(to_string(Kind::kUniform), "uniform");
  EXPECT_STREQ(to_string(Kind::kPiecewise), "piecewise");
  EXPECT_STREQ(to_string(Kind::kSmooth), "smooth");
  EXPECT_STREQ(to_string(Kind::kTrace), "trace");
}

}  // namespace
}  // namespace teleop
