#pragma once
// The external arm driver's wire contract (idl/teleop_msgs.idl): ArmStateMsg up, ArmCommand down.
// Units: q rad, qdot rad/s, tau_ext and tau N m; t_exp s since the common start; source_stamp_ns
// CLOCK_REALTIME ns of the sender. The arrays are MAX_JOINTS long; a sender writes n_joints = n
// (the arm model's) and the first n entries, the rest zero; a receiver refuses n_joints != n
// (wrong_count), never truncates or pads.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "teleop/config/arm_size.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/runtime/sample_check.hpp"
#include "teleop_msgs.h"

namespace teleop::node {

static_assert(kMaxJoints <= teleop_msgs_MAX_JOINTS, "the wire types carry every arm the models allow");

/// The arm's n joints (the model's: arm_joint_count), checked against what the wire types carry
/// (std::invalid_argument otherwise). Every sender and receiver of the wire is sized by it.
inline int wire_joints(const ExperimentConfig& cfg) {
  const int n = arm_joint_count(cfg.arm);
  if (n < 1 || n > teleop_msgs_MAX_JOINTS)
    throw std::invalid_argument("arm: " + std::to_string(n) + " joints; the wire types carry 1 to " +
                                std::to_string(teleop_msgs_MAX_JOINTS) + " (idl/teleop_msgs.idl MAX_JOINTS)");
  return n;
}

/// ArmStateMsg packed for an Inbox: q (n), qdot (n), tau_ext (n).
constexpr int arm_state_width(int n) { return 3 * n; }

/// Validates (n_joints = n, finite values, stamps) and packs the first n entries (also when
/// invalid, for the log) into `out` (arm_state_width(n) values, resp. n); kNone when valid. A
/// wrong_count fills `d` with the announced and the expected n_joints. The plausibility bounds
/// of each stream are in plausibility.hpp (runtime::SampleGate).
runtime::SampleFault unpack_arm_state(const teleop_msgs_ArmStateMsg& m, int n, std::int64_t arrival_realtime_ns,
                                      const runtime::SampleLimits& limits, double* out, runtime::FaultDetail& d);
runtime::SampleFault unpack_arm_command(const teleop_msgs_ArmCommand& m, int n, std::int64_t arrival_realtime_ns,
                                        const runtime::SampleLimits& limits, double* out, runtime::FaultDetail& d);

/// Message of a state at experiment time t (tau_ext = the measured interaction torque), n = s.q.size().
void fill_arm_state(teleop_msgs_ArmStateMsg& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                    const ArmState& s);
/// Message of an actuator torque computed at the tick of experiment time t, n = tau.size().
void fill_arm_command(teleop_msgs_ArmCommand& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                      const JointVec& tau);

}  // namespace teleop::node
