// Adaptive robust law (3.12/3.28 with 3.17): the Lyapunov function V = 1/2 delta^T M delta +
// 1/2 theta_tilde^T Gamma^-1 theta_tilde (3.31) does not grow in a disturbance-free transient with
// the update-first order; the torque-first (explicit Euler) order pumps energy in at high gain;
// the printed sign (digest C3) diverges; projection keeps theta_hat in its bounds. Every property
// is checked on both instantiations (joint_count.hpp): the two-link arm's fixed-size one and the
// run-time-sized one, and the two compute the same numbers bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "teleop/control/adaptive_robust_law.hpp"
#include "arm_fixture.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/util/rk4.hpp"

#include "lyapunov_trace.hpp"

using namespace teleop;
using J = Vec<2>;
using P = Vec<5>;

namespace {
const test::ModelEval kArm{ArmModel::two_link()};
const P kTheta = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);

struct ArcTrace : test::LyapunovTrace {
  bool in_box = true;
};

// Slave-type regulation to a fixed q_d (qdot_d = qddot_d = 0) with tau = -u, no disturbance.
template <int N>
ArcTrace regulate(AdaptiveRobustGains g, const P& theta_hat0, double T, double dt = 1e-3) {
  AdaptiveRobustLawT<N> law(kArm, g, theta_hat0);
  const J q_d(0.3, -0.2), K1(1.0, 1.0);
  Vec<4> x = Vec<4>::Zero();
  ArcTrace tr;
  const int n = static_cast<int>(T / dt);
  for (int k = 0; k < n; ++k) {
    const J q = x.head<2>(), qdot = x.tail<2>();
    const J e = q - q_d, qdot_o = -K1.cwiseProduct(e), qddot_o = -K1.cwiseProduct(qdot);
    const J delta = qdot - qdot_o;
    const P tt = kTheta - law.theta_hat();
    const double V = 0.5 * delta.dot(kArm.inertia(q, kTheta) * delta) + 0.5 * tt.dot(tt.cwiseQuotient(g.gamma));
    if (!tr.observe(V)) break;
    const J tau = -law.step(q, qdot, qdot_o, qddot_o, dt).u;
    if (g.projection) tr.in_box = tr.in_box && g.projection->contains(law.theta_hat());
    auto f = [&](double, const Vec<4>& s) {
      Vec<4> d;
      d << s.tail<2>(), kArm.forward_dynamics(s.head<2>(), s.tail<2>(), tau, kTheta);
      return d;
    };
    x = rk4_step(f, k * dt, x, dt);
  }
  return tr;
}

AdaptiveRobustGains gains(double gamma, UpdateOrder order, double phi = 0.05) {
  AdaptiveRobustGains g;
  g.K2 = J(1, 1);
  g.Kd = J(5, 5);
  g.gamma = P::Constant(gamma);
  g.boundary_layer = phi;
  g.order = order;
  return g;
}

template <class T>
class AdaptiveRobustLawN : public ::testing::Test {};
using Instantiations = ::testing::Types<std::integral_constant<int, kTwoLinkN>,
                                        std::integral_constant<int, kDynamicJoints>>;
}  // namespace
TYPED_TEST_SUITE(AdaptiveRobustLawN, Instantiations);

TYPED_TEST(AdaptiveRobustLawN, LyapunovFunctionDoesNotGrowWithUpdateFirst) {
  constexpr int N = TypeParam::value;
  const ArcTrace tr = regulate<N>(gains(60.0, UpdateOrder::kUpdateFirst), 0.8 * kTheta, 10.0);
  ASSERT_TRUE(tr.finite);
  EXPECT_LE(tr.max_increase, 1e-6 * tr.V0);  // non-increasing up to round-off and O(dt^2)
  EXPECT_LT(tr.V_end, 0.01 * tr.V0);
}

TYPED_TEST(AdaptiveRobustLawN, TorqueFirstOrderPumpsEnergyInAtHighGain) {
  constexpr int N = TypeParam::value;
  // omega dt ~ 0.2 regime of digest 5: the same gains, only the order differs.
  const ArcTrace update_first = regulate<N>(gains(400.0, UpdateOrder::kUpdateFirst), 0.8 * kTheta, 3.0);
  const ArcTrace torque_first = regulate<N>(gains(400.0, UpdateOrder::kTorqueFirst), 0.8 * kTheta, 3.0);
  ASSERT_TRUE(update_first.finite);
  EXPECT_LE(update_first.V_max, update_first.V0 * (1 + 1e-9));
  EXPECT_TRUE(!torque_first.finite || torque_first.V_max > 10.0 * torque_first.V0);
}

