// Independent properties of the two-link arm model (2.6 Properties 1-3, 4.1, 4.3).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <random>

#include "teleop/model/two_link_arm.hpp"

using teleop::CoriolisForm;
using teleop::TwoLinkArm;
using JVec = TwoLinkArm::JVec;
using JMat = TwoLinkArm::JMat;

namespace {
const TwoLinkArm::PVec kTheta = TwoLinkArm::theta_from(4.0, 0.5, 0.5, 0.5);

JVec rand_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return JVec(u(rng), u(rng));
}

// Mdot along the motion, by central difference in time: M(q + h qdot) - M(q - h qdot) / 2h.
JMat mdot_fd(const TwoLinkArm& arm, const JVec& q, const JVec& qdot) {
  const double h = 1e-6;
  return (arm.inertia(q + h * qdot, kTheta) - arm.inertia(q - h * qdot, kTheta)) / (2 * h);
}
}  // namespace

TEST(TwoLinkArm, ThetaFromMassesMatchesDigest) {
  const double expected[5] = {1.25, 0.125, 0.125, 0.25, 2.25};  // digest section 2
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(kTheta(i), expected[i], 1e-15);
}

TEST(TwoLinkArm, InertiaSymmetricPositiveDefinite) {
  TwoLinkArm arm;
  std::mt19937_64 rng(1);
  for (int k = 0; k < 1000; ++k) {
    const JVec q = rand_vec(rng, M_PI);
    const JMat M = arm.inertia(q, kTheta);
    EXPECT_DOUBLE_EQ(M(0, 1), M(1, 0));
    EXPECT_GT(M(0, 0), 0.0);
    EXPECT_GT(M.determinant(), 0.0);
  }
}

TEST(TwoLinkArm, ChristoffelFormMakesMdotMinus2CSkewSymmetric) {
  TwoLinkArm arm(9.81, CoriolisForm::kChristoffel);
  std::mt19937_64 rng(2);
  for (int k = 0; k < 500; ++k) {
    const JVec q = rand_vec(rng, M_PI), qdot = rand_vec(rng, 3.0), x = rand_vec(rng, 2.0);
    const JMat N = mdot_fd(arm, q, qdot) - 2.0 * arm.coriolis(q, qdot, kTheta);
    EXPECT_NEAR((N + N.transpose()).norm(), 0.0, 1e-7);
    EXPECT_NEAR(x.dot(N * x), 0.0, 1e-7);
  }
}

TEST(TwoLinkArm, PrintedFormIsNotSkewSymmetricButGivesTheSameCqdot) {
  TwoLinkArm printed(9.81, CoriolisForm::kPrinted), chris(9.81, CoriolisForm::kChristoffel);
  std::mt19937_64 rng(3);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const JVec q = rand_vec(rng, M_PI), qdot = rand_vec(rng, 3.0);
    const JMat N = mdot_fd(printed, q, qdot) - 2.0 * printed.coriolis(q, qdot, kTheta);
    worst = std::max(worst, (N + N.transpose()).norm());
    // The same plant: C qdot agrees (digest C2).
    EXPECT_NEAR((printed.coriolis(q, qdot, kTheta) * qdot - chris.coriolis(q, qdot, kTheta) * qdot).norm(), 0.0,
                1e-12);
  }
  EXPECT_GT(worst, 0.1);
}

TEST(TwoLinkArm, RegressorIdentityHoldsForBothForms) {
  for (auto form : {CoriolisForm::kChristoffel, CoriolisForm::kPrinted}) {
    TwoLinkArm arm(9.81, form);
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(0.1, 3.0);
    for (int k = 0; k < 1000; ++k) {
      const JVec q = rand_vec(rng, M_PI), qdot = rand_vec(rng, 3), v = rand_vec(rng, 3), a = rand_vec(rng, 10);
      TwoLinkArm::PVec th;
      for (int i = 0; i < 5; ++i) th(i) = u(rng);  // any theta, not only the true one
      const JVec lhs = arm.inertia(q, th) * a + arm.coriolis(q, qdot, th) * v + arm.gravity(q, th);
      const JVec rhs = -arm.regressor(q, qdot, v, a) * th;  // (3.10)
      EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-11) << "form " << static_cast<int>(form);
    }
  }
}

TEST(TwoLinkArm, GravityIsGradientOfPotentialEnergy) {
  // Point masses at the link ends: U = g [ (m1+m2) l1 sin q1 + m2 l2 sin(q1+q2) ] (q measured from horizontal).
  const double m1 = 4.0, m2 = 0.5, l1 = 0.5, l2 = 0.5, g = 9.81;
  auto U = [&](const JVec& q) { return g * ((m1 + m2) * l1 * std::sin(q(0)) + m2 * l2 * std::sin(q(0) + q(1))); };
  TwoLinkArm arm(g);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const JVec q = rand_vec(rng, M_PI);
    const double h = 1e-6;
    JVec grad;
    for (int i = 0; i < 2; ++i) {
      JVec e = JVec::Zero();
      e(i) = h;
      grad(i) = (U(q + e) - U(q - e)) / (2 * h);
    }
    EXPECT_NEAR((arm.gravity(q, kTheta) - grad).norm(), 0.0, 1e-7);
  }
}

TEST(TwoLinkArm, InertiaMatchesKineticEnergyOfPointMasses) {
  // T = 1/2 qdot^T M qdot must equal the kinetic energy of the two point masses.
  const double m1 = 4.0, m2 = 0.5, l1 = 0.5, l2 = 0.5;
  TwoLinkArm arm;
  std::mt19937_64 rng(6);
  for (int k = 0; k < 200; ++k) {
    const JVec q = rand_vec(rng, M_PI), qd = rand_vec(rng, 2);
    const double v1x = -l1 * std::sin(q(0)) * qd(0), v1y = l1 * std::cos(q(0)) * qd(0);
    const double v2x = v1x - l2 * std::sin(q(0) + q(1)) * (qd(0) + qd(1));
    const double v2y = v1y + l2 * std::cos(q(0) + q(1)) * (qd(0) + qd(1));
    const double T = 0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.5 * m2 * (v2x * v2x + v2y * v2y);
    EXPECT_NEAR(0.5 * qd.dot(arm.inertia(q, kTheta) * qd), T, 1e-12);
  }
}

TEST(TwoLinkArm, FusedForwardDynamicsMatchesTheGenericSolve) {
  // The override must equal the interface's reference M^-1 (tau - C qdot - G), with and without G.
  TwoLinkArm arm;
  const teleop::ArmModel<2, 5>& generic = arm;
  std::mt19937_64 rng(7);
  for (int k = 0; k < 500; ++k) {
    const JVec q = rand_vec(rng, M_PI), qdot = rand_vec(rng, 3), tau = rand_vec(rng, 20);
    for (bool g : {true, false}) {
      JVec rhs = tau - arm.coriolis(q, qdot, kTheta) * qdot;
      if (g) rhs -= arm.gravity(q, kTheta);
      const JVec ref = arm.inertia(q, kTheta).ldlt().solve(rhs);
      EXPECT_NEAR((generic.forward_dynamics(q, qdot, tau, kTheta, g) - ref).norm(), 0.0, 1e-9 * (1 + ref.norm()));
    }
  }
}
