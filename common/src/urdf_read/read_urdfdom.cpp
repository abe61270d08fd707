// read_urdf_record (urdf_record.hpp) with urdfdom linked in: the file through urdfdom, into a UrdfRecord.
#include <exception>
#include <map>
#include <mutex>
#include <string>

#include <console_bridge/console.h>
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

// urdfdom reports what it cannot read through console_bridge and, for some elements, still returns a
// model: a malformed <inertial> (mass "0,5", an origin "inf 0 0") becomes a default, massless one.
// While it parses, this handler takes the place of console_bridge's and keeps the error-level
// messages (warnings go to the previous handler), so any error fails the read, with urdfdom's text.
// It catches whatever urdfdom reports, in every element and version, without parsing the XML twice.
class ErrorCapture : public console_bridge::OutputHandler {
 public:
  ErrorCapture() : previous_(console_bridge::getOutputHandler()), level_(console_bridge::getLogLevel()) {
    if (level_ > console_bridge::CONSOLE_BRIDGE_LOG_ERROR) console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    console_bridge::useOutputHandler(this);
  }
  ~ErrorCapture() override {
    console_bridge::useOutputHandler(previous_);
    console_bridge::setLogLevel(level_);
  }
  ErrorCapture(const ErrorCapture&) = delete;
  ErrorCapture& operator=(const ErrorCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* filename, int line) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors_ += (errors_.empty() ? "" : "; ") + text;
    } else if (previous_) {
      previous_->log(text, level, filename, line);
    }
  }
  const std::string& errors() const { return errors_; }

 private:
  console_bridge::OutputHandler* previous_;
  console_bridge::LogLevel level_;
  std::string errors_;
};

std::mutex& console_mutex() {  // console_bridge's handler is one per process
  static std::mutex m;
  return m;
}

bool read_with_urdfdom(const std::string& path, UrdfRecord& out, std::string& error) {
  try {
    urdf::ModelInterfaceSharedPtr model;
    std::string reported;
    {
      const std::lock_guard<std::mutex> lock(console_mutex());
      ErrorCapture capture;
      model = urdf::parseURDFFile(path);
      reported = capture.errors();
    }
    if (!model || !reported.empty()) {
      error = "urdfdom cannot parse the file" + (reported.empty() ? std::string() : " (" + reported + ")");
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
