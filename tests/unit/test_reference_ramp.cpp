// ReferenceRamp (issue 6 §2): the filter input is continuous across a resume; between ticks it
// moves at most |q_live - q_hold| dt / ramp_s plus the live motion, and it is the live position
// from ramp_s on.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "teleop/control/reference_ramp.hpp"
#include "teleop/control/reference_step_fade.hpp"
#include "teleop/control/step_ramp.hpp"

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

// ReferenceStepFade: the filter input is the one used last at the start (nothing steps), differs
// from the input without the fade by exactly (1 - alpha) d0 whatever that input does (so a moving
// reference keeps its motion, unlike ReferenceRamp's fixed start), moves between ticks at most
// |d0| dt / ramp_s plus the input's own motion, and is the input itself from ramp_s on.
TEST(ReferenceStepFade, StartsWhereTheInputWasAndFadesTheOffsetOutAlongAMovingInput) {
  const double dt = 1e-3, ramp_s = 0.4, t0 = 5.0;
  const V2 r_prev(0.1, -0.05);
  auto x = [](double t) { return V2(0.6 + 0.2 * std::sin(3.0 * t), -0.4 + 0.1 * std::cos(5.0 * t)); };
  ReferenceStepFade fade(ramp_s);
  EXPECT_FALSE(fade.active());
  fade.start(t0, r_prev, x(t0));
  const V2 d0 = r_prev - x(t0);
  EXPECT_EQ(fade.offset(), d0);
  V2 prev = r_prev;
  double max_excess = -1.0, max_offset_error = 0.0;
  for (int k = 0; k <= 600; ++k) {
    const double t = t0 + k * dt;
    const V2 r = fade.apply(t, x(t));
    if (k == 0) {
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(r(j), r_prev(j), 1e-15);
    }
    const double alpha = std::min(1.0, (t - t0) / ramp_s);
    const V2 expected_offset = (1.0 - alpha) * d0;
    max_offset_error = std::max(max_offset_error, (r - x(t) - expected_offset).cwiseAbs().maxCoeff());
    const V2 x_step = k ? V2(x(t) - x(t - dt)) : V2(V2::Zero());
    for (int j = 0; j < 2; ++j)
      max_excess = std::max(max_excess, std::fabs(r(j) - prev(j)) -
                                            (std::fabs(d0(j)) * dt / ramp_s + std::fabs(x_step(j)) + 1e-15));
    if (t >= t0 + ramp_s) {
      EXPECT_EQ(r, x(t)) << "t = " << t;
    }
    prev = r;
  }
  EXPECT_LE(max_offset_error, 1e-15);
  EXPECT_LE(max_excess, 0.0);
  EXPECT_FALSE(fade.active());
}

TEST(ReferenceStepFade, ZeroDurationOrAStopTakesTheInputAtOnce) {
  ReferenceStepFade none(0.0);
  none.start(1.0, V2(1.0, 1.0), V2(0.0, 0.0));
  EXPECT_FALSE(none.active());
  EXPECT_EQ(none.apply(1.0, V2(0.5, 0.25)), V2(0.5, 0.25));
  ReferenceStepFade fade(1.0);
  EXPECT_EQ(fade.apply(7.0, V2(0.123, -4.5)), V2(0.123, -4.5));  // never started
  fade.start(7.0, V2(1.0, 1.0), V2(0.0, 0.0));
  EXPECT_TRUE(fade.active());
  fade.stop();
  EXPECT_EQ(fade.apply(7.1, V2(0.2, 0.3)), V2(0.2, 0.3));
}

// StepRamp (the master side's fade-in after a join and blend after a slave's restart): s_i = i / N
// at the i-th step after start(), exactly, and 1 from the N-th on, where the ramp ends; N = 0 never
// runs; a restart begins again from the first step. At whole periods it is the slave's time-based
// ReferenceRamp to rounding.
TEST(StepRamp, IsIOverNUntilItEndsAtTheNthStep) {
  const std::uint64_t n = 500;
  StepRamp ramp(n);
  EXPECT_FALSE(ramp.active());
  ramp.start();
  double prev = 0.0;
  for (std::uint64_t i = 1; i <= n; ++i) {
    ASSERT_TRUE(ramp.active()) << "i = " << i;
    const double s = ramp.advance();
    EXPECT_GT(s, prev);
    if (i < n) {
      EXPECT_EQ(s, static_cast<double>(i) / static_cast<double>(n)) << "i = " << i;
    } else {
      EXPECT_EQ(s, 1.0);
    }
    prev = s;
  }
  EXPECT_FALSE(ramp.active());
  ramp.start();  // a second ramp starts from its first step again
  ASSERT_TRUE(ramp.active());
  EXPECT_EQ(ramp.advance(), 1.0 / static_cast<double>(n));

  StepRamp none(0);
  none.start();
  EXPECT_FALSE(none.active());
}

TEST(StepRamp, AgreesWithTheTimeBasedRampAtWholePeriods) {
  const double dt = 1e-3, ramp_s = 0.25, t0 = 2.0;
  StepRamp steps(static_cast<std::uint64_t>(std::llround(ramp_s / dt)));
  ReferenceRamp time(ramp_s);
  const V2 from(0.0, 0.0), to(1.0, 1.0);
  steps.start();
  time.start(t0, from);
  for (int i = 1; steps.active(); ++i) {
    const double s = steps.advance();
    const V2 r = time.blend(t0 + i * dt, to);
    EXPECT_NEAR(s, r(0), 1e-12) << "step " << i;
  }
  EXPECT_FALSE(time.active());
}

}  // namespace
}  // namespace teleop
