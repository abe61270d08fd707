#pragma once
// Hardware-interface split (as in ros2_control): a node reads the arm's state and writes a torque
// command. Implemented by the built-in simulated arm and by the DDS proxy of an external driver.
#include <cstdint>

#include "teleop/types.hpp"

namespace teleop {

/// One reading of an arm with n joints (n = the arm model's joints()); every vector has n entries.
struct ArmState {
  using JVec = JointVec;
  ArmState() = default;
  /// At rest at the origin, in contact on every joint.
  explicit ArmState(int n)
      : q(JVec::Zero(n)), qdot(JVec::Zero(n)), tau_interaction(JVec::Zero(n)), in_contact(JointMask::Constant(n, true)) {}
  int joints() const { return static_cast<int>(q.size()); }
  double t = 0.0;          ///< experiment time of the reading (s)
  JVec q;                  ///< joint positions (rad)
  JVec qdot;               ///< joint velocities (rad/s)
  JVec tau_interaction;    ///< measured interaction torque: tau_hum (master) / tau_ext (slave)
  JointMask in_contact;    ///< per joint
  /// Control periods since the driver last delivered a fresh state (0: fresh for this tick).
  /// A core that sees safety.driver_deadline_periods or more stops safely (issue 6 §1).
  std::uint64_t periods_since_update = 0;
};

class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  /// Latest state of the arm.
  virtual ArmState read() = 0;
  /// Actuator torque to apply to the joints until the next write (N m).
  virtual void write(const JointVec& tau_actuator) = 0;
};

}  // namespace teleop
