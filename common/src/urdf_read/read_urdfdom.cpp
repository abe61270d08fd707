// read_urdf_record (urdf_record.hpp) with urdfdom linked in: the file through urdfdom, into a UrdfRecord.
#include <exception>
#include <map>

#include <urdf_parser/urdf_parser.h>

#include "urdf_record.hpp"

namespace teleop::urdf_read {
namespace {

PoseRecord pose(const urdf::Pose& u) {
  return {u.position.x, u.position.y, u.position.z, u.rotation.w, u.rotation.x, u.rotation.y, u.rotation.z};
}

JointKind kind(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return JointKind::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointKind::kContinuous;
    case urdf::Joint::FIXED: return JointKind::kFixed;
    case urdf::Joint::PRISMATIC: return JointKind::kPrismatic;
    case urdf::Joint::FLOATING: return JointKind::kFloating;
    case urdf::Joint::PLANAR: return JointKind::kPlanar;
    default: return JointKind::kUnknown;
  }
}

bool read_with_urdfdom(const std::string& path, UrdfRecord& out, std::string& error) {
  try {
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
    if (!model) {
      error = "urdfdom cannot parse the file";
      return false;
    }
    out = UrdfRecord{};
    out.robot_name = model->getName();
    std::map<std::string, int> joint_index;
    for (const auto& [name, j] : model->joints_) {
      JointRecord r;
      r.name = j->name;
      r.parent_link = j->parent_link_name;
      r.child_link = j->child_link_name;
      r.kind = kind(j->type);
      r.origin = pose(j->parent_to_joint_origin_transform);
      r.axis[0] = j->axis.x, r.axis[1] = j->axis.y, r.axis[2] = j->axis.z;
      if (j->limits) {
        r.has_limits = true;
        r.lower = j->limits->lower, r.upper = j->limits->upper;
        r.velocity = j->limits->velocity, r.effort = j->limits->effort;
      }
      joint_index[name] = static_cast<int>(out.joints.size());
      out.joints.push_back(std::move(r));
    }
    for (const auto& [name, l] : model->links_) {
      LinkRecord r;
      r.name = l->name;
      if (l->parent_joint) r.parent_joint = joint_index.at(l->parent_joint->name);
      if (l->inertial) {
        const urdf::Inertial& in = *l->inertial;
        r.has_inertial = true;
        r.mass = in.mass, r.ixx = in.ixx, r.ixy = in.ixy, r.ixz = in.ixz;
        r.iyy = in.iyy, r.iyz = in.iyz, r.izz = in.izz;
        r.inertial_origin = pose(in.origin);
      }
      out.links.push_back(std::move(r));
    }
    return true;
  } catch (const std::exception& e) {
    error = std::string("urdfdom cannot parse the file (") + e.what() + ")";
    return false;
  }
}

}  // namespace
}  // namespace teleop::urdf_read

bool teleop::urdf_read::read_urdf_record(const std::string& path, UrdfRecord& out, std::string& error) {
  return read_with_urdfdom(path, out, error);
}
