// H_r(s) = 1/(Z_r s + 1)^2 (3.4.1): unit DC gain, exact step response, derivative of a ramp, on
// both instantiations (joint_count.hpp): the two-link arm's fixed-size one and the run-time-sized one.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "teleop/control/reference_filter.hpp"

using J = teleop::Vec<2>;

namespace {
template <class T>
class ReferenceFilterN : public ::testing::Test {
 protected:
  using Filter = teleop::ReferenceFilterT<T::value>;
};
using Instantiations = ::testing::Types<std::integral_constant<int, teleop::kTwoLinkN>,
                                        std::integral_constant<int, teleop::kDynamicJoints>>;
}  // namespace
TYPED_TEST_SUITE(ReferenceFilterN, Instantiations);

TYPED_TEST(ReferenceFilterN, StepResponseMatchesContinuousTimeSolution) {
  using Filter = typename TestFixture::Filter;
  // y(t) = u (1 - (1 + t/Z) e^{-t/Z}), v = u t/Z^2 e^{-t/Z} for a unit step from rest.
  const double Z = 0.05, dt = 1e-3;
  Filter f(Z, dt, J::Zero());
  const J u(1.0, -2.0);
  for (int k = 0; k <= 500; ++k) {
    const double t = k * dt;
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(f.y()(j), u(j) * (1 - (1 + t / Z) * std::exp(-t / Z)), 1e-12);
      EXPECT_NEAR(f.v()(j), u(j) * t / (Z * Z) * std::exp(-t / Z), 1e-10);
    }
    f.advance(u);
  }
}

TYPED_TEST(ReferenceFilterN, UnitDcGain) {
  using Filter = typename TestFixture::Filter;
  Filter f(0.05, 1e-3, J::Zero());
  const J u(0.3, -0.7);
  for (int k = 0; k < 5000; ++k) f.advance(u);
  EXPECT_NEAR((f.y() - u).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.v().norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.a(u).norm(), 0.0, 1e-9);
}

TYPED_TEST(ReferenceFilterN, RampDerivativeAndLag) {
  using Filter = typename TestFixture::Filter;
  // For u = r t the output settles to y = r (t - 2 Z), v = r, a = 0.
  const double Z = 0.05, dt = 1e-3, r = 0.4;
  Filter f(Z, dt, J::Zero());
  double t = 0.0;
  for (int k = 0; k < 3000; ++k, t += dt) f.advance(J::Constant(r * t));  // u held on [t, t + dt)
  const J u = J::Constant(r * t);
  // With a zero-order-held staircase input the equivalent ramp lags by dt/2.
  EXPECT_NEAR(f.v()(0), r, 1e-4 * r);  // staircase ripple is O((dt/Z)^2) r
  EXPECT_NEAR(f.y()(0), r * (t - 2 * Z - dt / 2), 1e-3 * r * dt);
  EXPECT_NEAR(f.a(u)(1), 0.0, 0.5 * r / Z);  // within the staircase ripple
}

TYPED_TEST(ReferenceFilterN, RejectsNonPositiveTimeConstant) {
  using Filter = typename TestFixture::Filter;
  EXPECT_THROW(Filter(0.0, 1e-3, J::Zero()), std::invalid_argument);
  EXPECT_THROW(Filter(-1.0, 1e-3, J::Zero()), std::invalid_argument);
}
