#include "teleop/model/urdf_chain.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include <urdf_parser/urdf_parser.h>

namespace teleop {
namespace {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Pose then(const Pose& b) const { return {R * b.R, p + R * b.p}; }  // this * b
};

Pose to_pose(const urdf::Pose& u) {
  Pose out;
  out.R = Eigen::Quaterniond(u.rotation.w, u.rotation.x, u.rotation.y, u.rotation.z).normalized().toRotationMatrix();
  out.p = Eigen::Vector3d(u.position.x, u.position.y, u.position.z);
  return out;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ModelError("URDF " + path + ": " + what);
}

// Adds the inertial of one link, whose frame is at pose T in the joint frame, to pi_i: mass, first
// moment m c and the inertia tensor about the joint frame origin (parallel axis theorem).
void add_inertial(const std::string& path, const urdf::Link& link, const Pose& T, ParamVec& pi, int i) {
  if (!link.inertial) fail(path, "link '" + link.name + "' has no <inertial> (write mass 0 for a massless link)");
  const urdf::Inertial& in = *link.inertial;
  const double vals[7] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  for (double x : vals)
    if (!std::isfinite(x)) fail(path, "link '" + link.name + "' has a non-finite inertial value");
  if (in.mass < 0.0) fail(path, "link '" + link.name + "' has a negative mass " + std::to_string(in.mass));
  const Pose com = T.then(to_pose(in.origin));  // inertial frame in the joint frame
  Eigen::Matrix3d I_c;
  I_c << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  // A physical rigid body: principal moments >= 0 and each at most the sum of the other two.
  const Eigen::Vector3d J = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I_c).eigenvalues();
  const double tol = 1e-12 * std::max(1.0, J.cwiseAbs().maxCoeff());
  if (J.minCoeff() < -tol || J(2) > J(0) + J(1) + tol)
    fail(path, "link '" + link.name + "' has an inertia that no rigid body has (principal moments " +
                   std::to_string(J(0)) + ", " + std::to_string(J(1)) + ", " + std::to_string(J(2)) + ")");
  const Eigen::Vector3d c = com.p;
  const Eigen::Matrix3d I_o =
      com.R * I_c * com.R.transpose() + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  const int o = kLinkInertialParams * i;
  pi(o) += in.mass;
  pi.segment<3>(o + 1) += in.mass * c;
  pi(o + 4) += I_o(0, 0);
  pi(o + 5) += I_o(0, 1);
  pi(o + 6) += I_o(0, 2);
  pi(o + 7) += I_o(1, 1);
  pi(o + 8) += I_o(1, 2);
  pi(o + 9) += I_o(2, 2);
}

}  // namespace

SerialChain load_urdf_chain(const std::string& path, const std::string& base_link, const std::string& tip_link) {
  if (!std::ifstream(path).good()) fail(path, "cannot open the file");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) fail(path, "urdfdom cannot parse the file");
  if (!model->getLink(base_link)) fail(path, "base_link '" + base_link + "' is not a link of robot '" + model->getName() + "'");
  if (!model->getLink(tip_link)) fail(path, "tip_link '" + tip_link + "' is not a link of robot '" + model->getName() + "'");

  // The joints from tip up to base, then reversed.
  std::vector<urdf::JointConstSharedPtr> joints;
  urdf::LinkConstSharedPtr link = model->getLink(tip_link);
  while (link->name != base_link) {
    if (!link->parent_joint) fail(path, "tip_link '" + tip_link + "' is not below base_link '" + base_link + "'");
    joints.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  std::vector<urdf::JointConstSharedPtr> path_joints(joints.rbegin(), joints.rend());

  SerialChain chain;
  chain.name = model->getName();
  int n = 0;
  for (const auto& j : path_joints) {
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        ++n;
        break;
      case urdf::Joint::FIXED:
        break;
      case urdf::Joint::PRISMATIC:
        fail(path, "joint '" + j->name + "' is prismatic (only revolute, continuous and fixed joints are supported)");
      case urdf::Joint::FLOATING:
        fail(path, "joint '" + j->name + "' is floating (only revolute, continuous and fixed joints are supported)");
      case urdf::Joint::PLANAR:
        fail(path, "joint '" + j->name + "' is planar (only revolute, continuous and fixed joints are supported)");
      default:
        fail(path, "joint '" + j->name + "' has an unknown type");
    }
  }
  if (n == 0) fail(path, "no revolute joint between '" + base_link + "' and '" + tip_link + "'");
  if (n > kMaxJoints)
    fail(path, "the chain '" + base_link + "' -> '" + tip_link + "' has " + std::to_string(n) +
                   " movable joints, more than kMaxJoints = " + std::to_string(kMaxJoints));
  chain.n = n;
  chain.pi = ParamVec::Zero(kLinkInertialParams * n);
  chain.q_min.resize(n);
  chain.q_max.resize(n);
  chain.qdot_max.resize(n);
  chain.tau_max.resize(n);

  const double inf = std::numeric_limits<double>::infinity();
  Pose T;      // current link frame in the last movable joint's frame (the base frame before joint 0)
  int i = -1;  // the last movable joint so far
  for (const auto& j : path_joints) {
    const Pose origin = T.then(to_pose(j->parent_to_joint_origin_transform));
    const urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
    if (j->type == urdf::Joint::FIXED) {
      T = origin;  // folded into the next transform
    } else {
      ++i;
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (!(axis.norm() > 1e-9)) fail(path, "joint '" + j->name + "' has a zero axis");
      chain.joint_names.push_back(j->name);
      chain.R0[i] = origin.R;
      chain.p0[i] = origin.p;
      chain.axis[i] = axis.normalized();
      const bool continuous = j->type == urdf::Joint::CONTINUOUS;
      if (!continuous && !j->limits) fail(path, "revolute joint '" + j->name + "' has no <limit>");
      chain.q_min(i) = continuous ? -inf : j->limits->lower;
      chain.q_max(i) = continuous ? inf : j->limits->upper;
      chain.qdot_max(i) = j->limits && j->limits->velocity > 0.0 ? j->limits->velocity : inf;
      chain.tau_max(i) = j->limits && j->limits->effort > 0.0 ? j->limits->effort : inf;
      if (!(chain.q_min(i) < chain.q_max(i)))
        fail(path, "joint '" + j->name + "' has lower limit >= upper limit");
      T = Pose{};
    }
    if (i >= 0) add_inertial(path, *child, T, chain.pi, i);  // links before the first joint do not move
  }
  return chain;
}

}  // namespace teleop
