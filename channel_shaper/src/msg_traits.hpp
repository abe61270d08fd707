#pragma once
// How the shaper reads and rebuilds each relayed message type: the values it keeps in the
// SlotPool (q_m forward, theta_ext_hat backward), the flags (FLAG_*, forwarded unchanged) and the
// topic name suffixes.
#include <algorithm>
#include <cstdint>

#include "teleop_msgs.h"

namespace teleop::shaper {

struct MasterStateTraits {  // forward: q_m, master -> slave (T1)
  using Msg = teleop_msgs_MasterState;
  static constexpr const char* kRawSuffix = "master_state";
  static constexpr const char* kDelayedSuffix = "master_state_delayed";
  static constexpr std::uint32_t kMaxValues = teleop_msgs_MAX_JOINTS;
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_MasterState_desc; }
  static std::uint32_t count(const Msg& m) { return m.n_joints; }
  static std::uint32_t flags(const Msg& m) { return m.flags; }
  static const double* values(const Msg& m) { return m.q; }
  static void rebuild(Msg& m, std::uint64_t seq, std::int64_t stamp_ns, double t_exp, std::uint32_t flags,
                      const double* v, std::uint32_t n) {
    m = Msg{};
    m.seq = seq;
    m.source_stamp_ns = stamp_ns;
    m.t_exp = t_exp;
    m.flags = flags;
    m.n_joints = n;
    std::copy(v, v + n, m.q);
  }
};

struct EnvEstimateTraits {  // backward: theta_ext_hat = [B, K, C] (3.38), slave -> master (T2)
  using Msg = teleop_msgs_EnvEstimate;
  static constexpr const char* kRawSuffix = "env_estimate";
  static constexpr const char* kDelayedSuffix = "env_estimate_delayed";
  static constexpr std::uint32_t kMaxValues = 3;
  static const dds_topic_descriptor_t& descriptor() { return teleop_msgs_EnvEstimate_desc; }
  static std::uint32_t count(const Msg& m) { return (m.flags & teleop_msgs_FLAG_END_OF_STREAM) ? 0 : 3; }
  static std::uint32_t flags(const Msg& m) { return m.flags; }
  static const double* values(const Msg& m) { return m.theta_ext; }
  static void rebuild(Msg& m, std::uint64_t seq, std::int64_t stamp_ns, double t_exp, std::uint32_t flags,
                      const double* v, std::uint32_t n) {
    m = Msg{};
    m.seq = seq;
    m.source_stamp_ns = stamp_ns;
    m.t_exp = t_exp;
    m.flags = flags;
    std::copy(v, v + std::min<std::uint32_t>(n, 3), m.theta_ext);
  }
};

}  // namespace teleop::shaper
