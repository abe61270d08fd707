#pragma once
// The external arm driver's wire contract (idl/teleop_msgs.idl): ArmStateMsg up, ArmCommand down.
// Units: q rad, qdot rad/s, tau_ext and tau N m; t_exp s since the common start; source_stamp_ns
// CLOCK_REALTIME ns of the sender. Only the first n_joints (= 2) entries are used.
#include <array>
#include <cstdint>

#include "teleop/config/experiment_config.hpp"  // kArmJoints
#include "teleop/plant/arm_driver.hpp"
#include "teleop/runtime/sample_check.hpp"
#include "teleop_msgs.h"

namespace teleop::node {

/// ArmStateMsg packed for an Inbox: q (2), qdot (2), tau_ext (2).
constexpr int kArmStateValues = 3 * kArmJoints;
using ArmStateValues = std::array<double, kArmStateValues>;
using ArmCommandValues = std::array<double, kArmJoints>;

/// Validates (joint count, finite values, stamps) and packs (also when invalid); kNone when valid.
/// The plausibility bounds of each stream are in plausibility.hpp (runtime::SampleGate).
runtime::SampleFault unpack_arm_state(const teleop_msgs_ArmStateMsg& m, std::int64_t arrival_realtime_ns,
                                      const runtime::SampleLimits& limits, ArmStateValues& out);
runtime::SampleFault unpack_arm_command(const teleop_msgs_ArmCommand& m, std::int64_t arrival_realtime_ns,
                                        const runtime::SampleLimits& limits, ArmCommandValues& out);

/// Message of a state at experiment time t (tau_ext = the measured interaction torque).
void fill_arm_state(teleop_msgs_ArmStateMsg& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                    const ArmState& s);
/// Message of an actuator torque computed at the tick of experiment time t.
void fill_arm_command(teleop_msgs_ArmCommand& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                      const JointVec& tau);

}  // namespace teleop::node
