#include "teleop/node/arm_messages.hpp"

namespace teleop::node {

namespace {

/// n_joints must be the arm's n (and within the arrays): else wrong_count, with both in `d`.
bool count_ok(std::uint32_t n_joints, int n, runtime::FaultDetail& d) {
  if (n_joints == static_cast<std::uint32_t>(n) && n <= teleop_msgs_MAX_JOINTS) return true;
  d.id = n_joints;
  d.ref_id = static_cast<std::uint64_t>(n);
  return false;
}

}  // namespace

runtime::SampleFault unpack_arm_state(const teleop_msgs_ArmStateMsg& m, int n, std::int64_t arrival_realtime_ns,
                                      const runtime::SampleLimits& limits, double* out, runtime::FaultDetail& d) {
  for (int j = 0; j < n; ++j) {  // also when refused: for the log
    out[j] = m.q[j];
    out[n + j] = m.qdot[j];
    out[2 * n + j] = m.tau_ext[j];
  }
  if (!count_ok(m.n_joints, n, d)) return runtime::SampleFault::kCount;
  const auto w = static_cast<std::uint32_t>(arm_state_width(n));
  return runtime::check_sample(w, w, out, m.source_stamp_ns, m.t_exp, arrival_realtime_ns, limits);
}

runtime::SampleFault unpack_arm_command(const teleop_msgs_ArmCommand& m, int n, std::int64_t arrival_realtime_ns,
                                        const runtime::SampleLimits& limits, double* out, runtime::FaultDetail& d) {
  for (int j = 0; j < n; ++j) out[j] = m.tau[j];  // also when refused: for the log
  if (!count_ok(m.n_joints, n, d)) return runtime::SampleFault::kCount;
  const auto w = static_cast<std::uint32_t>(n);
  return runtime::check_sample(w, w, out, m.source_stamp_ns, m.t_exp, arrival_realtime_ns, limits);
}

void fill_arm_state(teleop_msgs_ArmStateMsg& m, std::uint64_t seq, std::int64_t stamp_ns, double t,
                    const ArmState& s) {
  m = teleop_msgs_ArmStateMsg{};
  m.seq = seq;
  m.source_stamp_ns = stamp_ns;
  m.t_exp = t;
  const int n = static_cast<int>(s.q.size());
  m.n_joints = static_cast<std::uint32_t>(n);
  for (int j = 0; j < n && j < teleop_msgs_MAX_JOINTS; ++j) {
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
