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
