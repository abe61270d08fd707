#include "teleop/model/urdf_chain.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include "../urdf_read/urdf_record.hpp"
#include "teleop/util/format_number.hpp"

namespace teleop {
namespace {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Pose then(const Pose& b) const { return {R * b.R, p + R * b.p}; }  // this * b
};

using urdf_read::JointKind;
using urdf_read::JointRecord;
using urdf_read::LinkRecord;

Pose to_pose(const urdf_read::PoseRecord& u) {
  Pose out;
  out.R = Eigen::Quaterniond(u.qw, u.qx, u.qy, u.qz).normalized().toRotationMatrix();
  out.p = Eigen::Vector3d(u.x, u.y, u.z);
  return out;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ModelError("URDF " + path + ": " + what);
}

bool finite_pose(const urdf_read::PoseRecord& u) {
  for (double x : {u.x, u.y, u.z, u.qw, u.qx, u.qy, u.qz})
    if (!std::isfinite(x)) return false;
  return true;
}

// Every number of a movable or fixed joint on the chain is finite (the parser's; urdfdom 3 refuses
// "inf" and "nan" itself, another reader may not).
void check_finite_joint(const std::string& path, const JointRecord& j) {
  const double limits[4] = {j.lower, j.upper, j.velocity, j.effort};
  bool ok = finite_pose(j.origin) && std::isfinite(j.axis[0]) && std::isfinite(j.axis[1]) && std::isfinite(j.axis[2]);
  for (double x : limits) ok = ok && (!j.has_limits || std::isfinite(x));
  if (!ok) fail(path, "joint '" + j.name + "' has a non-finite <origin>, <axis> or <limit> value");
}

// Adds the inertial of one link, whose frame is at pose T in the joint frame, to pi_i: mass, first
// moment m c and the inertia tensor about the joint frame origin (parallel axis theorem).
void add_inertial(const std::string& path, const LinkRecord& link, const Pose& T, ParamVec& pi, int i) {
  if (!link.has_inertial) fail(path, "link '" + link.name + "' has no <inertial> (write mass 0 for a massless link)");
  const LinkRecord& in = link;
  const double vals[7] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
  for (double x : vals)
    if (!std::isfinite(x)) fail(path, "link '" + link.name + "' has a non-finite inertial value");
  if (!finite_pose(in.inertial_origin)) fail(path, "link '" + link.name + "' has a non-finite inertial <origin>");
  if (in.mass < 0.0) fail(path, "link '" + link.name + "' has a negative mass " + std::to_string(in.mass));
  const Pose com = T.then(to_pose(in.inertial_origin));  // inertial frame in the joint frame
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
  if (!I_o.allFinite() || !c.allFinite())  // finite inputs whose products overflow
    fail(path, "link '" + link.name + "' has an inertial whose moments about its joint frame are not finite (mass " +
                   std::to_string(in.mass) + " at " + std::to_string(c.norm()) + " m)");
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
  urdf_read::UrdfRecord model;
  std::string error;
  if (!urdf_read::read_urdf_record(path, model, error)) fail(path, error);
  const std::string robot = "' is not a link of robot '" + model.robot_name + "'";
  if (!model.link(base_link)) fail(path, "base_link '" + base_link + robot);
  if (!model.link(tip_link)) fail(path, "tip_link '" + tip_link + robot);

  // The joints from tip up to base, then reversed.
  std::vector<const JointRecord*> joints;
  const LinkRecord* link = model.link(tip_link);
  while (link->name != base_link) {
    if (link->parent_joint < 0) fail(path, "tip_link '" + tip_link + "' is not below base_link '" + base_link + "'");
    const JointRecord* j = &model.joints[static_cast<std::size_t>(link->parent_joint)];
    joints.push_back(j);
    link = model.link(j->parent_link);
    if (!link) fail(path, "joint '" + j->name + "' names a parent link '" + j->parent_link + "' not in the file");
  }
  std::vector<const JointRecord*> path_joints(joints.rbegin(), joints.rend());

  SerialChain chain;
  chain.name = model.robot_name;
  int n = 0;
  for (const auto& j : path_joints) {
    switch (j->kind) {
      case JointKind::kRevolute:
      case JointKind::kContinuous:
        ++n;
        break;
      case JointKind::kFixed:
        break;
      case JointKind::kPrismatic:
        fail(path, "joint '" + j->name + "' is prismatic (only revolute, continuous and fixed joints are supported)");
      case JointKind::kFloating:
        fail(path, "joint '" + j->name + "' is floating (only revolute, continuous and fixed joints are supported)");
      case JointKind::kPlanar:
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
    check_finite_joint(path, *j);
    const Pose origin = T.then(to_pose(j->origin));
    const LinkRecord* child = model.link(j->child_link);
    if (!child) fail(path, "joint '" + j->name + "' names a child link '" + j->child_link + "' not in the file");
    if (j->kind == JointKind::kFixed) {
      T = origin;  // folded into the next transform
    } else {
      ++i;
      const Eigen::Vector3d axis(j->axis[0], j->axis[1], j->axis[2]);
      if (!(axis.norm() > 1e-9)) fail(path, "joint '" + j->name + "' has a zero axis");
      chain.joint_names.push_back(j->name);
      chain.R0[i] = origin.R;
      chain.p0[i] = origin.p;
      chain.axis[i] = axis.normalized();
      const bool continuous = j->kind == JointKind::kContinuous;
      if (!continuous && !j->has_limits) fail(path, "revolute joint '" + j->name + "' has no <limit>");
      chain.q_min(i) = continuous ? -inf : j->lower;
      chain.q_max(i) = continuous ? inf : j->upper;
      chain.qdot_max(i) = j->has_limits && j->velocity > 0.0 ? j->velocity : inf;
      chain.tau_max(i) = j->has_limits && j->effort > 0.0 ? j->effort : inf;
      if (!(chain.q_min(i) < chain.q_max(i)))
        fail(path, "joint '" + j->name + "' has lower limit >= upper limit");
      T = Pose{};
    }
    if (i >= 0) add_inertial(path, *child, T, chain.pi, i);  // links before the first joint do not move
  }
  if (!chain.pi.allFinite()) fail(path, "the chain's inertial parameters are not finite (a sum of links overflows)");
  // M(q) SPD (Property 1): forward dynamics needs it; mass 0 links are fine while every joint moves a mass.
  const SingularInertia singular = chain_singular_inertia(chain, chain.pi);
  if (singular.joint >= 0)
    fail(path, "the chain's inertia matrix M(q) is not positive definite at q = " + format_numbers(singular.q) +
                   " (joint '" + chain.joint_names[static_cast<std::size_t>(singular.joint)] + "' moves no mass)");
  return chain;
}

}  // namespace teleop
