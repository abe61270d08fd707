// Independent properties of the serial-chain dynamics on the shipped URDFs (2.6 Properties 1-3):
// Mdot - 2C skew, M SPD, G = dV/dq, Y pi = inverse dynamics, forward dynamics inverts it, energy
// of the free chain conserved by RK4, and no allocation after ChainData's construction.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <Eigen/Eigenvalues>

#include "chain_test_util.hpp"
#include "teleop/util/rk4.hpp"

using teleop::ChainData;
using teleop::JointMat;
using teleop::JointVec;
using teleop::SerialChain;

// A counting global operator new for the allocation test (armed only inside the test's scope).
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
// GCC's -Wmismatched-new-delete sees free() of what operator new returned; here operator new is the
// malloc above, so the pair matches.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

class ChainProperties : public ::testing::TestWithParam<const char*> {
 protected:
  SerialChain chain = std::string(GetParam()) == "panda" ? chain_test::panda() : chain_test::two_link();
};

TEST_P(ChainProperties, MdotMinus2CIsSkewSymmetric) {
  ChainData d(chain);
  std::mt19937_64 rng(21);
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    const JointVec q = chain_test::random_vec(rng, chain.n, M_PI), qdot = chain_test::random_vec(rng, chain.n, 2.0);
    // Mdot along the motion by central differences: (M(q + h qdot) - M(q - h qdot)) / 2h.
    const JointMat Mp = teleop::chain_inertia(chain, d, JointVec(q + h * qdot), chain.pi);
    const JointMat Mm = teleop::chain_inertia(chain, d, JointVec(q - h * qdot), chain.pi);
    const JointMat N = (Mp - Mm) / (2 * h) - 2.0 * teleop::chain_coriolis(chain, d, q, qdot, chain.pi);
    worst = std::max(worst, (N + N.transpose()).cwiseAbs().maxCoeff());
  }
  std::printf("[ %s ] max |N + N'| = %.2e (N = Mdot - 2C, Mdot by central differences, h = 1e-6)\n", GetParam(), worst);
  EXPECT_LT(worst, 1e-7);  // difference error O(h^2) + rounding O(eps / h)
}

TEST_P(ChainProperties, InertiaSymmetricPositiveDefinite) {
  ChainData d(chain);
  std::mt19937_64 rng(22);
  for (int k = 0; k < 200; ++k) {
    const JointMat M = teleop::chain_inertia(chain, d, chain_test::random_vec(rng, chain.n, M_PI), chain.pi);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::MatrixXd Md = M;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Md);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST_P(ChainProperties, GravityIsTheGradientOfThePotential) {
  ChainData d(chain);
  std::mt19937_64 rng(23);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const JointVec q = chain_test::random_vec(rng, chain.n, M_PI);
    const JointVec G = teleop::chain_gravity(chain, d, q, chain.pi);
    for (int j = 0; j < chain.n; ++j) {
      JointVec qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const double dV = (chain_test::potential_energy(chain, qp) - chain_test::potential_energy(chain, qm)) / (2 * h);
      EXPECT_NEAR(G(j), dV, 1e-7) << "joint " << j;
    }
  }
}

