// models/two_link.urdf as a SerialChain against the thesis's closed form (4.1), (4.3), written here
// from the digest (§2) independently of the code under test: M, G and C(q, qdot) qdot_o (the
// Christoffel form, digest C2) agree to 1e-12, and its base parameters map onto the 5 of (4.3).
#include <gtest/gtest.h>

#include <cstdio>

#include "chain_test_util.hpp"
#include "teleop/model/base_parameters.hpp"

using teleop::ChainData;
using teleop::JointMat;
using teleop::JointVec;
using teleop::ParamVec;
using teleop::SerialChain;

namespace {

constexpr double kG = 9.81, kL1 = 0.5, kL2 = 0.5;

// theta of (4.3) for point masses m1, m2 at the link ends.
Eigen::Matrix<double, 5, 1> thesis_theta(double m1, double m2) {
  Eigen::Matrix<double, 5, 1> th;
  th << kL2 * kL2 * m2 + kL1 * kL1 * (m1 + m2), kL1 * kL2 * m2, kL2 * kL2 * m2, kL2 * m2, kL1 * (m1 + m2);
  return th;
}
// M (4.1).
JointMat thesis_M(const JointVec& q, const Eigen::Matrix<double, 5, 1>& th) {
  const double c2 = std::cos(q(1));
  JointMat M(2, 2);
  M << th(0) + 2 * th(1) * c2, th(2) + th(1) * c2, th(2) + th(1) * c2, th(2);
  return M;
}
// C, Christoffel form (digest C2): h [[-q2dot, -(q1dot + q2dot)], [q1dot, 0]], h = th2 sin q2.
JointMat thesis_C(const JointVec& q, const JointVec& qd, const Eigen::Matrix<double, 5, 1>& th) {
  const double h = th(1) * std::sin(q(1));
  JointMat C(2, 2);
  C << -h * qd(1), -h * (qd(0) + qd(1)), h * qd(0), 0.0;
  return C;
}
// G (4.1, digest C1).
JointVec thesis_G(const JointVec& q, const Eigen::Matrix<double, 5, 1>& th) {
  JointVec G(2);
  G << kG * (th(3) * std::cos(q(0) + q(1)) + th(4) * std::cos(q(0))), kG * th(3) * std::cos(q(0) + q(1));
  return G;
}

// The chain's standard parameters for point masses m1, m2 at x = l in each link frame:
// m, m c = (m l, 0, 0), inertia about the origin m diag(0, l^2, l^2).
ParamVec point_mass_pi(double m1, double m2) {
  ParamVec pi = ParamVec::Zero(20);
  const double m[2] = {m1, m2}, l[2] = {kL1, kL2};
  for (int i = 0; i < 2; ++i) {
    pi(10 * i) = m[i];
    pi(10 * i + 1) = m[i] * l[i];
    pi(10 * i + 7) = m[i] * l[i] * l[i];
    pi(10 * i + 9) = m[i] * l[i] * l[i];
  }
  return pi;
}

}  // namespace

TEST(ChainTwoLink, UrdfParametersArePointMasses) {
  const SerialChain chain = chain_test::two_link();
  EXPECT_LT((chain.pi - point_mass_pi(4.0, 0.5)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(chain.gravity.z(), -kG, 0.0);
}

TEST(ChainTwoLink, MatchesTheThesisClosedForm) {
  const SerialChain chain = chain_test::two_link();
  ChainData d(chain);
  const auto th = thesis_theta(4.0, 0.5);
  std::mt19937_64 rng(41);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const JointVec q = chain_test::random_vec(rng, 2, M_PI), qd = chain_test::random_vec(rng, 2, 3.0);
    const JointVec qo = chain_test::random_vec(rng, 2, 3.0), ao = chain_test::random_vec(rng, 2, 5.0);
    worst = std::max(worst, (teleop::chain_inertia(chain, d, q, chain.pi) - thesis_M(q, th)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (teleop::chain_gravity(chain, d, q, chain.pi) - thesis_G(q, th)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (teleop::chain_coriolis(chain, d, q, qd, chain.pi) - thesis_C(q, qd, th)).cwiseAbs().maxCoeff());
    // Y pi = M qddot_o + C(q, qdot) qdot_o + G = -Y_thesis theta (3.10)
    const JointVec closed = thesis_M(q, th) * ao + thesis_C(q, qd, th) * qo + thesis_G(q, th);
    worst = std::max(worst, (teleop::chain_regressor(chain, d, q, qd, qo, ao) * chain.pi - closed).cwiseAbs().maxCoeff());
  }
  std::printf("[ two_link vs (4.1) ] max deviation of M, G, C, Y pi: %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

// The base parameters of the URDF chain are [MX1R, MZ1R, YY1R, MX2, MZ2, YY2] (columns 1, 3, 7, 11,
// 13, 17: m c_x, m c_z, I_yy of each link, link 1's regrouped with link 2's mass terms). For any
// point masses: MZ1R = MZ2 = 0 and theta (4.3) = T theta_b with
//   th1 = YY1R + YY2, th2 = l1 MX2, th3 = YY2, th4 = MX2, th5 = MX1R.
TEST(ChainTwoLink, BaseParametersMapOntoTheThesisTheta) {
  const SerialChain chain = chain_test::two_link();
  const teleop::BaseParameters b = teleop::chain_base_parameters(chain);
  ASSERT_EQ(b.columns, (std::vector<int>{1, 3, 7, 11, 13, 17}));
  Eigen::Matrix<double, 5, 6> T;
  T << 0, 0, 1, 0, 0, 1,  //
      0, 0, 0, kL1, 0, 0,  //
      0, 0, 0, 0, 0, 1,    //
      0, 0, 0, 1, 0, 0,    //
      1, 0, 0, 0, 0, 0;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> mass(0.1, 10.0);
  for (int k = 0; k < 100; ++k) {
    const double m1 = mass(rng), m2 = mass(rng);
    const ParamVec pb = b.reduce(point_mass_pi(m1, m2));
    EXPECT_NEAR(pb(1), 0.0, 1e-12);
    EXPECT_NEAR(pb(4), 0.0, 1e-12);
    const Eigen::Matrix<double, 6, 1> pb6 = pb;
    EXPECT_LT((T * pb6 - thesis_theta(m1, m2)).cwiseAbs().maxCoeff(), 1e-12);
  }
}
