#pragma once
// The master side of run_node (node_common/include/teleop/node/node_run.hpp): MasterLoopCore,
// q_m out on <prefix>/master_state, theta_ext_hat(t - T2) in from <prefix>/env_estimate_delayed.
#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "teleop/node/plausibility.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/runtime/sample_check.hpp"
#include "teleop_msgs.h"

namespace teleop::node {

struct MasterTraits {
  static constexpr const char* kName = "master_node";
  static constexpr const char* kSide = "master";
  static constexpr TelemetrySide kTelemetry = TelemetrySide::kMaster;
  static constexpr const char* kOutSuffix = kMasterStateRaw;
  static constexpr const char* kInSuffix = kEnvEstimateDelayed;
  static constexpr const char* kEndedReason = "slave estimate stream ended (end-of-stream marker)";
  static constexpr int kInValues = kEnvParams;  // theta_ext_hat = [B, K, C] (3.38)
  using Core = MasterLoopCore;
  using OutMsg = teleop_msgs_MasterState;
  using InMsg = teleop_msgs_EnvEstimate;

  static const dds_topic_descriptor_t& out_desc() { return teleop_msgs_MasterState_desc; }
  static const dds_topic_descriptor_t& in_desc() { return teleop_msgs_EnvEstimate_desc; }
  static std::unique_ptr<SimulatedArm> make_sim_arm(const ExperimentConfig& cfg) { return SimulatedArm::make_master(cfg); }

  static runtime::SampleFault unpack(const InMsg& m, std::int64_t arrival_rt, const runtime::SampleLimits& limits,
                                     std::array<double, kInValues>& v) {
    for (int i = 0; i < kInValues; ++i) v[static_cast<std::size_t>(i)] = m.theta_ext[i];
    return runtime::check_sample(kInValues, kInValues, v.data(), m.source_stamp_ns, m.t_exp, arrival_rt, limits);
  }
  /// What the listener lets through (issue 6 §1): inside the estimator's box.
  static runtime::StreamBounds<kInValues> in_bounds(const ExperimentConfig& cfg) { return theta_ext_bounds(cfg); }
  static constexpr const char* const* kInNames = kThetaExtNames;
  static void offer(Core& core, const runtime::Arrival<kInValues>& a) {
    core.offer(a.t_exp, a.t_arrival - a.t_send, EnvVec(a.values[0], a.values[1], a.values[2]));
  }
  /// q_m(t) as measured at tick k (what the simulator pushes into its forward channel).
  static void fill(OutMsg& m, std::uint64_t k, double t, std::int64_t stamp, const Core& core) {
    m = OutMsg{};
    m.seq = k;
    m.source_stamp_ns = stamp;
    m.t_exp = t;
    m.n_joints = kArmJoints;
    for (int j = 0; j < kArmJoints; ++j) m.q[j] = core.q_m()(j);
  }
  static std::string status(const TelemetryRecord& r) {
    char b[256];
    std::snprintf(b, sizeof b, "t=%.3f e_pm=%.3e,%.3e theta_ext_rx=%.4g,%.4g,%.4g eff_bwd=%.4f", r.t, r.e_pm[0],
                  r.e_pm[1], r.theta_ext_rx[0], r.theta_ext_rx[1], r.theta_ext_rx[2], r.delay_bwd_eff);
    return b;
  }
};

}  // namespace teleop::node
