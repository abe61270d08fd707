// The adaptive robust law (3.12/3.28, 3.17) on the serial-chain kind with base parameters: it is
// sized by P_b (not the 10 n standard parameters), and on the Panda (models/panda.urdf) a
// slave-type regulation with tau = -u from a wrong estimate (half the true theta_b) converges while
// V = 1/2 delta^T M delta + 1/2 theta_tilde_b^T Gamma^-1 theta_tilde_b (3.31) does not grow.
#include <gtest/gtest.h>

#include <cstdio>

#include "chain_test_util.hpp"
#include "teleop/control/adaptive_robust_law.hpp"
#include "teleop/util/rk4.hpp"

namespace teleop {
namespace {

AdaptiveRobustLaw::Gains gains(int n, int P) {
  AdaptiveRobustLaw::Gains g;
  g.K2 = JointVec::Constant(n, 5.0);
  g.Kd = JointVec::Constant(n, 0.5);
  g.gamma = ParamVec::Constant(P, 0.5);
  g.boundary_layer = 0.05;
  return g;
}

TEST(AdaptiveRobustLawChain, IsSizedByTheBaseParameters) {
  const ArmModel panda = ArmModel::chain(chain_test::panda());
  const int n = panda.joints(), P = panda.params(), Pb = panda.base_params();
  ASSERT_EQ(Pb, 43);
  const ParamVec th_b = panda.base().reduce(panda.serial_chain()->pi);
  EXPECT_NO_THROW(AdaptiveRobustLaw(panda, gains(n, Pb), th_b));
  EXPECT_THROW(AdaptiveRobustLaw(panda, gains(n, P), panda.serial_chain()->pi), std::invalid_argument);
  AdaptiveRobustLaw law(panda, gains(n, Pb), th_b);
  const JointVec z = JointVec::Zero(n);
  JointVec q = JointVec::Zero(n);
  q(3) = -1.5;  // inside the Panda's joint-4 limits
  // At rest with the true theta_b and no error: u = Y_th theta_b = -G(q) (3.10).
  const JointVec u = law.step(q, z, z, z, 0.0).u;
  ArmData d(panda);
  const JointVec G = gravity(panda, d, q, panda.serial_chain()->pi);
  EXPECT_NEAR((u + G).norm(), 0.0, 1e-9 * (1 + G.norm()));
}

TEST(AdaptiveRobustLawChain, PandaRegulationConvergesAndTheLyapunovFunctionDoesNotGrow) {
  const SerialChain chain = chain_test::panda();
  const ArmModel panda = ArmModel::chain(chain);
  const int n = panda.joints(), Pb = panda.base_params();
  const ParamVec th_b = panda.base().reduce(chain.pi);
  AdaptiveRobustLaw::Gains g = gains(n, Pb);
  g.Kd.setZero();  // smooth: V non-increasing without the switching term
  AdaptiveRobustLaw law(panda, g, ParamVec(0.5 * th_b));
  JointVec q_d(n), K1 = JointVec::Constant(n, 2.0);
  q_d << 0.3, -0.4, 0.2, -1.8, 0.1, 1.5, 0.5;
  JointStateVec x = JointStateVec::Zero(2 * n);
  x(3) = -1.5;
  x(5) = 1.2;
  ArmData d(panda);
  const double dt = 1e-3;
  double V0 = 0.0, V_max_rise = 0.0, V_prev = 0.0;
  for (int k = 0; k < 10000; ++k) {  // 10 s
    const JointVec q = x.head(n), qdot = x.tail(n);
    const JointVec e = q - q_d, qdot_o = -K1.cwiseProduct(e), qddot_o = -K1.cwiseProduct(qdot);
    const JointVec delta = qdot - qdot_o;
    const ParamVec tt = th_b - law.theta_hat();
    const double V = 0.5 * delta.dot(inertia(panda, d, q, chain.pi) * delta) + 0.5 * tt.dot(tt.cwiseQuotient(g.gamma));
    if (k == 0) V0 = V;
    if (k > 0) V_max_rise = std::max(V_max_rise, V - V_prev);
    V_prev = V;
    const JointVec tau = -law.step(q, qdot, qdot_o, qddot_o, dt).u;
    auto f = [&](double, const JointStateVec& s) {
      JointStateVec ds(2 * n);
      ds << s.tail(n), forward_dynamics(panda, d, s.head(n), s.tail(n), tau, chain.pi);
      return ds;
    };
    x = rk4_step(f, k * dt, x, dt);
  }
  const double e_end = (x.head(n) - q_d).cwiseAbs().maxCoeff();
  std::printf("[ Panda regulation, P_b = %d ] V0 %.3f, largest rise per step %.2e, max |e| after 10 s %.2e rad\n", Pb,
              V0, V_max_rise, e_end);
  EXPECT_LT(V_max_rise, 1e-6 * V0);
  EXPECT_LT(e_end, 1e-2);
}

}  // namespace
}  // namespace teleop
