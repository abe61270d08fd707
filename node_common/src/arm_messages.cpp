#include "teleop/node/arm_messages.hpp"

namespace teleop::node {

runtime::SampleFault unpack_arm_state(const teleop_msgs_ArmStateMsg& m, std::int64_t arrival_realtime_ns,
                                      const runtime::SampleLimits& limits, ArmStateValues& out) {
  if (m.n_joints != static_cast<std::uint32_t>(kArmJoints)) return runtime::SampleFault::kCount;
  for (int j = 0; j < kArmJoints; ++j) {
    out[static_cast<std::size_t>(j)] = m.q[j];
    out[static_cast<std::size_t>(kArmJoints + j)] = m.qdot[j];
    out[static_cast<std::size_t>(2 * kArmJoints + j)] = m.tau_ext[j];
  }
  return runtime::check_sample(kArmStateValues, kArmStateValues, out.data(), m.source_stamp_ns, m.t_exp,
                               arrival_realtime_ns, limits);
}

runtime::SampleFault unpack_arm_command(const teleop_msgs_ArmCommand& m, std::int64_t arrival_realtime_ns,
                                        const runtime::SampleLimits& limits, ArmCommandValues& out) {
  for (int j = 0; j < kArmJoints; ++j) out[static_cast<std::size_t>(j)] = m.tau[j];  // also when refused: for the log
  return runtime::check_sample(m.n_joints, kArmJoints, m.tau, m.source_stamp_ns, m.t_exp, arrival_realtime_ns,
                               limits);
}

void fill_arm_state(teleop_msgs_ArmStateMsg& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                    const ArmState& s) {
  m = teleop_msgs_ArmStateMsg{};
  m.seq = seq;
  m.source_stamp_ns = stamp_ns;
  m.t_exp = t;
  m.n_joints = kArmJoints;
  for (int j = 0; j < kArmJoints; ++j) {
    m.q[j] = s.q(j);
    m.qdot[j] = s.qdot(j);
    m.tau_ext[j] = s.tau_interaction(j);
  }
}

void fill_arm_command(teleop_msgs_ArmCommand& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                      const JointVec& tau) {
  m = teleop_msgs_ArmCommand{};
  m.seq = seq;
  m.source_stamp_ns = stamp_ns;
  m.t_exp = t;
  m.n_joints = static_cast<std::uint32_t>(tau.size());
  for (int j = 0; j < tau.size() && j < teleop_msgs_MAX_JOINTS; ++j) m.tau[j] = tau(j);
}

}  // namespace teleop::node
