// Independent properties of every arm model through the interface of arm_model.hpp (2.6
// Properties 1-3, 4.1, 4.3, (6.8)): n and P are taken from the model.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "teleop/model/arm_model.hpp"

namespace teleop {
namespace {

struct Case {
  std::string name;
  ArmModel model;
  ParamVec theta;  // the true parameters
};

std::vector<Case> cases() {
  JointVec J(3), B(3);
  J << 4.0, 3.0, 0.5;
  B << 2.0, 2.0, 0.1;
  return {{"two_link", ArmModel::two_link(9.81, CoriolisForm::kChristoffel), ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5)},
          {"two_link_printed", ArmModel::two_link(9.81, CoriolisForm::kPrinted), ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5)},
          {"linear_2", ArmModel::linear(2), ArmModel::linear_theta(J.head(2), B.head(2))},
          {"linear_3", ArmModel::linear(3), ArmModel::linear_theta(J, B)}};
}

JointVec rand_vec(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVec v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

// Mdot along the motion, by central difference in time: (M(q + h qdot) - M(q - h qdot)) / 2h.
JointMat mdot_fd(const Case& c, ArmData& d, const JointVec& q, const JointVec& qdot) {
  const double h = 1e-6;
  const JointMat Mp = inertia(c.model, d, q + h * qdot, c.theta);
  const JointMat Mm = inertia(c.model, d, q - h * qdot, c.theta);
  return (Mp - Mm) / (2 * h);
}

TEST(ArmModel, SizesComeFromTheModel) {
  EXPECT_EQ(joints(ArmModel::two_link()), 2);
  EXPECT_EQ(params(ArmModel::two_link()), 5);
  EXPECT_EQ(joints(ArmModel::linear(7)), 7);
  EXPECT_EQ(params(ArmModel::linear(7)), 14);
  EXPECT_THROW(ArmModel::linear(0), std::invalid_argument);
  EXPECT_THROW(ArmModel::linear(kMaxJoints + 1), std::invalid_argument);
  const ArmModel m = ArmModel::linear(4);
  ArmData d(m);
  EXPECT_EQ(d.M.rows(), 4);
  EXPECT_EQ(d.Y.rows(), 4);
  EXPECT_EQ(d.Y.cols(), 8);
}

TEST(ArmModel, TwoLinkThetaFromMassesMatchesDigest) {
  const ParamVec th = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);
  const double expected[5] = {1.25, 0.125, 0.125, 0.25, 2.25};  // digest section 2
  ASSERT_EQ(th.size(), 5);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(th(i), expected[i], 1e-15);
}

TEST(ArmModel, InertiaSymmetricPositiveDefinite) {
  for (const auto& c : cases()) {
    ArmData d(c.model);
    const int n = c.model.joints();
    std::mt19937_64 rng(1);
    for (int k = 0; k < 500; ++k) {
      const JointMat M = inertia(c.model, d, rand_vec(rng, n, M_PI), c.theta);
      ASSERT_EQ(M.rows(), n);
      EXPECT_EQ((M - M.transpose()).norm(), 0.0) << c.name;
      EXPECT_EQ(Eigen::LLT<JointMat>(M).info(), Eigen::Success) << c.name;
    }
  }
}

TEST(ArmModel, MdotMinus2CIsSkewSymmetric) {
  for (const auto& c : cases()) {
    if (c.model.kind() == ArmModelKind::kTwoLink && c.model.coriolis_form() == CoriolisForm::kPrinted) continue;
    ArmData d(c.model);
    const int n = c.model.joints();
    std::mt19937_64 rng(2);
    for (int k = 0; k < 300; ++k) {
      const JointVec q = rand_vec(rng, n, M_PI), qdot = rand_vec(rng, n, 3.0), x = rand_vec(rng, n, 2.0);
      const JointMat Md = mdot_fd(c, d, q, qdot);
      const JointMat N = Md - 2.0 * coriolis(c.model, d, q, qdot, c.theta);
      EXPECT_NEAR((N + N.transpose()).norm(), 0.0, 1e-7) << c.name;
      EXPECT_NEAR(x.dot(N * x), 0.0, 1e-7) << c.name;
    }
  }
}

TEST(ArmModel, PrintedCoriolisIsNotSkewSymmetricButGivesTheSameCqdot) {
  const ArmModel printed = ArmModel::two_link(9.81, CoriolisForm::kPrinted);
  const ArmModel chris = ArmModel::two_link(9.81, CoriolisForm::kChristoffel);
  const ParamVec th = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);
  ArmData dp(printed), dc(chris);
  const Case cp{"printed", printed, th};
  std::mt19937_64 rng(3);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const JointVec q = rand_vec(rng, 2, M_PI), qdot = rand_vec(rng, 2, 3.0);
    const JointMat Md = mdot_fd(cp, dp, q, qdot);
    const JointMat N = Md - 2.0 * coriolis(printed, dp, q, qdot, th);
    worst = std::max(worst, (N + N.transpose()).norm());
    const JointVec a = coriolis(printed, dp, q, qdot, th) * qdot, b = coriolis(chris, dc, q, qdot, th) * qdot;
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);  // the same plant (digest C2)
  }
  EXPECT_GT(worst, 0.1);
}