TYPED_TEST(AdaptiveRobustLawN, PrintedSignDiverges) {
  constexpr int N = TypeParam::value;
  auto g = gains(60.0, UpdateOrder::kUpdateFirst);
  g.sign = AdaptiveLawSign::kPrinted;
  const ArcTrace tr = regulate<N>(g, 0.8 * kTheta, 3.0);
  EXPECT_TRUE(!tr.finite || tr.V_max > 100.0 * tr.V0);
}

TYPED_TEST(AdaptiveRobustLawN, ProjectionKeepsEstimatesInTheirBounds) {
  constexpr int N = TypeParam::value;
  auto g = gains(400.0, UpdateOrder::kUpdateFirst, 0.0);  // sgn chattering drives drift
  g.projection = ArmParamBox{0.9 * kTheta, 1.1 * kTheta};
  const ArcTrace tr = regulate<N>(g, kTheta, 5.0);
  EXPECT_TRUE(tr.finite);
  EXPECT_TRUE(tr.in_box);
}

TYPED_TEST(AdaptiveRobustLawN, FeedbackIsRegressorTermPlusRobustTerms) {
  constexpr int N = TypeParam::value;
  // With Gamma tiny the update is negligible: u = Y theta_hat + K2 delta + Kd sat(delta/phi).
  auto g = gains(1e-12, UpdateOrder::kUpdateFirst, 0.1);
  AdaptiveRobustLawT<N> law(kArm, g, kTheta);
  const J q(0.2, 0.4), qdot(0.1, -0.3), v(0.05, 0.02), a(1.0, -2.0);
  const auto out = law.step(q, qdot, v, a, 1e-3);
  const J delta = qdot - v;
  // -Y theta = M a + C v + G (3.10), so Y theta = -(M a + C v + G).
  const J expected = -(kArm.inertia(q, kTheta) * a + kArm.coriolis(q, qdot, kTheta) * v + kArm.gravity(q, kTheta)) +
                     delta + 5.0 * (delta / 0.1).cwiseMax(-1.0).cwiseMin(1.0);
  EXPECT_NEAR((out.u - expected).norm(), 0.0, 1e-9);
  EXPECT_EQ(J(out.delta), delta);
}

// The fixed-size instantiation is the run-time-sized one's arithmetic: the same u and theta_hat,
// bit for bit, over a transient with projection active and both update orders.
TEST(AdaptiveRobustLaw, TwoLinkInstantiationMatchesTheRunTimeSizedOneBitForBit) {
  for (const UpdateOrder order : {UpdateOrder::kUpdateFirst, UpdateOrder::kTorqueFirst}) {
    auto g = gains(400.0, order, 0.0);
    g.projection = ArmParamBox{0.9 * kTheta, 1.1 * kTheta};
    AdaptiveRobustLawT<kTwoLinkN> fixed(kArm, g, kTheta);
    AdaptiveRobustLaw dynamic(kArm, g, kTheta);
    int projected = 0;
    for (int k = 0; k < 3000; ++k) {
      const double t = 1e-3 * k;
      const J q(0.3 * std::sin(t), -0.2 * std::cos(2 * t)), qdot(0.3 * std::cos(t), 0.4 * std::sin(2 * t));
      const J v(0.1 * std::sin(3 * t), 0.2), a(std::cos(t), -std::sin(5 * t));
      const J u_fixed = fixed.step(q, qdot, v, a, 1e-3).u;
      const JointVec u_dynamic = dynamic.step(q, qdot, v, a, 1e-3).u;
      ASSERT_EQ(u_dynamic.size(), 2);
      for (int i = 0; i < 2; ++i) ASSERT_EQ(u_fixed(i), u_dynamic(i)) << "u[" << i << "] at step " << k;
      for (int i = 0; i < 5; ++i) ASSERT_EQ(fixed.theta_hat()(i), dynamic.theta_hat()(i)) << "theta_hat at step " << k;
      const P th = fixed.theta_hat();
      projected += (th.array() == (0.9 * kTheta).array() || th.array() == (1.1 * kTheta).array()).any();
    }
    EXPECT_GT(projected, 0);  // the box was reached: the projection branch ran
  }
}

TEST(AdaptiveRobustLaw, TwoLinkInstantiationRefusesOtherArms) {
  AdaptiveRobustGains g;
  g.K2 = J(1, 1);
  g.Kd = J(1, 1);
  g.gamma = Vec<4>::Constant(1.0);
  EXPECT_THROW((AdaptiveRobustLawT<kTwoLinkN>(ArmModel::linear(2), g, Vec<4>::Ones())), std::invalid_argument);
}
