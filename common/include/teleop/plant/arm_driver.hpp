#pragma once
// Hardware-interface split (as in ros2_control): a node reads the arm's state and writes a torque
// command. Implemented by the built-in simulated arm and by the DDS proxy of an external driver.
#include <cstdint>

#include "teleop/types.hpp"
#include "teleop/config/experiment_config.hpp"

namespace teleop {

struct ArmState {
  using JVec = Vec<kArmJoints>;
  double t = 0.0;                     ///< experiment time of the reading (s)
  JVec q = JVec::Zero();              ///< joint positions (rad)
  JVec qdot = JVec::Zero();           ///< joint velocities (rad/s)
  JVec tau_interaction = JVec::Zero();  ///< measured interaction torque: tau_hum (master) / tau_ext (slave)
  Eigen::Matrix<bool, kArmJoints, 1> in_contact = Eigen::Matrix<bool, kArmJoints, 1>::Constant(true);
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
  virtual void write(const Vec<kArmJoints>& tau_actuator) = 0;
};

}  // namespace teleop
