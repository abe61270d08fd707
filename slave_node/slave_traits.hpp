#pragma once
// The slave side of run_node (node_common/include/teleop/node/node_run.hpp): SlaveLoopCore; it
// receives the forward link sample (q_m(t - T1) and the controller's fields) from
// <prefix>/<forward topic>_delayed and sends the backward one (arc: theta_ext_hat) on
// <prefix>/<backward topic>;
// the wire types follow controller.type (link_wire.hpp).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "teleop/node/link_traits.hpp"
#include "teleop/node/status_line.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/slave_loop_core.hpp"

namespace teleop::node {

struct SlaveSideTraits {
  static constexpr const char* kName = "slave_node";
  static constexpr const char* kSide = "slave";
  static constexpr TelemetrySide kTelemetry = TelemetrySide::kSlave;
  static constexpr const char* kEndedReason = SlaveLoopCore::kInputEndedReason;
  static constexpr const char* kJoinStart = "the slave holds where the arm is until a q_m arrives, then ramps to it over safety.ramp_s";  // --join (core.join())
  using Core = SlaveLoopCore;

  static std::unique_ptr<SimulatedArm> make_sim_arm(const ExperimentConfig& cfg) { return SimulatedArm::make_slave(cfg); }
  /// The next q_m taken into use follows refused ones: its step is faded out (ReferenceStepFade).
  static void after_refusal(Core& c) { c.input_refused(); }
  /// Samples taken with their step faded in so far, and when the last fade began (node.log).
  static std::uint64_t reference_fades(const Core& c) { return c.fades_after_refusal() + c.fades_after_gap(); }
  static double last_fade_t(const Core& c) { return c.last_fade_t(); }
  static std::string status(const TelemetryRecord& r) {
    return status_line(r.t, "e_ps", r.e_ps, "theta_ext_hat", r.theta_ext_hat, "eff_fwd", r.delay_fwd_eff);
  }
  /// The node's traits for the links L of a controller.type (link_wire.hpp's Links).
  template <class L>
  using For = LinkTraits<SlaveSideTraits, typename L::Backward, typename L::Forward>;
  /// run(For<links of controller.type>{}).
  template <class F>
  static int with_traits(ControllerType type, F&& run) {
    return with_links(type, [&](auto links) { return run(For<decltype(links)>{}); });
  }
};

}  // namespace teleop::node
