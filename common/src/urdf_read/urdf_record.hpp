#pragma once
// Private: what load_urdf_chain needs of a URDF file, as urdfdom read it (names, joint types,
// origins, axes, limits, inertials), in plain types, so that urdfdom itself can live in a plugin
// (read_plugin.cpp) that a program loads only when an arm is a URDF one.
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
/// Defined twice: read_direct.cpp (urdfdom linked in) and read_plugin.cpp (urdfdom in the plugin).
bool read_urdf_record(const std::string& path, UrdfRecord& out, std::string& error);

/// The one function the plugin exports (read_urdfdom.cpp), looked up by read_plugin.cpp.
using ReadEntry = bool (*)(const std::string& path, UrdfRecord& out, std::string& error);
inline constexpr const char* kPluginEntry = "teleop_urdf_read_v1";
inline constexpr const char* kPluginFile = "libteleop_urdf_reader.so";

}  // namespace teleop::urdf_read
