#pragma once
// Topic names of the runtime (Cyclone 0.10.2 accepts letters, digits, '_' and '/', see
// teleop/dds/topic.hpp). The data channel, as relayed by channel_shaper:
//   <prefix>/master_state          master_node -> channel_shaper     (q_m, raw)
//   <prefix>/master_state_delayed  channel_shaper -> slave_node      (q_m(t - T1))
//   <prefix>/env_estimate          slave_node -> channel_shaper      (theta_ext_hat, raw)
//   <prefix>/env_estimate_delayed  channel_shaper -> master_node     (theta_ext_hat(t - T2))
// An external arm driver of side S (master or slave):
//   <prefix>/S/arm_state           driver -> node (ArmStateMsg)
//   <prefix>/S/arm_command         node -> driver (ArmCommand)
#include <string>

#include "teleop/dds/topic.hpp"

namespace teleop::node {

inline constexpr const char* kMasterStateRaw = "master_state";
inline constexpr const char* kMasterStateDelayed = "master_state_delayed";
inline constexpr const char* kEnvEstimateRaw = "env_estimate";
inline constexpr const char* kEnvEstimateDelayed = "env_estimate_delayed";
inline constexpr const char* kArmState = "arm_state";
inline constexpr const char* kArmCommand = "arm_command";

/// `prefix/suffix`, validated (the DDS layer's one definition).
using dds::topic_name;
/// "<prefix>/<side>/<suffix>" (side "master" or "slave").
std::string arm_topic_name(const std::string& prefix, const std::string& side, const std::string& suffix);

}  // namespace teleop::node