TEST_P(ChainProperties, RegressorTimesPiIsInverseDynamics) {
  ChainData d(chain);
  std::mt19937_64 rng(24);
  for (int k = 0; k < 200; ++k) {
    const JointVec q = chain_test::random_vec(rng, chain.n, M_PI), qd = chain_test::random_vec(rng, chain.n, 2.0);
    const JointVec qo = chain_test::random_vec(rng, chain.n, 2.0), ao = chain_test::random_vec(rng, chain.n, 5.0);
    const JointVec tau = teleop::chain_inverse_dynamics(chain, d, q, qd, qo, ao, chain.pi);
    const JointVec Ypi = teleop::chain_regressor(chain, d, q, qd, qo, ao) * chain.pi;
    EXPECT_LT((tau - Ypi).cwiseAbs().maxCoeff(), 1e-10);
    // and it is M qddot_o + C(q, qdot) qdot_o + G, with qdot_o != qdot (the two velocities).
    const JointVec rhs = JointMat(teleop::chain_inertia(chain, d, q, chain.pi)) * ao +
                         JointMat(teleop::chain_coriolis(chain, d, q, qd, chain.pi)) * qo +
                         teleop::chain_gravity(chain, d, q, chain.pi);
    EXPECT_LT((tau - rhs).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST_P(ChainProperties, ForwardDynamicsInvertsInverseDynamics) {
  ChainData d(chain);
  std::mt19937_64 rng(25);
  for (int k = 0; k < 200; ++k) {
    const JointVec q = chain_test::random_vec(rng, chain.n, M_PI), qd = chain_test::random_vec(rng, chain.n, 2.0);
    const JointVec qdd = chain_test::random_vec(rng, chain.n, 5.0);
    const JointVec tau = teleop::chain_inverse_dynamics(chain, d, q, qd, qd, qdd, chain.pi);
    const JointVec back = teleop::chain_forward_dynamics(chain, d, q, qd, tau, chain.pi, true);
    EXPECT_LT((back - qdd).cwiseAbs().maxCoeff(), 1e-8);
    // without gravity: the torque without G gives the same acceleration.
    const JointVec tau0 = tau - teleop::chain_gravity(chain, d, q, chain.pi);
    EXPECT_LT((teleop::chain_forward_dynamics(chain, d, q, qd, tau0, chain.pi, false) - qdd).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// The free chain (tau = 0, gravity on) conserves E = qdot' M qdot / 2 + V(q); RK4 at 1 ms for 10 s.
TEST_P(ChainProperties, FreeChainEnergyConservedByRk4) {
  ChainData d(chain);
  const int n = chain.n;
  using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * teleop::kMaxJoints, 1>;
  auto energy = [&](const State& x) {
    const JointVec q = x.head(n), qd = x.tail(n);
    return 0.5 * qd.dot(JointMat(teleop::chain_inertia(chain, d, q, chain.pi)) * qd) +
           chain_test::potential_energy(chain, q);
  };
  const JointVec zero = JointVec::Zero(n);
  auto f = [&](double, const State& x) {
    State dx(2 * n);
    dx.head(n) = x.tail(n);
    dx.tail(n) = teleop::chain_forward_dynamics(chain, d, JointVec(x.head(n)), JointVec(x.tail(n)), zero, chain.pi, true);
    return dx;
  };
  std::mt19937_64 rng(26);
  State x(2 * n);
  x.head(n) = chain_test::random_vec(rng, n, 1.0);
  x.tail(n) = chain_test::random_vec(rng, n, 0.5);
  const double E0 = energy(x);
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < 10000; ++k) {
    x = teleop::rk4_step(f, 1e-3 * k, x, 1e-3);
    worst = std::max(worst, std::abs(energy(x) - E0));
    scale = std::max(scale, 0.5 * x.tail(n).dot(JointMat(teleop::chain_inertia(chain, d, JointVec(x.head(n)), chain.pi)) *
                                                 JointVec(x.tail(n))));
  }
  std::printf("[ %s ] RK4 1 ms, 10 s: max |E - E0| = %.2e J (max kinetic energy %.2f J)\n", GetParam(), worst, scale);
  EXPECT_LT(worst, 1e-5 * std::max(1.0, scale));  // the bound: 10 ppm of the largest kinetic energy
}

TEST_P(ChainProperties, NoAllocationAfterChainDataConstruction) {
  ChainData d(chain);
  std::mt19937_64 rng(27);
  const JointVec q = chain_test::random_vec(rng, chain.n, M_PI), qd = chain_test::random_vec(rng, chain.n, 2.0);
  const JointVec qo = chain_test::random_vec(rng, chain.n, 2.0), ao = chain_test::random_vec(rng, chain.n, 5.0);
  g_allocations = 0;
  g_counting = true;
  double sink = 0.0;
  sink += teleop::chain_regressor(chain, d, q, qd, qo, ao).sum();
  sink += teleop::chain_inverse_dynamics(chain, d, q, qd, qo, ao, chain.pi).sum();
  sink += teleop::chain_inertia(chain, d, q, chain.pi).sum();
  sink += teleop::chain_coriolis(chain, d, q, qd, chain.pi).sum();
  sink += teleop::chain_gravity(chain, d, q, chain.pi).sum();
  sink += teleop::chain_forward_dynamics(chain, d, q, qd, ao, chain.pi, true).sum();
  g_counting = false;
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter works: an allocation while armed is seen.
  g_counting = true;
  void* probe = ::operator new(sizeof(int));  // a direct call: never elided, unlike a new-expression
  g_counting = false;
  ::operator delete(probe);
  EXPECT_EQ(g_allocations.load(), 1);
}

INSTANTIATE_TEST_SUITE_P(Models, ChainProperties, ::testing::Values("two_link", "panda"));

}  // namespace
