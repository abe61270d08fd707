#pragma once
// An arm driver's safe action (the driver contract's deadline, master_node/README.md): applied
// when no fresh command arrived for safety.driver_deadline_periods periods, after a refused
// (out-of-range or non-finite) command, and before the first command.
//   hold_damped: tau = -driver_damping * qdot (brakes the arm, no set-point), within +-tau_max
//     (the config keeps it inside up to qdot_max; beyond, a runaway arm gets the bound), and 0 on a
//     joint whose measured qdot is not finite (nothing to brake against)
//   zero_torque: tau = 0 (a real arm's own gravity compensation / brakes hold it)
#include <cmath>

#include "teleop/config/experiment_config.hpp"
#include "teleop/types.hpp"

namespace teleop::node {

/// The safe action's torque for an arm of limits `side` (safety.master or safety.slave).
inline JointVec driver_safe_torque(const SafetyConfig& s, const ArmLimitsConfig& side, const JointVec& qdot) {
  JointVec tau = JointVec::Zero(qdot.size());
  if (s.driver_safe_action == DriverSafeAction::kHoldDamped)
    for (int j = 0; j < qdot.size(); ++j) {
      const auto i = static_cast<std::size_t>(j);
      const double x = -s.driver_damping[i] * qdot(j), lim = side.tau_max[i];
      tau(j) = !std::isfinite(x) ? 0.0 : std::fabs(x) > lim ? std::copysign(lim, x) : x;
    }
  return tau;
}

/// "hold_damped" or "zero_torque".
inline const char* to_string(DriverSafeAction a) {
  return a == DriverSafeAction::kHoldDamped ? "hold_damped" : "zero_torque";
}

}  // namespace teleop::node
