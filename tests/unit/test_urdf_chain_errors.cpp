// load_urdf_chain refuses bad URDFs with a ModelError naming the file and the link or joint at fault.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scratch_dir.hpp"
#include "teleop/model/urdf_chain.hpp"

namespace {

const char* kInertial = R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";

std::string link(const std::string& name, bool inertial = true) {
  return "<link name=\"" + name + "\">" + (inertial ? kInertial : "") + "</link>\n";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>" +
         "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n";
}
// A chain base - l1 - ... - l<n> of revolute joints j1..j<n>.
std::string chain_body(int n) {
  std::string body = link("base", false);
  for (int i = 1; i <= n; ++i)
    body += link("l" + std::to_string(i)) + joint("j" + std::to_string(i), "revolute", i == 1 ? "base" : "l" + std::to_string(i - 1), "l" + std::to_string(i));
  return body;
}

// The message of the ModelError thrown by the load, or "" if none.
std::string error_of(const std::string& path, const std::string& base, const std::string& tip) {
  try {
    teleop::load_urdf_chain(path, base, tip);
  } catch (const teleop::ModelError& e) {
    return e.what();
  }
  return "";
}

// Each test writes its URDFs into its own scratch directory, removed when the test ends.
class UrdfChainErrors : public ::testing::Test {
 protected:
  std::string write(const std::string& file, const std::string& body) const {
    return dir_.write(file, "<?xml version=\"1.0\"?>\n<robot name=\"bad\">\n" + body + "</robot>\n");
  }
  teleop::test::ScratchDir dir_{"teleop_urdf"};
};

}  // namespace

