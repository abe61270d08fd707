// Independent properties of every arm model through the interface of arm_model.hpp (2.6
// Properties 1-3, 4.1, 4.3, (6.8)): n and P are taken from the model. The serial-chain kind runs
// the same properties on models/two_link.urdf and models/panda.urdf.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "chain_test_util.hpp"
#include "teleop/model/arm_model.hpp"

namespace teleop {
namespace {

struct ArmCase {
  std::string name;
  ArmModel model;
  ParamVec theta;                             // the true parameters
  std::function<double(const JointVec&)> U;   // potential energy of the true arm (chains; else empty)
};

const std::vector<ArmCase>& arm_cases() {
  static const std::vector<ArmCase> all = [] {
    JointVec J(3), B(3);
    J << 4.0, 3.0, 0.5;
    B << 2.0, 2.0, 0.1;
    const SerialChain two = chain_test::two_link(), panda = chain_test::panda();
    return std::vector<ArmCase>{
        {"two_link", ArmModel::two_link(9.81, CoriolisForm::kChristoffel), ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5), {}},
        {"two_link_printed", ArmModel::two_link(9.81, CoriolisForm::kPrinted), ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5), {}},
        {"linear_2", ArmModel::linear(2), ArmModel::linear_theta(J.head(2), B.head(2)), {}},
        {"linear_3", ArmModel::linear(3), ArmModel::linear_theta(J, B), {}},
        {"chain_two_link_urdf", ArmModel::chain(two), two.pi,
         [two](const JointVec& q) { return chain_test::potential_energy(two, q); }},
        {"chain_panda_urdf", ArmModel::chain(panda), panda.pi,
         [panda](const JointVec& q) { return chain_test::potential_energy(panda, q); }}};
  }();
  return all;
}

