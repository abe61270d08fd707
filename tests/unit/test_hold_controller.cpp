// HoldController (issue 6 §1, §2): on the simulated arm (exact gravity, no external torque, no
// disturbance) the hold law started from a moving state never increases
// V = 1/2 qdot^T M qdot + 1/2 (q_hold - q)^T K_p (q_hold - q), and the arm comes to rest at q_hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "arm_fixture.hpp"
#include "teleop/control/hold_controller.hpp"
#include "teleop/plant/simulated_arm.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

class NoInteraction final : public Interaction {
 public:
  JVec on_arm(double, const JVec& q, const JVec&) const override { return JVec::Zero(q.size()); }
  JVec measured(double, const JVec& q, const JVec&) const override { return JVec::Zero(q.size()); }
  JointMask in_contact(const JVec& q) const override { return JointMask::Constant(q.size(), false); }
};

TEST(HoldController, EnergyNonIncreasingFromAMovingStateAndSettlesAtTheHold) {
  ArmConfig arm;
  DisturbanceConfig none;
  none.amplitude = {0.0, 0.0};
  const V2 q0(0.3, -0.2), qdot0(1.5, -2.0), q_hold(0.1, 0.05), kp(20.0, 5.0), kd(5.0, 1.0);
  SimulatedArm plant(arm, none, std::make_unique<NoInteraction>(), q0, qdot0);
  const test::ModelEval model{plant.model()};
  HoldController hold(kp, kd);
  const double dt = 1e-3;
  auto energy = [&](const ArmState& s) {
    const V2 e = q_hold - s.q;
    return 0.5 * s.qdot.dot(model.inertia(s.q, plant.theta()) * s.qdot) + 0.5 * e.dot(kp.cwiseProduct(e));
  };
  ArmState s = plant.read();
  const double V0 = energy(s);
  double V = V0, max_rise = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 20 s
    plant.write(hold.torque(s.q, s.qdot, q_hold, model.gravity(s.q, plant.theta())));
    plant.advance(dt);
    s = plant.read();
    const double Vn = energy(s);
    max_rise = std::max(max_rise, Vn - V);
    V = Vn;
  }
  // Non-increasing up to the zero-order hold of the torque over a period (O(dt^2) per step).
  EXPECT_LT(max_rise, 1e-6 * V0);
  EXPECT_LT(V, 1e-6 * V0);
  EXPECT_LT((s.q - q_hold).norm(), 1e-3);
  EXPECT_LT(s.qdot.norm(), 1e-3);
}

TEST(HoldController, NonFiniteStateGivesZeroTorqueAndNonFiniteEstimateDropsGravity) {
  ArmConfig arm;
  test::ModelEval model{ArmModel::two_link(arm.g, arm.coriolis)};
  HoldController hold(V2(20.0, 5.0), V2(5.0, 1.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto theta = arm_theta(arm);
  const V2 q(0.1, 0.2), qdot(0.3, -0.1), qh(0.0, 0.0);
  const V2 g = model.gravity(q, theta);
  EXPECT_EQ(hold.torque(V2(nan, 0.0), V2::Zero(), V2::Zero(), g), V2::Zero());
  EXPECT_EQ(hold.torque(V2::Zero(), V2(0.0, INFINITY), V2::Zero(), g), V2::Zero());
  const V2 pd = V2(20.0, 5.0).cwiseProduct(qh - q) - V2(5.0, 1.0).cwiseProduct(qdot);
  EXPECT_TRUE(hold.torque(q, qdot, qh, V2(nan, 1.0)).isApprox(pd));
  EXPECT_TRUE(hold.torque(q, qdot, qh, g).isApprox(pd + g));
}

// A finite reading beyond the divergence bound is as unusable as a non-finite one: K_p (q_hold - q)
// from q = 1e6 rad would be a full-torque command. At the bound itself the hold still acts.
TEST(HoldController, StateBeyondTheBoundGivesZeroTorque) {
  const V2 kp(20.0, 5.0), kd(5.0, 1.0);
  const HoldController hold(kp, kd, 1000.0);
  EXPECT_EQ(hold.torque(V2(1e6, 0.0), V2::Zero(), V2::Zero(), V2::Zero()), V2::Zero());
  EXPECT_EQ(hold.torque(V2::Zero(), V2(0.0, -1000.5), V2::Zero(), V2::Zero()), V2::Zero());
  EXPECT_EQ(hold.torque(V2(-INFINITY, 0.0), V2::Zero(), V2::Zero(), V2::Zero()), V2::Zero());
  EXPECT_EQ(hold.torque(V2(1000.0, 0.0), V2(0.0, 1000.0), V2::Zero(), V2::Zero()),
            V2(-20000.0, -1000.0));  // within the bound: the PD, however large (the limiter saturates it)
  const HoldController unbounded(kp, kd);  // the default: only non-finite states are refused
  EXPECT_EQ(unbounded.torque(V2(1e6, 0.0), V2::Zero(), V2::Zero(), V2::Zero()), V2(-2e7, 0.0));
}

}  // namespace
}  // namespace teleop
