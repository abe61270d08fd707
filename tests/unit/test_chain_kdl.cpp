// The serial-chain dynamics against Orocos KDL (ChainDynParam), an independent implementation
// built by kdl_parser from the same URDF: M, C(q, qdot) qdot, G and the regressor's Y pi.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cstdio>

#include "chain_test_util.hpp"

namespace {

using teleop::JointMat;
using teleop::JointVec;

struct KdlOracle {
  KDL::Chain chain;
  KdlOracle(const std::string& file, const std::string& base, const std::string& tip, const Eigen::Vector3d& g) {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(chain_test::model_path(file), tree)) throw std::runtime_error("kdl_parser: " + file);
    if (!tree.getChain(base, tip, chain)) throw std::runtime_error("KDL getChain: " + file);
    dyn = std::make_unique<KDL::ChainDynParam>(chain, KDL::Vector(g.x(), g.y(), g.z()));
  }
  std::unique_ptr<KDL::ChainDynParam> dyn;
  static KDL::JntArray jnt(const JointVec& v) {
    KDL::JntArray a(static_cast<unsigned>(v.size()));
    a.data = v;
    return a;
  }
  JointMat mass(const JointVec& q) {
    KDL::JntSpaceInertiaMatrix H(static_cast<unsigned>(q.size()));
    dyn->JntToMass(jnt(q), H);
    return H.data;
  }
  JointVec coriolis(const JointVec& q, const JointVec& qdot) {
    KDL::JntArray c(static_cast<unsigned>(q.size()));
    dyn->JntToCoriolis(jnt(q), jnt(qdot), c);
    return c.data;
  }
  JointVec gravity(const JointVec& q) {
    KDL::JntArray g(static_cast<unsigned>(q.size()));
    dyn->JntToGravity(jnt(q), g);
    return g.data;
  }
};

// Largest deviations over random states, printed for the report and checked against 1e-9.
void compare_with_kdl(const teleop::SerialChain& chain, const std::string& file, const std::string& base,
                      const std::string& tip, std::uint64_t seed) {
  KdlOracle kdl(file, base, tip, chain.gravity);
  ASSERT_EQ(static_cast<int>(kdl.chain.getNrOfJoints()), chain.n);
  teleop::ChainData d(chain);
  std::mt19937_64 rng(seed);
  double eM = 0, eC = 0, eG = 0, eY = 0, eID = 0;
  for (int k = 0; k < 300; ++k) {
    const JointVec q = chain_test::random_vec(rng, chain.n, M_PI);
    const JointVec qdot = chain_test::random_vec(rng, chain.n, 2.0);
    const JointVec qddot = chain_test::random_vec(rng, chain.n, 5.0);
    const JointMat M_k = kdl.mass(q);
    const JointVec c_k = kdl.coriolis(q, qdot), g_k = kdl.gravity(q);
    eM = std::max(eM, (teleop::chain_inertia(chain, d, q, chain.pi) - M_k).cwiseAbs().maxCoeff());
    eC = std::max(eC, (teleop::chain_coriolis(chain, d, q, qdot, chain.pi) * qdot - c_k).cwiseAbs().maxCoeff());
    eG = std::max(eG, (teleop::chain_gravity(chain, d, q, chain.pi) - g_k).cwiseAbs().maxCoeff());
    const JointVec tau_k = M_k * qddot + c_k + g_k;
    const JointVec Ypi = teleop::chain_regressor(chain, d, q, qdot, qdot, qddot) * chain.pi;
    eY = std::max(eY, (Ypi - tau_k).cwiseAbs().maxCoeff());
    eID = std::max(eID, (teleop::chain_inverse_dynamics(chain, d, q, qdot, qdot, qddot, chain.pi) - tau_k)
                            .cwiseAbs()
                            .maxCoeff());
  }
  std::printf("[ KDL %s ] max |dM| %.2e  |d(C qdot)| %.2e  |dG| %.2e  |Y pi - tau| %.2e  |ID - tau| %.2e\n",
              file.c_str(), eM, eC, eG, eY, eID);
  EXPECT_LT(eM, 1e-9);
  EXPECT_LT(eC, 1e-9);
  EXPECT_LT(eG, 1e-9);
  EXPECT_LT(eY, 1e-9);
  EXPECT_LT(eID, 1e-9);
}

}  // namespace

TEST(ChainKdl, TwoLinkUrdfAgreesWithKdl) {
  compare_with_kdl(chain_test::two_link(), "two_link.urdf", "base", "link2", 11);
}

TEST(ChainKdl, PandaAgreesWithKdl) {
  compare_with_kdl(chain_test::panda(), "panda.urdf", "panda_link0", "panda_link8", 12);
}
