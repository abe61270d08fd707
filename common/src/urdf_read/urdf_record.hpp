#pragma once
// Private: what load_urdf_chain needs of a URDF file, as urdfdom read it (names, joint types,
// origins, axes, limits, inertials), in plain types, so that urdfdom stays out of a program that
// runs only non-URDF arms (read_reexec.cpp).
#include <string>
#include <vector>

namespace teleop::urdf_read {

/// A pose as URDF writes it: position and unit quaternion (w, x, y, z).
struct PoseRecord {
  double x = 0.0, y = 0.0, z = 0.0;
  double qw = 1.0, qx = 0.0, qy = 0.0, qz = 0.0;
};

enum class JointKind { kRevolute, kContinuous, kFixed, kPrismatic, kFloating, kPlanar, kUnknown };

struct JointRecord {
  std::string name, parent_link, child_link;
  JointKind kind = JointKind::kUnknown;
  PoseRecord origin;  ///< parent link frame -> joint frame
  double axis[3] = {1.0, 0.0, 0.0};
  bool has_limits = false;
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
};

struct LinkRecord {
  std::string name;
  int parent_joint = -1;  ///< index into UrdfRecord::joints, -1 for the root
  bool has_inertial = false;
  double mass = 0.0, ixx = 0.0, ixy = 0.0, ixz = 0.0, iyy = 0.0, iyz = 0.0, izz = 0.0;
  PoseRecord inertial_origin;  ///< link frame -> inertial frame
};

struct UrdfRecord {
  std::string robot_name;
  std::vector<LinkRecord> links;
  std::vector<JointRecord> joints;
  /// The link called `name`, nullptr if the file has none.
  const LinkRecord* link(const std::string& name) const {
    for (const LinkRecord& l : links)
      if (l.name == name) return &l;
    return nullptr;
  }
};

/// Reads `path` with urdfdom. false (and `error` set) when urdfdom cannot parse it; never throws.
/// Defined twice: read_urdfdom.cpp (urdfdom linked in) and read_reexec.cpp (the process becomes
/// the program's build with urdfdom, <executable>kUrdfProgramSuffix, and does not return).
bool read_urdf_record(const std::string& path, UrdfRecord& out, std::string& error);

inline constexpr const char* kUrdfProgramSuffix = "_urdf";

}  // namespace teleop::urdf_read
