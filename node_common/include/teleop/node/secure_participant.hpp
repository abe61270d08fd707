#pragma once
// The participant of a runtime process, with the secure DDS profile (DDS Security: authentication,
// access control, encryption) when security.enabled: Cyclone's dds.sec.* participant QoS
// properties point at the process's identity in security.dir (README "Secure profile").
#include <string>

#include "teleop/config/experiment_config.hpp"
#include "teleop/config/security_files.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/qos.hpp"

namespace teleop::node {

/// The dds.sec.* properties (builtin auth, access control and crypto plugins) for `files`.
dds::Qos security_qos(const SecurityFiles& files);

/// Joins cfg.dds.domain as `identity` (master, slave, shaper, arm_master, arm_slave). With the
/// profile off this is exactly dds::Participant(cfg.dds.domain); with it on, a missing file is a
/// ConfigError naming security.dir (check_security_identity).
dds::Participant open_participant(const ExperimentConfig& cfg, const std::string& identity);

}  // namespace teleop::node
