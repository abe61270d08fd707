#pragma once
// The slave side of run_node (node_common/include/teleop/node/node_run.hpp): SlaveLoopCore,
// q_m(t - T1) in from <prefix>/master_state_delayed, theta_ext_hat out on <prefix>/env_estimate.
#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "teleop/node/plausibility.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_check.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop_msgs.h"

namespace teleop::node {

struct SlaveTraits {
  static constexpr const char* kName = "slave_node";
  static constexpr const char* kSide = "slave";
  static constexpr TelemetrySide kTelemetry = TelemetrySide::kSlave;
  static constexpr const char* kOutSuffix = kEnvEstimateRaw;
  static constexpr const char* kInSuffix = kMasterStateDelayed;
  static constexpr const char* kEndedReason = "master stream ended (end-of-stream marker)";
  static constexpr int kInValues = kArmJoints;  // q_m
  using Core = SlaveLoopCore;
  using OutMsg = teleop_msgs_EnvEstimate;
  using InMsg = teleop_msgs_MasterState;

  static const dds_topic_descriptor_t& out_desc() { return teleop_msgs_EnvEstimate_desc; }
  static const dds_topic_descriptor_t& in_desc() { return teleop_msgs_MasterState_desc; }
  static std::unique_ptr<SimulatedArm> make_sim_arm(const ExperimentConfig& cfg) { return SimulatedArm::make_slave(cfg); }

  static runtime::SampleFault unpack(const InMsg& m, std::int64_t arrival_rt, const runtime::SampleLimits& limits,
                                     std::array<double, kInValues>& v) {
    if (m.n_joints != static_cast<std::uint32_t>(kInValues)) return runtime::SampleFault::kCount;
    for (int i = 0; i < kInValues; ++i) v[static_cast<std::size_t>(i)] = m.q[i];
    return runtime::check_sample(m.n_joints, kInValues, v.data(), m.source_stamp_ns, m.t_exp, arrival_rt, limits);
  }
  /// What the listener lets through (issue 6 §1): inside the master's joint limits, bounded jumps.
  static runtime::StreamBounds<kInValues> in_bounds(const ExperimentConfig& cfg) { return q_m_bounds(cfg); }
  static constexpr const char* const* kInNames = kQmNames;
  static void offer(Core& core, const runtime::Arrival<kInValues>& a) {
    core.offer(a.t_exp, a.t_arrival - a.t_send, Vec<kArmJoints>(a.values[0], a.values[1]));
  }
  /// theta_ext_hat after tick k's estimator update (what the simulator pushes backward).
  static void fill(OutMsg& m, std::uint64_t k, double t, std::int64_t stamp, const Core& core) {
    m = OutMsg{};
    m.seq = k;
    m.source_stamp_ns = stamp;
    m.t_exp = t;
    for (int i = 0; i < kEnvParams; ++i) m.theta_ext[i] = core.theta_ext_hat()(i);
  }
  static std::string status(const TelemetryRecord& r) {
    char b[256];
    std::snprintf(b, sizeof b, "t=%.3f e_ps=%.3e,%.3e theta_ext_hat=%.4g,%.4g,%.4g eff_fwd=%.4f", r.t, r.e_ps[0],
                  r.e_ps[1], r.theta_ext_hat[0], r.theta_ext_hat[1], r.theta_ext_hat[2], r.delay_fwd_eff);
    return b;
  }
};

}  // namespace teleop::node
