#pragma once
// Hardware-interface split (as in ros2_control): a node reads the arm's state and writes a torque
// command. Implemented by the built-in simulated arm and by the DDS proxy of an external driver.
#include <cmath>
#include <cstdint>
#include <limits>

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

/// ArmState::periods_since_update of a state `age_s` old at a period of `period_s`: 0 when it is
/// fresh for this tick (age <= half a period), else the periods rounded. Any age gives a defined
/// count: a NaN age or one beyond 2^63 periods (a wire time far in the past) is the maximum, never an
/// out-of-range conversion.
inline std::uint64_t periods_since_update_of(double age_s, double period_s) {
  if (age_s <= 0.5 * period_s) return 0;
  const double periods = age_s / period_s;
  if (!(periods < 9.2e18)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(std::llround(periods));
}

class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  /// Latest state of the arm.
  virtual ArmState read() = 0;
  /// Actuator torque to apply to the joints until the next write (N m). A loop core writes once
  /// per tick, except while the state read() returns is safety.driver_deadline_periods or more
  /// periods old: then it writes nothing, and the driver's own deadline safe action takes over.
  virtual void write(const JointVec& tau_actuator) = 0;
};

}  // namespace teleop
