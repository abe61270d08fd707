// RK4 is fourth-order: on a system with a known solution, halving h divides the error by ~16.
#include <gtest/gtest.h>

#include <cmath>

#include "teleop/types.hpp"
#include "teleop/util/rk4.hpp"

namespace {
using X = teleop::Vec<2>;

// Damped oscillator x'' + 2 z w x' + w^2 x = 0, x(0) = 1, x'(0) = 0: closed-form solution.
double exact(double t, double w, double z) {
  const double wd = w * std::sqrt(1 - z * z);
  return std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t));
}

double error_at(double T, double h, double w, double z) {
  auto f = [&](double, const X& x) { return X(x(1), -2 * z * w * x(1) - w * w * x(0)); };
  X x(1.0, 0.0);
  const int n = static_cast<int>(std::lround(T / h));
  for (int k = 0; k < n; ++k) x = teleop::rk4_step(f, k * h, x, h);
  return std::fabs(x(0) - exact(T, w, z));
}
}  // namespace

TEST(Rk4, ConvergesWithOrderFour) {
  const double w = 20.0, z = 0.1, T = 2.0;
  double prev = error_at(T, 0.01, w, z);
  for (double h : {0.005, 0.0025, 0.00125}) {
    const double e = error_at(T, h, w, z);
    const double order = std::log2(prev / e);
    EXPECT_NEAR(order, 4.0, 0.3) << "h = " << h;
    prev = e;
  }
}

TEST(Rk4, TimeArgumentIsUsed) {
  // x' = cos(t): x(T) = sin(T) exactly for a time-dependent right-hand side.
  using S = teleop::Vec<1>;
  auto f = [](double t, const S&) { return S(std::cos(t)); };
  S x = S::Zero();
  const double h = 0.01;
  for (int k = 0; k < 300; ++k) x = teleop::rk4_step(f, k * h, x, h);
  EXPECT_NEAR(x(0), std::sin(3.0), 1e-10);
}

TEST(Rk4, StagePointsOnAnArrayAreRk4StepBitForBit) {
  // rk4_step_points (the plants' loop form, f told the time point) against rk4_step on the same
  // time-dependent oscillator: the same state, bit for bit, over 2000 steps; the points are t,
  // t + h/2 (k2 and k3) and t + h.
  const double w = 20.0, z = 0.1, h = 1e-3;
  auto rhs = [&](double t, double x0, double x1) { return -2 * z * w * x1 - w * w * x0 + std::cos(3.0 * t); };
  X x(1.0, 0.0);
  double a[2] = {1.0, 0.0};
  int points[3] = {0, 0, 0};
  for (int k = 0; k < 2000; ++k) {
    const double t = k * h;
    x = teleop::rk4_step([&](double tt, const X& s) { return X(s(1), rhs(tt, s(0), s(1))); }, t, x, h);
    const double tp[3] = {t, t + h / 2, t + h};
    teleop::rk4_step_points(
        [&](int p, const double(&s)[2], double(&d)[2]) {
          ++points[p];
          d[0] = s[1];
          d[1] = rhs(tp[p], s[0], s[1]);
        },
        a, h);
    ASSERT_EQ(a[0], x(0)) << k;
    ASSERT_EQ(a[1], x(1)) << k;
  }
  EXPECT_EQ(points[0], 2000);
  EXPECT_EQ(points[1], 4000);
  EXPECT_EQ(points[2], 2000);
}
