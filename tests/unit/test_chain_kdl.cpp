// The serial-chain dynamics against Orocos KDL (ChainDynParam), an independent implementation
// built by kdl_parser from the same URDF: M, C(q, qdot) qdot, G and the regressor's Y pi.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cstdio>

#include "chain_test_util.hpp"
#include "scratch_dir.hpp"

namespace {

using teleop::JointMat;
using teleop::JointVec;

struct KdlOracle {
  KDL::Chain chain;
  KdlOracle(const std::string& path, const std::string& base, const std::string& tip, const Eigen::Vector3d& g) {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(path, tree)) throw std::runtime_error("kdl_parser: " + path);
    if (!tree.getChain(base, tip, chain)) throw std::runtime_error("KDL getChain: " + path);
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
void compare_with_kdl(const std::string& path, const std::string& base, const std::string& tip, std::uint64_t seed) {
  const teleop::SerialChain chain = teleop::load_urdf_chain(path, base, tip);
  const std::string file = path.substr(path.rfind('/') + 1);
  KdlOracle kdl(path, base, tip, chain.gravity);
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

TEST(ChainKdl, TwoLinkUrdfAgreesWithKdl) { compare_with_kdl(chain_test::model_path("two_link.urdf"), "base", "link2", 11); }

TEST(ChainKdl, PandaAgreesWithKdl) {
  compare_with_kdl(chain_test::model_path("panda.urdf"), "panda_link0", "panda_link8", 12);
}

// The loader's folding: fixed joints with rotations between movable ones, massive links behind
// them, inertial origins with rpy, a tilted axis, a continuous joint, a side branch off the path.
TEST(ChainKdl, FixedJointsAndInertialFramesAgreeWithKdl) {
  auto inertial = [](const char* xyz, const char* rpy, const char* m, const char* I) {
    return std::string("<inertial><origin xyz=\"") + xyz + "\" rpy=\"" + rpy + "\"/><mass value=\"" + m +
           "\"/><inertia " + I + "/></inertial>";
  };
  const char* I1 = R"(ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0015" izz="0.015")";
  const char* I2 = R"(ixx="0.01" ixy="0" ixz="0.001" iyy="0.012" iyz="0" izz="0.008")";
  auto link = [](const std::string& name, const std::string& in) { return "<link name=\"" + name + "\">" + in + "</link>\n"; };
  auto joint = [](const char* name, const char* type, const char* parent, const char* child, const char* xyz,
                  const char* rpy, const char* axis) {
    return std::string("<joint name=\"") + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-2\" upper=\"2\" effort=\"50\" velocity=\"3\"/></joint>\n";
  };
  std::string body = link("world", "") + link("mount", inertial("0 0 0.05", "0 0 0", "2", I1)) +
                     joint("weld", "fixed", "world", "mount", "0.1 0 0.2", "0.3 0 0.5", "1 0 0") +
                     link("l1", inertial("0.05 0.02 0.1", "0.2 -0.4 0.7", "1.5", I1)) +
                     joint("j1", "revolute", "mount", "l1", "0 0 0.1", "0 0 0", "0 0 1") +
                     link("l1b", inertial("0.1 0 0", "0.5 0.1 -0.3", "0.7", I2)) +
                     joint("bracket", "fixed", "l1", "l1b", "0.2 0.05 0.3", "1.0 0.2 -0.4", "1 0 0") +
                     link("side", inertial("0 0 0", "0 0 0", "5", I1)) +
                     joint("branch", "fixed", "l1", "side", "0 0.3 0", "0 0 0", "1 0 0") +
                     link("l2", inertial("0.2 -0.03 0.01", "0 0.3 0", "1.1", I1)) +
                     joint("j2", "revolute", "l1b", "l2", "0.3 0 0", "-1.2 0 0.3", "0.6 0 0.8") +
                     link("l3", inertial("0.01 0.1 -0.05", "0.1 0.2 0.3", "0.9", I2)) +
                     joint("j3", "continuous", "l2", "l3", "0.25 0.1 0", "0 1.5707963267948966 0", "0 1 0") +
                     link("tool", inertial("0 0 0.04", "0 0 0", "0.4", I2)) +
                     joint("flange", "fixed", "l3", "tool", "0 0 0.1", "0.7 0 0", "1 0 0");
  const teleop::test::ScratchDir dir("teleop_kdl");
  compare_with_kdl(dir.write("folded.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"folded\">\n" + body + "</robot>\n"),
                   "world", "tool", 13);
}