TEST_F(UrdfChainErrors, AGoodChainLoads) {
  const teleop::SerialChain c = teleop::load_urdf_chain(write("good.urdf", chain_body(3)), "base", "l3");
  EXPECT_EQ(c.n, 3);
  EXPECT_EQ(c.joint_names, (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_DOUBLE_EQ(c.tau_max(0), 10.0);
}

TEST_F(UrdfChainErrors, MissingFile) {
  const std::string msg = error_of("/nonexistent/arm.urdf", "base", "tip");
  EXPECT_NE(msg.find("/nonexistent/arm.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST_F(UrdfChainErrors, UnparsableFile) {
  const std::string path = dir_.write("garbage.urdf", "not xml <<<");
  EXPECT_NE(error_of(path, "base", "l1").find("cannot parse"), std::string::npos);
}

TEST_F(UrdfChainErrors, LinkNotInTheFile) {
  const std::string path = write("missing_link.urdf", chain_body(2));
  std::string msg = error_of(path, "base", "gripper");
  EXPECT_NE(msg.find("tip_link 'gripper'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  msg = error_of(path, "world", "l2");
  EXPECT_NE(msg.find("base_link 'world'"), std::string::npos) << msg;
}

TEST_F(UrdfChainErrors, TipNotBelowBase) {
  const std::string msg = error_of(write("reversed.urdf", chain_body(2)), "l2", "l1");
  EXPECT_NE(msg.find("not below base_link 'l2'"), std::string::npos) << msg;
}

TEST_F(UrdfChainErrors, PrismaticJointNamed) {
  const std::string body = link("base", false) + link("l1") + joint("j1", "revolute", "base", "l1") + link("l2") +
                           joint("slider", "prismatic", "l1", "l2");
  const std::string msg = error_of(write("prismatic.urdf", body), "base", "l2");
  EXPECT_NE(msg.find("joint 'slider' is prismatic"), std::string::npos) << msg;
}

TEST_F(UrdfChainErrors, FloatingJointNamed) {
  const std::string body = link("base", false) + link("l1") + joint("free", "floating", "base", "l1");
  EXPECT_NE(error_of(write("floating.urdf", body), "base", "l1").find("joint 'free' is floating"), std::string::npos);
}

TEST_F(UrdfChainErrors, LinkWithoutInertialNamed) {
  const std::string body = link("base", false) + link("l1", false) + joint("j1", "revolute", "base", "l1");
  const std::string msg = error_of(write("no_inertial.urdf", body), "base", "l1");
  EXPECT_NE(msg.find("link 'l1' has no <inertial>"), std::string::npos) << msg;
}

TEST_F(UrdfChainErrors, OnlyFixedJoints) {
  const std::string body = link("base", false) + link("l1") + joint("weld", "fixed", "base", "l1");
  EXPECT_NE(error_of(write("fixed_only.urdf", body), "base", "l1").find("no revolute joint"), std::string::npos);
}

TEST_F(UrdfChainErrors, MoreThanSixteenJoints) {
  const std::string path = write("seventeen.urdf", chain_body(17));
  const std::string msg = error_of(path, "base", "l17");
  EXPECT_NE(msg.find("17 movable joints"), std::string::npos) << msg;
  EXPECT_NE(msg.find("kMaxJoints = 16"), std::string::npos) << msg;
  EXPECT_EQ(teleop::load_urdf_chain(path, "base", "l16").n, 16);  // the capacity itself loads
}

TEST_F(UrdfChainErrors, ImpossibleInertiaNamed) {
  // principal moments 0.1, 0.1, 0.5: 0.5 > 0.1 + 0.1 (triangle inequality of a rigid body)
  const std::string body = link("base", false) +
                           R"(<link name="rod"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial></link>)" +
                           joint("j1", "revolute", "base", "rod");
  const std::string msg = error_of(write("bad_inertia.urdf", body), "base", "rod");
  EXPECT_NE(msg.find("link 'rod' has an inertia that no rigid body has"), std::string::npos) << msg;
}

// A link l<i> of `inertial` below a revolute joint j<i>, in a base - l1 - l2 chain with l1 as kInertial.
std::string two_links_with(const std::string& l2_inertial) {
  return link("base", false) + link("l1") + joint("j1", "revolute", "base", "l1") + "<link name=\"l2\">" +
         l2_inertial + "</link>\n" + joint("j2", "revolute", "l1", "l2");
}

// urdfdom reports a malformed <inertial> on the console and returns a massless link; the load fails
// with its report, naming the link.
TEST_F(UrdfChainErrors, MalformedInertialMassNamed) {
  const std::string path = write("comma_mass.urdf", two_links_with(
      R"(<inertial><mass value="0,5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  const std::string msg = error_of(path, "base", "l2");
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot parse"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0,5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[l2]"), std::string::npos) << msg;
}

TEST_F(UrdfChainErrors, NonFiniteInertialOriginNamed) {
  const std::string path = write("inf_com.urdf", two_links_with(
      R"(<inertial><origin xyz="inf 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)"));
  const std::string msg = error_of(path, "base", "l2");
  EXPECT_NE(msg.find("cannot parse"), std::string::npos) << msg;
  EXPECT_NE(msg.find("inf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[l2]"), std::string::npos) << msg;
}

// Finite numbers whose parallel-axis moments overflow: 1e300 kg at 1e10 m.
TEST_F(UrdfChainErrors, OverflowingInertialNamed) {
  const std::string path = write("huge_inertial.urdf", two_links_with(
      R"(<inertial><origin xyz="1e10 0 0"/><mass value="1e300"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>)"));
  const std::string msg = error_of(path, "base", "l2");
  EXPECT_NE(msg.find("link 'l2'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

// A massless distal link (mass 0, inertia 0): joint j2 moves nothing, M(q) is singular.
TEST_F(UrdfChainErrors, SingularInertiaMatrixNamesTheJoint) {
  const std::string path = write("massless_tip.urdf", two_links_with(
      R"(<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>)"));
  const std::string msg = error_of(path, "base", "l2");
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("M(q) is not positive definite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint 'j2' moves no mass"), std::string::npos) << msg;
}

// A massless link that a later joint's link moves with it is fine (models/README.md: mass 0 links);
// with both axes z (chain_body's joints), j1 - j2 would move nothing, so j2 turns about x here.
TEST_F(UrdfChainErrors, MasslessLinkCarryingAMassLoads) {
  std::string j2 = joint("j2", "revolute", "l1", "l2");
  j2.replace(j2.find("0 0 1"), 5, "1 0 0");
  const std::string massless = R"(<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>)";
  const std::string body = link("base", false) + "<link name=\"l1\">" + massless + "</link>\n" +
                           joint("j1", "revolute", "base", "l1") + link("l2") + j2;
  EXPECT_EQ(error_of(write("massless_middle.urdf", body), "base", "l2"), "");
  // Coaxial j1, j2 with all the mass beyond both: turning them against each other moves nothing.
  const std::string coaxial = link("base", false) + "<link name=\"l1\">" + massless + "</link>\n" +
                              joint("j1", "revolute", "base", "l1") + link("l2") + joint("j2", "revolute", "l1", "l2");
  EXPECT_NE(error_of(write("coaxial.urdf", coaxial), "base", "l2").find("not positive definite"), std::string::npos);
}

// Forward dynamics with a singular M (a chain built past the loader): NaN, never a silent qddot = 0.
TEST_F(UrdfChainErrors, ForwardDynamicsOfASingularChainIsNotZero) {
  teleop::SerialChain c = teleop::load_urdf_chain(write("fd.urdf", chain_body(2)), "base", "l2");
  c.pi.segment<teleop::kLinkInertialParams>(teleop::kLinkInertialParams).setZero();  // link 2 massless
  teleop::ChainData d(c);
  const teleop::JointVec q = teleop::JointVec::Zero(2), tau = teleop::JointVec::Constant(2, 1.0);
  const teleop::JointVec qddot = teleop::chain_forward_dynamics(c, d, q, q, tau, c.pi);
  EXPECT_TRUE(std::isnan(qddot(1))) << qddot.transpose();
}
