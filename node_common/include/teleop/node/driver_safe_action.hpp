#pragma once
// An arm driver's safe action (the driver contract's deadline, master_node/README.md): applied
// when no fresh command arrived for safety.driver_deadline_periods periods, after a refused
// (out-of-range or non-finite) command, and before the first command.
//   hold_damped: tau = -driver_damping * qdot (brakes the arm, no set-point)
//   zero_torque: tau = 0 (a real arm's own gravity compensation / brakes hold it)
#include "teleop/config/experiment_config.hpp"
#include "teleop/types.hpp"

namespace teleop::node {

inline JointVec driver_safe_torque(const SafetyConfig& s, const JointVec& qdot) {
  JointVec tau = JointVec::Zero(qdot.size());
  if (s.driver_safe_action == DriverSafeAction::kHoldDamped)
    for (int j = 0; j < qdot.size(); ++j) tau(j) = -s.driver_damping[static_cast<std::size_t>(j)] * qdot(j);
  return tau;
}

/// "hold_damped" or "zero_torque".
inline const char* to_string(DriverSafeAction a) {
  return a == DriverSafeAction::kHoldDamped ? "hold_damped" : "zero_torque";
}

}  // namespace teleop::node
