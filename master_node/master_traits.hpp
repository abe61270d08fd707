#pragma once
// The master side of run_node (node_common/include/teleop/node/node_run.hpp): MasterLoopCore; it
// sends the forward link sample (q_m and the controller's fields) on <prefix>/<forward topic>
// and receives the backward one (arc: theta_ext_hat(t - T2)) from <prefix>/<backward topic>_delayed; the
// wire types follow controller.type (link_wire.hpp).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "teleop/node/link_traits.hpp"
#include "teleop/node/status_line.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/master_loop_core.hpp"

namespace teleop::node {

struct MasterSideTraits {
  static constexpr const char* kName = "master_node";
  static constexpr const char* kSide = "master";
  static constexpr TelemetrySide kTelemetry = TelemetrySide::kMaster;
  static constexpr const char* kEndedReason = MasterLoopCore::kInputEndedReason;
  static constexpr const char* kJoinStart = "the target starts at rest where the arm is (no start-position check)";  // --join (core.join())
  using Core = MasterLoopCore;

  static std::unique_ptr<SimulatedArm> make_sim_arm(const ExperimentConfig& cfg) { return SimulatedArm::make_master(cfg); }
  /// A backward sample after refused ones needs nothing more: the master follows no received
  /// position. What it receives is a torque it renders (arc: theta_ext_hat into the target
  /// impedance, which integrates it into q_d; the other schemes: into tau_m, saturated), so the
  /// refusals only leave the last accepted value in use a little longer, as a loss does.
  static void after_refusal(Core&) {}
  /// So the master fades nothing in (node.log's fade lines are the slave's).
  static std::uint64_t reference_fades(const Core&) { return 0; }
  static double last_fade_t(const Core&) { return 0.0; }
  static std::string status(const TelemetryRecord& r) {
    return status_line(r.t, "e_pm", r.e_pm, "theta_ext_rx", r.theta_ext_rx, "eff_bwd", r.delay_bwd_eff);
  }
  /// The node's traits for the links L of a controller.type (link_wire.hpp's Links).
  template <class L>
  using For = LinkTraits<MasterSideTraits, typename L::Forward, typename L::Backward>;
  /// run(For<links of controller.type>{}).
  template <class F>
  static int with_traits(ControllerType type, F&& run) {
    return with_links(type, [&](auto links) { return run(For<decltype(links)>{}); });
  }
};

}  // namespace teleop::node
