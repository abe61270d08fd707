#include "teleop/config/security_files.hpp"

#include <algorithm>
#include <filesystem>

#include "teleop/config/config_loader.hpp"

namespace teleop {

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  const std::filesystem::path d(dir);
  auto in = [&](const std::string& name) { return (d / name).string(); };
  return {in("identity_ca.pem"),    in(identity + "_cert.pem"), in(identity + "_key.pem"),
          in("permissions_ca.pem"), in("governance.p7s"),       in(identity + "_permissions.p7s")};
}

std::vector<std::string> shared_security_file_names() {
  return {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"};
}

void check_security_identity(const ExperimentConfig& cfg, const std::string& identity) {
  if (!cfg.security.enabled) return;
  const std::string file = cfg.source_file.empty() ? "<config>" : cfg.source_file;
  const auto& known = security_identities();
  if (std::find(known.begin(), known.end(), identity) == known.end())
    throw ConfigError(file, "security.dir", "no identity '" + identity + "' in the secure profile");
  const SecurityFiles f = security_files(cfg.security.dir, identity);
  for (const std::string* p : {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca, &f.governance,
                               &f.permissions}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*p, ec))
      throw ConfigError(file, "security.dir",
                        "missing " + *p + " (identity '" + identity +
                            "'; make the folder with launch_scripts/make_security.sh)");
  }
}

}  // namespace teleop
