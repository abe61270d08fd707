// Pure parts of the nodes' wire checks (issue 6 §1): the bounds each stream gets from the config
// (plausibility.hpp), the arm driver's deadline decision (command_deadline.hpp) and safe torque.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "teleop/node/command_deadline.hpp"
#include "teleop/node/driver_safe_action.hpp"
#include "teleop/node/plausibility.hpp"
#include "teleop/node/status_line.hpp"
#include "unit_shared.hpp"

namespace teleop::node {
namespace {

using Reason = CommandDeadline::Reason;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ExperimentConfig config() {
  ExperimentConfig c;
  c.safety.master.q_min = {-1.5, -2.5};
  c.safety.master.q_max = {1.0, 2.0};
  c.safety.master.qdot_max = {2.0, 4.0};
  c.safety.slave.q_min = {-0.5, -0.6};
  c.safety.slave.q_max = {0.7, 0.8};
  c.safety.slave.qdot_max = {1.0, 1.5};
  c.safety.slave.tau_max = {30.0, 10.0};
  c.safety.jump_margin_rad = 0.02;
  c.estimator.min = {0.0, 1.0, -3.0};
  c.estimator.max = {10.0, 300.0, 3.0};
  return c;
}

bool inside(const runtime::StreamBounds& b, std::size_t i, double v) { return v >= b.lo[i] && v <= b.hi[i]; }

TEST(Plausibility, QmUsesTheMastersLimitsAndJumpBound) {
  const auto b = q_m_bounds(config());
  EXPECT_EQ(b.lo[0], -1.5);
  EXPECT_EQ(b.hi[1], 2.0);
  EXPECT_TRUE(b.jump);
  EXPECT_EQ(b.rate[1], 4.0);
  EXPECT_EQ(b.jump_margin, 0.02);
}

TEST(Plausibility, ThetaExtUsesTheEstimatorBox) {
  const auto b = theta_ext_bounds(config());
  EXPECT_EQ(b.lo[1], 1.0);
  EXPECT_EQ(b.hi[1], 300.0);
  EXPECT_EQ(b.lo[2], -3.0);
  EXPECT_FALSE(b.jump);
}

TEST(Plausibility, ArmStateMarginsAreStated) {
  const auto b = arm_state_bounds(config(), "slave");
  EXPECT_TRUE(inside(b, 0, 0.7 + kArmStateQMarginRad - 1e-9));  // q just beyond the limit: for the core
  EXPECT_FALSE(inside(b, 0, 0.7 + kArmStateQMarginRad + 1e-9));
  EXPECT_TRUE(inside(b, 3, -kArmStateQdotFactor * 1.5 + 1e-9));  // qdot
  EXPECT_FALSE(inside(b, 3, -kArmStateQdotFactor * 1.5 - 1e-9));
  EXPECT_TRUE(inside(b, 4, kInteractionTauFactor * 30.0));  // tau_ext
  EXPECT_FALSE(inside(b, 5, kInteractionTauFactor * 10.0 + 1e-6));
  // q moves at most kArmStateQdotFactor qdot_max |dt| + jump_margin_rad; qdot and tau_ext have no jump bound.
  EXPECT_TRUE(b.jump);
  EXPECT_EQ(b.jump_margin, config().safety.jump_margin_rad);
  EXPECT_EQ(b.rate[0], kArmStateQdotFactor * config().safety.slave.qdot_max[0]);
  EXPECT_EQ(b.rate[2], std::numeric_limits<double>::infinity());
  EXPECT_EQ(b.rate[4], std::numeric_limits<double>::infinity());
  EXPECT_FALSE(arm_state_bounds(config(), "master").lo[0] == b.lo[0]);  // each side its own limits
  EXPECT_THROW(arm_state_bounds(config(), "left"), std::invalid_argument);
}

TEST(Plausibility, ArmCommandIsTheTorqueLimit) {
  const auto b = arm_command_bounds(config(), "slave");
  EXPECT_EQ(b.lo[0], -30.0);
  EXPECT_EQ(b.hi[1], 10.0);
}

/// A 7-joint arm (the linear model), joint j's limits growing with j.
ExperimentConfig seven_joints() {
  ExperimentConfig c;
  const int n = 7;
  c.arm.model = ArmModelKind::kLinear;
  c.arm.J.assign(n, 1.0);
  c.arm.damping.assign(n, 2.0);
  for (ArmLimitsConfig* l : {&c.safety.master, &c.safety.slave}) {
    l->q_min.resize(n), l->q_max.resize(n), l->qdot_max.resize(n), l->tau_max.resize(n);
    for (int j = 0; j < n; ++j) {
      l->q_min[j] = -1.0 - 0.1 * j;
      l->q_max[j] = 1.0 + 0.1 * j;
      l->qdot_max[j] = 2.0 + j;
      l->tau_max[j] = 80.0 - 10.0 * j;
    }
  }
  c.safety.slave.q_max[6] = 2.75;  // the slave's own joint 7
  c.safety.jump_margin_rad = 0.02;
  return c;
}

using teleop::test::next_down;
using teleop::test::next_up;

/// The bound at value i is exactly `lo` and `hi`: one ulp inside passes, one ulp outside does not.
void expect_box(const runtime::StreamBounds& b, std::size_t i, double lo, double hi) {
  EXPECT_TRUE(inside(b, i, lo) && inside(b, i, next_up(lo)) && !inside(b, i, next_down(lo))) << "value " << i << " lo " << lo;
  EXPECT_TRUE(inside(b, i, hi) && inside(b, i, next_down(hi)) && !inside(b, i, next_up(hi))) << "value " << i << " hi " << hi;
}

TEST(Plausibility, SevenJointsBoundJoint7OneUlpInsideAndOutside) {
  const ExperimentConfig c = seven_joints();
  const auto qm = q_m_bounds(c);
  ASSERT_EQ(qm.width(), 7u);
  expect_box(qm, 6, -1.6, 1.6);  // q_m[6]: the master's limits
  EXPECT_EQ(qm.rate[6], 8.0);
  const auto st = arm_state_bounds(c, "slave");
  ASSERT_EQ(st.width(), 21u);  // q, qdot, tau_ext of 7 joints
  expect_box(st, 6, -1.6 - kArmStateQMarginRad, 2.75 + kArmStateQMarginRad);             // q[6]
  expect_box(st, 13, -kArmStateQdotFactor * 8.0, kArmStateQdotFactor * 8.0);            // qdot[6]
  expect_box(st, 20, -kInteractionTauFactor * 20.0, kInteractionTauFactor * 20.0);      // tau_ext[6]
  const auto cmd = arm_command_bounds(c, "master");
  ASSERT_EQ(cmd.width(), 7u);
  expect_box(cmd, 6, -20.0, 20.0);  // tau[6] <= tau_max
  expect_box(cmd, 0, -80.0, 80.0);
}

TEST(Plausibility, NamesAreBuiltForTheArmsN) {
  const ValueNames q = q_m_names(7), st = arm_state_names(7), cmd = arm_command_names(7);
  ASSERT_EQ(q.size(), 7u);
  EXPECT_STREQ(q.data()[6], "q_m[6]");
  ASSERT_EQ(st.size(), 21u);
  EXPECT_STREQ(st.data()[7], "qdot[0]");
  EXPECT_STREQ(st.data()[20], "tau_ext[6]");
  EXPECT_STREQ(cmd.data()[6], "tau[6]");
  const ValueNames copy = st;  // a copy points at its own strings
  EXPECT_STREQ(copy.data()[20], "tau_ext[6]");
  EXPECT_NE(copy.data()[20], st.data()[20]);
}

TEST(StatusLine, CarriesEveryJointOfTheArm) {
  // The launchers' progress line shows what status.txt holds: all n joints, not the first two.
  teleop::JointVec e(7);
  for (int j = 0; j < 7; ++j) e[j] = (j + 1) * 1e-3;
  const double theta[3] = {4.5, 100.0, -0.2};
  const std::string s = teleop::node::status_line(1.5, "e_ps", e, "theta_ext_hat", theta, "eff_fwd", 0.25);
  EXPECT_EQ(s, "t=1.500 e_ps=1.000e-03,2.000e-03,3.000e-03,4.000e-03,5.000e-03,6.000e-03,7.000e-03 "
               "theta_ext_hat=4.5,100,-0.2 eff_fwd=0.2500");
  teleop::JointVec e2(2);
  e2 << -1.0, 2.0;
  EXPECT_EQ(teleop::node::status_line(0.0, "e_pm", e2, "theta_ext_rx", theta, "eff_bwd", 0.0),
            "t=0.000 e_pm=-1.000e+00,2.000e+00 theta_ext_rx=4.5,100,-0.2 eff_bwd=0.0000");
}

TEST(CommandDeadline, SafeActionAfterExactlyTheDeadlinePeriods) {
  const double dt = 1e-3;
  CommandDeadline w(20, dt);
  EXPECT_EQ(w.decide(0.0, kNaN, kNaN), Reason::kNoCommandYet);
  EXPECT_FALSE(w.entered());
  EXPECT_EQ(w.decide(0.001, 0.001, kNaN), Reason::kNone);
  EXPECT_FALSE(w.resumed());  // starting is not resuming
  // Last command at t = 0.5; ticks 0.501 .. 0.519 apply it (19 periods), 0.520 is the deadline.
  EXPECT_EQ(w.decide(0.5, 0.5, kNaN), Reason::kNone);
  for (int k = 501; k <= 519; ++k) EXPECT_EQ(w.decide(k * dt, 0.5, kNaN), Reason::kNone) << k;
  EXPECT_EQ(w.decide(0.520, 0.5, kNaN), Reason::kDeadline);
  EXPECT_TRUE(w.entered());
  EXPECT_EQ(w.decide(0.521, 0.5, kNaN), Reason::kDeadline);
  EXPECT_FALSE(w.entered());  // entered once
  EXPECT_EQ(w.decide(0.600, 0.600, kNaN), Reason::kNone);
  EXPECT_TRUE(w.resumed());
}

TEST(CommandDeadline, ARefusedCommandHoldsUntilAValidNewerOne) {
  CommandDeadline w(20, 1e-3);
  EXPECT_EQ(w.decide(1.000, 1.000, kNaN), Reason::kNone);
  EXPECT_EQ(w.decide(1.001, 1.000, 1.0012), Reason::kRefused);  // the command of 1.001 was refused
  EXPECT_TRUE(w.entered());
  EXPECT_EQ(w.decide(1.002, 1.000, 1.0012), Reason::kRefused);  // an older valid one is not used
  EXPECT_EQ(w.decide(1.003, 1.003, 1.0012), Reason::kNone);
  EXPECT_TRUE(w.resumed());
  EXPECT_EQ(w.decide(0.0, kNaN, 0.0), Reason::kRefused);  // refused before any valid one
}

TEST(DriverSafeAction, HoldDampedOpposesTheVelocityZeroTorqueIsZero) {
  SafetyConfig s;
  s.driver_damping = {5.0, 1.0};
  const JointVec qdot = (JointVec(2) << 0.2, -0.3).finished();
  s.driver_safe_action = DriverSafeAction::kHoldDamped;
  const JointVec tau = driver_safe_torque(s, s.slave, qdot);
  EXPECT_DOUBLE_EQ(tau(0), -1.0);
  EXPECT_DOUBLE_EQ(tau(1), 0.3);
  EXPECT_LT(tau.dot(qdot), 0.0);  // removes energy
  s.driver_safe_action = DriverSafeAction::kZeroTorque;
  EXPECT_EQ(driver_safe_torque(s, s.slave, qdot), JointVec::Zero(2));
}

// A real arm gets no command beyond its torque bound and none that is not finite from the driver's
// own action either: a runaway arm (qdot far above qdot_max) gets +-tau_max, a joint whose measured
// qdot is not finite gets 0; within qdot_max the config keeps the action unsaturated.
TEST(DriverSafeAction, HoldDampedIsBoundedAndFiniteForAnyMeasuredVelocity) {
  SafetyConfig s;
  s.driver_damping = {5.0, 1.0};
  s.driver_safe_action = DriverSafeAction::kHoldDamped;
  s.slave.tau_max = {100.0, 50.0};
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {100.0, -1e300, inf, -inf, kNaN, 1e-300}) {
    const JointVec tau = driver_safe_torque(s, s.slave, (JointVec(2) << v, -v).finished());
    for (int j = 0; j < 2; ++j) {
      ASSERT_TRUE(std::isfinite(tau(j))) << v;
      ASSERT_LE(std::fabs(tau(j)), s.slave.tau_max[static_cast<std::size_t>(j)]) << v;
      if (std::isfinite(v) && v != 0.0) {
        EXPECT_LE(tau(j) * (j == 0 ? v : -v), 0.0) << v;  // still brakes
      }
    }
  }
  const JointVec runaway = driver_safe_torque(s, s.slave, (JointVec(2) << 100.0, -100.0).finished());
  EXPECT_EQ(runaway(0), -100.0);
  EXPECT_EQ(runaway(1), 50.0);
  EXPECT_EQ(driver_safe_torque(s, s.slave, (JointVec(2) << kNaN, 1.0).finished())(0), 0.0);
}

}  // namespace
}  // namespace teleop::node
