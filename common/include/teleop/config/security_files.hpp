#pragma once
// The files of the secure DDS profile in security.dir, as launch_scripts/make_security.sh writes
// them (README "Secure profile"): shared by every process
//   identity_ca.pem  permissions_ca.pem  governance.p7s
// and per identity (master, slave, shaper, arm_master, arm_slave)
//   <identity>_cert.pem  <identity>_key.pem  <identity>_permissions.p7s
#include <string>
#include <vector>

#include "teleop/config/experiment_config.hpp"

namespace teleop {

/// The identities make_security.sh creates (arm_<side>: the fake_arm_driver of that side).
inline const std::vector<std::string>& security_identities() {
  static const std::vector<std::string> names{"master", "slave", "shaper", "arm_master", "arm_slave"};
  return names;
}

/// Absolute paths of one participant's security files (names only, no file access).
struct SecurityFiles {
  std::string identity_ca, certificate, private_key;   // authentication
  std::string permissions_ca, governance, permissions;  // access control
};

/// The files of `identity` in folder `dir`.
SecurityFiles security_files(const std::string& dir, const std::string& identity);

/// The names (relative to security.dir) every process needs.
std::vector<std::string> shared_security_file_names();

/// When cfg.security.enabled: throws ConfigError naming security.dir and the first missing file
/// of `identity` (or the unknown identity). Does nothing when the profile is off.
void check_security_identity(const ExperimentConfig& cfg, const std::string& identity);

}  // namespace teleop