TEST(ArmModel, RegressorTimesThetaIsInverseDynamicsForAnyTheta) {
  for (const auto& c : cases()) {
    ArmData d(c.model);
    const int n = c.model.joints(), P = c.model.params();
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(0.1, 3.0);
    for (int k = 0; k < 500; ++k) {
      const JointVec q = rand_vec(rng, n, M_PI), qdot = rand_vec(rng, n, 3), v = rand_vec(rng, n, 3),
                     a = rand_vec(rng, n, 10);
      ParamVec th(P);
      for (int i = 0; i < P; ++i) th(i) = u(rng);  // any theta, not only the true one
      JointVec lhs = inertia(c.model, d, q, th) * a;
      lhs += coriolis(c.model, d, q, qdot, th) * v;
      lhs += damping(c.model, d, v, th);
      lhs += gravity(c.model, d, q, th);
      const RegressorMat& Y = regressor(c.model, d, q, qdot, v, a);
      ASSERT_EQ(Y.rows(), n);
      ASSERT_EQ(Y.cols(), P);
      const JointVec rhs = Y * th;  // Y theta = M qddot_o + C qdot_o + D qdot_o + G
      EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-11 * (1 + lhs.norm())) << c.name;
    }
  }
}

TEST(ArmModel, GravityIsGradientOfPotentialEnergy) {
  // Two-link, point masses at the link ends: U = g [(m1+m2) l1 sin q1 + m2 l2 sin(q1+q2)]
  // (q from the horizontal). The linear plant has no potential: G = 0.
  const double m1 = 4.0, m2 = 0.5, l1 = 0.5, l2 = 0.5, g = 9.81;
  auto U = [&](const JointVec& q) { return g * ((m1 + m2) * l1 * std::sin(q(0)) + m2 * l2 * std::sin(q(0) + q(1))); };
  for (const auto& c : cases()) {
    ArmData d(c.model);
    const int n = c.model.joints();
    std::mt19937_64 rng(5);
    for (int k = 0; k < 200; ++k) {
      const JointVec q = rand_vec(rng, n, M_PI);
      JointVec grad = JointVec::Zero(n);
      if (c.model.has_gravity()) {
        const double h = 1e-6;
        for (int i = 0; i < n; ++i) {
          JointVec e = JointVec::Zero(n);
          e(i) = h;
          grad(i) = (U(q + e) - U(q - e)) / (2 * h);
        }
      }
      EXPECT_NEAR((gravity(c.model, d, q, c.theta) - grad).norm(), 0.0, 1e-7) << c.name;
    }
  }
}

TEST(ArmModel, TwoLinkInertiaMatchesKineticEnergyOfPointMasses) {
  // T = 1/2 qdot^T M qdot must equal the kinetic energy of the two point masses.
  const double m1 = 4.0, m2 = 0.5, l1 = 0.5, l2 = 0.5;
  const ArmModel arm = ArmModel::two_link();
  ArmData d(arm);
  const ParamVec th = ArmModel::two_link_theta(m1, m2, l1, l2);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 200; ++k) {
    const JointVec q = rand_vec(rng, 2, M_PI), qd = rand_vec(rng, 2, 2);
    const double v1x = -l1 * std::sin(q(0)) * qd(0), v1y = l1 * std::cos(q(0)) * qd(0);
    const double v2x = v1x - l2 * std::sin(q(0) + q(1)) * (qd(0) + qd(1));
    const double v2y = v1y + l2 * std::cos(q(0) + q(1)) * (qd(0) + qd(1));
    const double T = 0.5 * m1 * (v1x * v1x + v1y * v1y) + 0.5 * m2 * (v2x * v2x + v2y * v2y);
    EXPECT_NEAR(0.5 * qd.dot(inertia(arm, d, q, th) * qd), T, 1e-12);
  }
}

TEST(ArmModel, ForwardDynamicsInvertsInverseDynamics) {
  // qddot = FD(q, qdot, tau) must give back tau through Y(q, qdot, qdot, qddot) theta, with and
  // without G (the target model).
  for (const auto& c : cases()) {
    ArmData d(c.model);
    const int n = c.model.joints();
    std::mt19937_64 rng(7);
    for (int k = 0; k < 300; ++k) {
      const JointVec q = rand_vec(rng, n, M_PI), qdot = rand_vec(rng, n, 3), tau = rand_vec(rng, n, 20);
      for (bool with_g : {true, false}) {
        const JointVec qddot = forward_dynamics(c.model, d, q, qdot, tau, c.theta, with_g);
        JointVec back = regressor(c.model, d, q, qdot, qdot, qddot) * c.theta;
        if (!with_g) back -= gravity(c.model, d, q, c.theta);
        EXPECT_NEAR((back - tau).norm(), 0.0, 1e-9 * (1 + tau.norm())) << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace teleop
