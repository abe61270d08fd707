// The loop cores' energy increment (system/actuator_power.hpp, E_m and E_s): tau . qdot exactly as
// two products and one sum for n = 2 (Eigen's dot for other n), and nothing when any entry of
// tau or qdot is inf or NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../../common/src/system/actuator_power.hpp"

namespace teleop {
namespace {

TEST(ActuatorPower, IsTheDotProductOfFiniteVectorsAndNothingOtherwise) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-5.0, 160.0);
  std::uniform_int_distribution<int> special(0, 9);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  int finite_seen = 0, skipped = 0;
  for (const int n : {2, 3}) {
    for (int k = 0; k < 20000; ++k) {
      JointVec tau(n), qdot(n);
      bool finite = true;
      for (JointVec* v : {&tau, &qdot})
        for (int i = 0; i < n; ++i) {
          const int s = special(rng);
          (*v)(i) = s == 0 ? nan : s == 1 ? inf : s == 2 ? -inf : unit(rng) * std::pow(10.0, exponent(rng));
          finite &= std::isfinite((*v)(i));
        }
      double power = -7.0;
      ASSERT_EQ(system_detail::finite_power(tau, qdot, power), finite) << "n " << n << " k " << k;
      if (!finite) {
        EXPECT_EQ(power, -7.0);  // untouched
        ++skipped;
        continue;
      }
      ++finite_seen;
      double expect = tau(0) * qdot(0);
      for (int i = 1; i < n; ++i) expect += tau(i) * qdot(i);
      const double want = n == 2 ? expect : tau.dot(qdot);  // n = 2: the same two products and sum
      // A product may overflow: inf, or NaN for inf - inf (the same in both).
      EXPECT_TRUE(power == want || (std::isnan(power) && std::isnan(want))) << power << " vs " << want;
    }
  }
  EXPECT_GT(finite_seen, 1000);
  EXPECT_GT(skipped, 1000);
}

}  // namespace
}  // namespace teleop
