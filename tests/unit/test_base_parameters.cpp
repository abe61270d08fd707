// Base parameters of the shipped chains (Gautier 1990): Y_b(state) reduce(pi) == Y(state) pi at new
// random states, and the ranks that the structure of each chain predicts.
#include <gtest/gtest.h>

#include <cstdio>

#include "chain_test_util.hpp"
#include "teleop/model/base_parameters.hpp"

using teleop::BaseParameters;
using teleop::ChainData;
using teleop::JointVec;
using teleop::ParamVec;
using teleop::RegressorMat;
using teleop::SerialChain;

namespace {

void print(const char* name, const BaseParameters& b) {
  std::printf("[ %s ] %d base parameters, columns:", name, b.size());
  for (int c : b.columns) std::printf(" %d", c);
  std::printf("\n");
}

// Y_b reduce(theta) == Y theta at states the decomposition never saw, for the true pi and random theta.
void check_reduction(const SerialChain& chain, const BaseParameters& b, std::uint64_t seed) {
  ChainData d(chain);
  std::mt19937_64 rng(seed);
  RegressorMat Y_b;
  const ParamVec pi_b = b.reduce(chain.pi);
  ParamVec theta(chain.params());
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < theta.size(); ++i) theta(i) = normal(rng);
  const ParamVec theta_b = b.reduce(theta);
  for (int k = 0; k < 200; ++k) {
    const JointVec q = chain_test::random_vec(rng, chain.n, M_PI), qd = chain_test::random_vec(rng, chain.n, 2.0);
    const JointVec qo = chain_test::random_vec(rng, chain.n, 2.0), ao = chain_test::random_vec(rng, chain.n, 5.0);
    const RegressorMat& Y = teleop::chain_regressor(chain, d, q, qd, qo, ao);
    b.select(Y, Y_b);
    ASSERT_EQ(Y_b.cols(), b.size());
    EXPECT_LT((Y_b * pi_b - Y * chain.pi).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((Y_b * theta_b - Y * theta).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, theta.cwiseAbs().maxCoeff()));
  }
}

// The rank measured with the default options equals the expected one, and the reduction holds.
void expect_rank(const char* name, const SerialChain& chain, int rank, std::uint64_t seed) {
  const BaseParameters b = teleop::chain_base_parameters(chain);
  print(name, b);
  EXPECT_EQ(b.size(), rank);
  check_reduction(chain, b, seed);
}

}  // namespace

// Two parallel axes normal to gravity: link 1 keeps I_yy, m c_x, m c_z (regrouped with link 2's mass
// terms), link 2 keeps I_yy, m c_x, m c_z: 6. The thesis's 5 parameters (4.3) are a subset of these
// directions: with the masses on the link axes m c_z = 0, and th2 = l1 th4 is a relation of
// the point-mass model, not of the regressor (test_chain_two_link.cpp maps the one onto the other).
TEST(BaseParameters, TwoLinkUrdfHasSixBaseParameters) { expect_rank("two_link", chain_test::two_link(), 6, 31); }

// The Panda's known count: 43 dynamic coefficients without friction (Gaz et al. 2019; the authors'
// matlab/parameters_retrieval/get_Panda_coefficients_expanded.m lists 43 plus 21 friction terms).
TEST(BaseParameters, PandaHas43BaseParameters) { expect_rank("panda", chain_test::panda(), 43, 32); }

// Another seed and sample count may pick other (equally valid) columns, never another rank.
TEST(BaseParameters, RankDoesNotDependOnTheSamples) {
  const SerialChain chain = chain_test::panda();
  teleop::BaseParameterOptions other;
  other.seed = 7;
  other.samples = 100;
  const BaseParameters b = teleop::chain_base_parameters(chain, other);
  EXPECT_EQ(b.size(), teleop::chain_base_parameters(chain).size());
  check_reduction(chain, b, 33);
}