JointVec rand_vec(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVec v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

// Mdot along the motion, by central difference in time: (M(q + h qdot) - M(q - h qdot)) / 2h.
JointMat mdot_fd(const ArmCase& c, ArmData& d, const JointVec& q, const JointVec& qdot) {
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
  const ArmModel panda = ArmModel::chain(chain_test::panda());
  EXPECT_EQ(panda.kind(), ArmModelKind::kChain);
  EXPECT_EQ(joints(panda), 7);
  EXPECT_EQ(params(panda), 70);
  EXPECT_EQ(panda.base_params(), 43);  // Gaz et al.'s dynamic coefficients without friction
  EXPECT_EQ(ArmModel::chain(chain_test::two_link()).base_params(), 6);
}

// For the closed forms the regressor has full column rank: the base set is the whole theta in
// order, so the adaptive laws adapt the same theta as before (theta_b = theta, Y_b = Y).
TEST(ArmModel, BaseSetOfTheClosedFormsIsTheWholeThetaInOrder) {
  for (const auto& c : arm_cases()) {
    if (c.model.kind() == ArmModelKind::kChain) continue;
    const int P = c.model.params();
    std::vector<int> all(P);
    for (int i = 0; i < P; ++i) all[i] = i;
    EXPECT_EQ(c.model.base().columns, all) << c.name;
    EXPECT_TRUE(c.model.base_is_full()) << c.name;
    EXPECT_EQ(c.model.base().reduce(c.theta), c.theta) << c.name;
  }
  EXPECT_EQ(ArmModel::linear(kMaxJoints).base_params(), 2 * kMaxJoints);
}

TEST(ArmModel, BaseRegressorAndBaseGravityGiveTheFullModelsTorques) {
  for (const auto& c : arm_cases()) {
    ArmData d(c.model);
    const int n = c.model.joints();
    const ParamVec th_b = c.model.base().reduce(c.theta);
    ASSERT_EQ(th_b.size(), c.model.base_params());
    std::mt19937_64 rng(8);
    for (int k = 0; k < 200; ++k) {
      const JointVec q = rand_vec(rng, n, M_PI), qd = rand_vec(rng, n, 3), v = rand_vec(rng, n, 3), a = rand_vec(rng, n, 5);
      const JointVec full = regressor(c.model, d, q, qd, v, a) * c.theta;
      const RegressorMat& Yb = base_regressor(c.model, d, q, qd, v, a);
      ASSERT_EQ(Yb.cols(), c.model.base_params());
      EXPECT_NEAR((Yb * th_b - full).norm(), 0.0, 1e-9 * (1 + full.norm())) << c.name;
      const JointVec G = gravity(c.model, d, q, c.theta);
      EXPECT_NEAR((base_gravity(c.model, d, q, th_b) - G).norm(), 0.0, 1e-9 * (1 + G.norm())) << c.name;
    }
  }
}

// models/two_link.urdf as the chain kind against the closed-form two_link kind (4.1), (4.3):
// M, G, C qdot_o, and Y_b theta_b = Y_two_link (T theta_b) for theta_b with MZ1R = MZ2 = 0
// (models/README.md: th1 = YY1R + YY2, th2 = l1 MX2, th3 = YY2, th4 = MX2, th5 = MX1R).
TEST(ArmModel, TwoLinkUrdfChainEqualsTheClosedFormKind) {
  const ArmModel chain = ArmModel::chain(chain_test::two_link());
  const ArmModel closed = ArmModel::two_link(9.81, CoriolisForm::kChristoffel);
  const ParamVec pi = chain.serial_chain()->pi, th = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);
  ASSERT_EQ(chain.base().columns, (std::vector<int>{1, 3, 7, 11, 13, 17}));
  Eigen::Matrix<double, 5, 6> T;
  T << 0, 0, 1, 0, 0, 1, 0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0;
  ArmData dc(chain), dt(closed);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> par(0.05, 3.0);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const JointVec q = rand_vec(rng, 2, M_PI), qd = rand_vec(rng, 2, 3), v = rand_vec(rng, 2, 3), a = rand_vec(rng, 2, 5);
    worst = std::max(worst, (inertia(chain, dc, q, pi) - inertia(closed, dt, q, th)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (gravity(chain, dc, q, pi) - gravity(closed, dt, q, th)).cwiseAbs().maxCoeff());
    const JointVec cv_chain = coriolis(chain, dc, q, qd, pi) * v, cv_closed = coriolis(closed, dt, q, qd, th) * v;
    worst = std::max(worst, (cv_chain - cv_closed).cwiseAbs().maxCoeff());
    Eigen::Matrix<double, 6, 1> tb;
    for (int i = 0; i < 6; ++i) tb(i) = par(rng);
    tb(1) = tb(4) = 0.0;  // MZ1R = MZ2 = 0: the masses on the link axes, as (4.3) assumes
    const ParamVec th_b = tb, th_map = Eigen::Matrix<double, 5, 1>(T * tb);
    const JointVec y_chain = base_regressor(chain, dc, q, qd, v, a) * th_b;
    const JointVec y_closed = regressor(closed, dt, q, qd, v, a) * th_map;
    worst = std::max(worst, (y_chain - y_closed).cwiseAbs().maxCoeff());
  }
  std::printf("[ two_link.urdf chain vs two_link kind ] max deviation of M, G, C v, Y_b theta_b: %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(ArmModel, TwoLinkThetaFromMassesMatchesDigest) {
  const ParamVec th = ArmModel::two_link_theta(4.0, 0.5, 0.5, 0.5);
  const double expected[5] = {1.25, 0.125, 0.125, 0.25, 2.25};  // digest section 2
  ASSERT_EQ(th.size(), 5);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(th(i), expected[i], 1e-15);
}

TEST(ArmModel, InertiaSymmetricPositiveDefinite) {
  for (const auto& c : arm_cases()) {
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
  for (const auto& c : arm_cases()) {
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
  const ArmCase cp{"printed", printed, th, {}};  // no U: this case checks C only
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
  for (const auto& c : arm_cases()) {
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
  for (const auto& c : arm_cases()) {
    ArmData d(c.model);
    const int n = c.model.joints();
    std::mt19937_64 rng(5);
    for (int k = 0; k < 200; ++k) {
      const JointVec q = rand_vec(rng, n, M_PI);
      JointVec grad = JointVec::Zero(n);
      if (c.model.has_gravity()) {
        const auto& V = c.U ? c.U : std::function<double(const JointVec&)>(U);
        const double h = 1e-6;
        for (int i = 0; i < n; ++i) {
          JointVec e = JointVec::Zero(n);
          e(i) = h;
          grad(i) = (V(q + e) - V(q - e)) / (2 * h);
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
  for (const auto& c : arm_cases()) {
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
