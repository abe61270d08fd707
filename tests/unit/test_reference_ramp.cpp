// ReferenceRamp (issue 6 §2): the filter input is continuous across a resume; between ticks it
// moves at most |q_live - q_hold| dt / ramp_s plus the live motion, and it is the live position
// from ramp_s on.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "teleop/control/reference_ramp.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

TEST(ReferenceRamp, NoJumpAndBoundedStepForAMovingLivePosition) {
  const double dt = 1e-3, ramp_s = 0.5, t0 = 3.0;
  ReferenceRamp ramp(ramp_s);
  const V2 q_hold(0.2, -0.1);
  ramp.start(t0, q_hold);
  auto live = [](double t) { return V2(0.01 * std::sin(2.0 * t), -0.3 + 0.02 * std::cos(3.0 * t)); };
  V2 prev = q_hold;  // the filter input before the resume (the hold)
  double max_excess = -1.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = t0 + k * dt;
    const V2 r = ramp.blend(t, live(t));
    const V2 live_step = k ? V2(live(t) - live(t - dt)) : V2(V2::Zero());
    for (int j = 0; j < 2; ++j) {
      const double bound = std::fabs(live(t)(j) - q_hold(j)) * dt / ramp_s + std::fabs(live_step(j)) + 1e-15;
      max_excess = std::max(max_excess, std::fabs(r(j) - prev(j)) - bound);
    }
    if (t >= t0 + ramp_s) {
      EXPECT_EQ(r, live(t)) << "t = " << t;
    }
    prev = r;
  }
  EXPECT_LE(max_excess, 0.0);
  EXPECT_FALSE(ramp.active());
}

TEST(ReferenceRamp, ZeroDurationTakesTheLivePositionAtOnce) {
  ReferenceRamp ramp(0.0);
  ramp.start(1.0, V2(1.0, 1.0));
  EXPECT_FALSE(ramp.active());
  EXPECT_EQ(ramp.blend(1.0, V2(0.5, 0.25)), V2(0.5, 0.25));
}

TEST(ReferenceRamp, InactiveRampPassesTheInputThrough) {
  ReferenceRamp ramp(1.0);
  const V2 x(0.123, -4.5);
  EXPECT_EQ(ramp.blend(7.0, x), x);
}

}  // namespace
}  // namespace teleop
